//! Many points in one call.
//!
//! * `psm_batch_evaluate`: struct of arrays (one array per quantity). The fast path:
//!   the caller passes only the columns it has and asks only for the columns it wants,
//!   and the arguments (pointers, options, column choice) are checked once per call.
//! * `psm_point_evaluate_array`: array of `PsmFlightState` in, array of `PsmPointResult` out;
//!   convenient when the points already live in structs.
//!
//! Both give every row its own status; a failed row never stops the others.

use super::aircraft::{handle, PsmAircraft};
use super::args::{array, array_mut, flag, input, optional_array, optional_array_mut};
use super::point::{
    set_speed, speed_error, with_result_fields, PsmFlightState, PsmOptions, PsmPointResult,
    PsmSpeedKind,
};
use super::status::{guard, Failure, PsmStatus};
use psmodel::aircraft::Aircraft;
use psmodel::batch::{evaluate_rows, temperature_kind, BatchRows, Chunk, InputLanes};
use psmodel::error::ModelError;
use psmodel::lanes::{PointLanes, LANES};
use psmodel::limits::check_state;
use psmodel::parallel::{share_out, PART_ROWS};
use psmodel::point::ModelOptions;
use psmodel::point::{AirTemperature, FlightState, GroundTrack};
use std::sync::{Mutex, PoisonError};

/// Input columns of `psm_batch_evaluate`: each a pointer to `count` values, or NULL.
///
/// Required: `mass_kg`, `flight_level`, and exactly one of the four speed columns.
/// Optional (NULL means the stated default for every row): at most one of
/// `isa_deviation_k` / `air_temperature_k` (neither: ISA); the rate columns (0);
/// `latitude_deg` (none: constant gravity); `groundspeed_m_s` with `track_deg` (both
/// or neither; need `latitude_deg`). Zero-initialise the struct (`PsmBatchInput in =
/// {0};`) and set the columns you have. Ranges and units as in `PsmFlightState`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmBatchInput {
    /// Total aircraft mass, kg. Required.
    pub mass_kg: *const f64,
    /// Flight level (pressure altitude in hundreds of feet). Required.
    pub flight_level: *const f64,
    /// Flight Mach number.
    pub mach: *const f64,
    /// True airspeed, m/s.
    pub true_airspeed_m_s: *const f64,
    /// Calibrated airspeed, m/s.
    pub calibrated_airspeed_m_s: *const f64,
    /// Equivalent airspeed, m/s.
    pub equivalent_airspeed_m_s: *const f64,
    /// Deviation from ISA temperature, K.
    pub isa_deviation_k: *const f64,
    /// Static air temperature, K.
    pub air_temperature_k: *const f64,
    /// True rate of climb dh/dt, m/s.
    pub rate_of_climb_m_s: *const f64,
    /// Rate of change of true airspeed, m/s².
    pub true_airspeed_rate_m_s2: *const f64,
    /// Tail-wind component, m/s.
    pub tailwind_m_s: *const f64,
    /// Rate of change of the tail-wind component, m/s².
    pub tailwind_rate_m_s2: *const f64,
    /// Geodetic latitude, degrees.
    pub latitude_deg: *const f64,
    /// Ground speed, m/s (Eötvös term of Eq. 7).
    pub groundspeed_m_s: *const f64,
    /// Ground track from true North, degrees.
    pub track_deg: *const f64,
    /// 1: check the operating limits with footnote 12's 20 % relaxation; 0: nominal.
    /// Used only when `PsmBatchOutput.limit_flags` is not NULL.
    pub relaxed_limits: u32,
}

/// Output columns of `psm_batch_evaluate`: each a pointer to room for `count` values,
/// or NULL for "not wanted" (only `status` is required). The names, units and
/// meanings are those of `PsmPointResult`. Rows whose status is not `PSM_OK` get NaN
/// in every double column and 0 in every integer column.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmBatchOutput {
    /// Per-row status (`PsmStatus` values). Required.
    pub status: *mut u32,
    /// Per-row bit-set of `PsmLimitFlag` values (computed only when not NULL).
    pub limit_flags: *mut u32,
    /// Flight Mach number used.
    pub mach: *mut f64,
    /// Static pressure, Pa.
    pub static_pressure_pa: *mut f64,
    /// Static air temperature, K.
    pub air_temperature_k: *mut f64,
    /// Air density, kg/m³.
    pub density_kg_m3: *mut f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: *mut f64,
    /// Dynamic viscosity, Pa·s.
    pub dynamic_viscosity_pa_s: *mut f64,
    /// True airspeed, m/s.
    pub true_airspeed_m_s: *mut f64,
    /// Net vertical acceleration, m/s².
    pub gravity_m_s2: *mut f64,
    /// Climb gradient, rad.
    pub climb_angle_rad: *mut f64,
    /// Aircraft Reynolds number.
    pub reynolds_number: *mut f64,
    /// Skin-friction coefficient.
    pub skin_friction_coefficient: *mut f64,
    /// Zero-lift drag coefficient.
    pub zero_lift_drag_coefficient: *mut f64,
    /// Low-speed Oswald factor.
    pub oswald_factor: *mut f64,
    /// Lift-dependent drag factor.
    pub lift_dependent_drag_factor: *mut f64,
    /// Crest-critical Mach number.
    pub crest_critical_mach: *mut f64,
    /// Wave-drag variable.
    pub wave_drag_variable: *mut f64,
    /// Wave-drag coefficient.
    pub wave_drag_coefficient: *mut f64,
    /// Lift coefficient.
    pub lift_coefficient: *mut f64,
    /// Drag coefficient.
    pub drag_coefficient: *mut f64,
    /// Lift-to-drag ratio.
    pub lift_to_drag: *mut f64,
    /// Total required net thrust, N.
    pub thrust_n: *mut f64,
    /// Total thrust coefficient.
    pub thrust_coefficient: *mut f64,
    /// Best overall efficiency at this Mach number.
    pub best_overall_efficiency: *mut f64,
    /// Thrust coefficient of best efficiency.
    pub thrust_coefficient_at_best_efficiency: *mut f64,
    /// Normalised thrust.
    pub normalised_thrust: *mut f64,
    /// η_o from the engine map before deterioration.
    pub map_overall_efficiency: *mut f64,
    /// η_o before deterioration, consistent with the fuel flow.
    pub overall_efficiency_new: *mut f64,
    /// In-service η_o.
    pub overall_efficiency_in_service: *mut f64,
    /// Total fuel mass flow, kg/s.
    pub fuel_flow_kg_s: *mut f64,
    /// Flight-idle fuel flow, kg/s.
    pub flight_idle_fuel_flow_kg_s: *mut f64,
    /// 1 when at flight idle, else 0.
    pub flight_idle: *mut u32,
    /// Bit-set of `PsmModelFlag` values.
    pub model_flags: *mut u32,
    /// Iterations of the mass-loss term.
    pub iterations: *mut u32,
}

/// The value a failed row gets: NaN for quantities, 0 for integers.
trait Missing: Copy {
    const MISSING: Self;
}
impl Missing for f64 {
    const MISSING: f64 = f64::NAN;
}
impl Missing for u32 {
    const MISSING: u32 = 0;
}

macro_rules! output_columns {
    (; $($ty:ident $name:ident = $value:expr, $lane:expr;)*) => {
        /// The checked output columns (None: not wanted).
        struct Columns {
            $($name: Option<*mut $ty>,)*
        }

        impl Columns {
            fn new(out: &PsmBatchOutput, count: usize) -> Result<Columns, Failure> {
                Ok(Columns {
                    $($name: optional_array_mut(
                        out.$name,
                        count,
                        concat!("output->", stringify!($name)),
                    )?,)*
                })
            }

            /// Whether no column but `fuel_flow_kg_s` is wanted (the kernel can then
            /// compute the fuel flow only).
            fn fuel_flow_at_most(&self) -> bool {
                true $(&& (self.$name.is_none() || stringify!($name) == "fuel_flow_kg_s"))*
            }

            /// Writes the rows of `chunk` into every wanted column, column by column
            /// (NaN/0 for the rows that failed).
            ///
            /// # Safety
            /// Every column must have room for `chunk.start + chunk.len` values.
            #[inline(always)]
            unsafe fn write_chunk(&self, chunk: &Chunk) {
                $(
                    if let Some(column) = self.$name {
                        for k in 0..chunk.len {
                            let v: $ty = if chunk.ok[k] {
                                ($lane)(&chunk.points, k)
                            } else {
                                <$ty as Missing>::MISSING
                            };
                            // SAFETY: in bounds by the caller's contract.
                            unsafe { column.add(chunk.start + k).write(v) };
                        }
                    }
                )*
            }

            /// [`Self::write_chunk`] of a full chunk whose rows all passed: each wanted
            /// column as one whole-chunk write, with no test per row.
            ///
            /// # Safety
            /// Every column must have room for `chunk.start + LANES` values.
            #[inline(always)]
            unsafe fn write_full_chunk(&self, chunk: &Chunk) {
                $(
                    if let Some(column) = self.$name {
                        let values: [$ty; LANES] =
                            std::array::from_fn(|k| ($lane)(&chunk.points, k));
                        // SAFETY: in bounds by the caller's contract.
                        unsafe {
                            column
                                .add(chunk.start)
                                .cast::<[$ty; LANES]>()
                                .write_unaligned(values)
                        };
                    }
                )*
            }
        }

        impl PsmPointResult {
            /// The result of a failed row: NaN quantities, zero integers.
            fn missing() -> PsmPointResult {
                PsmPointResult { $($name: <$ty as Missing>::MISSING,)* }
            }
        }
    };
}
with_result_fields!(output_columns!());

/// How the air temperature columns are given.
#[derive(Clone, Copy)]
enum TemperatureColumn {
    Isa,
    Deviation(*const f64),
    Kelvin(*const f64),
}

/// The checked input columns.
struct InputColumns {
    mass_kg: *const f64,
    flight_level: *const f64,
    speed_kind: PsmSpeedKind,
    speed: *const f64,
    temperature: TemperatureColumn,
    rate_of_climb_m_s: Option<*const f64>,
    true_airspeed_rate_m_s2: Option<*const f64>,
    tailwind_m_s: Option<*const f64>,
    tailwind_rate_m_s2: Option<*const f64>,
    latitude_deg: Option<*const f64>,
    ground_track: Option<(*const f64, *const f64)>,
}

impl InputColumns {
    fn new(input: &PsmBatchInput, count: usize) -> Result<InputColumns, Failure> {
        let speeds = [
            (PsmSpeedKind::Mach, input.mach),
            (PsmSpeedKind::TrueAirspeed, input.true_airspeed_m_s),
            (
                PsmSpeedKind::CalibratedAirspeed,
                input.calibrated_airspeed_m_s,
            ),
            (
                PsmSpeedKind::EquivalentAirspeed,
                input.equivalent_airspeed_m_s,
            ),
        ];
        let given = speeds.iter().filter(|(_, p)| !p.is_null()).count();
        let first = speeds.iter().find(|(_, p)| !p.is_null());
        let (speed_kind, speed) = match (given, first) {
            (1, Some(&pair)) => pair,
            _ => {
                return Err(Failure::argument(format!(
                    "exactly one of input->mach, true_airspeed_m_s, calibrated_airspeed_m_s, \
                     equivalent_airspeed_m_s must be given ({given} are)"
                )))
            }
        };
        let speed = array(speed, count, &format!("input->{}", speed_kind.field()))?;
        let temperature = match (
            optional_array(input.isa_deviation_k, count, "input->isa_deviation_k")?,
            optional_array(input.air_temperature_k, count, "input->air_temperature_k")?,
        ) {
            (None, None) => TemperatureColumn::Isa,
            (Some(d), None) => TemperatureColumn::Deviation(d),
            (None, Some(t)) => TemperatureColumn::Kelvin(t),
            (Some(_), Some(_)) => {
                return Err(Failure::argument(
                    "input->isa_deviation_k and input->air_temperature_k are both given \
                     (at most one may be)",
                ))
            }
        };
        let latitude_deg = optional_array(input.latitude_deg, count, "input->latitude_deg")?;
        let ground_track = match (
            optional_array(input.groundspeed_m_s, count, "input->groundspeed_m_s")?,
            optional_array(input.track_deg, count, "input->track_deg")?,
        ) {
            (None, None) => None,
            (Some(g), Some(t)) => {
                if latitude_deg.is_none() {
                    return Err(Failure::argument(
                        "input->groundspeed_m_s and track_deg need input->latitude_deg (the \
                         Eötvös term of Eq. 7 depends on the latitude)",
                    ));
                }
                Some((g, t))
            }
            _ => {
                return Err(Failure::argument(
                    "input->groundspeed_m_s and input->track_deg must be given together",
                ))
            }
        };
        Ok(InputColumns {
            mass_kg: array(input.mass_kg, count, "input->mass_kg")?,
            flight_level: array(input.flight_level, count, "input->flight_level")?,
            speed_kind,
            speed,
            temperature,
            rate_of_climb_m_s: optional_array(
                input.rate_of_climb_m_s,
                count,
                "input->rate_of_climb_m_s",
            )?,
            true_airspeed_rate_m_s2: optional_array(
                input.true_airspeed_rate_m_s2,
                count,
                "input->true_airspeed_rate_m_s2",
            )?,
            tailwind_m_s: optional_array(input.tailwind_m_s, count, "input->tailwind_m_s")?,
            tailwind_rate_m_s2: optional_array(
                input.tailwind_rate_m_s2,
                count,
                "input->tailwind_rate_m_s2",
            )?,
            latitude_deg,
            ground_track,
        })
    }

    /// Writes the core state of row `i` into `state` field by field (speed still to be
    /// set).
    ///
    /// # Safety
    /// `i` must be below the count the columns were checked for.
    #[inline]
    unsafe fn read_state(&self, i: usize, state: &mut FlightState) {
        // SAFETY: every column holds at least `count` values (caller's contract).
        let at = |p: *const f64| unsafe { p.add(i).read() };
        let or_zero = |p: Option<*const f64>| p.map_or(0.0, at);
        state.mass_kg = at(self.mass_kg);
        state.mach = 0.0;
        state.flight_level = at(self.flight_level);
        state.temperature = match self.temperature {
            TemperatureColumn::Isa => AirTemperature::Isa,
            TemperatureColumn::Deviation(p) => AirTemperature::IsaDeviation(at(p)),
            TemperatureColumn::Kelvin(p) => AirTemperature::Kelvin(at(p)),
        };
        state.rate_of_climb_m_s = or_zero(self.rate_of_climb_m_s);
        state.true_airspeed_rate_m_s2 = or_zero(self.true_airspeed_rate_m_s2);
        state.tailwind_m_s = or_zero(self.tailwind_m_s);
        state.tailwind_rate_m_s2 = or_zero(self.tailwind_rate_m_s2);
        state.latitude_deg = self.latitude_deg.map(at);
        state.ground_track = self.ground_track.map(|(g, t)| GroundTrack {
            groundspeed_m_s: at(g),
            track_deg: at(t),
        });
    }
}

impl InputColumns {
    /// Whether `read_lanes` can read these columns: the speed as a Mach number (an
    /// airspeed is converted row by row) and no latitude or ground track.
    fn lane_readable(&self) -> bool {
        self.speed_kind == PsmSpeedKind::Mach
            && self.latitude_deg.is_none()
            && self.ground_track.is_none()
    }

    /// Reads rows `start..start + len` into `lanes`, column by column, as `read_state`
    /// and `set_speed` would (the columns must be `lane_readable`).
    ///
    /// # Safety
    /// `start + len` must not exceed the count the columns were checked for.
    #[inline(always)]
    unsafe fn read_lanes(&self, start: usize, len: usize, lanes: &mut InputLanes) {
        let len = len.min(LANES);
        // A whole chunk as one fixed-size copy (a slice copy of run-time length is a
        // call to memmove, which cost a fifth of the batch).
        let copy = |to: &mut [f64; LANES], from: Option<*const f64>| match from {
            // SAFETY: every column holds at least `start + len` values (caller's
            // contract).
            Some(p) if len == LANES => {
                *to = unsafe { p.add(start).cast::<[f64; LANES]>().read_unaligned() }
            }
            // SAFETY: as above.
            Some(p) => unsafe { copy_part(to, p.add(start), len) },
            None => *to = [0.0; LANES],
        };
        copy(&mut lanes.mass_kg, Some(self.mass_kg));
        copy(&mut lanes.mach, Some(self.speed));
        copy(&mut lanes.flight_level, Some(self.flight_level));
        let (kind, values) = match self.temperature {
            TemperatureColumn::Isa => (temperature_kind::ISA, None),
            TemperatureColumn::Deviation(p) => (temperature_kind::ISA_DEVIATION, Some(p)),
            TemperatureColumn::Kelvin(p) => (temperature_kind::KELVIN, Some(p)),
        };
        lanes.temperature_kind = [kind; LANES];
        copy(&mut lanes.temperature, values);
        copy(&mut lanes.rate_of_climb_m_s, self.rate_of_climb_m_s);
        copy(
            &mut lanes.true_airspeed_rate_m_s2,
            self.true_airspeed_rate_m_s2,
        );
        copy(&mut lanes.tailwind_m_s, self.tailwind_m_s);
        copy(&mut lanes.tailwind_rate_m_s2, self.tailwind_rate_m_s2);
    }
}

/// The first `len` lanes of `to` from `from` (the last, partial chunk of a batch).
/// Out of line: inlined, the compiler merged the whole-chunk copies into this loop,
/// as a call to memcpy of run-time length.
///
/// # Safety
/// `from` must point to at least `len` values.
#[cold]
#[inline(never)]
unsafe fn copy_part(to: &mut [f64; LANES], from: *const f64, len: usize) {
    for (k, value) in to.iter_mut().enumerate().take(len) {
        // SAFETY: k < len (caller's contract).
        *value = unsafe { from.add(k).read() };
    }
}

/// Keeps the count of failed rows and the message of the first.
#[derive(Default)]
struct RowFailures {
    count: usize,
    /// The first failed row (the caller's number) and its message.
    first: Option<(usize, String)>,
    /// The caller's number of row 0 (a part of `psm_batch_evaluate_parallel`).
    first_row: usize,
}

impl RowFailures {
    fn add(&mut self, row: usize, failure: &Failure) {
        self.count += 1;
        if self.first.is_none() {
            let row = self.first_row + row;
            self.first = Some((row, format!("row {row}: {}", failure.message)));
        }
    }

    /// Adds another part's failures; the first message stays the lowest row's.
    fn merge(&mut self, other: RowFailures) {
        self.count += other.count;
        if let Some((row, message)) = other.first {
            if self.first.as_ref().is_none_or(|(mine, _)| row < *mine) {
                self.first = Some((row, message));
            }
        }
    }

    fn finish(self, total: usize) -> Result<(), Failure> {
        match self.first {
            None => Ok(()),
            Some((_, first)) => Err(Failure {
                status: PsmStatus::PsmErrRowsFailed,
                message: format!("{} of {total} rows failed; first: {first}", self.count),
            }),
        }
    }
}

/// Evaluates `count` points given as columns (struct of arrays). This is the fast path.
///
/// `output->status[i]` is written for every row; the other wanted columns get the row's
/// values, or NaN/0 when its status is not `PSM_OK`. Returns `PSM_OK` when every row
/// succeeded, `PSM_ERR_ROWS_FAILED` when some did (the message describes the first),
/// and another status, with nothing written, when the arguments themselves are bad
/// (NULL, a missing or contradictory column, a 0/1 flag out of range).
///
/// Input and output arrays must not overlap. Thread-safe: `aircraft` is only read, so
/// several threads may each evaluate their own slice of a large batch.
///
/// # Safety
/// Each pointer must be NULL or valid for its type; every non-NULL column must hold
/// (or have room for) `count` values.
#[no_mangle]
pub unsafe extern "C" fn psm_batch_evaluate(
    aircraft: *const PsmAircraft,
    options: *const PsmOptions,
    count: usize,
    input: *const PsmBatchInput,
    output: *const PsmBatchOutput,
) -> PsmStatus {
    guard("psm_batch_evaluate", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        // SAFETY: forwarded contract.
        let o = unsafe { super::args::input(options, "options") }?.to_core_checked()?;
        // SAFETY: forwarded contract.
        let inp = unsafe { super::args::input(input, "input") }?;
        // SAFETY: forwarded contract.
        let out = unsafe { super::args::input(output, "output") }?;
        let failures = evaluate_columns(a, &o, count, inp, out, 0)?;
        failures.finish(count)
    })
}

/// `psm_batch_evaluate`'s work for rows `0..count` of the columns, whose rows are rows
/// `first_row..` of the caller's (for the messages).
fn evaluate_columns(
    a: &Aircraft,
    o: &ModelOptions,
    count: usize,
    inp: &PsmBatchInput,
    out: &PsmBatchOutput,
    first_row: usize,
) -> Result<RowFailures, Failure> {
    let columns = InputColumns::new(inp, count)?;
    let status = array_mut(out.status, count, "output->status")?;
    let limit_flags = optional_array_mut(out.limit_flags, count, "output->limit_flags")?;
    let relaxed = flag(inp.relaxed_limits, "input->relaxed_limits")?;
    let wanted = Columns::new(out, count)?;
    // The limit flags read each row's `FlightState` (`chunk.states`).
    let lanes = columns.lane_readable() && limit_flags.is_none();
    // (The limit flags read the whole result.)
    let fuel_flow_only = wanted.fuel_flow_at_most() && limit_flags.is_none();
    let mut rows = ColumnRows {
        aircraft: a,
        lanes,
        fuel_flow_only,
        columns,
        wanted,
        status,
        limit_flags,
        relaxed,
        failures: RowFailures {
            first_row,
            ..RowFailures::default()
        },
    };
    evaluate_rows(a, o, count, &mut rows)?;
    Ok(rows.failures)
}

/// `psm_batch_evaluate` on `threads` threads (0: one per available core; fewer when
/// there would be fewer than 4096 rows per thread), the calling thread among them; every
/// thread has returned before this call does. The rows are handed out in parts of 4096,
/// each thread taking the next part when it has finished one, so a faster core does
/// more of them. Statuses, outputs and the returned status and message are those of
/// `psm_batch_evaluate`, bit for bit, for any number of threads.
///
/// # Safety
/// As for `psm_batch_evaluate`.
#[no_mangle]
pub unsafe extern "C" fn psm_batch_evaluate_parallel(
    aircraft: *const PsmAircraft,
    options: *const PsmOptions,
    count: usize,
    input: *const PsmBatchInput,
    output: *const PsmBatchOutput,
    threads: usize,
) -> PsmStatus {
    guard("psm_batch_evaluate_parallel", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        // SAFETY: forwarded contract.
        let o = unsafe { super::args::input(options, "options") }?.to_core_checked()?;
        // SAFETY: forwarded contract.
        let inp = unsafe { super::args::input(input, "input") }?;
        // SAFETY: forwarded contract.
        let out = unsafe { super::args::input(output, "output") }?;
        // Every argument checked once for the whole range, before any thread starts.
        InputColumns::new(inp, count)?;
        array_mut(out.status, count, "output->status")?;
        optional_array_mut(out.limit_flags, count, "output->limit_flags")?;
        flag(inp.relaxed_limits, "input->relaxed_limits")?;
        Columns::new(out, count)?;
        let threads = psmodel::batch::thread_count(threads, count);
        if threads <= 1 {
            return evaluate_columns(a, &o, count, inp, out, 0)?.finish(count);
        }
        // The parts' row failures added up, and the error of the lowest part that
        // returned one (none is expected once the arguments are checked).
        let merged = Mutex::new((RowFailures::default(), None::<(usize, Failure)>));
        let all = Part {
            input: *inp,
            output: *out,
            start: 0,
            len: count,
        };
        share_out((0..count).step_by(PART_ROWS), threads, |start| {
            // SAFETY: start < count; each start is handed to one thread only.
            let part = unsafe { all.rows(start, PART_ROWS) };
            let result = evaluate_columns(a, &o, part.len, &part.input, &part.output, part.start);
            let mut merged = merged.lock().unwrap_or_else(PoisonError::into_inner);
            match result {
                Ok(failures) => merged.0.merge(failures),
                Err(e)
                    if merged
                        .1
                        .as_ref()
                        .is_none_or(|(start, _)| part.start < *start) =>
                {
                    merged.1 = Some((part.start, e));
                }
                Err(_) => {}
            }
        });
        match merged.into_inner().unwrap_or_else(PoisonError::into_inner) {
            (_, Some((_, e))) => Err(e),
            (failures, None) => failures.finish(count),
        }
    })
}

/// One part of `psm_batch_evaluate_parallel`'s rows: the caller's columns from row
/// `start` on, `len` rows.
struct Part {
    input: PsmBatchInput,
    output: PsmBatchOutput,
    start: usize,
    len: usize,
}

impl Part {
    /// Rows `start..start + len` of these rows (fewer at the end).
    ///
    /// # Safety
    /// `start` must be below `self.len`.
    unsafe fn rows(&self, start: usize, len: usize) -> Part {
        // SAFETY: caller's contract: within every column.
        unsafe {
            Part {
                input: self.input.shifted(start),
                output: self.output.shifted(start),
                start: self.start + start,
                len: len.min(self.len - start),
            }
        }
    }
}

// SAFETY: the whole call's `Part` is shared between the threads only to be read (its
// pointers copied and shifted); the parts made from it cover disjoint rows of the
// caller's columns (the inputs only read), each part is evaluated by one thread, and
// `share_out` joins every thread before `psm_batch_evaluate_parallel` returns.
unsafe impl Sync for Part {}

/// `p + start` when `p` is not NULL.
///
/// # Safety
/// A non-NULL `p` must point to at least `start` values.
unsafe fn shift<T>(p: *const T, start: usize) -> *const T {
    if p.is_null() {
        p
    } else {
        // SAFETY: caller's contract.
        unsafe { p.add(start) }
    }
}

/// `shift` for output columns.
///
/// # Safety
/// As for `shift`.
unsafe fn shift_mut<T>(p: *mut T, start: usize) -> *mut T {
    if p.is_null() {
        p
    } else {
        // SAFETY: caller's contract.
        unsafe { p.add(start) }
    }
}

impl PsmBatchInput {
    /// Every column from row `start` on.
    ///
    /// # Safety
    /// Every non-NULL column must hold at least `start` values.
    unsafe fn shifted(&self, start: usize) -> PsmBatchInput {
        // SAFETY: caller's contract, column by column.
        unsafe {
            PsmBatchInput {
                mass_kg: shift(self.mass_kg, start),
                flight_level: shift(self.flight_level, start),
                mach: shift(self.mach, start),
                true_airspeed_m_s: shift(self.true_airspeed_m_s, start),
                calibrated_airspeed_m_s: shift(self.calibrated_airspeed_m_s, start),
                equivalent_airspeed_m_s: shift(self.equivalent_airspeed_m_s, start),
                isa_deviation_k: shift(self.isa_deviation_k, start),
                air_temperature_k: shift(self.air_temperature_k, start),
                rate_of_climb_m_s: shift(self.rate_of_climb_m_s, start),
                true_airspeed_rate_m_s2: shift(self.true_airspeed_rate_m_s2, start),
                tailwind_m_s: shift(self.tailwind_m_s, start),
                tailwind_rate_m_s2: shift(self.tailwind_rate_m_s2, start),
                latitude_deg: shift(self.latitude_deg, start),
                groundspeed_m_s: shift(self.groundspeed_m_s, start),
                track_deg: shift(self.track_deg, start),
                relaxed_limits: self.relaxed_limits,
            }
        }
    }
}

macro_rules! shifted_output {
    (; $($ty:ident $name:ident = $value:expr, $lane:expr;)*) => {
        impl PsmBatchOutput {
            /// Every column from row `start` on.
            ///
            /// # Safety
            /// Every non-NULL column must have room for at least `start` values.
            unsafe fn shifted(&self, start: usize) -> PsmBatchOutput {
                // SAFETY: caller's contract, column by column.
                unsafe {
                    PsmBatchOutput {
                        status: shift_mut(self.status, start),
                        limit_flags: shift_mut(self.limit_flags, start),
                        $($name: shift_mut(self.$name, start),)*
                    }
                }
            }
        }
    };
}
with_result_fields!(shifted_output!());

/// The rows of `psm_batch_evaluate`: read from the input columns, written to the
/// wanted output columns.
struct ColumnRows<'a> {
    aircraft: &'a Aircraft,
    /// Whether the rows are read straight into the lanes (`BatchRows::read_lanes`).
    lanes: bool,
    /// Whether the only output column wanted (besides the status) is the fuel flow
    /// (`BatchRows::fuel_flow_only`).
    fuel_flow_only: bool,
    columns: InputColumns,
    wanted: Columns,
    status: *mut u32,
    limit_flags: Option<*mut u32>,
    relaxed: bool,
    failures: RowFailures,
}

/// The columns were checked for `count` rows, and `evaluate_rows` asks only for rows
/// below `count`: every pointer access below is in bounds.
impl BatchRows for ColumnRows<'_> {
    type Error = Failure;

    #[inline]
    fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), Failure> {
        // SAFETY: row < count (see the impl's comment).
        unsafe { self.columns.read_state(row, state) };
        // SAFETY: as above.
        let speed = unsafe { self.columns.speed.add(row).read() };
        set_speed(state, self.columns.speed_kind, speed)
    }

    #[inline(always)]
    fn read_lanes(&mut self, start: usize, len: usize, lanes: &mut InputLanes) -> bool {
        if self.lanes {
            // SAFETY: start + len <= count (see the impl's comment).
            unsafe { self.columns.read_lanes(start, len, lanes) };
        }
        self.lanes
    }

    #[inline(always)]
    fn fuel_flow_only(&self) -> bool {
        self.fuel_flow_only
    }

    fn rejected(&mut self, row: usize, state: &FlightState, error: ModelError) -> Failure {
        // SAFETY: as above.
        let speed = unsafe { self.columns.speed.add(row).read() };
        speed_error(state, self.columns.speed_kind, speed, error)
    }

    fn failed(&mut self, row: usize, failure: Failure) {
        // SAFETY: as above.
        unsafe { self.status.add(row).write(failure.status as u32) };
        self.failures.add(row, &failure);
    }

    #[inline(always)]
    fn evaluated(&mut self, chunk: &Chunk) {
        if chunk.len == LANES && chunk.ok == [true; LANES] && self.limit_flags.is_none() {
            // The common chunk: whole arrays, no test per row (compiled into the batch
            // loop's SIMD copy).
            // SAFETY: the columns have room for every row of the chunk (checked for the
            // count, `evaluate_rows` asks only for rows below it).
            unsafe {
                let ok = [PsmStatus::PsmOk as u32; LANES];
                self.status
                    .add(chunk.start)
                    .cast::<[u32; LANES]>()
                    .write_unaligned(ok);
                match (self.fuel_flow_only, self.wanted.fuel_flow_kg_s) {
                    (true, Some(column)) => column
                        .add(chunk.start)
                        .cast::<[f64; LANES]>()
                        .write_unaligned(chunk.points.fuel_flow_kg_s),
                    (true, None) => {}
                    (false, _) => self.wanted.write_full_chunk(chunk),
                }
            }
            return;
        }
        self.evaluated_row_by_row(chunk);
    }
}

impl ColumnRows<'_> {
    /// [`BatchRows::evaluated`] of a chunk with a failed row, a short chunk or limit
    /// flags wanted: row by row.
    #[inline(never)]
    fn evaluated_row_by_row(&mut self, chunk: &Chunk) {
        for k in 0..chunk.len {
            let row = chunk.start + k;
            if chunk.ok[k] {
                // SAFETY: as above.
                unsafe { self.status.add(row).write(PsmStatus::PsmOk as u32) };
            }
            if let Some(flags) = self.limit_flags {
                let bits = if chunk.ok[k] {
                    let point = chunk.points.result(k);
                    check_state(self.aircraft, &chunk.states[k], &point, self.relaxed).bits()
                } else {
                    0
                };
                // SAFETY: as above.
                unsafe { flags.add(row).write(bits) };
            }
        }
        // SAFETY: as above.
        unsafe { self.wanted.write_chunk(chunk) };
    }
}

/// Evaluates `count` points given as an array of `PsmFlightState` into an array of
/// `PsmPointResult` (array of structs), with a status per row in `statuses`. Rows that
/// fail get NaN in every double field and 0 in every integer field. Returns as
/// `psm_batch_evaluate` does.
///
/// # Safety
/// Each pointer must be NULL or valid for its type; `states`, `results` and `statuses`
/// must each hold (or have room for) `count` elements and must not overlap.
#[no_mangle]
pub unsafe extern "C" fn psm_point_evaluate_array(
    aircraft: *const PsmAircraft,
    options: *const PsmOptions,
    count: usize,
    states: *const PsmFlightState,
    results: *mut PsmPointResult,
    statuses: *mut u32,
) -> PsmStatus {
    guard("psm_point_evaluate_array", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        // SAFETY: forwarded contract.
        let o = unsafe { input(options, "options") }?.to_core_checked()?;
        let states = array(states, count, "states")?;
        let results = array_mut(results, count, "results")?;
        let statuses = array_mut(statuses, count, "statuses")?;
        let mut rows = StructRows {
            states,
            results,
            statuses,
            failures: RowFailures::default(),
        };
        evaluate_rows(a, &o, count, &mut rows)?;
        rows.failures.finish(count)
    })
}

/// The rows of `psm_point_evaluate_array`. The arrays were checked for `count` elements and
/// `evaluate_rows` asks only for rows below `count`: every access is in bounds.
struct StructRows {
    states: *const PsmFlightState,
    results: *mut PsmPointResult,
    statuses: *mut u32,
    failures: RowFailures,
}

impl BatchRows for StructRows {
    type Error = Failure;

    #[inline]
    fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), Failure> {
        // SAFETY: row < count (see the struct's comment).
        *state = unsafe { &*self.states.add(row) }.to_core()?;
        Ok(())
    }

    fn rejected(&mut self, row: usize, state: &FlightState, error: ModelError) -> Failure {
        // SAFETY: as above.
        match unsafe { &*self.states.add(row) }.speed() {
            Ok((kind, value)) => speed_error(state, kind, value, error),
            Err(failure) => failure,
        }
    }

    fn failed(&mut self, row: usize, failure: Failure) {
        // SAFETY: as above.
        unsafe {
            self.results.add(row).write(PsmPointResult::missing());
            self.statuses.add(row).write(failure.status as u32);
        }
        self.failures.add(row, &failure);
    }

    #[inline]
    fn evaluated(&mut self, chunk: &Chunk) {
        for k in 0..chunk.len {
            if chunk.ok[k] {
                let r = chunk.points.result(k);
                let value = PsmPointResult::from_core(&r, chunk.states[k].mach);
                // SAFETY: as above.
                unsafe {
                    self.results.add(chunk.start + k).write(value);
                    self.statuses
                        .add(chunk.start + k)
                        .write(PsmStatus::PsmOk as u32);
                }
            }
        }
    }
}

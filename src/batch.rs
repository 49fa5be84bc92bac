//! Many points in one call, each with its own outcome.
//!
//! Rows are read [`LANES`] at a time (row by row, or a whole chunk straight into the
//! lanes when the reader can: `BatchRows::read_lanes`), checked in lanes (row by row
//! with `check_point` only in a chunk with a row that fails, for its message),
//! evaluated by `performance::evaluate_points`, and handed back in order; a failed row
//! never stops the others. On x86-64 the loop runs in a copy compiled for AVX-512 or AVX2 when the
//! processor has them (chosen at run time, once per call), else in the baseline (SSE2)
//! copy. The numbers are bit-for-bit those of the baseline copy and of `evaluate`:
//! Rust never fuses or reorders floating-point operations, and every operation used
//! is correctly rounded by IEEE 754 on each instruction set. The driver allocates
//! nothing (a row that fails may, to describe its error).

use crate::aircraft::Aircraft;
use crate::atmosphere::{isa_temperature_k, speed_of_sound_m_s};
use crate::constants::G_ISA_M_S2;
use crate::error::ModelError;
use crate::lanes::{PointLanes, PreparedTerms, StateLanes, LANES};
use crate::parallel;
use crate::performance::evaluate_lanes;
use crate::point::{
    check_point, climb_angle_accepted, AirTemperature, FlightState, ModelOptions, PointResult,
};
use crate::ranges;

/// One group of up to [`LANES`] consecutive rows after evaluation.
pub struct Chunk {
    /// Index of the chunk's first row.
    pub start: usize,
    /// Rows in the chunk (`LANES`, or fewer at the end).
    pub len: usize,
    /// Whether row `start + k` passed its checks and has its result in lane `k`.
    pub ok: [bool; LANES],
    /// The checked states (lanes whose row failed hold a copy of another lane's); not
    /// filled for a reader that reads lanes (`BatchRows::read_lanes`).
    pub states: [FlightState; LANES],
    /// The results, lane by lane.
    pub points: PointLanes<LANES>,
}

/// Where a batch reads its rows and writes its results.
pub trait BatchRows {
    /// Why a row could not be evaluated.
    type Error;
    /// Writes the state of `row` into `state` (its checks are done by the batch), or
    /// says why it has none. In place rather than returned: a returned state is copied
    /// with wide loads from narrow stores, which stalls the loop (`benches/README.md`).
    fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), Self::Error>;
    /// The error for `row`, whose `state` the model's checks rejected with `error`
    /// (default: that error). A reader that derived part of the state (a Mach number
    /// from an airspeed) can say which input was wrong.
    #[cold]
    fn rejected(&mut self, row: usize, state: &FlightState, error: ModelError) -> Self::Error
    where
        Self::Error: From<ModelError>,
    {
        let _ = (row, state);
        error.into()
    }
    /// Whether `evaluated` reads only `chunk.points.fuel_flow_kg_s` (and `chunk.ok`):
    /// then the kernel computes only the fuel flow (`performance::evaluate_fuel_flow_points`,
    /// the same bits) and the other fields of `chunk.points` hold no meaningful values.
    /// Default false.
    #[inline(always)]
    fn fuel_flow_only(&self) -> bool {
        false
    }
    /// `row` failed (from `read_state` or from the model's checks).
    fn failed(&mut self, row: usize, error: Self::Error);
    /// The rows of `chunk` are evaluated: write them out. Called in row order, after
    /// `failed` for each of its failed rows.
    fn evaluated(&mut self, chunk: &Chunk);
    /// Reads rows `start..start + len` (`len` ≤ [`LANES`]) straight into `rows`, lane
    /// `k` holding row `start + k`, and returns true; or returns false (the default)
    /// and the batch reads the rows one by one with `read_state`. For readers whose
    /// rows sit in columns: no `FlightState` per row. A reader may do this only for
    /// rows that have neither a latitude nor a ground track and whose `read_state`
    /// cannot fail, and must give exactly the numbers `read_state` would. The batch
    /// then fills `chunk.states` only for a chunk with a row that fails the lane
    /// checks (it re-reads that chunk with `read_state`), so such a reader must not
    /// read `chunk.states` in `evaluated`.
    #[inline(always)]
    fn read_lanes(&mut self, start: usize, len: usize, rows: &mut InputLanes) -> bool {
        let _ = (start, len, rows);
        false
    }
}

/// How lane `k` of [`InputLanes`] gives its air temperature.
pub mod temperature_kind {
    /// The ISA temperature at the flight level (the value is ignored).
    pub const ISA: u8 = 0;
    /// ISA plus the value, K.
    pub const ISA_DEVIATION: u8 = 1;
    /// The value is the static air temperature, K.
    pub const KELVIN: u8 = 2;
}

/// The inputs of [`LANES`] consecutive rows as read, before the checks: a
/// `FlightState` without its latitude and ground track, one array per field.
#[derive(Debug, Clone, Copy)]
pub struct InputLanes {
    pub mass_kg: [f64; LANES],
    pub mach: [f64; LANES],
    pub flight_level: [f64; LANES],
    /// A [`temperature_kind`] per lane, and its value.
    pub temperature_kind: [u8; LANES],
    pub temperature: [f64; LANES],
    pub rate_of_climb_m_s: [f64; LANES],
    pub true_airspeed_rate_m_s2: [f64; LANES],
    pub tailwind_m_s: [f64; LANES],
    pub tailwind_rate_m_s2: [f64; LANES],
}

impl InputLanes {
    fn zeroed() -> InputLanes {
        InputLanes {
            mass_kg: [0.0; LANES],
            mach: [0.0; LANES],
            flight_level: [0.0; LANES],
            temperature_kind: [temperature_kind::ISA; LANES],
            temperature: [0.0; LANES],
            rate_of_climb_m_s: [0.0; LANES],
            true_airspeed_rate_m_s2: [0.0; LANES],
            tailwind_m_s: [0.0; LANES],
            tailwind_rate_m_s2: [0.0; LANES],
        }
    }

    /// Puts `state` into lane `k` (its latitude and ground track excepted).
    #[inline(always)]
    fn set(&mut self, k: usize, state: &FlightState) {
        self.mass_kg[k] = state.mass_kg;
        self.mach[k] = state.mach;
        self.flight_level[k] = state.flight_level;
        (self.temperature_kind[k], self.temperature[k]) = match state.temperature {
            AirTemperature::Isa => (temperature_kind::ISA, 0.0),
            AirTemperature::IsaDeviation(d) => (temperature_kind::ISA_DEVIATION, d),
            AirTemperature::Kelvin(t) => (temperature_kind::KELVIN, t),
        };
        self.rate_of_climb_m_s[k] = state.rate_of_climb_m_s;
        self.true_airspeed_rate_m_s2[k] = state.true_airspeed_rate_m_s2;
        self.tailwind_m_s[k] = state.tailwind_m_s;
        self.tailwind_rate_m_s2[k] = state.tailwind_rate_m_s2;
    }
}

/// Evaluates rows `0..count` of `rows`; an error (nothing evaluated) when `options` are
/// invalid.
pub fn evaluate_rows<R>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    count: usize,
    rows: &mut R,
) -> Result<(), ModelError>
where
    R: BatchRows,
    R::Error: From<ModelError>,
{
    options.validate()?;
    match SimdCopy::selected() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `selected` picks a copy only when the processor has its features.
        SimdCopy::Avx512 => unsafe { evaluate_rows_avx512(aircraft, options, count, rows) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        SimdCopy::Avx2 => unsafe { evaluate_rows_avx2(aircraft, options, count, rows) },
        _ => evaluate_rows_portable(aircraft, options, count, rows),
    }
    Ok(())
}

/// The compiled copies of the batch loop, slowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum SimdCopy {
    /// Baseline instructions (SSE2 on x86-64).
    Portable,
    /// AVX2 and FMA: four f64 per instruction.
    Avx2,
    /// AVX-512 (F, DQ, VL) with AVX2 and FMA: eight f64 per instruction.
    Avx512,
}

/// The environment variable that caps the copy the batch uses: `portable`, `avx2` or
/// `avx512` (for benchmarks and tests on a machine that has the faster ones; a copy
/// the processor lacks is never chosen).
pub const COPY_ENV: &str = "PSMODEL_SIMD";

impl SimdCopy {
    /// The copies this processor can run, slowest first.
    pub fn available() -> Vec<SimdCopy> {
        let mut copies = vec![SimdCopy::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            let avx2 =
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
            if avx2 {
                copies.push(SimdCopy::Avx2);
            }
            if avx2
                && std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512dq")
                && std::is_x86_feature_detected!("avx512vl")
            {
                copies.push(SimdCopy::Avx512);
            }
        }
        copies
    }

    /// The copy batches use: the fastest available, capped by `PSMODEL_SIMD` (read
    /// once per process).
    pub fn selected() -> SimdCopy {
        static SELECTED: std::sync::OnceLock<SimdCopy> = std::sync::OnceLock::new();
        *SELECTED.get_or_init(|| {
            let best = *SimdCopy::available().last().unwrap_or(&SimdCopy::Portable);
            let cap = match std::env::var(COPY_ENV).as_deref() {
                Ok("portable") => SimdCopy::Portable,
                Ok("avx2") => SimdCopy::Avx2,
                _ => SimdCopy::Avx512,
            };
            best.min(cap)
        })
    }

    /// The copy's name as `PSMODEL_SIMD` spells it.
    pub fn name(self) -> &'static str {
        match self {
            SimdCopy::Portable => "portable",
            SimdCopy::Avx2 => "avx2",
            SimdCopy::Avx512 => "avx512",
        }
    }
}

/// Declares a copy of `evaluate_rows_portable` compiled for the given target features.
macro_rules! compiled_copy {
    ($(#[$doc:meta])* $name:ident, $features:literal) => {
        $(#[$doc])*
        /// # Safety
        /// The processor must support the features named in `target_feature`.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $name<R>(aircraft: &Aircraft, options: &ModelOptions, count: usize, rows: &mut R)
        where
            R: BatchRows,
            R::Error: From<ModelError>,
        {
            evaluate_rows_portable(aircraft, options, count, rows)
        }
    };
}

compiled_copy!(
    /// The loop for AVX-512 (eight f64 per instruction).
    evaluate_rows_avx512,
    "avx512f,avx512dq,avx512vl,avx2,fma"
);
compiled_copy!(
    /// The loop for AVX2 (four f64 per instruction).
    evaluate_rows_avx2,
    "avx2,fma"
);

/// The batch loop, with the kernel of all outputs or of the fuel flow only
/// (`BatchRows::fuel_flow_only`).
#[inline(always)]
fn evaluate_rows_portable<R>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    count: usize,
    rows: &mut R,
) where
    R: BatchRows,
    R::Error: From<ModelError>,
{
    if rows.fuel_flow_only() {
        evaluate_rows_with::<R, false>(aircraft, options, count, rows)
    } else {
        evaluate_rows_with::<R, true>(aircraft, options, count, rows)
    }
}

/// [`evaluate_rows_portable`] with all outputs (`ALL`) or the fuel flow only.
// (The lane loops index many arrays by lane, the form the vectoriser turns into SIMD.)
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn evaluate_rows_with<R, const ALL: bool>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    count: usize,
    rows: &mut R,
) where
    R: BatchRows,
    R::Error: From<ModelError>,
{
    let mut lanes = StateLanes::<LANES>::zeroed();
    let mut terms = PreparedTerms::<LANES>::zeroed();
    let mut input = InputLanes::zeroed();
    let mut chunk = Chunk {
        start: 0,
        len: 0,
        ok: [false; LANES],
        states: [FlightState::steady(0.0, 0.0, 0.0); LANES],
        points: PointLanes::zeroed(),
    };
    let mut read_errors: [Option<R::Error>; LANES] = std::array::from_fn(|_| None);
    let mut local_gravity = [false; LANES];
    // The mass's range and the type's as one (`InputRange::within`).
    let (min_mass_kg, max_mass_kg) = aircraft.mass_range_kg();
    let (min_mass_kg, max_mass_kg) = ranges::MASS_KG.within(min_mass_kg, max_mass_kg);
    let mut start = 0;
    while start < count {
        let len = LANES.min(count - start);
        let mut first_ok = None;
        let mut any_read_error = false;
        // Read the chunk: straight into the lanes when the reader can, else row by
        // row (`read_errors` holds only `None` here: the loop below takes every error
        // out).
        let read_as_lanes = rows.read_lanes(start, len, &mut input);
        if read_as_lanes {
            local_gravity = [false; LANES];
        } else {
            read_rows(
                rows,
                start,
                len,
                &mut chunk.states,
                &mut input,
                &mut read_errors,
                &mut any_read_error,
                &mut local_gravity,
            );
        }
        // The checks of `check_point`, lane by lane without branches: every range,
        // the type's mass range and the climb angle; T, a and V on the way.
        let mut passed = [false; LANES];
        for k in 0..LANES {
            let kind = input.temperature_kind[k];
            let value = input.temperature[k];
            let fl = input.flight_level[k];
            let isa = isa_temperature_k(fl);
            let t = if kind == temperature_kind::ISA {
                isa
            } else if kind == temperature_kind::ISA_DEVIATION {
                isa + value
            } else {
                value
            };
            let given_ok = if kind == temperature_kind::ISA_DEVIATION {
                ranges::ISA_DEVIATION_K.contains(value)
            } else {
                ranges::AIR_TEMPERATURE_K.contains(value) | (kind == temperature_kind::ISA)
            };
            let a = speed_of_sound_m_s(t);
            let mach = input.mach[k];
            let v = mach * a;
            let roc = input.rate_of_climb_m_s[k];
            let sin_climb_angle = roc / v;
            let m = input.mass_kg[k];
            passed[k] = ranges::MACH.contains(mach)
                & ranges::FLIGHT_LEVEL.contains(fl)
                & given_ok
                & ranges::AIR_TEMPERATURE_K.contains(t)
                & ranges::RATE_OF_CLIMB_M_S.contains(roc)
                & ranges::TRUE_AIRSPEED_RATE_M_S2.contains(input.true_airspeed_rate_m_s2[k])
                & ranges::TAILWIND_M_S.contains(input.tailwind_m_s[k])
                & ranges::TAILWIND_RATE_M_S2.contains(input.tailwind_rate_m_s2[k])
                & (m >= min_mass_kg)
                & (m <= max_mass_kg)
                & climb_angle_accepted(sin_climb_angle);
            lanes.mass_kg[k] = m;
            lanes.mach[k] = mach;
            lanes.flight_level[k] = fl;
            lanes.air_temperature_k[k] = t;
            lanes.speed_of_sound_m_s[k] = a;
            lanes.true_airspeed_m_s[k] = v;
            lanes.rate_of_climb_m_s[k] = roc;
            lanes.sin_climb_angle[k] = sin_climb_angle;
            lanes.true_airspeed_rate_m_s2[k] = input.true_airspeed_rate_m_s2[k];
            lanes.tailwind_m_s[k] = input.tailwind_m_s[k];
            lanes.tailwind_rate_m_s2[k] = input.tailwind_rate_m_s2[k];
            lanes.gravity_m_s2[k] = G_ISA_M_S2;
        }
        // The common case: every row read, passed and needs no local gravity.
        let mut all_decided = !any_read_error;
        for k in 0..LANES {
            all_decided &= (passed[k] & !local_gravity[k]) | (k >= len);
        }
        if all_decided {
            for k in 0..LANES {
                chunk.ok[k] = k < len;
            }
            first_ok = Some(0);
        }
        // Otherwise row by row, in order, only where the lanes could not decide: a row
        // that failed to read, failed a check (the scalar checks give the message) or
        // needs the local gravity.
        if !all_decided && read_as_lanes {
            // The row path needs the rows' states (and their read errors).
            read_rows(
                rows,
                start,
                len,
                &mut chunk.states,
                &mut input,
                &mut read_errors,
                &mut any_read_error,
                &mut local_gravity,
            );
        }
        for k in 0..if all_decided { 0 } else { LANES } {
            chunk.ok[k] = false;
            if k >= len {
                continue;
            }
            let row = start + k;
            if let Some(error) = read_errors[k].take() {
                rows.failed(row, error);
                continue;
            }
            if passed[k] & !local_gravity[k] {
                chunk.ok[k] = true;
                first_ok.get_or_insert(k);
                continue;
            }
            let state = &chunk.states[k];
            match check_point(aircraft, state, options) {
                Ok(point) => {
                    lanes.set(k, &point);
                    chunk.ok[k] = true;
                    first_ok.get_or_insert(k);
                }
                Err(error) => {
                    let error = rows.rejected(row, state, error);
                    rows.failed(row, error);
                }
            }
        }
        chunk.start = start;
        chunk.len = len;
        if let Some(good) = first_ok {
            // Lanes without a valid row compute on a copy of a valid one (none to fill
            // in the common, full chunk of valid rows).
            for k in 0..if all_decided && len == LANES {
                0
            } else {
                LANES
            } {
                if !chunk.ok[k] {
                    lanes.copy_lane(good, k);
                    chunk.states[k] = chunk.states[good];
                }
            }
            evaluate_lanes::<LANES, ALL>(aircraft, options, &lanes, &mut terms, &mut chunk.points);
        }
        rows.evaluated(&chunk);
        start += len;
    }
}

/// Reads rows `start..start + len` one by one into `states` and `input`, noting read
/// errors and the rows that need the local gravity.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn read_rows<R: BatchRows>(
    rows: &mut R,
    start: usize,
    len: usize,
    states: &mut [FlightState; LANES],
    input: &mut InputLanes,
    read_errors: &mut [Option<R::Error>; LANES],
    any_read_error: &mut bool,
    local_gravity: &mut [bool; LANES],
) {
    for k in 0..len {
        let state = &mut states[k];
        if let Err(error) = rows.read_state(start + k, state) {
            read_errors[k] = Some(error);
            *any_read_error = true;
        }
        input.set(k, state);
        // (A latitude or ground track: `check_point` checks them and resolves g.)
        local_gravity[k] = state.latitude_deg.is_some() || state.ground_track.is_some();
    }
}

/// Evaluates every state into `results` (same length): the batch form of `evaluate`,
/// with the same numbers, faster per point (the SIMD copies; `benches/README.md`).
///
/// Returns an error, with `results` untouched, when the lengths differ or `options`
/// are invalid; otherwise each row gets its own `Ok` or `Err`.
pub fn evaluate_batch(
    aircraft: &Aircraft,
    states: &[FlightState],
    options: &ModelOptions,
    results: &mut [Result<PointResult, ModelError>],
) -> Result<(), ModelError> {
    if results.len() != states.len() {
        return Err(ModelError::InvalidInput {
            field: "results.len()",
            value: results.len() as f64,
            allowed: "the number of states",
        });
    }
    struct Slices<'a> {
        states: &'a [FlightState],
        results: &'a mut [Result<PointResult, ModelError>],
    }
    impl BatchRows for Slices<'_> {
        type Error = ModelError;
        fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), ModelError> {
            *state = self.states[row];
            Ok(())
        }
        fn failed(&mut self, row: usize, error: ModelError) {
            self.results[row] = Err(error);
        }
        fn evaluated(&mut self, chunk: &Chunk) {
            for k in 0..chunk.len {
                if chunk.ok[k] {
                    self.results[chunk.start + k] = Ok(chunk.points.result(k));
                }
            }
        }
    }
    evaluate_rows(
        aircraft,
        options,
        states.len(),
        &mut Slices { states, results },
    )
}

/// `evaluate_batch` on several threads (0: one per available core; fewer when the rows
/// are few), the calling thread among them: the rows are handed out in parts of
/// `parallel::PART_ROWS`, each thread taking the next part when it has finished one, so
/// a faster core does more of them. The results are those of `evaluate_batch`, bit for
/// bit, whatever the number of threads.
pub fn evaluate_batch_parallel(
    aircraft: &Aircraft,
    states: &[FlightState],
    options: &ModelOptions,
    results: &mut [Result<PointResult, ModelError>],
    threads: usize,
) -> Result<(), ModelError> {
    if results.len() != states.len() {
        return evaluate_batch(aircraft, states, options, results);
    }
    options.validate()?;
    let threads = thread_count(threads, states.len());
    if threads <= 1 {
        return evaluate_batch(aircraft, states, options, results);
    }
    let parts = states
        .chunks(parallel::PART_ROWS)
        .zip(results.chunks_mut(parallel::PART_ROWS));
    parallel::share_out(parts, threads, |(states, results)| {
        // Cannot fail: the lengths are equal and the options were validated above.
        let _ = evaluate_batch(aircraft, states, options, results);
    });
    Ok(())
}

/// Rows below which a part is not worth a thread of its own: starting the thread would
/// cost a large share of the part's work (`benches/README.md`).
pub const MIN_ROWS_PER_THREAD: usize = 4096;

/// The threads to use for `rows` rows when `requested` (0: the available cores).
pub fn thread_count(requested: usize, rows: usize) -> usize {
    let wanted = if requested == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        requested
    };
    wanted.min(rows.div_ceil(MIN_ROWS_PER_THREAD)).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::performance::evaluate;
    use crate::point::GroundTrack;

    /// A spread of states over the envelope and beyond it, some invalid.
    fn states(code: &str) -> Vec<FlightState> {
        let a = AircraftDatabase::embedded().get(code).unwrap();
        let mut out = Vec::new();
        for i in 0..9 {
            for j in 0..8 {
                for (n, roc) in [-12.0, -3.0, 0.0, 4.0, 15.0].into_iter().enumerate() {
                    let mut s = FlightState::steady(
                        a.mtom_kg * (0.55 + 0.05 * j as f64),
                        0.22 + 0.075 * i as f64,
                        5.0 + 55.0 * j as f64 + 3.0 * i as f64,
                    );
                    s.rate_of_climb_m_s = roc;
                    s.true_airspeed_rate_m_s2 = 0.2 * (n as f64 - 2.0);
                    s.tailwind_m_s = 10.0 * (i as f64 - 4.0);
                    s.tailwind_rate_m_s2 = 0.05 * (j as f64 - 3.0);
                    s.temperature = match (i + j) % 3 {
                        0 => AirTemperature::Isa,
                        1 => AirTemperature::IsaDeviation(12.0),
                        _ => AirTemperature::Kelvin(240.0),
                    };
                    if n == 3 {
                        s.latitude_deg = Some(10.0 * j as f64 - 30.0);
                        s.ground_track = Some(GroundTrack {
                            groundspeed_m_s: 220.0,
                            track_deg: 45.0 * i as f64,
                        });
                    }
                    if (i * 8 + j) % 11 == 0 && n == 1 {
                        s.mass_kg = f64::NAN; // invalid row
                    }
                    out.push(s);
                }
            }
        }
        out
    }

    #[test]
    fn batch_gives_exactly_what_evaluate_gives_row_by_row() {
        let options = ModelOptions::default();
        for code in ["A320", "B77W", "E190", "A388", "CRJ9"] {
            let a = AircraftDatabase::embedded().get(code).unwrap();
            // An odd count: the last chunk is partial.
            let states: Vec<FlightState> = states(code).into_iter().take(357).collect();
            let mut results = vec![Ok(PointResult::default()); states.len()];
            evaluate_batch(a, &states, &options, &mut results).unwrap();
            let (mut ok, mut failed, mut idle) = (0, 0, 0);
            for (s, got) in states.iter().zip(&results) {
                match (evaluate(a, s, &options), got) {
                    (Ok(want), Ok(got)) => {
                        // Bit for bit: the same operations in the same order.
                        assert_eq!(format!("{want:?}"), format!("{got:?}"), "{code} {s:?}");
                        ok += 1;
                        idle += usize::from(got.flight_idle);
                    }
                    (Err(want), Err(got)) => {
                        // (Display, since a NaN value never compares equal.)
                        assert_eq!(want.to_string(), got.to_string());
                        failed += 1;
                    }
                    (want, got) => panic!("{code} {s:?}: {want:?} vs {got:?}"),
                }
            }
            // The grid covers valid, invalid and flight-idle rows.
            assert!(
                ok > 250 && failed > 5 && idle > 20,
                "{code}: {ok} {failed} {idle}"
            );
        }
    }

    /// Collects what `evaluate_rows` hands back, for comparing the compiled copies.
    struct Collect<'a> {
        states: &'a [FlightState],
        results: Vec<Option<PointResult>>,
        /// Read whole chunks (`read_lanes`) when none of their rows has a latitude or
        /// ground track.
        lanes: bool,
        /// Chunks read that way.
        lane_reads: usize,
    }

    impl BatchRows for Collect<'_> {
        type Error = ModelError;
        fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), ModelError> {
            *state = self.states[row];
            Ok(())
        }
        fn failed(&mut self, row: usize, _: ModelError) {
            self.results[row] = None;
        }
        fn read_lanes(&mut self, start: usize, len: usize, rows: &mut InputLanes) -> bool {
            let states = &self.states[start..start + len];
            let local = |s: &FlightState| s.latitude_deg.is_some() || s.ground_track.is_some();
            if !self.lanes || states.iter().any(local) {
                return false;
            }
            for (k, s) in states.iter().enumerate() {
                rows.set(k, s);
            }
            self.lane_reads += 1;
            true
        }
        fn evaluated(&mut self, chunk: &Chunk) {
            for k in 0..chunk.len {
                if chunk.ok[k] {
                    self.results[chunk.start + k] = Some(chunk.points.result(k));
                }
            }
        }
    }

    /// Results as text: `{:?}` prints each f64 in its shortest round-trip form, so two
    /// results print the same exactly when every field has the same bits (±0 differ;
    /// NaN compares equal to NaN, unlike `==`).
    fn bits(results: &[Option<PointResult>]) -> Vec<String> {
        results.iter().map(|r| format!("{r:?}")).collect()
    }

    #[test]
    fn every_compiled_copy_gives_the_same_bits() {
        // The dispatch picks one copy per machine; check each copy this machine can run.
        let options = ModelOptions::default();
        let mut copies_run = vec!["portable"];
        for code in ["B738", "A388", "E75L", "CRJ9"] {
            let a = AircraftDatabase::embedded().get(code).unwrap();
            // Then the same rows with constant gravity, so that whole chunks (invalid
            // rows among them) can be read as lanes.
            let mut states = states(code);
            let constant_gravity: Vec<FlightState> = states
                .iter()
                .map(|s| FlightState {
                    latitude_deg: None,
                    ground_track: None,
                    ..*s
                })
                .collect();
            states.extend(constant_gravity);
            // Each copy reads the rows one by one, then by whole chunks where it can:
            // the same bits.
            let run = |copy: &dyn Fn(&mut Collect)| {
                let [by_rows, by_lanes] = [false, true].map(|lanes| {
                    let mut rows = Collect {
                        states: &states,
                        results: vec![None; states.len()],
                        lanes,
                        lane_reads: 0,
                    };
                    copy(&mut rows);
                    assert_eq!(rows.lane_reads > 10, lanes, "{code}: {}", rows.lane_reads);
                    bits(&rows.results)
                });
                assert_eq!(by_rows, by_lanes, "{code}: read_lanes");
                by_rows
            };
            let expected: Vec<Option<PointResult>> = states
                .iter()
                .map(|s| evaluate(a, s, &options).ok())
                .collect();
            assert!(expected.iter().filter(|r| r.is_some()).count() > 250);
            let expected = bits(&expected);
            let portable = run(&|rows| evaluate_rows_portable(a, &options, states.len(), rows));
            assert_eq!(portable, expected, "{code} portable");
            #[cfg(target_arch = "x86_64")]
            {
                let avx2 =
                    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
                if avx2 {
                    // SAFETY: the features were just detected.
                    let got =
                        run(&|rows| unsafe { evaluate_rows_avx2(a, &options, states.len(), rows) });
                    assert_eq!(got, expected, "{code} AVX2");
                    copies_run.push("AVX2");
                }
                if avx2
                    && std::is_x86_feature_detected!("avx512f")
                    && std::is_x86_feature_detected!("avx512dq")
                    && std::is_x86_feature_detected!("avx512vl")
                {
                    // SAFETY: as above.
                    let got = run(&|rows| unsafe {
                        evaluate_rows_avx512(a, &options, states.len(), rows)
                    });
                    assert_eq!(got, expected, "{code} AVX-512");
                    copies_run.push("AVX-512");
                }
            }
        }
        copies_run.dedup();
        // Shown with --nocapture: which copies this machine could check.
        println!("compiled copies checked: {}", copies_run.join(", "));
    }

    /// A reader that wants only the fuel flow (`BatchRows::fuel_flow_only`).
    struct FuelFlows<'a> {
        states: &'a [FlightState],
        fuel_flow_bits: Vec<Option<u64>>,
    }

    impl BatchRows for FuelFlows<'_> {
        type Error = ModelError;
        fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), ModelError> {
            *state = self.states[row];
            Ok(())
        }
        fn fuel_flow_only(&self) -> bool {
            true
        }
        fn failed(&mut self, row: usize, _: ModelError) {
            self.fuel_flow_bits[row] = None;
        }
        fn evaluated(&mut self, chunk: &Chunk) {
            for k in 0..chunk.len {
                if chunk.ok[k] {
                    self.fuel_flow_bits[chunk.start + k] =
                        Some(chunk.points.fuel_flow_kg_s[k].to_bits());
                }
            }
        }
    }

    #[test]
    fn the_fuel_flow_only_kernel_gives_the_fuel_flow_bits_on_every_copy() {
        let options = ModelOptions::default();
        let no_floor = ModelOptions {
            flight_idle_floor: false,
            ..options
        };
        for code in ["A320", "A388", "CRJ9"] {
            let a = AircraftDatabase::embedded().get(code).unwrap();
            let states = states(code);
            for options in [options, no_floor] {
                let expected: Vec<Option<u64>> = states
                    .iter()
                    .map(|s| {
                        evaluate(a, s, &options)
                            .ok()
                            .map(|r| r.fuel_flow_kg_s.to_bits())
                    })
                    .collect();
                // Valid rows, failed rows and rows at flight idle among them.
                let valid = expected.iter().filter(|f| f.is_some()).count();
                let idle = states
                    .iter()
                    .filter(|s| evaluate(a, s, &options).is_ok_and(|r| r.flight_idle))
                    .count();
                assert!(valid > 250 && valid < states.len(), "{code}: {valid}");
                assert!(idle > 20 || !options.flight_idle_floor, "{code}: {idle}");
                let run = |copy: &dyn Fn(&mut FuelFlows)| {
                    let mut rows = FuelFlows {
                        states: &states,
                        fuel_flow_bits: vec![Some(0); states.len()],
                    };
                    copy(&mut rows);
                    rows.fuel_flow_bits
                };
                let portable = run(&|rows| evaluate_rows_portable(a, &options, states.len(), rows));
                assert_eq!(portable, expected, "{code} portable");
                #[cfg(target_arch = "x86_64")]
                for copy in SimdCopy::available() {
                    let got = match copy {
                        SimdCopy::Portable => continue,
                        // SAFETY: `available` lists only the copies this processor runs.
                        SimdCopy::Avx2 => run(&|rows| unsafe {
                            evaluate_rows_avx2(a, &options, states.len(), rows)
                        }),
                        // SAFETY: as above.
                        SimdCopy::Avx512 => run(&|rows| unsafe {
                            evaluate_rows_avx512(a, &options, states.len(), rows)
                        }),
                    };
                    assert_eq!(got, expected, "{code} {}", copy.name());
                }
            }
        }
    }

    #[test]
    fn the_parallel_batch_gives_the_serial_batchs_bits_on_any_number_of_threads() {
        let options = ModelOptions::default();
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        // Enough rows for several threads, with the invalid rows of `states`.
        let states: Vec<FlightState> = (0..40).flat_map(|_| states("A320")).collect();
        assert!(states.len() > 2 * MIN_ROWS_PER_THREAD);
        let mut serial = vec![Ok(PointResult::default()); states.len()];
        evaluate_batch(a, &states, &options, &mut serial).unwrap();
        let text = |r: &[Result<PointResult, ModelError>]| format!("{r:?}");
        for threads in [0, 1, 2, 3, 7] {
            let mut parallel = vec![Ok(PointResult::default()); states.len()];
            evaluate_batch_parallel(a, &states, &options, &mut parallel, threads).unwrap();
            assert_eq!(text(&parallel), text(&serial), "{threads} threads");
        }
        assert_eq!(thread_count(2, 10), 1);
        assert_eq!(thread_count(2, 3 * MIN_ROWS_PER_THREAD), 2);
        let mut short = vec![Ok(PointResult::default()); 1];
        assert!(evaluate_batch_parallel(a, &states, &options, &mut short, 2).is_err());
    }

    #[test]
    fn length_mismatch_and_bad_options_are_errors() {
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let states = [FlightState::steady(65_000.0, 0.78, 350.0); 3];
        let mut results = vec![Ok(PointResult::default()); 2];
        let e = evaluate_batch(a, &states, &ModelOptions::default(), &mut results);
        assert!(matches!(
            e,
            Err(ModelError::InvalidInput {
                field: "results.len()",
                ..
            })
        ));
        let mut results = vec![Ok(PointResult::default()); 3];
        let bad = ModelOptions {
            deterioration_factor: 2.0,
            ..ModelOptions::default()
        };
        assert!(evaluate_batch(a, &states, &bad, &mut results).is_err());
        evaluate_batch(a, &[], &ModelOptions::default(), &mut []).unwrap();
    }
}

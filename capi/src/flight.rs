//! The whole flight: a trajectory given as columns (time, altitude, speed, …) through the
//! trajectory module — derived rates, phases, point model, envelope, mass integration —
//! with one result row per input row and the flight's summary.
//!
//! Within a column, NaN marks a missing or unreadable sample of a recorded trajectory:
//! that row gets a bridged status (`PSM_FLIGHT_POINT_STATUS_BRIDGED` and its `PsmBadData`
//! reason) and the integration spans it; nothing is silently dropped. Which columns
//! exist is chosen by NULL / non-NULL, as in `psm_batch_evaluate`. A record with
//! several flights (ground stops) is reported flight by flight by
//! `psm_flight_run_flights`.

use super::aircraft::{handle, PsmAircraft};
use super::args::{array, flag, input, optional_array, optional_array_mut, output};
use super::point::PsmOptions;
use super::status::{guard, guard_value, Failure, PsmStatus};
use psmodel::kinematics::wind_from_components;
use psmodel::lto::LTO_MODES;
use psmodel::performance::AirTemperature;
use psmodel::trajectory::status::{lto_token, Context};
use psmodel::trajectory::{
    BadData, FlightProcessor, FlightStart, FlightSummary, GroundReason, Phase, PointOutput, Sample,
    Speed, StatusKind, Summary, TrajectoryOptions, Vertical, Wind,
};
use std::ffi::c_char;

/// Options of `psm_flight_run`. Start from `psm_flight_options_default`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsmFlightOptions {
    /// The point model's options.
    pub model: PsmOptions,
    /// Width of the centred window for the derived rates, s (0 to 3600; 0: central
    /// differences; default 30).
    pub smoothing_window_s: f64,
    /// 1: below FL 30 use Section 8's LTO fuel flows and add the parts of the LTO cycle
    /// the record lacks; 0 (default): the clean-configuration model for every airborne
    /// point, and Section 8's take-off fuel flow for the take-off roll only.
    pub lto: u32,
    /// 1: exclude points outside the relaxed envelope (footnote 12) from the fuel
    /// integration, bridging them; 0: keep them (default).
    pub filter_envelope: u32,
    /// 1: burn the ICAO idle fuel flow on the ground; 0: no ground fuel (default).
    pub taxi_fuel: u32,
    /// Padding; must be 0.
    pub reserved: u32,
}

/// Input columns of `psm_flight_run`, one value per trajectory point, each a pointer to
/// `count` values or NULL when the record lacks that quantity.
///
/// Required: `time_s` (increasing), `flight_level`, and exactly one speed column.
/// Optional: at most one temperature column (none: ISA); at most one vertical-speed
/// column (none: derived from the flight-level series); at most one wind pair,
/// `wind_speed_m_s` with `wind_from_deg` or `wind_u_m_s` with `wind_v_m_s` (each both
/// or neither); `latitude_deg`, `heading_deg`, `track_deg`
/// (`track_deg` is required with `groundspeed_m_s`). Zero-initialise and set the
/// columns you have.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmFlightInput {
    /// Time, s (any origin).
    pub time_s: *const f64,
    /// Flight level (pressure altitude in hundreds of feet).
    pub flight_level: *const f64,
    /// Flight Mach number.
    pub mach: *const f64,
    /// True airspeed, m/s.
    pub true_airspeed_m_s: *const f64,
    /// Calibrated airspeed, m/s.
    pub calibrated_airspeed_m_s: *const f64,
    /// Ground speed, m/s (with `track_deg`; the wind triangle of Eq. 14 gives the
    /// airspeed).
    pub groundspeed_m_s: *const f64,
    /// Static air temperature, K.
    pub air_temperature_k: *const f64,
    /// Deviation from the ISA temperature, K.
    pub isa_deviation_k: *const f64,
    /// True (geometric) rate of climb dh/dt, m/s.
    pub rate_of_climb_m_s: *const f64,
    /// Barometric vertical rate (of pressure altitude), ft/min (Eq. 15 gives dh/dt).
    pub vertical_rate_ft_min: *const f64,
    /// Wind speed, m/s.
    pub wind_speed_m_s: *const f64,
    /// Direction the wind blows from, degrees true.
    pub wind_from_deg: *const f64,
    /// Eastward wind component u, m/s (with `wind_v_m_s`; instead of
    /// `wind_speed_m_s`/`wind_from_deg`, as weather models give the wind).
    pub wind_u_m_s: *const f64,
    /// Northward wind component v, m/s (with `wind_u_m_s`).
    pub wind_v_m_s: *const f64,
    /// Geodetic latitude, degrees (local gravity, Appendix A; Eötvös term, Eq. 7).
    pub latitude_deg: *const f64,
    /// True heading, degrees (tail wind of Eq. 12).
    pub heading_deg: *const f64,
    /// Ground track, degrees true.
    pub track_deg: *const f64,
    /// The source's on-ground flag: 1 on the ground, 0 not, any other value unknown.
    /// A row flagged on the ground burns no airborne fuel whatever its altitude and
    /// speed (ADS-B surface rows carry stale or garbage values).
    pub on_ground: *const u8,
}

/// Output columns of `psm_flight_run`: each a pointer to room for `count` values, or
/// NULL for "not wanted". Quantities that do not apply to a row (a bridged point's
/// lift coefficient, a ground point's thrust) are NaN.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmFlightOutput {
    /// How the row entered the fuel integration (`PsmFlightPointStatus`).
    pub point_status: *mut u32,
    /// Why a bridged row was bridged (`PsmBadData`; 0 otherwise).
    pub bad_data: *mut u32,
    /// Flight phase (`PsmPhase`).
    pub phase: *mut u32,
    /// The point model's `PsmModelFlag` bits.
    pub model_flags: *mut u32,
    /// The relaxed envelope's `PsmLimitFlag` bits (footnote 12).
    pub limit_flags: *mut u32,
    /// 1 if the row follows a gap in the sampling — an interval longer than the
    /// smoothing window, than 3 typical sampling intervals (the median of the latest
    /// 15) and than 1 s — else 0. Informative: the interval is integrated like any.
    pub after_gap: *mut u32,
    /// 1 if the row could not be tested for a spike and was used as recorded: too few
    /// neighbours within the spike window (±15 s, or 4.5 typical sampling intervals up
    /// to ±300 s) — fewer than 2 on each side and fewer than 4 on either, as for a row
    /// isolated between gaps or a record sampled every 5 min; else 0. Counted in
    /// `PsmFlightSummary.points_spike_unchecked`.
    pub spike_unchecked: *mut u32,
    /// The Section 8 mode of a `PSM_FLIGHT_POINT_STATUS_LTO` row (`PsmLtoModeKind`; 0
    /// for any other row).
    pub lto_mode: *mut u32,
    /// 1 if the integration interval ending at this row (from the last good row) is
    /// longer than 5 minutes, so the state was interpolated linearly over it; else 0.
    /// Counted in `PsmFlightSummary.long_intervals`.
    pub long_interval: *mut u32,
    /// 1 if the integrated mass would have dropped below the mass floor (0.3 MTOM) here:
    /// it is held at the floor and no more fuel is counted; else 0. Counted in
    /// `PsmFlightSummary.points_at_mass_floor`.
    pub mass_floor: *mut u32,
    /// Why a ground row is on the ground although its airspeed alone would not say so
    /// (`PsmGroundReason`; 0 otherwise).
    pub ground_reason: *mut u32,
    /// 1 on the first row of a flight after a ground stop (flights 2, 3, …), else 0.
    pub new_flight: *mut u32,
    /// What was wrong with the refused value of a bridged row (`PsmBadDataContext`; 0
    /// for a row without a detail). `bad_data` says which check refused it.
    pub bad_data_context: *mut u32,
    /// The refused value of a bridged row, in the unit of the quantity its `bad_data`
    /// reason names (flight level, Mach or m/s, s, K, …); NaN when it was missing or
    /// unreadable, and on rows without a detail.
    pub bad_data_value: *mut f64,
    /// What the refused value was compared with (NaN when the context has none): the
    /// lower bound (`RANGE`), the local fit (`SPIKE`), the previous row's time
    /// (`BEFORE_PREVIOUS`), the next row's time (`AFTER_NEXT`), the trusted flight level
    /// (`BURST`).
    pub bad_data_reference: *mut f64,
    /// The second number of the comparison (NaN when the context has none): the upper
    /// bound (`RANGE`), the allowed distance from the fit (`SPIKE`), the time since the
    /// trusted flight level, s (`BURST`).
    pub bad_data_bound: *mut f64,
    /// Flight level used.
    pub flight_level: *mut f64,
    /// Static air temperature used, K.
    pub air_temperature_k: *mut f64,
    /// Mach number used.
    pub mach: *mut f64,
    /// True airspeed used, m/s.
    pub true_airspeed_m_s: *mut f64,
    /// True rate of climb, given or derived, m/s.
    pub rate_of_climb_m_s: *mut f64,
    /// Rate of change of true airspeed, m/s².
    pub true_airspeed_rate_m_s2: *mut f64,
    /// Tail-wind component, m/s (Eq. 12).
    pub tailwind_m_s: *mut f64,
    /// Rate of change of the tail-wind component, m/s².
    pub tailwind_rate_m_s2: *mut f64,
    /// Lift coefficient, Eq. (16).
    pub lift_coefficient: *mut f64,
    /// Drag coefficient, Eq. (39).
    pub drag_coefficient: *mut f64,
    /// Lift-to-drag ratio, Eq. (45).
    pub lift_to_drag: *mut f64,
    /// Total required net thrust, N (Eq. 13; Section 8 mode thrust with lto).
    pub thrust_n: *mut f64,
    /// In-service overall efficiency consistent with the fuel flow (Eqs 1, 66).
    pub overall_efficiency_in_service: *mut f64,
    /// Total fuel flow, kg/s.
    pub fuel_flow_kg_s: *mut f64,
    /// Aircraft mass at this row, kg (integrated; interpolated on bridged rows).
    pub mass_kg: *mut f64,
    /// Fuel burned since the first row (with LTO fuel added before the record), kg.
    pub fuel_burned_kg: *mut f64,
}

/// How a row entered the fuel integration.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmFlightPointStatus {
    /// Clean-configuration model (Sections 2–7), integrated.
    Computed = 0,
    /// The Section 8 fuel flow of the mode, integrated: below FL 30 with lto, and the
    /// take-off roll in any case.
    Lto = 1,
    /// On the ground: no fuel, or the ICAO idle fuel flow with taxi_fuel.
    Ground = 2,
    /// Computed but outside the relaxed envelope with filter_envelope: bridged.
    Filtered = 3,
    /// Bad data (reason in `bad_data`): bridged.
    Bridged = 4,
}

/// Why a row was bridged (0: it was not).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmBadData {
    /// The row was not bridged for bad data.
    None = 0,
    /// Time missing or unreadable.
    InvalidTime = 1,
    /// Same time as the previous row.
    DuplicateTime = 2,
    /// Out of time order: earlier than the previous row, or one of up to 4 consecutive
    /// rows stamped ahead of the rows around them.
    TimeNotMonotonic = 3,
    /// Flight level missing, NaN or outside −20 to 650.
    InvalidAltitude = 4,
    /// Speed missing, negative or impossible.
    InvalidSpeed = 5,
    /// Ground track missing (needed with a ground speed).
    InvalidTrack = 6,
    /// Temperature missing or out of range.
    InvalidTemperature = 7,
    /// Given vertical rate missing or out of range.
    InvalidVerticalRate = 8,
    /// Wind missing or above 200 m/s.
    InvalidWind = 9,
    /// Latitude missing or out of range.
    InvalidLatitude = 10,
    /// Heading missing or out of range.
    InvalidHeading = 11,
    /// Altitude more than 300 ft from a robust local line through its neighbours (more
    /// where they scatter about it: a coarse record's level-offs).
    SpikeAltitude = 12,
    /// Airspeed more than 15 m/s from a robust local line through its neighbours (more
    /// where they scatter about it).
    SpikeSpeed = 13,
    /// The point model refused the derived state (e.g. climb steeper than 30°).
    ModelRejected = 14,
    /// Part of an altitude burst: away from the last trusted altitude faster than any
    /// transport climbs or descends (any number of rows).
    AltitudeBurst = 15,
    /// Above the type's (FL)MO by more than 2,000 ft.
    AboveCeiling = 16,
    /// Airborne but far below any flight speed at that level.
    BelowMinimumSpeed = 17,
}

/// Flight phase of a row; also the index of the `phase_*` arrays of the summary.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmPhase {
    /// On the ground.
    Ground = 0,
    /// Take-off and initial climb below FL 30.
    TakeOff = 1,
    /// Climb.
    Climb = 2,
    /// Cruise.
    Cruise = 3,
    /// Descent.
    Descent = 4,
    /// Approach and landing below FL 30.
    Approach = 5,
    /// Not known (a row with bad data).
    Unknown = 6,
}

/// The Section 8 mode of an LTO row, in the order of the LTO cycle's airborne modes.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmLtoModeKind {
    /// Not an LTO row.
    None = 0,
    /// Take-off (100 % of maximum take-off thrust): the take-off roll, and with lto the
    /// first part of the climb below FL 30.
    TakeOff = 1,
    /// Climb-out (85 %).
    ClimbOut = 2,
    /// Approach (30 %).
    Approach = 3,
}

/// Why a ground row is on the ground although its airspeed alone would not say so.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmGroundReason {
    /// Not a ground row, or its airspeed says so.
    None = 0,
    /// The source's on-ground flag (`PsmFlightInput.on_ground`) says so.
    OnGroundFlag = 1,
    /// No altitude (an ADS-B surface position), next to ground rows or to a touchdown
    /// or lift-off at low altitude.
    NoAltitude = 2,
    /// After a touchdown, with the touchdown's speed still repeated (a stale speed).
    StaleSpeed = 3,
}

/// What was wrong with the refused value of a bridged row (`bad_data_value`), and what
/// `bad_data_reference` and `bad_data_bound` hold.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmBadDataContext {
    /// No detail (not bridged for bad data).
    None = 0,
    /// Outside the quantity's fixed accepted range (e.g. flight level −20 to 650).
    Allowed = 1,
    /// The same time as the previous row.
    Repeated = 2,
    /// Earlier than the previous row, whose time is the reference.
    BeforePrevious = 3,
    /// Later than the row after it (a forward glitch), whose time is the reference.
    AfterNext = 4,
    /// Farther than the bound from the robust local fit, which is the reference.
    Spike = 5,
    /// Outside reference..bound, limits that depend on the type or the point.
    Range = 6,
    /// An altitude burst: away from the trusted flight level (the reference), bound
    /// seconds earlier, faster than any transport climbs or descends.
    Burst = 7,
}

/// Number of `PsmPhase` values (the length of the summary's phase arrays; the arrays
/// are written with the literal, which cbindgen needs, and checked below).
const PHASES: usize = 7;
/// Number of `PsmBadData` values, `PSM_BAD_DATA_NONE` included.
const BAD_DATA_KINDS: usize = 18;
/// Number of `PsmGroundReason` values, `PSM_GROUND_REASON_NONE` included.
const GROUND_REASON_KINDS: usize = 4;
/// Capacity of `PsmFlightSummary.warnings`, bytes including the terminating NUL.
const WARNINGS_CAPACITY: usize = 512;

const _: () = {
    assert!(Phase::ALL.len() == PHASES);
    assert!(BadData::ALL.len() + 1 == BAD_DATA_KINDS);
    assert!(PsmPhase::Unknown as usize == PHASES - 1);
    assert!(PsmBadData::BelowMinimumSpeed as usize == BAD_DATA_KINDS - 1);
    assert!(GroundReason::ALL.len() + 1 == GROUND_REASON_KINDS);
    assert!(PsmGroundReason::StaleSpeed as usize == GROUND_REASON_KINDS - 1);
    assert!(LTO_MODES.len() == PsmLtoModeKind::Approach as usize);
};

/// The flight's totals, filled by `psm_flight_run`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmFlightSummary {
    /// Mass at the first row, kg.
    pub initial_mass_kg: f64,
    /// Mass at the end, kg.
    pub final_mass_kg: f64,
    /// Initial minus final mass, kg (every kilogram is in a phase).
    pub trip_fuel_kg: f64,
    /// From the first to the last row with a valid time, s.
    pub duration_s: f64,
    /// Longest interval the integration had to span (gaps, bridged runs), s.
    pub longest_interval_s: f64,
    /// Time-weighted mean in-service η_o over computed cruise rows (NaN: no cruise).
    pub cruise_mean_overall_efficiency_in_service: f64,
    /// Time-weighted mean L/D over computed cruise rows (NaN: no cruise).
    pub cruise_mean_lift_to_drag: f64,
    /// Time-weighted mean fuel flow over computed cruise rows, kg/s (NaN: no cruise).
    pub cruise_mean_fuel_flow_kg_s: f64,
    /// Section 8 fuel added for parts of the LTO cycle missing from the record, kg.
    pub lto_added_fuel_kg: f64,
    /// Section 8 time added for those parts, s.
    pub lto_added_time_s: f64,
    /// Input rows.
    pub points: u64,
    /// Rows bridged for bad data.
    pub points_bridged: u64,
    /// Rows outside the relaxed envelope excluded with filter_envelope.
    pub points_filtered: u64,
    /// Rows computed with the clean-configuration model.
    pub points_computed: u64,
    /// Rows whose fuel flow came from Section 8.
    pub points_lto: u64,
    /// Rows on the ground.
    pub points_ground: u64,
    /// Rows violating at least one limit of the relaxed envelope.
    pub points_outside_envelope: u64,
    /// Rows used as recorded without a spike test (`PsmFlightOutput.spike_unchecked`).
    pub points_spike_unchecked: u64,
    /// Integration intervals longer than 5 minutes (`PsmFlightOutput.long_interval`).
    pub long_intervals: u64,
    /// Rows where the mass was held at the floor (`PsmFlightOutput.mass_floor`).
    pub points_at_mass_floor: u64,
    /// Fuel by phase, kg, indexed by `PsmPhase`.
    pub phase_fuel_kg: [f64; 7],
    /// Time by phase, s, indexed by `PsmPhase`.
    pub phase_time_s: [f64; 7],
    /// Integrated rows by phase, indexed by `PsmPhase`.
    pub phase_points: [u64; 7],
    /// Bridged rows by reason, indexed by `PsmBadData` (element 0 unused, 0).
    pub bridged_by_reason: [u64; 18],
    /// Ground rows by `PsmGroundReason` (element 0 unused, 0).
    pub ground_by_reason: [u64; 4],
    /// Number of warnings (their text, joined by "; " and truncated, is in `warnings`).
    pub warning_count: u64,
    /// Plain-language warnings, NUL-terminated ("" when none).
    pub warnings: [c_char; 512],
}

// The literal array lengths of `PsmFlightSummary` match the enums.
const _: () = {
    // SAFETY: all-zero bytes are a valid PsmFlightSummary (numbers and arrays).
    let s: PsmFlightSummary = unsafe { std::mem::zeroed() };
    assert!(s.phase_fuel_kg.len() == PHASES && s.phase_points.len() == PHASES);
    assert!(s.phase_time_s.len() == PHASES);
    assert!(s.bridged_by_reason.len() == BAD_DATA_KINDS);
    assert!(s.ground_by_reason.len() == GROUND_REASON_KINDS);
    assert!(s.warnings.len() == WARNINGS_CAPACITY);
};

impl PsmFlightOptions {
    pub(crate) fn core_options(&self) -> Result<TrajectoryOptions, Failure> {
        if self.reserved != 0 {
            return Err(Failure::argument("options.reserved must be 0"));
        }
        Ok(TrajectoryOptions {
            model: self.model.to_core_checked()?,
            smoothing_window_s: self.smoothing_window_s,
            lto: flag(self.lto, "options.lto")?,
            filter_envelope: flag(self.filter_envelope, "options.filter_envelope")?,
            taxi_fuel: flag(self.taxi_fuel, "options.taxi_fuel")?,
        })
    }
}

/// The default flight options: default model options, a 30-s window, no LTO
/// substitution, no envelope filter, no taxi fuel.
#[no_mangle]
pub extern "C" fn psm_flight_options_default() -> PsmFlightOptions {
    let d = TrajectoryOptions::default();
    let o = PsmFlightOptions {
        model: PsmOptions::from_core(&d.model),
        smoothing_window_s: d.smoothing_window_s,
        lto: u32::from(d.lto),
        filter_envelope: u32::from(d.filter_envelope),
        taxi_fuel: u32::from(d.taxi_fuel),
        reserved: 0,
    };
    guard_value("psm_flight_options_default", o, || o)
}

type Column = Option<*const f64>;
/// A column and how its values become the core's type.
type Reader<T> = (fn(f64) -> T, *const f64);

/// The checked input columns.
pub(crate) struct Columns {
    time_s: *const f64,
    flight_level: *const f64,
    speed: Reader<Speed>,
    temperature: Option<Reader<AirTemperature>>,
    vertical: Option<Reader<Vertical>>,
    wind: Option<WindColumns>,
    latitude_deg: Column,
    heading_deg: Column,
    track_deg: Column,
    on_ground: Option<*const u8>,
}

/// The wind columns given: speed and direction, or the components.
#[derive(Clone, Copy)]
enum WindColumns {
    /// Speed, m/s, and the direction it blows from, degrees true.
    Polar(*const f64, *const f64),
    /// Eastward and northward components, m/s.
    Components(*const f64, *const f64),
}

/// Both columns of a pair, or neither (an error naming both otherwise).
fn pair(
    a: (*const f64, &str),
    b: (*const f64, &str),
    count: usize,
) -> Result<Option<(*const f64, *const f64)>, Failure> {
    match (
        optional_array(a.0, count, &format!("input->{}", a.1))?,
        optional_array(b.0, count, &format!("input->{}", b.1))?,
    ) {
        (Some(x), Some(y)) => Ok(Some((x, y))),
        (None, None) => Ok(None),
        _ => Err(Failure::argument(format!(
            "input->{} and input->{} must be given together",
            a.1, b.1
        ))),
    }
}

/// The one non-NULL column of a group, or an error naming the group's columns.
fn one_of<T: Copy>(
    group: &str,
    columns: &[(&str, *const f64, T)],
    count: usize,
    required: bool,
) -> Result<Option<(T, *const f64)>, Failure> {
    let given = columns.iter().filter(|c| !c.1.is_null()).count();
    let names: Vec<&str> = columns.iter().map(|c| c.0).collect();
    match (given, columns.iter().find(|c| !c.1.is_null())) {
        (0, _) if !required => Ok(None),
        (1, Some(&(name, ptr, kind))) => {
            Ok(Some((kind, array(ptr, count, &format!("input->{name}"))?)))
        }
        _ => Err(Failure::argument(format!(
            "{} one {group} column of input->{} must be given ({given} are)",
            if required { "exactly" } else { "at most" },
            names.join(", ")
        ))),
    }
}

impl Columns {
    pub(crate) fn new(i: &PsmFlightInput, count: usize) -> Result<Columns, Failure> {
        let time_s = array(i.time_s, count, "input->time_s")?;
        let flight_level = array(i.flight_level, count, "input->flight_level")?;
        let speed = one_of::<fn(f64) -> Speed>(
            "speed",
            &[
                ("mach", i.mach, Speed::Mach),
                (
                    "true_airspeed_m_s",
                    i.true_airspeed_m_s,
                    Speed::TrueAirspeed,
                ),
                (
                    "calibrated_airspeed_m_s",
                    i.calibrated_airspeed_m_s,
                    Speed::CalibratedAirspeed,
                ),
                ("groundspeed_m_s", i.groundspeed_m_s, Speed::Ground),
            ],
            count,
            true,
        )?
        .ok_or_else(|| Failure::argument("no speed column"))?;
        let temperature = one_of::<fn(f64) -> AirTemperature>(
            "temperature",
            &[
                (
                    "air_temperature_k",
                    i.air_temperature_k,
                    AirTemperature::Kelvin,
                ),
                (
                    "isa_deviation_k",
                    i.isa_deviation_k,
                    AirTemperature::IsaDeviation,
                ),
            ],
            count,
            false,
        )?;
        let vertical = one_of::<fn(f64) -> Vertical>(
            "vertical-speed",
            &[
                (
                    "rate_of_climb_m_s",
                    i.rate_of_climb_m_s,
                    Vertical::RateOfClimb,
                ),
                (
                    "vertical_rate_ft_min",
                    i.vertical_rate_ft_min,
                    Vertical::PressureAltitudeRate,
                ),
            ],
            count,
            false,
        )?;
        let polar = pair(
            (i.wind_speed_m_s, "wind_speed_m_s"),
            (i.wind_from_deg, "wind_from_deg"),
            count,
        )?;
        let components = pair(
            (i.wind_u_m_s, "wind_u_m_s"),
            (i.wind_v_m_s, "wind_v_m_s"),
            count,
        )?;
        let wind = match (polar, components) {
            (Some((s, d)), None) => Some(WindColumns::Polar(s, d)),
            (None, Some((u, v))) => Some(WindColumns::Components(u, v)),
            (None, None) => None,
            (Some(_), Some(_)) => {
                return Err(Failure::argument(
                    "at most one wind pair of input->wind_speed_m_s/wind_from_deg and \
                     input->wind_u_m_s/wind_v_m_s must be given (both are)",
                ))
            }
        };
        let track_deg = optional_array(i.track_deg, count, "input->track_deg")?;
        if !i.groundspeed_m_s.is_null() && track_deg.is_none() {
            return Err(Failure::argument(
                "input->groundspeed_m_s needs input->track_deg (Eq. 14)",
            ));
        }
        let on_ground = (!i.on_ground.is_null()).then_some(i.on_ground);
        Ok(Columns {
            on_ground,
            time_s,
            flight_level,
            speed: (speed.0, speed.1),
            temperature,
            vertical,
            wind,
            latitude_deg: optional_array(i.latitude_deg, count, "input->latitude_deg")?,
            heading_deg: optional_array(i.heading_deg, count, "input->heading_deg")?,
            track_deg,
        })
    }

    /// The sample of row `i`.
    ///
    /// # Safety
    /// `i` must be below the count the columns were checked for.
    pub(crate) unsafe fn sample(&self, i: usize) -> Sample {
        // SAFETY: every column holds at least `count` values (caller's contract).
        let at = |p: *const f64| unsafe { p.add(i).read() };
        Sample {
            time_s: at(self.time_s),
            flight_level: at(self.flight_level),
            speed: (self.speed.0)(at(self.speed.1)),
            temperature: self
                .temperature
                .map_or(AirTemperature::Isa, |(f, p)| f(at(p))),
            vertical: self.vertical.map_or(Vertical::Derive, |(f, p)| f(at(p))),
            wind: self.wind.map(|w| match w {
                WindColumns::Polar(s, d) => Wind {
                    speed_m_s: at(s),
                    from_deg: at(d),
                },
                WindColumns::Components(u, v) => {
                    let (speed_m_s, from_deg) = wind_from_components(at(u), at(v));
                    Wind {
                        speed_m_s,
                        from_deg,
                    }
                }
            }),
            latitude_deg: self.latitude_deg.map(at),
            heading_deg: self.heading_deg.map(at),
            track_deg: self.track_deg.map(at),
            // SAFETY: as above.
            on_ground: self
                .on_ground
                .and_then(|p| match unsafe { p.add(i).read() } {
                    0 => Some(false),
                    1 => Some(true),
                    _ => None,
                }),
        }
    }
}

/// Every column of `PsmFlightOutput`: its element type and its value for a row. The one
/// list behind the column checks and the row writes (`PsmFlightOutput` itself is written
/// out for cbindgen; `Outputs::new` destructures it field by field, so a field missing
/// here does not compile).
macro_rules! with_output_columns {
    ($callback:ident) => {
        $callback! {
            u32 point_status = |p: &PointOutput| point_status_code(p.status.kind);
            u32 bad_data = |p: &PointOutput| match p.status.kind {
                StatusKind::Bridged(b) => bad_data_code(b),
                _ => 0,
            };
            u32 phase = |p: &PointOutput| phase_code(p.phase);
            u32 model_flags = |p: &PointOutput| p.status.model_flags.bits();
            u32 limit_flags = |p: &PointOutput| p.limits.bits();
            u32 after_gap = |p: &PointOutput| u32::from(p.status.after_gap);
            u32 spike_unchecked = |p: &PointOutput| u32::from(p.status.spike_unchecked);
            u32 lto_mode = |p: &PointOutput| lto_mode_code(p.status.kind);
            u32 long_interval = |p: &PointOutput| u32::from(p.status.long_interval);
            u32 mass_floor = |p: &PointOutput| u32::from(p.status.mass_floor);
            u32 ground_reason = |p: &PointOutput| ground_reason_code(p.status.ground);
            u32 new_flight = |p: &PointOutput| u32::from(p.status.new_flight);
            u32 bad_data_context = |p: &PointOutput| detail(p).0 as u32;
            f64 bad_data_value = |p: &PointOutput| p.status.detail.map_or(f64::NAN, |d| d.value);
            f64 bad_data_reference = |p: &PointOutput| detail(p).1;
            f64 bad_data_bound = |p: &PointOutput| detail(p).2;
            f64 flight_level = |p: &PointOutput| p.flight_level;
            f64 air_temperature_k = |p: &PointOutput| p.air_temperature_k;
            f64 mach = |p: &PointOutput| p.mach;
            f64 true_airspeed_m_s = |p: &PointOutput| p.true_airspeed_m_s;
            f64 rate_of_climb_m_s = |p: &PointOutput| p.rate_of_climb_m_s;
            f64 true_airspeed_rate_m_s2 = |p: &PointOutput| p.true_airspeed_rate_m_s2;
            f64 tailwind_m_s = |p: &PointOutput| p.tailwind_m_s;
            f64 tailwind_rate_m_s2 = |p: &PointOutput| p.tailwind_rate_m_s2;
            f64 lift_coefficient = |p: &PointOutput| p.lift_coefficient;
            f64 drag_coefficient = |p: &PointOutput| p.drag_coefficient;
            f64 lift_to_drag = |p: &PointOutput| p.lift_to_drag;
            f64 thrust_n = |p: &PointOutput| p.thrust_n;
            f64 overall_efficiency_in_service = |p: &PointOutput| p.overall_efficiency_in_service;
            f64 fuel_flow_kg_s = |p: &PointOutput| p.fuel_flow_kg_s;
            f64 mass_kg = |p: &PointOutput| p.mass_kg;
            f64 fuel_burned_kg = |p: &PointOutput| p.fuel_burned_kg;
        }
    };
}

macro_rules! output_columns {
    ($($ty:ident $name:ident = $value:expr;)*) => {
        /// The checked output columns (None: not wanted).
        struct Outputs {
            $($name: Option<*mut $ty>,)*
        }

        impl Outputs {
            fn new(o: &PsmFlightOutput, count: usize) -> Result<Outputs, Failure> {
                let PsmFlightOutput { $($name),* } = *o;
                Ok(Outputs {
                    $($name: optional_array_mut(
                        $name,
                        count,
                        concat!("output->", stringify!($name)),
                    )?,)*
                })
            }

            /// Writes row `i` of every wanted column.
            ///
            /// # Safety
            /// Every column must have room for more than `i` values.
            unsafe fn write(&self, i: usize, p: &PointOutput) {
                $(if let Some(c) = self.$name {
                    // SAFETY: in bounds by the caller's contract.
                    unsafe { c.add(i).write(($value)(p)) };
                })*
            }
        }
    };
}

with_output_columns!(output_columns);

/// `PsmFlightPointStatus` code of a row's kind.
fn point_status_code(kind: StatusKind) -> u32 {
    (match kind {
        StatusKind::Ok => PsmFlightPointStatus::Computed,
        StatusKind::Lto(_) => PsmFlightPointStatus::Lto,
        StatusKind::Ground => PsmFlightPointStatus::Ground,
        StatusKind::Filtered => PsmFlightPointStatus::Filtered,
        StatusKind::Bridged(_) => PsmFlightPointStatus::Bridged,
    }) as u32
}

/// `PsmLtoModeKind` code of an LTO row's mode (its position in `LTO_MODES`, plus one).
fn lto_mode_code(kind: StatusKind) -> u32 {
    match kind {
        StatusKind::Lto(token) => LTO_MODES
            .iter()
            .position(|m| lto_token(m) == token)
            .map_or(0, |i| i as u32 + 1),
        _ => 0,
    }
}

/// `PsmGroundReason` code (its position in `GroundReason::ALL`, plus one; 0 for none).
fn ground_reason_code(g: Option<GroundReason>) -> u32 {
    g.and_then(|g| GroundReason::ALL.iter().position(|x| *x == g))
        .map_or(0, |i| i as u32 + 1)
}

/// A bridged row's detail as (`PsmBadDataContext`, reference, bound).
fn detail(p: &PointOutput) -> (PsmBadDataContext, f64, f64) {
    let n = f64::NAN;
    let Some(d) = p.status.detail else {
        return (PsmBadDataContext::None, n, n);
    };
    match d.context {
        Context::Allowed(_) => (PsmBadDataContext::Allowed, n, n),
        Context::Repeated => (PsmBadDataContext::Repeated, n, n),
        Context::BeforePrevious(t) => (PsmBadDataContext::BeforePrevious, t, n),
        Context::AfterNext(t) => (PsmBadDataContext::AfterNext, t, n),
        Context::Spike { fit, allowed } => (PsmBadDataContext::Spike, fit, allowed),
        Context::Range(lo, hi) => (PsmBadDataContext::Range, lo, hi),
        Context::Burst { from, dt_s } => (PsmBadDataContext::Burst, from, dt_s),
    }
}

/// `PsmBadData` code of a core reason (its position in `BadData::ALL`, plus one).
fn bad_data_code(b: BadData) -> u32 {
    BadData::ALL
        .iter()
        .position(|x| *x == b)
        .map_or(0, |i| i as u32 + 1)
}

/// `PsmPhase` code of a core phase.
fn phase_code(p: Phase) -> u32 {
    p.index() as u32
}

fn summary(s: &Summary) -> PsmFlightSummary {
    let mut out = PsmFlightSummary {
        initial_mass_kg: s.initial_mass_kg,
        final_mass_kg: s.final_mass_kg,
        trip_fuel_kg: s.trip_fuel_kg,
        duration_s: s.duration_s,
        longest_interval_s: s.longest_interval_s,
        cruise_mean_overall_efficiency_in_service: s.cruise_mean_overall_efficiency_in_service,
        cruise_mean_lift_to_drag: s.cruise_mean_lift_to_drag,
        cruise_mean_fuel_flow_kg_s: s.cruise_mean_fuel_flow_kg_s,
        lto_added_fuel_kg: s.lto_added_fuel_kg,
        lto_added_time_s: s.lto_added_time_s,
        points: s.points,
        points_bridged: s.points_bridged,
        points_filtered: s.points_filtered,
        points_computed: s.points_computed,
        points_lto: s.points_lto,
        points_ground: s.points_ground,
        points_outside_envelope: s.points_outside_envelope,
        points_spike_unchecked: s.points_spike_unchecked,
        long_intervals: s.long_intervals,
        points_at_mass_floor: s.points_at_mass_floor,
        phase_fuel_kg: [0.0; PHASES],
        phase_time_s: [0.0; PHASES],
        phase_points: [0; PHASES],
        bridged_by_reason: [0; BAD_DATA_KINDS],
        ground_by_reason: [0; GROUND_REASON_KINDS],
        warning_count: s.warnings.len() as u64,
        warnings: [0; WARNINGS_CAPACITY],
    };
    for phase in Phase::ALL {
        let (k, t) = (phase.index(), s.phase_totals[phase.index()]);
        out.phase_fuel_kg[k] = t.fuel_kg;
        out.phase_time_s[k] = t.time_s;
        out.phase_points[k] = t.points;
    }
    for b in BadData::ALL {
        out.bridged_by_reason[bad_data_code(b) as usize] = s.bridged_counts[b as usize];
    }
    for g in GroundReason::ALL {
        out.ground_by_reason[ground_reason_code(Some(g)) as usize] = s.ground_counts[g as usize];
    }
    let text = s.warnings.join("; ");
    let mut end = text.len().min(WARNINGS_CAPACITY - 1);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    for (dst, src) in out.warnings.iter_mut().zip(text.as_bytes()[..end].iter()) {
        *dst = if *src == 0 { b'?' } else { *src } as c_char;
    }
    out
}

/// Processes a whole flight given as columns: derived rates (smoothed), phases, the
/// point model, the relaxed envelope and the mass integrated from `initial_mass_kg`
/// (RK4 between good points; bad rows bridged).
///
/// # Parameters
/// - `aircraft`: a live handle; `options`: from `psm_flight_options_default`, edited.
/// - `initial_mass_kg`: the mass at the first row.
/// - `count`: the number of rows; `input`: one column per quantity (NULL: not given).
/// - `output`: the columns wanted (NULL: not wanted), each with room for `count`
///   values; each gets one value per input row, in input order.
/// - `summary`: the totals of the flight.
///
/// # Returns
/// `PSM_OK` when the flight was processed — bridged rows are reported per row and in
/// the summary, not as a failure — or another status, with nothing written, when the
/// arguments are bad (NULL, missing or contradictory columns, options or the initial
/// mass out of range).
///
/// # Memory and lifetimes
/// The library writes only into the caller's arrays and `*summary` and keeps no
/// pointer after the call; the memory it uses inside is bounded by the smoothing
/// window, not by `count`, and released before it returns.
///
/// # Thread safety
/// `aircraft` is only read: calls on other threads may share it.
///
/// # Safety
/// Each pointer must be NULL or valid for its type; every non-NULL column must hold
/// (or have room for) `count` values; inputs and outputs must not overlap.
#[no_mangle]
pub unsafe extern "C" fn psm_flight_run(
    aircraft: *const PsmAircraft,
    options: *const PsmFlightOptions,
    initial_mass_kg: f64,
    count: usize,
    input: *const PsmFlightInput,
    output: *const PsmFlightOutput,
    summary: *mut PsmFlightSummary,
) -> PsmStatus {
    guard("psm_flight_run", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        // SAFETY: forwarded contract.
        let o = unsafe { self::input(options, "options") }?.core_options()?;
        // SAFETY: forwarded contract.
        let columns = Columns::new(unsafe { self::input(input, "input") }?, count)?;
        // SAFETY: forwarded contract.
        let outputs = Outputs::new(unsafe { self::input(output, "output") }?, count)?;
        let summary_out = output_ptr(summary)?;
        let mut processor = FlightProcessor::new(a, initial_mass_kg, o)?;
        for i in 0..count {
            // SAFETY: i < count.
            processor.push(unsafe { columns.sample(i) }, i);
            while let Some((p, row)) = processor.next_output() {
                // SAFETY: row < count (tags are input rows).
                unsafe { outputs.write(row, &p) };
            }
        }
        processor.finish();
        while let Some((p, row)) = processor.next_output() {
            // SAFETY: row < count.
            unsafe { outputs.write(row, &p) };
        }
        // SAFETY: checked non-NULL and aligned.
        unsafe { summary_out.write(self::summary(processor.summary())) };
        Ok(())
    })
}

/// Why a flight of a record starts where it does.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmFlightStart {
    /// The first row of the record.
    RecordStart = 0,
    /// The departure after a ground stop (on the ground for 10 minutes after a
    /// landing, or a gap of 10 minutes that starts on or near the ground).
    GroundStop = 1,
    /// After an interval longer than a day.
    LongInterval = 2,
}

/// One flight of a record (a record is split at its ground stops; each flight starts
/// at the initial mass given), filled by `psm_flight_run_flights`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmRecordFlight {
    /// 1, 2, … (the `flight` output column's value for its rows).
    pub flight: u32,
    /// Why it starts there (`PsmFlightStart`).
    pub start_reason: u32,
    /// Time of its first and last integrated row, s (the input's time base).
    pub start_time_s: f64,
    pub end_time_s: f64,
    pub duration_s: f64,
    pub initial_mass_kg: f64,
    pub final_mass_kg: f64,
    /// Initial minus final mass, kg; the phase fuels add up to it.
    pub trip_fuel_kg: f64,
    /// Section 8 fuel and time added for parts of the LTO cycle the flight lacks.
    pub lto_added_fuel_kg: f64,
    pub lto_added_time_s: f64,
    /// Input rows of the flight, and how many of them were bridged, filtered,
    /// computed with the clean model, with Section 8, on the ground.
    pub points: u64,
    pub points_bridged: u64,
    pub points_filtered: u64,
    pub points_computed: u64,
    pub points_lto: u64,
    pub points_ground: u64,
    /// Fuel by phase, kg, indexed by `PsmPhase`.
    pub phase_fuel_kg: [f64; 7],
    /// Time by phase, s, indexed by `PsmPhase`.
    pub phase_time_s: [f64; 7],
    /// Integrated rows by phase, indexed by `PsmPhase`.
    pub phase_points: [u64; 7],
}

fn record_flight(f: &FlightSummary) -> PsmRecordFlight {
    let mut out = PsmRecordFlight {
        flight: f.flight,
        start_reason: match f.start_reason {
            FlightStart::RecordStart => PsmFlightStart::RecordStart,
            FlightStart::GroundStop => PsmFlightStart::GroundStop,
            FlightStart::LongInterval => PsmFlightStart::LongInterval,
        } as u32,
        start_time_s: f.start_time_s,
        end_time_s: f.end_time_s,
        duration_s: f.duration_s,
        initial_mass_kg: f.initial_mass_kg,
        final_mass_kg: f.final_mass_kg,
        trip_fuel_kg: f.trip_fuel_kg,
        lto_added_fuel_kg: f.lto_added_fuel_kg,
        lto_added_time_s: f.lto_added_time_s,
        points: f.points,
        points_bridged: f.points_bridged,
        points_filtered: f.points_filtered,
        points_computed: f.points_computed,
        points_lto: f.points_lto,
        points_ground: f.points_ground,
        phase_fuel_kg: [0.0; PHASES],
        phase_time_s: [0.0; PHASES],
        phase_points: [0; PHASES],
    };
    for (k, t) in f.phase_totals.iter().enumerate() {
        out.phase_fuel_kg[k] = t.fuel_kg;
        out.phase_time_s[k] = t.time_s;
        out.phase_points[k] = t.points;
    }
    out
}

/// Like `psm_flight_run`, for a record that may hold several flights (an arrival, a
/// ground stop and the next departure, as ADS-B records often do): `*summary` gets
/// the totals over the flights (`trip_fuel_kg` their sum, `final_mass_kg` the last
/// one's), `flight` (NULL: not wanted; else room for `count` values) each row's flight
/// number, and `flights` the first `flights_capacity` flights' own summaries, each
/// starting at `initial_mass_kg`; `*flight_count` is set to the number of flights
/// (more than `flights_capacity`: the rest were not written). `flights` may be NULL
/// with a capacity of 0 to ask for the count.
///
/// # Safety
/// As `psm_flight_run`; `flights` must have room for `flights_capacity` values.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn psm_flight_run_flights(
    aircraft: *const PsmAircraft,
    options: *const PsmFlightOptions,
    initial_mass_kg: f64,
    count: usize,
    input: *const PsmFlightInput,
    output: *const PsmFlightOutput,
    flight: *mut u32,
    summary: *mut PsmFlightSummary,
    flights: *mut PsmRecordFlight,
    flights_capacity: usize,
    flight_count: *mut usize,
) -> PsmStatus {
    guard("psm_flight_run_flights", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        // SAFETY: forwarded contract.
        let o = unsafe { self::input(options, "options") }?.core_options()?;
        // SAFETY: forwarded contract.
        let columns = Columns::new(unsafe { self::input(input, "input") }?, count)?;
        // SAFETY: forwarded contract.
        let outputs = Outputs::new(unsafe { self::input(output, "output") }?, count)?;
        let flight_column = optional_array_mut(flight, count, "flight")?;
        let flights_out = match (flights.is_null(), flights_capacity) {
            (true, 0) => None,
            (true, _) => return Err(Failure::null("flights")),
            (false, _) if !flights.is_aligned() => {
                return Err(Failure::argument("flights is misaligned"))
            }
            (false, _) => Some(flights),
        };
        let count_out = super::args::output(flight_count, "flight_count")?;
        let summary_out = output_ptr(summary)?;
        let mut processor = FlightProcessor::new(a, initial_mass_kg, o)?;
        let write = |p: &PointOutput, row: usize| {
            // SAFETY: row < count (tags are input rows).
            unsafe { outputs.write(row, p) };
            if let Some(f) = flight_column {
                // SAFETY: room for `count` values.
                unsafe { f.add(row).write(p.flight) };
            }
        };
        for i in 0..count {
            // SAFETY: i < count.
            processor.push(unsafe { columns.sample(i) }, i);
            while let Some((p, row)) = processor.next_output() {
                write(&p, row);
            }
        }
        processor.finish();
        while let Some((p, row)) = processor.next_output() {
            write(&p, row);
        }
        let s = processor.summary();
        if let Some(dst) = flights_out {
            for (k, f) in s.flights.iter().take(flights_capacity).enumerate() {
                // SAFETY: k < flights_capacity.
                unsafe { dst.add(k).write(record_flight(f)) };
            }
        }
        // SAFETY: checked non-NULL and aligned.
        unsafe {
            count_out.write(s.flights.len());
            summary_out.write(self::summary(s));
        }
        Ok(())
    })
}

fn output_ptr(p: *mut PsmFlightSummary) -> Result<*mut PsmFlightSummary, Failure> {
    output(p, "summary")
}

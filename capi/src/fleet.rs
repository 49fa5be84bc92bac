//! Fleet inventories: the rows of many flights in one call, told apart by a flight-id
//! column (rows of several aircraft may be interleaved in time), each flight typed from
//! its designator (the 67 modelled types and `data/aircraft_synonyms.csv`), its initial
//! mass set by a rule (a fraction of MTOM, a per-flight column, or the estimate from
//! its own trip), its fuel and the emissions that follow from the fuel. The records run
//! on a pool of threads inside the call (`psmodel::fleet::run_records`); the method is
//! in `docs/fleet.md`.

use super::args::{in_range, input, optional_array, output, string};
use super::flight::{Columns, PsmFlightInput, PsmFlightOptions, PsmFlightStart};
use super::status::{guard, guard_value, Failure, PsmStatus};
use psmodel::aircraft::AircraftDatabase;
use psmodel::fleet::{
    records_by_id, run_records, EmissionIndices, FleetData, FleetOptions, FlightInput,
    FlightResult, FlightStatus, MassEstimateRule, MassRule, MassSource, MassTable, TypeTable,
};
use psmodel::trajectory::FlightStart;
use std::ffi::c_char;

/// `PsmFleetInput.type_index` of a row without a type designator: UINT32_MAX (constants
/// are not exported to the header).
const NO_TYPE: u32 = u32::MAX;

/// How `psm_fleet_run` sets each flight's initial mass.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmFleetMassRule {
    /// From the flight's own trip: operating empty mass + payload at `load_factor` +
    /// 1.05 × trip fuel + a 30-minute final reserve, solved to self-consistency and
    /// capped at MTOM and the maximum landing mass (docs/fleet.md).
    Estimate = 0,
    /// `initial_mass_fraction` × MTOM (Eq. 49) for every flight.
    FractionOfMtom = 1,
    /// The flight's first finite `PsmFleetInput.mass_kg`; flights without one get
    /// `initial_mass_fraction` × MTOM.
    PerFlight = 2,
}

/// Options of `psm_fleet_run`. Start from `psm_fleet_options_default`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsmFleetOptions {
    /// The trajectory processing of every flight, as `psm_flight_run`.
    pub flight: PsmFlightOptions,
    /// A `PsmFleetMassRule` (default `PSM_FLEET_MASS_RULE_ESTIMATE`).
    pub mass_rule: u32,
    /// Worker threads (0, the default: one per core; at most 256).
    pub threads: u32,
    /// Initial mass as a fraction of MTOM, 0.3 to 1.5 (default 0.8), for
    /// `FRACTION_OF_MTOM` and for the flights without a mass under `PER_FLIGHT`.
    pub initial_mass_fraction: f64,
    /// Payload as a fraction of the maximum payload, 0 to 1, for `ESTIMATE` (default 0.7).
    pub load_factor: f64,
    /// Emission indices, kg per kg of fuel, 0 to 10 (defaults: CO₂ 3.16, H₂O 1.23, SO₂
    /// 600e-6 × 64.06 / 32.06 ≈ 0.0012, from 600 ppm of sulphur).
    pub ei_co2_kg_per_kg: f64,
    pub ei_h2o_kg_per_kg: f64,
    pub ei_so2_kg_per_kg: f64,
}

/// Input columns of `psm_fleet_run`: `count` rows of many flights.
///
/// `trajectory` holds the columns of `psm_flight_run` (the same rules: NULL for a
/// quantity the data lack). Each row belongs to the flight of its `flight_id`; the rows
/// of one flight id are taken in input order, wherever they are (interleaved with other
/// flights' rows or grouped). The trajectory processing splits a flight id's rows at
/// ground stops and long gaps: each such flight is one `PsmFleetFlight`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmFleetInput {
    /// The trajectory columns, one value per row.
    pub trajectory: PsmFlightInput,
    /// The flight id of each row (any numbering: a hash, an index). Required.
    pub flight_id: *const u64,
    /// Each row's type designator as an index into `designators`, or UINT32_MAX for
    /// none; a flight takes the first row's with a type. NULL: no types
    /// (every flight is `PSM_FLEET_STATUS_UNKNOWN_TYPE`).
    pub type_index: *const u32,
    /// ICAO type designators (NUL-terminated UTF-8), `designator_count` of them, such
    /// as a pandas categorical's categories; may be NULL when `designator_count` is 0.
    pub designators: *const *const c_char,
    pub designator_count: usize,
    /// Longitude, degrees (NULL: none); with `trajectory.latitude_deg` it gives the
    /// distance along the track.
    pub longitude_deg: *const f64,
    /// Initial mass, kg (NULL: none; NaN in a row: not given), for
    /// `PSM_FLEET_MASS_RULE_PER_FLIGHT`.
    pub mass_kg: *const f64,
}

/// What became of a flight.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmFleetStatus {
    /// Computed: its fuel and emissions are set.
    Computed = 0,
    /// A known type that is not modelled (turboprop, helicopter, …; `reason` says).
    NotModelled = 1,
    /// A designator neither modelled nor listed as a synonym, or none.
    UnknownType = 2,
    /// Modelled, but the run refused it (`reason` says why, e.g. a mass out of range).
    Failed = 3,
}

/// How a flight's designator was resolved.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmTypeResolution {
    /// One of the 67 modelled types.
    Modelled = 0,
    /// A synonym: computed with the modelled type in `aircraft`.
    Synonym = 1,
    /// A type listed as not modelled.
    NotModelled = 2,
    /// Not known.
    UnknownType = 3,
}

/// How a flight's initial mass was set.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmMassSource {
    /// Not set (the flight was not computed).
    None = 0,
    /// A fraction of MTOM.
    Fraction = 1,
    /// The flight's `mass_kg`.
    Column = 2,
    /// Estimated from the trip.
    Estimate = 3,
    /// Estimated, capped at MTOM.
    EstimateAtMtom = 4,
    /// Estimated, capped at the maximum landing mass plus the trip fuel.
    EstimateAtLandingLimit = 5,
}

/// Capacity of `PsmFleetFlight.reason`, bytes including the terminating NUL.
const REASON_CAPACITY: usize = 160;
/// Capacity of `PsmFleetFlight.aircraft`, bytes including the terminating NUL.
const AIRCRAFT_CAPACITY: usize = 8;

/// One flight of a fleet run. Quantities that do not apply (a flight that was not
/// computed) are NaN.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PsmFleetFlight {
    /// The `flight_id` of its rows.
    pub flight_id: u64,
    /// Its number among the flights of that id: 1, 2, … (split at ground stops).
    pub flight: u32,
    /// Why it starts where it does (`PsmFlightStart`).
    pub start_reason: u32,
    /// A `PsmFleetStatus`.
    pub status: u32,
    /// A `PsmTypeResolution`.
    pub type_resolution: u32,
    /// A `PsmMassSource`.
    pub mass_source: u32,
    /// The `type_index` of its designator (UINT32_MAX: none).
    pub type_index: u32,
    /// The modelled type computed with, NUL-terminated ("" when none).
    pub aircraft: [c_char; 8],
    /// First and last valid times of its rows, s (the input's time base).
    pub start_time_s: f64,
    pub end_time_s: f64,
    /// Duration of the integrated flight, s.
    pub duration_s: f64,
    /// Great-circle distance along the valid positions, km (NaN without positions).
    pub distance_km: f64,
    pub initial_mass_kg: f64,
    pub trip_fuel_kg: f64,
    /// Fuel × the options' emission indices, kg.
    pub co2_kg: f64,
    pub h2o_kg: f64,
    pub so2_kg: f64,
    /// Its input rows; of them computed with the clean model, bridged, on the ground.
    pub points: u64,
    pub points_computed: u64,
    pub points_bridged: u64,
    pub points_ground: u64,
    /// Why it was not computed, NUL-terminated ("" when computed).
    pub reason: [c_char; 160],
}

const _: () = {
    // SAFETY: all-zero bytes are a valid PsmFleetFlight (numbers and arrays).
    let f: PsmFleetFlight = unsafe { std::mem::zeroed() };
    assert!(f.reason.len() == REASON_CAPACITY && f.aircraft.len() == AIRCRAFT_CAPACITY);
};

/// The default fleet options: the default flight options, the mass estimate with a
/// load factor of 0.7 (0.8 MTOM as the fraction), the documented emission indices, one
/// thread per core.
#[no_mangle]
pub extern "C" fn psm_fleet_options_default() -> PsmFleetOptions {
    let e = EmissionIndices::default();
    let o = PsmFleetOptions {
        flight: super::flight::psm_flight_options_default(),
        mass_rule: PsmFleetMassRule::Estimate as u32,
        threads: 0,
        initial_mass_fraction: 0.8,
        load_factor: MassEstimateRule::default().load_factor,
        ei_co2_kg_per_kg: e.co2_kg_per_kg,
        ei_h2o_kg_per_kg: e.h2o_kg_per_kg,
        ei_so2_kg_per_kg: e.so2_kg_per_kg,
    };
    guard_value("psm_fleet_options_default", o, || o)
}

impl PsmFleetOptions {
    fn core_options(&self) -> Result<(FleetOptions, usize), Failure> {
        let trajectory = self.flight.core_options()?;
        let fraction = || {
            in_range(
                "options.initial_mass_fraction",
                self.initial_mass_fraction,
                0.3,
                1.5,
                "0.3 to 1.5 of MTOM",
            )
        };
        let mass = match self.mass_rule {
            0 => {
                let rule = MassEstimateRule {
                    load_factor: in_range(
                        "options.load_factor",
                        self.load_factor,
                        0.0,
                        1.0,
                        "0 to 1",
                    )?,
                    ..MassEstimateRule::default()
                };
                MassRule::Estimate(rule)
            }
            1 => MassRule::FractionOfMtom(fraction()?),
            2 => MassRule::PerFlight {
                fallback_fraction: fraction()?,
            },
            other => {
                return Err(Failure::argument(format!(
                    "options.mass_rule = {other} is invalid (allowed: 0 estimate, 1 \
                     fraction of MTOM, 2 per flight)"
                )))
            }
        };
        let index = |name: &str, v: f64| in_range(name, v, 0.0, 10.0, "0 to 10 kg/kg");
        let emissions = EmissionIndices {
            co2_kg_per_kg: index("options.ei_co2_kg_per_kg", self.ei_co2_kg_per_kg)?,
            h2o_kg_per_kg: index("options.ei_h2o_kg_per_kg", self.ei_h2o_kg_per_kg)?,
            so2_kg_per_kg: index("options.ei_so2_kg_per_kg", self.ei_so2_kg_per_kg)?,
        };
        if self.threads > 256 {
            return Err(Failure::argument(format!(
                "options.threads = {} is invalid (allowed: 0 to 256)",
                self.threads
            )));
        }
        let options = FleetOptions {
            trajectory,
            mass,
            emissions,
        };
        Ok((options, self.threads as usize))
    }
}

/// Copies `text` into a fixed C string buffer, truncated at a character boundary.
fn c_text<const N: usize>(text: &str) -> [c_char; N] {
    let mut out = [0 as c_char; N];
    let mut end = text.len().min(N - 1);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    for (dst, src) in out.iter_mut().zip(&text.as_bytes()[..end]) {
        *dst = if *src == 0 { b'?' } else { *src } as c_char;
    }
    out
}

fn fleet_flight(flight_id: u64, type_index: u32, r: &FlightResult) -> PsmFleetFlight {
    let f = r.flight.as_ref();
    let n = f64::NAN;
    let (status, reason) = match &r.status {
        FlightStatus::Computed => (PsmFleetStatus::Computed, ""),
        FlightStatus::NotModelled(why) => (PsmFleetStatus::NotModelled, why.as_str()),
        FlightStatus::UnknownType => (PsmFleetStatus::UnknownType, "unknown type designator"),
        FlightStatus::Failed(why) => (PsmFleetStatus::Failed, why.as_str()),
    };
    let resolution = match r.type_resolution {
        "modelled" => PsmTypeResolution::Modelled,
        "synonym" => PsmTypeResolution::Synonym,
        "not_modelled" => PsmTypeResolution::NotModelled,
        _ => PsmTypeResolution::UnknownType,
    };
    let mass_source = match r.mass_source {
        None => PsmMassSource::None,
        Some(MassSource::Fraction) => PsmMassSource::Fraction,
        Some(MassSource::Column) => PsmMassSource::Column,
        Some(MassSource::Estimate) => PsmMassSource::Estimate,
        Some(MassSource::EstimateAtMtom) => PsmMassSource::EstimateAtMtom,
        Some(MassSource::EstimateAtLandingLimit) => PsmMassSource::EstimateAtLandingLimit,
    };
    let start = match f.map_or(FlightStart::RecordStart, |f| f.start_reason) {
        FlightStart::RecordStart => PsmFlightStart::RecordStart,
        FlightStart::GroundStop => PsmFlightStart::GroundStop,
        FlightStart::LongInterval => PsmFlightStart::LongInterval,
    };
    let computed = f.is_some();
    PsmFleetFlight {
        flight_id,
        flight: r.flight_number,
        start_reason: start as u32,
        status: status as u32,
        type_resolution: resolution as u32,
        mass_source: mass_source as u32,
        type_index,
        aircraft: c_text(r.modelled_type.as_deref().unwrap_or("")),
        start_time_s: r.start_time_s,
        end_time_s: r.end_time_s,
        duration_s: f.map_or(n, |f| f.duration_s),
        distance_km: r.distance_km,
        initial_mass_kg: r.initial_mass_kg,
        trip_fuel_kg: f.map_or(n, |f| f.trip_fuel_kg),
        co2_kg: if computed { r.emissions.co2_kg } else { n },
        h2o_kg: if computed { r.emissions.h2o_kg } else { n },
        so2_kg: if computed { r.emissions.so2_kg } else { n },
        points: r.points as u64,
        points_computed: f.map_or(0, |f| f.points_computed),
        points_bridged: f.map_or(0, |f| f.points_bridged),
        points_ground: f.map_or(0, |f| f.points_ground),
        reason: c_text(reason),
    }
}

/// Runs a fleet inventory: every flight of `input` through the whole-flight processing
/// of `psm_flight_run`, with its type, initial mass and emissions, on
/// `options->threads` threads.
///
/// # Parameters
/// - `options`: from `psm_fleet_options_default`, then changed; not NULL.
/// - `count`: rows in every non-NULL column of `input`.
/// - `input`: the columns (`PsmFleetInput`); not NULL. A `type_index` past
///   `designator_count` (other than UINT32_MAX), a NULL or non-UTF-8
///   designator, or an invalid trajectory column set is an error of the call.
/// - `flights`: room for `flights_capacity` results, or NULL with a capacity of 0
///   to ask for the number of flights.
/// - `flight_count`: receives the number of flights (not NULL). More than
///   `flights_capacity`: only the first `flights_capacity` were written (call again
///   with more room; the run is deterministic).
///
/// # Returns
/// `PSM_OK` when the arguments were valid, whatever became of each flight (its
/// `status` says: types not modelled or unknown and refused masses are statuses, not
/// errors); `PSM_ERR_NULL_POINTER`, `PSM_ERR_INVALID_ARGUMENT` or
/// `PSM_ERR_OUT_OF_RANGE` naming the parameter otherwise, with nothing written.
///
/// # Order
/// The flights in the order of their flight ids' first rows; the flights of one id in
/// time order. The same results, to the bit, for any `threads`.
///
/// # Memory and lifetimes
/// The library reads the caller's columns and strings during the call only and keeps
/// nothing; it allocates the flights' rows internally (about the size of the input)
/// and frees them before returning. The caller owns `flights`.
///
/// # Thread safety
/// Reentrant: calls on other threads with their own buffers may run at the same time.
///
/// # Safety
/// Every non-NULL column of `input` must hold `count` values; `designators` must hold
/// `designator_count` pointers; `flights` room for `flights_capacity` values.
#[no_mangle]
pub unsafe extern "C" fn psm_fleet_run(
    options: *const PsmFleetOptions,
    count: usize,
    input: *const PsmFleetInput,
    flights: *mut PsmFleetFlight,
    flights_capacity: usize,
    flight_count: *mut usize,
) -> PsmStatus {
    guard("psm_fleet_run", || {
        // SAFETY: forwarded contract.
        let (options, threads) = unsafe { self::input(options, "options") }?.core_options()?;
        // SAFETY: forwarded contract.
        let i = unsafe { self::input(input, "input") }?;
        let columns = Columns::new(&i.trajectory, count)?;
        let ids = super::args::array(i.flight_id, count, "input->flight_id")?;
        let type_index = optional_array(i.type_index, count, "input->type_index")?;
        let longitude = optional_array(i.longitude_deg, count, "input->longitude_deg")?;
        let mass = optional_array(i.mass_kg, count, "input->mass_kg")?;
        let names = super::args::array(i.designators, i.designator_count, "input->designators")?;
        let designators = (0..i.designator_count)
            .map(|k| {
                // SAFETY: `designators` holds `designator_count` pointers (contract);
                // each a NUL-terminated string.
                unsafe { string(names.add(k).read(), &format!("input->designators[{k}]")) }
                    .map(str::to_string)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let flights_out = match (flights.is_null(), flights_capacity) {
            (true, 0) => None,
            (true, _) => return Err(Failure::null("flights")),
            (false, _) if !flights.is_aligned() => {
                return Err(Failure::argument("flights is not aligned for its type"))
            }
            (false, _) => Some(flights),
        };
        let count_out = output(flight_count, "flight_count")?;
        // SAFETY: `ids` holds `count` values (checked).
        let id_values = unsafe { std::slice::from_raw_parts(ids, count) };
        let at = |p: *const f64, row: usize| {
            // SAFETY: row < count; the column holds `count` values.
            unsafe { p.add(row).read() }
        };
        let type_of = |row: usize| -> Result<u32, Failure> {
            let Some(p) = type_index else {
                return Ok(NO_TYPE);
            };
            // SAFETY: row < count.
            let t = unsafe { p.add(row).read() };
            if t != NO_TYPE && t as usize >= designators.len() {
                return Err(Failure::argument(format!(
                    "input->type_index[{row}] = {t} is invalid (allowed: 0 to {} or \
                     UINT32_MAX)",
                    designators.len() as i64 - 1
                )));
            }
            Ok(t)
        };
        let records = records_by_id(id_values);
        let mut inputs = Vec::with_capacity(records.len());
        let mut types = Vec::with_capacity(records.len());
        for rows in &records {
            let mut t = NO_TYPE;
            for &row in rows {
                let this = type_of(row)?;
                if t == NO_TYPE {
                    t = this;
                }
            }
            types.push(t);
            inputs.push(FlightInput {
                designator: designators.get(t as usize).cloned().unwrap_or_default(),
                mass_kg: mass.and_then(|p| rows.iter().map(|&r| at(p, r)).find(|m| m.is_finite())),
                // SAFETY: row < count.
                samples: rows.iter().map(|&r| unsafe { columns.sample(r) }).collect(),
                longitude_deg: longitude
                    .map_or_else(Vec::new, |p| rows.iter().map(|&r| at(p, r)).collect()),
            });
        }
        let (db, type_table, masses) = (
            AircraftDatabase::embedded(),
            TypeTable::embedded(),
            MassTable::embedded(),
        );
        let data = FleetData {
            database: db,
            types: &type_table,
            masses: &masses,
        };
        let results = run_records(&data, &options, &inputs, threads, false);
        let mut written = 0usize;
        for ((rows, results), t) in records.iter().zip(&results).zip(&types) {
            let id = id_values[rows[0]];
            for r in results {
                if let Some(dst) = flights_out {
                    if written < flights_capacity {
                        // SAFETY: written < flights_capacity.
                        unsafe { dst.add(written).write(fleet_flight(id, *t, r)) };
                    }
                }
                written += 1;
            }
        }
        // SAFETY: checked non-NULL and aligned.
        unsafe { count_out.write(written) };
        Ok(())
    })
}

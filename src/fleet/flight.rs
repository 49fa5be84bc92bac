//! One flight of an inventory: its type resolved, its initial mass set, its trajectory
//! run through the same processing as `psmodel flight`, its emissions and distance.

use super::emissions::{EmissionIndices, Emissions};
use super::mass::{estimate_take_off_mass, MassCap, MassEstimateRule, MassTable, TypeMasses};
use super::types::{Resolution, TypeTable};
use crate::aircraft::{Aircraft, AircraftDatabase};
use crate::error::ModelError;
use crate::trajectory::process::Cleaned;
use crate::trajectory::{
    FlightProcessor, FlightStart, FlightSummary, PointOutput, Sample, Summary, TrajectoryOptions,
};
use crate::trig::sin_cos_deg;
use std::ops::Range;

/// Mean Earth radius for the distance along the track (IUGG), m.
const EARTH_MEAN_RADIUS_M: f64 = 6_371_008.8;
/// A step between two positions faster than this over the ground is a bad position
/// (not added to the distance), m/s.
const MAX_GROUND_STEP_SPEED_M_S: f64 = 400.0;

/// How the initial (take-off) mass of each flight is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassRule {
    /// A fraction of the type's MTOM (Eq. 49).
    FractionOfMtom(f64),
    /// The flight's own value (a mass column); flights without one fall back to the
    /// fraction.
    PerFlight { fallback_fraction: f64 },
    /// From the flight's own trip (`mass::estimate_take_off_mass`).
    Estimate(MassEstimateRule),
}

/// How a flight's initial mass was set (written per flight).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassSource {
    Fraction,
    Column,
    Estimate,
    /// Estimated, capped at the maximum take-off mass.
    EstimateAtMtom,
    /// Estimated, capped at the maximum landing mass plus the trip fuel.
    EstimateAtLandingLimit,
}

impl MassSource {
    pub fn name(self) -> &'static str {
        match self {
            MassSource::Fraction => "fraction",
            MassSource::Column => "column",
            MassSource::Estimate => "estimate",
            MassSource::EstimateAtMtom => "estimate_at_mtom",
            MassSource::EstimateAtLandingLimit => "estimate_at_landing_limit",
        }
    }
}

/// Everything a fleet run applies to each flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FleetOptions {
    pub trajectory: TrajectoryOptions,
    pub mass: MassRule,
    pub emissions: EmissionIndices,
}

/// The data behind a fleet run: the aircraft, the synonyms and the masses.
#[derive(Debug, Clone, Copy)]
pub struct FleetData<'a> {
    pub database: &'a AircraftDatabase,
    pub types: &'a TypeTable,
    pub masses: &'a MassTable,
}

/// One flight as read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlightInput {
    /// The aircraft type designator as given (the first non-empty one of the flight).
    pub designator: String,
    /// The flight's own initial mass, kg (a mass column), if any.
    pub mass_kg: Option<f64>,
    pub samples: Vec<Sample>,
    /// Longitude of each sample, deg (NaN: none), for the distance; empty: no positions.
    pub longitude_deg: Vec<f64>,
}

/// Why a flight has no fuel figure, or `Computed`.
#[derive(Debug, Clone, PartialEq)]
pub enum FlightStatus {
    Computed,
    /// Known type, not a modelled one (turboprop, helicopter, …): the reason.
    NotModelled(String),
    /// A designator neither modelled nor listed (or none given).
    UnknownType,
    /// Modelled, but the run refused it (e.g. a mass outside the type's range).
    Failed(String),
}

impl FlightStatus {
    /// The status word written per flight.
    pub fn name(&self) -> &'static str {
        match self {
            FlightStatus::Computed => "computed",
            FlightStatus::NotModelled(_) => "not_modelled",
            FlightStatus::UnknownType => "unknown_type",
            FlightStatus::Failed(_) => "failed",
        }
    }
}

/// The outcome of one flight. A record (the rows of one key) split by the trajectory
/// processing at its ground stops or long gaps gives one outcome per flight.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightResult {
    /// The flight's number in its record: 1, 2, … (`FlightSummary::flight`).
    pub flight_number: u32,
    pub status: FlightStatus,
    /// How the designator was resolved (`modelled`, `synonym`, `not_modelled`,
    /// `unknown_type`).
    pub type_resolution: &'static str,
    /// The modelled type computed with.
    pub modelled_type: Option<String>,
    pub initial_mass_kg: f64,
    pub mass_source: Option<MassSource>,
    /// The flight's figures from the trajectory processing (trip fuel, counts, phases).
    pub flight: Option<FlightSummary>,
    pub emissions: Emissions,
    /// Along the track from the positions, km (NaN without positions).
    pub distance_km: f64,
    /// First and last valid times of the flight's rows, s.
    pub start_time_s: f64,
    pub end_time_s: f64,
    /// Input rows of the flight.
    pub points: usize,
    /// Every point's result, in input order (only when asked for).
    pub outputs: Vec<PointOutput>,
}

/// One run of a record through the trajectory processing.
struct Run {
    summary: Summary,
    /// The rows of each flight the processing found, in order (one range when the
    /// record is not split).
    flights: Vec<Range<usize>>,
    outputs: Vec<PointOutput>,
}

/// Runs the samples through a processor from `initial_mass_kg`; each row is tagged with
/// its index, so the rows of each flight are known from the outputs' flight numbers.
/// With `tape`, the first run keeps the cleaned stream (`Cleaned`) there and later runs
/// integrate it again instead of cleaning the samples again (the same bits).
fn run_samples(
    aircraft: &Aircraft,
    initial_mass_kg: f64,
    samples: &[Sample],
    options: TrajectoryOptions,
    keep_points: bool,
    tape: Option<&mut Option<Cleaned>>,
) -> Result<Run, ModelError> {
    // One output per row: sized once rather than grown (and copied) by doubling.
    let mut outputs = Vec::with_capacity(if keep_points { samples.len() } else { 0 });
    // First row of each flight; `in_order` stays true while rows come out in input
    // order with non-decreasing flight numbers (always, but checked, not assumed).
    let mut starts: Vec<usize> = Vec::new();
    let (mut next_row, mut in_order) = (0usize, true);
    let mut take = |p: &mut FlightProcessor<usize>| {
        while let Some((o, row)) = p.next_output() {
            in_order &= row == next_row;
            next_row = row + 1;
            let flight = o.flight as usize;
            if flight > starts.len() {
                in_order &= flight == starts.len() + 1;
                starts.push(row);
            }
            if keep_points {
                outputs.push(o);
            }
        }
    };
    let (mut p, record) = match tape {
        Some(Some(cleaned)) if cleaned.rows() == samples.len() as u64 => {
            let p = FlightProcessor::replay(aircraft, initial_mass_kg, cleaned, 0.., &mut take)?;
            (p, None)
        }
        tape => {
            let mut p = FlightProcessor::new(aircraft, initial_mass_kg, options)?;
            if tape.is_some() {
                p.record_cleaned();
            }
            for (i, s) in samples.iter().enumerate() {
                p.push(*s, i);
                take(&mut p);
            }
            (p, tape)
        }
    };
    p.finish();
    take(&mut p);
    if let Some(tape) = record {
        *tape = p.take_cleaned();
    }
    let summary = p.summary().clone();
    let consistent = in_order
        && next_row == samples.len()
        && starts.len() == summary.flights.len()
        && starts.first().is_none_or(|&s| s == 0);
    let flights = if consistent && starts.len() > 1 {
        let mut ends: Vec<usize> = starts[1..].to_vec();
        ends.push(samples.len());
        starts.iter().zip(ends).map(|(&a, b)| a..b).collect()
    } else {
        std::iter::once(0..samples.len()).collect()
    };
    Ok(Run {
        summary,
        flights,
        outputs,
    })
}

/// The record's summary as one flight (a record run alone that the processing does
/// not split is its only flight; otherwise its totals).
fn as_one_flight(summary: &Summary) -> FlightSummary {
    if let [only] = summary.flights.as_slice() {
        return only.clone();
    }
    let (first, last) = (summary.flights.first(), summary.flights.last());
    FlightSummary {
        flight: 1,
        start_reason: first.map_or(FlightStart::RecordStart, |f| f.start_reason),
        start_time_s: first.map_or(f64::NAN, |f| f.start_time_s),
        end_time_s: last.map_or(f64::NAN, |f| f.end_time_s),
        duration_s: summary.duration_s,
        initial_mass_kg: summary.initial_mass_kg,
        final_mass_kg: summary.final_mass_kg,
        trip_fuel_kg: summary.trip_fuel_kg,
        points: summary.points,
        points_bridged: summary.points_bridged,
        points_filtered: summary.points_filtered,
        points_computed: summary.points_computed,
        points_lto: summary.points_lto,
        points_ground: summary.points_ground,
        lto_added_fuel_kg: summary.lto_added_fuel_kg,
        lto_added_time_s: summary.lto_added_time_s,
        phases: summary.phases.clone(),
        phase_totals: summary.phase_totals,
    }
}

/// Great-circle length of the track through the valid positions, km.
pub fn track_distance_km(times_s: &[f64], latitudes: &[f64], longitudes: &[f64]) -> f64 {
    let mut total = 0.0;
    // The last position kept: time, latitude, longitude and the latitude's cosine.
    let mut last: Option<(f64, f64, f64, f64)> = None;
    for ((&t, &lat), &lon) in times_s.iter().zip(latitudes).zip(longitudes) {
        if !(t.is_finite() && lat.is_finite() && lon.is_finite() && lat.abs() <= 90.0) {
            continue;
        }
        // A latitude repeated (ADS-B records repeat a position until the next one
        // comes) has the cosine it had.
        let cos_lat = match last {
            Some((_, lat0, _, cos_lat0)) if lat.to_bits() == lat0.to_bits() => cos_lat0,
            _ => sin_cos_deg(lat).1,
        };
        if let Some((t0, lat0, lon0, cos_lat0)) = last {
            if t <= t0 {
                continue;
            }
            // The same position adds what the haversine gives for it, +0: nothing.
            if !(lat == lat0 && lon == lon0) {
                let d = haversine_m((lat0, cos_lat0), lon0, (lat, cos_lat), lon);
                if d > MAX_GROUND_STEP_SPEED_M_S * (t - t0) {
                    continue; // a jump no aircraft makes: a bad position
                }
                total += d;
            }
        }
        last = Some((t, lat, lon, cos_lat));
    }
    total / 1000.0
}

/// The haversine distance between two positions, each latitude with its cosine, m.
/// The half differences are taken in degrees, where the difference of two nearby
/// latitudes is exact (their radians would each be rounded first, an error of 1e-16
/// rad on a step of 1e-5 rad).
fn haversine_m(lat0: (f64, f64), lon0: f64, lat1: (f64, f64), lon1: f64) -> f64 {
    let sin_half_lat = sin_deg(0.5 * (lat1.0 - lat0.0));
    let sin_half_lon = sin_deg(0.5 * (lon1 - lon0));
    let h = sin_half_lat * sin_half_lat + lat0.1 * lat1.1 * sin_half_lon * sin_half_lon;
    2.0 * EARTH_MEAN_RADIUS_M * asin_of_root(h)
}

/// Below this, degrees, `sin_deg` takes the series: its first left-out term, x⁹/9!,
/// is below 1e-22 of x (x ≤ 0.0087 rad; a step of up to 110 km).
const SIN_SERIES_MAX_DEG: f64 = 0.5;

/// sin d of an angle in degrees: the series for the small half differences of the
/// positions of one step, else `trig::sin_cos_deg`.
fn sin_deg(d: f64) -> f64 {
    if d.abs() <= SIN_SERIES_MAX_DEG {
        let x = d.to_radians();
        let z = x * x;
        x + x * z * (-1.0 / 6.0 + z * (1.0 / 120.0 - z * (1.0 / 5040.0)))
    } else {
        sin_cos_deg(d).0
    }
}

/// Below this, `asin_of_root` takes the series: its first left-out term, 35 s⁹/1152,
/// is below 4e-18 of s (a step of up to 127 km on the sphere, every sampled one).
const ASIN_SERIES_MAX: f64 = 0.01;

/// asin(√h) for h ≥ 0 (√h capped at 1): the haversine's central half-angle, rad.
fn asin_of_root(h: f64) -> f64 {
    let s = h.sqrt().min(1.0);
    if s <= ASIN_SERIES_MAX {
        // asin s = s + s³/6 + 3 s⁵/40 + 5 s⁷/112 + …
        s + s * h * (1.0 / 6.0 + h * (3.0 / 40.0 + h * (5.0 / 112.0)))
    } else {
        s.asin()
    }
}

/// A flight's outcome before its mass and fuel: its rows' times, distance and count.
fn blank_result(
    input: &FlightInput,
    rows: Range<usize>,
    flight_number: u32,
    type_resolution: &'static str,
) -> FlightResult {
    let samples = &input.samples[rows.clone()];
    let times: Vec<f64> = samples.iter().map(|s| s.time_s).collect();
    let valid = || times.iter().copied().filter(|t| t.is_finite());
    let distance_km = if input.longitude_deg.len() == input.samples.len() {
        let lats: Vec<f64> = samples
            .iter()
            .map(|s| s.latitude_deg.unwrap_or(f64::NAN))
            .collect();
        track_distance_km(&times, &lats, &input.longitude_deg[rows])
    } else {
        f64::NAN
    };
    FlightResult {
        flight_number,
        status: FlightStatus::Computed,
        type_resolution,
        modelled_type: None,
        initial_mass_kg: f64::NAN,
        mass_source: None,
        flight: None,
        emissions: Emissions::default(),
        distance_km,
        start_time_s: valid().fold(f64::INFINITY, f64::min),
        end_time_s: valid().fold(f64::NEG_INFINITY, f64::max),
        points: samples.len(),
        outputs: Vec::new(),
    }
}

/// The take-off mass of a run of samples by the estimate, with how it was set and the
/// estimate's last run (the run from that mass, kept so that it is not run again).
fn estimated_mass(
    aircraft: &Aircraft,
    masses: &TypeMasses,
    rule: &MassEstimateRule,
    trajectory: TrajectoryOptions,
    samples: &[Sample],
    keep_points: bool,
    mut on_run: impl FnMut(&Run) -> Result<(), ModelError>,
) -> Result<(f64, MassSource, Option<Run>), ModelError> {
    let mut last: Option<(f64, Run)> = None;
    // The samples are cleaned in the first run only; the later runs replay them.
    let mut tape = None;
    let estimate = estimate_take_off_mass(aircraft, masses, rule, &trajectory.model, |m| {
        let run = run_samples(
            aircraft,
            m,
            samples,
            trajectory,
            keep_points,
            Some(&mut tape),
        )?;
        on_run(&run)?;
        let trip_fuel_kg = run.summary.trip_fuel_kg;
        last = Some((m, run));
        Ok(trip_fuel_kg)
    })?;
    let source = match estimate.capped {
        None => MassSource::Estimate,
        Some(MassCap::MaxTakeOff) => MassSource::EstimateAtMtom,
        Some(MassCap::MaxLanding) => MassSource::EstimateAtLandingLimit,
    };
    let mass = estimate.take_off_mass_kg;
    // The estimate ends with a run from the mass it returns (checked, not assumed).
    let run = last
        .filter(|(m, _)| m.to_bits() == mass.to_bits())
        .map(|(_, run)| run);
    Ok((mass, source, run))
}

/// The outcome of the flight `number` on `rows` before its mass and fuel: `whole` (the
/// record's, with its modelled type) when the rows are the whole record, else computed.
fn same_or_blank(
    whole: &FlightResult,
    input: &FlightInput,
    rows: Range<usize>,
    number: u32,
) -> FlightResult {
    let mut r = if rows == (0..input.samples.len()) {
        whole.clone()
    } else {
        let mut r = blank_result(input, rows, number, whole.type_resolution);
        r.modelled_type = whole.modelled_type.clone();
        r
    };
    r.flight_number = number;
    r
}

/// Runs one record (the rows of one key) and returns one outcome per flight in it
/// (never panics on its data: every problem is a flight's status).
///
/// The trajectory processing splits a record at its ground stops and long gaps
/// (`FlightSummary`). With a fixed initial mass (a fraction of MTOM, a column) the
/// record runs once and each flight is one of its flights, as in `psmodel flight`.
/// With the estimate each flight has its own take-off mass: the record runs once to
/// find its flights and, when there are several, each flight's rows run on their own.
pub fn run_flight(
    data: &FleetData,
    options: &FleetOptions,
    input: &FlightInput,
    keep_points: bool,
) -> Vec<FlightResult> {
    let all = 0..input.samples.len();
    let resolution = data.types.resolve(data.database, &input.designator);
    let mut result = blank_result(input, all.clone(), 1, resolution.name());
    let aircraft = match resolution {
        Resolution::Modelled(a) | Resolution::Synonym { aircraft: a, .. } => a,
        Resolution::NotModelled { reason } => {
            result.status = FlightStatus::NotModelled(reason.to_string());
            return vec![result];
        }
        Resolution::Unknown => {
            result.status = FlightStatus::UnknownType;
            return vec![result];
        }
    };
    result.modelled_type = Some(aircraft.icao().to_string());
    let failed = |mut r: FlightResult, why: String| {
        r.status = FlightStatus::Failed(why);
        r
    };
    let trajectory = options.trajectory;
    let mtom = aircraft.mtom_kg;
    let fixed = match options.mass {
        MassRule::FractionOfMtom(f) => Some((f * mtom, MassSource::Fraction)),
        MassRule::PerFlight { fallback_fraction } => Some(match input.mass_kg {
            Some(m) => (m, MassSource::Column),
            None => (fallback_fraction * mtom, MassSource::Fraction),
        }),
        MassRule::Estimate(_) => None,
    };
    if let Some((mass, source)) = fixed {
        let mut run = match run_samples(
            aircraft,
            mass,
            &input.samples,
            trajectory,
            keep_points,
            None,
        ) {
            Ok(run) => run,
            Err(e) => return vec![failed(result, e.to_string())],
        };
        let split = run.flights.len() > 1;
        let mut outputs = std::mem::take(&mut run.outputs);
        return run
            .flights
            .iter()
            .enumerate()
            .map(|(k, rows)| {
                let flight = if split {
                    run.summary.flights[k].clone()
                } else {
                    as_one_flight(&run.summary)
                };
                let mut r = same_or_blank(&result, input, rows.clone(), flight.flight);
                r.initial_mass_kg = mass;
                r.mass_source = Some(source);
                r.emissions = options.emissions.of(flight.trip_fuel_kg);
                r.flight = Some(flight);
                if keep_points {
                    // The whole record's points are moved, not copied.
                    r.outputs = if *rows == (0..outputs.len()) {
                        std::mem::take(&mut outputs)
                    } else {
                        outputs[rows.clone()].to_vec()
                    };
                }
                r
            })
            .collect();
    }
    let MassRule::Estimate(rule) = options.mass else {
        unreachable!("the fixed rules returned above")
    };
    let Some(masses) = data.masses.get(aircraft.icao()) else {
        let why = format!(
            "no masses for {} in the mass table: --estimate-mass cannot be used",
            aircraft.icao()
        );
        return vec![failed(result, why)];
    };
    // The first run of the estimate finds the record's flights; when there are several,
    // it stops (the whole record's trip fuel is no flight's) and each flight is
    // estimated on its own rows.
    let mut flights: Vec<(Range<usize>, u32, FlightStart)> = Vec::new();
    let samples = &input.samples;
    let whole = estimated_mass(
        aircraft,
        masses,
        &rule,
        trajectory,
        samples,
        keep_points,
        |run| {
            if flights.is_empty() {
                flights = run
                    .flights
                    .iter()
                    .zip(&run.summary.flights)
                    .map(|(rows, f)| (rows.clone(), f.flight, f.start_reason))
                    .collect();
            }
            if flights.len() > 1 {
                // Not an error of the flight: the signal to estimate each flight alone.
                return Err(ModelError::InvalidInput {
                    field: "flights",
                    value: flights.len() as f64,
                    allowed: "1 (the record is split)",
                });
            }
            Ok(())
        },
    );
    if flights.len() <= 1 {
        flights = vec![(all, 1, FlightStart::RecordStart)];
    }
    let split = flights.len() > 1;
    let mut whole = Some(whole);
    flights
        .into_iter()
        .map(|(rows, number, start_reason)| {
            let samples = &input.samples[rows.clone()];
            let mut r = same_or_blank(&result, input, rows, number);
            let set = match whole.take() {
                Some(whole) if !split => whole,
                _ => estimated_mass(
                    aircraft,
                    masses,
                    &rule,
                    trajectory,
                    samples,
                    keep_points,
                    |_| Ok(()),
                ),
            };
            let (mass, source, last_run) = match set {
                Ok(x) => x,
                Err(e) => return failed(r, e.to_string()),
            };
            r.initial_mass_kg = mass;
            r.mass_source = Some(source);
            let run = match last_run {
                Some(run) => Ok(run),
                None => run_samples(aircraft, mass, samples, trajectory, keep_points, None),
            };
            match run {
                Ok(run) => {
                    let mut flight = as_one_flight(&run.summary);
                    flight.flight = number;
                    flight.start_reason = start_reason;
                    r.emissions = options.emissions.of(flight.trip_fuel_kg);
                    r.flight = Some(flight);
                    r.outputs = run.outputs;
                    // Run alone, the rows are its record's flight 1.
                    for o in &mut r.outputs {
                        o.flight = number;
                    }
                    r
                }
                Err(e) => failed(r, e.to_string()),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::run_trajectory;
    use crate::trajectory::synthetic::{sample_flight_csv, SAMPLE_INITIAL_MASS_KG};

    fn sample_samples() -> Vec<Sample> {
        let text = sample_flight_csv();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let map = crate::trajectory::ColumnMap::from_header(&refs).unwrap();
        reader
            .records()
            .map(|r| {
                let r = r.unwrap();
                map.parse_row(|i| r.get(i))
            })
            .collect()
    }

    /// The only outcome of a record of one flight.
    fn one(mut results: Vec<FlightResult>) -> FlightResult {
        assert_eq!(results.len(), 1, "{results:?}");
        results.remove(0)
    }

    fn data<'a>(db: &'a AircraftDatabase, t: &'a TypeTable, m: &'a MassTable) -> FleetData<'a> {
        FleetData {
            database: db,
            types: t,
            masses: m,
        }
    }

    #[test]
    fn a_fleet_flight_is_the_same_flight_as_psmodel_flight() {
        let (db, t, m) = (
            AircraftDatabase::embedded(),
            TypeTable::embedded(),
            MassTable::embedded(),
        );
        let samples = sample_samples();
        let a320 = db.get("A320").unwrap();
        let options = FleetOptions {
            trajectory: TrajectoryOptions::default(),
            mass: MassRule::FractionOfMtom(SAMPLE_INITIAL_MASS_KG / a320.mtom_kg),
            emissions: EmissionIndices::default(),
        };
        let input = FlightInput {
            designator: "a320".into(),
            samples: samples.clone(),
            ..FlightInput::default()
        };
        let r = one(run_flight(&data(db, &t, &m), &options, &input, true));
        let (outputs, summary) = run_trajectory(
            a320,
            SAMPLE_INITIAL_MASS_KG * (1.0 + 0.0),
            samples,
            TrajectoryOptions::default(),
        )
        .unwrap();
        let s = r.flight.as_ref().unwrap();
        // The mass is given as a fraction of MTOM: the same up to the rounding of f·MTOM.
        assert!((r.initial_mass_kg - SAMPLE_INITIAL_MASS_KG).abs() < 1e-8);
        assert!((s.trip_fuel_kg - summary.trip_fuel_kg).abs() < 1e-8 * summary.trip_fuel_kg);
        assert_eq!(r.outputs.len(), outputs.len());
        assert_eq!(r.status, FlightStatus::Computed);
        assert_eq!(r.emissions.co2_kg, 3.16 * s.trip_fuel_kg);
        assert!(r.distance_km.is_nan(), "no positions");
        assert_eq!(r.end_time_s - r.start_time_s, s.duration_s);
    }

    #[test]
    fn types_not_modelled_or_unknown_are_reported_not_computed() {
        let (db, t, m) = (
            AircraftDatabase::embedded(),
            TypeTable::embedded(),
            MassTable::embedded(),
        );
        let options = FleetOptions {
            trajectory: TrajectoryOptions::default(),
            mass: MassRule::FractionOfMtom(0.8),
            emissions: EmissionIndices::default(),
        };
        let mut input = FlightInput {
            designator: "AT76".into(),
            samples: sample_samples()[..100].to_vec(),
            ..FlightInput::default()
        };
        let r = one(run_flight(&data(db, &t, &m), &options, &input, false));
        assert_eq!(r.status.name(), "not_modelled");
        assert!(r.flight.is_none() && r.emissions.co2_kg == 0.0);
        input.designator = "QQQQ".into();
        let r = one(run_flight(&data(db, &t, &m), &options, &input, false));
        assert_eq!(
            (r.status.name(), r.type_resolution),
            ("unknown_type", "unknown_type")
        );
        // A synonym computes with its stand-in.
        input.designator = "A19N".into();
        let r = one(run_flight(&data(db, &t, &m), &options, &input, false));
        assert_eq!(r.modelled_type.as_deref(), Some("A20N"));
        assert_eq!(
            (r.status.name(), r.type_resolution),
            ("computed", "synonym")
        );
        // A per-flight mass outside the type's range fails that flight alone.
        let per_flight = FleetOptions {
            mass: MassRule::PerFlight {
                fallback_fraction: 0.8,
            },
            ..options
        };
        input.mass_kg = Some(1.0);
        let r = one(run_flight(&data(db, &t, &m), &per_flight, &input, false));
        assert_eq!(r.status.name(), "failed", "{r:?}");
    }

    #[test]
    fn the_estimated_mass_is_self_consistent_for_the_sample_flight() {
        let (db, t, m) = (
            AircraftDatabase::embedded(),
            TypeTable::embedded(),
            MassTable::embedded(),
        );
        let rule = MassEstimateRule::default();
        let options = FleetOptions {
            trajectory: TrajectoryOptions::default(),
            mass: MassRule::Estimate(rule),
            emissions: EmissionIndices::default(),
        };
        let input = FlightInput {
            designator: "A320".into(),
            samples: sample_samples(),
            ..FlightInput::default()
        };
        let r = one(run_flight(&data(db, &t, &m), &options, &input, false));
        let s = r.flight.as_ref().unwrap();
        let masses = m.get("A320").unwrap();
        let a320 = db.get("A320").unwrap();
        // m = OEM + 0.7 max payload + 1.05 trip + hold, with trip the flight's at m.
        let hold = m0_hold(a320, masses.oem_kg + 0.7 * masses.max_payload_kg());
        let expected = masses.oem_kg + 0.7 * masses.max_payload_kg() + 1.05 * s.trip_fuel_kg + hold;
        assert!(
            (r.initial_mass_kg - expected).abs() < 2.0,
            "{} vs {expected}",
            r.initial_mass_kg
        );
        assert_eq!(r.mass_source, Some(MassSource::Estimate));
        // An A320 on a 1 h 51 min trip: 60–75 t at take-off.
        assert!(
            (60_000.0..75_000.0).contains(&r.initial_mass_kg),
            "{}",
            r.initial_mass_kg
        );
    }

    /// The estimate against a take-off mass known by construction. No published case
    /// fits (the paper's flight-recorder flights give no masses; ADS-B records none), so
    /// the known mass is built from the method's definition by an independent path: the
    /// payload and reserve from the type's masses, the hold's Mach number from its CAS by
    /// the isentropic relations written out here (not `air_data`), and the fixed point
    /// m = OEM + LF (MZFM − OEM) + 1.05 trip(m) + hold found by bisection over runs of
    /// `run_trajectory` (not the estimate's iteration, nor `run_flight`).
    #[test]
    fn the_estimate_reproduces_a_take_off_mass_known_by_construction() {
        let (db, t, m) = (
            AircraftDatabase::embedded(),
            TypeTable::embedded(),
            MassTable::embedded(),
        );
        let a320 = db.get("A320").unwrap();
        // The sample flight (1 h 51 min), every 4th row to keep the ~20 runs short.
        let samples: Vec<Sample> = sample_samples().into_iter().step_by(4).collect();
        // data/aircraft_masses.csv: A320 OEM 41,295 kg, MZFM 61,200 kg.
        let zero_fuel_kg = 41_295.0 + 0.7 * (61_200.0 - 41_295.0);
        // Hold: FL 15 (1,500 ft = 457.2 m), 210 kt CAS; ISA sea level p0, a0.
        let (p0, a0) = (101_325.0, (1.4_f64 * 287.052_87 * 288.15).sqrt());
        let p = p0 * (1.0 - 0.0065 * 457.2 / 288.15_f64).powf(5.255_88);
        let cas = 210.0 * 1852.0 / 3600.0;
        let qc = p0 * ((1.0 + 0.2 * (cas / a0).powi(2)).powf(3.5) - 1.0);
        let mach = (5.0 * ((qc / p + 1.0).powf(2.0 / 7.0) - 1.0)).sqrt();
        assert!((mach - 0.3275).abs() < 0.002, "{mach}"); // 210 kt CAS at 1,500 ft
        let hold_kg = crate::performance::evaluate(
            a320,
            &crate::performance::FlightState::steady(zero_fuel_kg, mach, 15.0),
            &crate::performance::ModelOptions::default(),
        )
        .unwrap()
        .fuel_flow_kg_s
            * 1800.0;
        let trip = |mass: f64| {
            run_trajectory(a320, mass, samples.clone(), TrajectoryOptions::default())
                .unwrap()
                .1
                .trip_fuel_kg
        };
        let excess = |mass: f64| zero_fuel_kg + hold_kg + 1.05 * trip(mass) - mass;
        let (mut lo, mut hi) = (zero_fuel_kg, a320.mtom_kg);
        assert!(excess(lo) > 0.0 && excess(hi) < 0.0);
        while hi - lo > 0.05 {
            let mid = 0.5 * (lo + hi);
            if excess(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let known_kg = 0.5 * (lo + hi);
        let options = FleetOptions {
            trajectory: TrajectoryOptions::default(),
            mass: MassRule::Estimate(MassEstimateRule::default()),
            emissions: EmissionIndices::default(),
        };
        let input = FlightInput {
            designator: "A320".into(),
            samples,
            ..FlightInput::default()
        };
        let r = one(run_flight(&data(db, &t, &m), &options, &input, false));
        // The estimate stops when a step is below 0.5 kg; the iteration contracts by
        // q = 1.05 d(trip)/dm ≈ 0.1 here, so it is within 0.5/(1 − q) < 0.6 kg of the
        // fixed point; the bisection's bracket adds 0.05 kg.
        assert!(
            (r.initial_mass_kg - known_kg).abs() < 0.65,
            "{} vs {known_kg}",
            r.initial_mass_kg
        );
        assert_eq!(r.mass_source, Some(MassSource::Estimate));
        // Zero-fuel 55.2 t + about 4 t of trip and 1 t of reserve: about 60 t.
        assert!((58_000.0..63_000.0).contains(&known_kg), "{known_kg}");
    }

    fn m0_hold(a: &Aircraft, mass_kg: f64) -> f64 {
        let rule = MassEstimateRule::default();
        let p = crate::atmosphere::pressure_from_flight_level(15.0);
        let mach = crate::air_data::mach_from_cas(210.0 * crate::constants::KNOT_M_S, p);
        let r = crate::performance::evaluate(
            a,
            &crate::performance::FlightState::steady(mass_kg, mach, 15.0),
            &crate::performance::ModelOptions::default(),
        )
        .unwrap();
        r.fuel_flow_kg_s * rule.final_reserve_s
    }

    #[test]
    fn haversine_matches_the_library_formula() {
        // The same formula on the library's sine and arcsine (half differences in
        // degrees): steps from 1 m to 2,000 km, anywhere, across the antimeridian.
        let mut uniform = crate::test_rng::uniform(0x9e37_79b9_7f4a_7c15u64);
        for _ in 0..20_000 {
            let lat0 = 170.0 * uniform() - 85.0;
            let lon0 = 360.0 * uniform() - 180.0;
            let step_deg = 10f64.powf(-5.0 + 6.3 * uniform());
            let bearing = std::f64::consts::TAU * uniform();
            let lat1 = (lat0 + step_deg * bearing.cos()).clamp(-90.0, 90.0);
            let lon1 = lon0 + step_deg * bearing.sin();
            let lon1 = if lon1 > 180.0 { lon1 - 360.0 } else { lon1 };
            let cos = |d: f64| d.to_radians().cos();
            let ours = haversine_m((lat0, cos(lat0)), lon0, (lat1, cos(lat1)), lon1);
            let sin_half = |d: f64| (0.5 * d).to_radians().sin();
            let h = sin_half(lat1 - lat0).powi(2)
                + cos(lat0) * cos(lat1) * sin_half(lon1 - lon0).powi(2);
            let library = 2.0 * EARTH_MEAN_RADIUS_M * h.sqrt().min(1.0).asin();
            // A few units in the last place of each factor.
            assert!(
                (ours - library).abs() <= 1e-14 * library,
                "{lat0} {lon0} -> {lat1} {lon1}: {ours} vs {library}"
            );
        }
    }

    #[test]
    fn distance_along_the_track() {
        // One degree of latitude along a meridian: 111.195 km on the mean sphere.
        let d = track_distance_km(&[0.0, 600.0], &[50.0, 51.0], &[8.0, 8.0]);
        assert!((d - 111.195).abs() < 0.01, "{d}");
        // A position 1,000 km away after 1 s is dropped; NaN positions are skipped.
        let d = track_distance_km(
            &[0.0, 1.0, 600.0, 700.0],
            &[50.0, 59.0, 51.0, f64::NAN],
            &[8.0, 8.0, 8.0, 8.0],
        );
        assert!((d - 111.195).abs() < 0.01, "{d}");
    }

    /// The haversine sum of every step, as `track_distance_km` was written before it
    /// skipped repeated positions.
    fn every_step_km(times_s: &[f64], latitudes: &[f64], longitudes: &[f64]) -> f64 {
        let mut total = 0.0;
        let mut last: Option<(f64, f64, f64, f64)> = None;
        for ((&t, &lat), &lon) in times_s.iter().zip(latitudes).zip(longitudes) {
            if !(t.is_finite() && lat.is_finite() && lon.is_finite() && lat.abs() <= 90.0) {
                continue;
            }
            let cos_lat = sin_cos_deg(lat).1;
            if let Some((t0, lat0, lon0, cos_lat0)) = last {
                if t <= t0 {
                    continue;
                }
                let d = haversine_m((lat0, cos_lat0), lon0, (lat, cos_lat), lon);
                if d > MAX_GROUND_STEP_SPEED_M_S * (t - t0) {
                    continue;
                }
                total += d;
            }
            last = Some((t, lat, lon, cos_lat));
        }
        total / 1000.0
    }

    #[test]
    fn repeated_positions_add_nothing_and_the_same_bits() {
        // Random tracks where positions repeat (and -0 meets +0), with a jump, a NaN
        // and a time going back now and then.
        let mut draws = crate::math::tests::uniform(usize::MAX, 17);
        let mut next = || draws.next().unwrap();
        for _ in 0..200 {
            let (mut times, mut lats, mut lons) = (Vec::new(), Vec::new(), Vec::new());
            let (mut t, mut lat, mut lon) = (0.0, 50.0 * next() - 25.0, 0.0);
            for _ in 0..500 {
                let pick = next();
                t += if pick < 0.02 { -3.0 } else { 1.0 };
                if pick > 0.4 {
                    lat += 0.002 * (next() - 0.5);
                }
                if pick > 0.6 {
                    lon += 0.002 * (next() - 0.5);
                }
                let lon_written = if lon == 0.0 && pick < 0.5 { -0.0 } else { lon };
                let lat_written = match pick {
                    p if p > 0.995 => f64::NAN,
                    p if p > 0.99 => lat + 5.0,
                    _ => lat,
                };
                times.push(t);
                lats.push(lat_written);
                lons.push(lon_written);
            }
            let (got, want) = (
                track_distance_km(&times, &lats, &lons),
                every_step_km(&times, &lats, &lons),
            );
            assert_eq!(got.to_bits(), want.to_bits(), "{got} {want}");
            assert!(got > 0.0);
        }
    }
}

//! One flight of an inventory: its type resolved, its initial mass set, its trajectory
//! run through the same processing as `psmodel flight`, its emissions and distance.

use super::emissions::{EmissionIndices, Emissions};
use super::mass::{estimate_take_off_mass, MassCap, MassEstimateRule, MassTable};
use super::types::{Resolution, TypeTable};
use crate::aircraft::{Aircraft, AircraftDatabase};
use crate::error::ModelError;
use crate::trajectory::{FlightProcessor, PointOutput, Sample, Summary, TrajectoryOptions};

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

/// The outcome of one flight.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightResult {
    pub status: FlightStatus,
    /// How the designator was resolved (`modelled`, `synonym`, `not_modelled`,
    /// `unknown_type`).
    pub type_resolution: &'static str,
    /// The modelled type computed with.
    pub modelled_type: Option<String>,
    pub initial_mass_kg: f64,
    pub mass_source: Option<MassSource>,
    pub summary: Option<Summary>,
    pub emissions: Emissions,
    /// Along the track from the positions, km (NaN without positions).
    pub distance_km: f64,
    /// First and last valid times, s.
    pub start_time_s: f64,
    pub end_time_s: f64,
    pub points: usize,
    /// Every point's result, in input order (only when asked for).
    pub outputs: Vec<PointOutput>,
}

/// Runs the samples through a processor from `initial_mass_kg`.
fn run_samples(
    aircraft: &Aircraft,
    initial_mass_kg: f64,
    samples: &[Sample],
    options: TrajectoryOptions,
    outputs: Option<&mut Vec<PointOutput>>,
) -> Result<Summary, ModelError> {
    let mut p = FlightProcessor::new(aircraft, initial_mass_kg, options)?;
    let mut sink = outputs;
    let mut take = |p: &mut FlightProcessor<()>| {
        while let Some((o, ())) = p.next_output() {
            if let Some(v) = sink.as_deref_mut() {
                v.push(o);
            }
        }
    };
    for s in samples {
        p.push(*s, ());
        take(&mut p);
    }
    p.finish();
    take(&mut p);
    Ok(p.summary().clone())
}

/// Great-circle length of the track through the valid positions, km.
pub fn track_distance_km(times_s: &[f64], latitudes: &[f64], longitudes: &[f64]) -> f64 {
    let mut total = 0.0;
    let mut last: Option<(f64, f64, f64)> = None;
    for ((&t, &lat), &lon) in times_s.iter().zip(latitudes).zip(longitudes) {
        if !(t.is_finite() && lat.is_finite() && lon.is_finite() && lat.abs() <= 90.0) {
            continue;
        }
        if let Some((t0, lat0, lon0)) = last {
            if t <= t0 {
                continue;
            }
            let d = haversine_m(lat0, lon0, lat, lon);
            if d > MAX_GROUND_STEP_SPEED_M_S * (t - t0) {
                continue; // a jump no aircraft makes: a bad position
            }
            total += d;
        }
        last = Some((t, lat, lon));
    }
    total / 1000.0
}

fn haversine_m(lat0: f64, lon0: f64, lat1: f64, lon1: f64) -> f64 {
    let (p0, p1) = (lat0.to_radians(), lat1.to_radians());
    let dp = p1 - p0;
    let dl = (lon1 - lon0).to_radians();
    let h = (dp / 2.0).sin().powi(2) + p0.cos() * p1.cos() * (dl / 2.0).sin().powi(2);
    2.0 * EARTH_MEAN_RADIUS_M * h.sqrt().min(1.0).asin()
}

/// Runs one flight (never panics on its data: every problem is its status).
pub fn run_flight(
    data: &FleetData,
    options: &FleetOptions,
    input: &FlightInput,
    keep_points: bool,
) -> FlightResult {
    let times: Vec<f64> = input.samples.iter().map(|s| s.time_s).collect();
    let valid = || times.iter().copied().filter(|t| t.is_finite());
    let start_time_s = valid().fold(f64::INFINITY, f64::min);
    let end_time_s = valid().fold(f64::NEG_INFINITY, f64::max);
    let distance_km = if input.longitude_deg.len() == input.samples.len() {
        let lats: Vec<f64> = input
            .samples
            .iter()
            .map(|s| s.latitude_deg.unwrap_or(f64::NAN))
            .collect();
        track_distance_km(&times, &lats, &input.longitude_deg)
    } else {
        f64::NAN
    };
    let resolution = data.types.resolve(data.database, &input.designator);
    let mut result = FlightResult {
        status: FlightStatus::Computed,
        type_resolution: resolution.name(),
        modelled_type: None,
        initial_mass_kg: f64::NAN,
        mass_source: None,
        summary: None,
        emissions: Emissions::default(),
        distance_km,
        start_time_s,
        end_time_s,
        points: input.samples.len(),
        outputs: Vec::new(),
    };
    let aircraft = match resolution {
        Resolution::Modelled(a) | Resolution::Synonym { aircraft: a, .. } => a,
        Resolution::NotModelled { reason } => {
            result.status = FlightStatus::NotModelled(reason.to_string());
            return result;
        }
        Resolution::Unknown => {
            result.status = FlightStatus::UnknownType;
            return result;
        }
    };
    result.modelled_type = Some(aircraft.icao().to_string());
    let trajectory = options.trajectory;
    let mtom = aircraft.mtom_kg;
    let set = match options.mass {
        MassRule::FractionOfMtom(f) => Ok((f * mtom, MassSource::Fraction)),
        MassRule::PerFlight { fallback_fraction } => Ok(match input.mass_kg {
            Some(m) => (m, MassSource::Column),
            None => (fallback_fraction * mtom, MassSource::Fraction),
        }),
        MassRule::Estimate(rule) => match data.masses.get(aircraft.icao()) {
            None => Err(format!(
                "no masses for {} in the mass table: --estimate-mass cannot be used",
                aircraft.icao()
            )),
            Some(masses) => {
                estimate_take_off_mass(aircraft, masses, &rule, &trajectory.model, |m| {
                    run_samples(aircraft, m, &input.samples, trajectory, None)
                        .map(|s| s.trip_fuel_kg)
                })
                .map(|e| {
                    let source = match e.capped {
                        None => MassSource::Estimate,
                        Some(MassCap::MaxTakeOff) => MassSource::EstimateAtMtom,
                        Some(MassCap::MaxLanding) => MassSource::EstimateAtLandingLimit,
                    };
                    (e.take_off_mass_kg, source)
                })
                .map_err(|e| e.to_string())
            }
        },
    };
    let (mass, source) = match set {
        Ok(x) => x,
        Err(why) => {
            result.status = FlightStatus::Failed(why);
            return result;
        }
    };
    result.initial_mass_kg = mass;
    result.mass_source = Some(source);
    let mut outputs = Vec::new();
    let sink = keep_points.then_some(&mut outputs);
    match run_samples(aircraft, mass, &input.samples, trajectory, sink) {
        Ok(summary) => {
            result.emissions = options.emissions.of(summary.trip_fuel_kg);
            result.summary = Some(summary);
            result.outputs = outputs;
        }
        Err(e) => result.status = FlightStatus::Failed(e.to_string()),
    }
    result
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
        let r = run_flight(&data(db, &t, &m), &options, &input, true);
        let (outputs, summary) = run_trajectory(
            a320,
            SAMPLE_INITIAL_MASS_KG * (1.0 + 0.0),
            samples,
            TrajectoryOptions::default(),
        )
        .unwrap();
        let s = r.summary.as_ref().unwrap();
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
        let r = run_flight(&data(db, &t, &m), &options, &input, false);
        assert_eq!(r.status.name(), "not_modelled");
        assert!(r.summary.is_none() && r.emissions.co2_kg == 0.0);
        input.designator = "QQQQ".into();
        let r = run_flight(&data(db, &t, &m), &options, &input, false);
        assert_eq!(
            (r.status.name(), r.type_resolution),
            ("unknown_type", "unknown_type")
        );
        // A synonym computes with its stand-in.
        input.designator = "A19N".into();
        let r = run_flight(&data(db, &t, &m), &options, &input, false);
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
        let r = run_flight(&data(db, &t, &m), &per_flight, &input, false);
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
        let r = run_flight(&data(db, &t, &m), &options, &input, false);
        let s = r.summary.as_ref().unwrap();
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
}

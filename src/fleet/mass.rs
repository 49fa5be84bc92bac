//! The take-off mass of a flight whose mass is not recorded: from its own trip.
//!
//! Take-off mass = operating empty mass + payload + reserve fuel + trip fuel, where the
//! payload is a load factor times the maximum payload (maximum zero-fuel mass − operating
//! empty mass), the trip fuel is what the model computes for the flight at that take-off
//! mass, and the reserve is a contingency share of the trip fuel plus a final reserve of
//! 30 minutes of holding. The trip fuel depends on the take-off mass (about in
//! proportion, Section 9 of the paper), so the equation is solved by iteration: a
//! fixed-point step, then secant steps (the trip fuel is close to linear in the mass,
//! so the third run usually confirms the mass found from the first two). The
//! result is capped at the maximum take-off mass (the model's, Eq. 49) and at the
//! maximum landing mass plus the trip fuel (an airline offloads payload first).
//!
//! The data (operating empty, maximum zero-fuel and maximum landing masses of the 67
//! types) are in `data/aircraft_masses.csv`; the method and its defaults in
//! `docs/fleet.md`.

use crate::air_data::mach_from_cas;
use crate::aircraft::{Aircraft, AircraftDatabase};
use crate::atmosphere::pressure_from_flight_level;
use crate::constants::KNOT_M_S;
use crate::error::ModelError;
use crate::performance::{evaluate, FlightState, ModelOptions};

/// The embedded mass table.
pub const EMBEDDED_MASSES_CSV: &str = include_str!("../../data/aircraft_masses.csv");

/// Masses of one type, kg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TypeMasses {
    /// Operating empty mass (typical in service).
    pub oem_kg: f64,
    /// Maximum zero-fuel mass.
    pub mzfm_kg: f64,
    /// Maximum landing mass.
    pub mlm_kg: f64,
}

impl TypeMasses {
    /// Maximum (structural) payload: maximum zero-fuel mass − operating empty mass.
    pub fn max_payload_kg(&self) -> f64 {
        self.mzfm_kg - self.oem_kg
    }
}

/// The masses of the modelled types, by ICAO code.
#[derive(Debug, Clone, PartialEq)]
pub struct MassTable {
    rows: Vec<(String, TypeMasses)>,
}

impl MassTable {
    /// The embedded table (parsed anew: it is small, and nothing is kept in a static).
    pub fn embedded() -> MassTable {
        MassTable::from_csv_str(EMBEDDED_MASSES_CSV).expect("the embedded mass table is valid")
    }

    /// Reads a table with the header `icao,oem_kg,mzfm_kg,mlm_kg`; every row must have
    /// 0 < OEM < MZFM ≤ MLM.
    pub fn from_csv_str(text: &str) -> Result<MassTable, ModelError> {
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let bad = |row: usize, reason: &str| ModelError::Database {
            row,
            column: String::new(),
            value: String::new(),
            reason: format!("aircraft masses: {reason}"),
        };
        let header = reader.headers().map_err(|e| bad(0, &e.to_string()))?;
        if header.iter().collect::<Vec<_>>() != ["icao", "oem_kg", "mzfm_kg", "mlm_kg"] {
            return Err(bad(0, "the header must be icao,oem_kg,mzfm_kg,mlm_kg"));
        }
        let mut rows: Vec<(String, TypeMasses)> = Vec::new();
        for (k, record) in reader.records().enumerate() {
            let row = k + 1;
            let record = record.map_err(|e| bad(row, &e.to_string()))?;
            let num = |i: usize| record[i].parse::<f64>().ok().filter(|x| x.is_finite());
            let (Some(oem_kg), Some(mzfm_kg), Some(mlm_kg)) = (num(1), num(2), num(3)) else {
                return Err(bad(row, "masses must be numbers"));
            };
            if !(oem_kg > 0.0 && oem_kg < mzfm_kg && mzfm_kg <= mlm_kg) {
                return Err(bad(row, "expected 0 < oem_kg < mzfm_kg <= mlm_kg"));
            }
            rows.push((
                record[0].to_ascii_uppercase(),
                TypeMasses {
                    oem_kg,
                    mzfm_kg,
                    mlm_kg,
                },
            ));
        }
        Ok(MassTable { rows })
    }

    /// The masses of `code` (a modelled type), if listed.
    pub fn get(&self, code: &str) -> Option<&TypeMasses> {
        self.rows
            .iter()
            .find(|(c, _)| c.eq_ignore_ascii_case(code))
            .map(|(_, m)| m)
    }

    /// Types of `db` without masses (empty for the embedded pair).
    pub fn missing_from(&self, db: &AircraftDatabase) -> Vec<String> {
        db.iter()
            .filter(|a| self.get(a.icao()).is_none())
            .map(|a| a.icao().to_string())
            .collect()
    }
}

/// The rule of the estimate (defaults in `Default`, documented in docs/fleet.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassEstimateRule {
    /// Payload as a fraction of the maximum payload (default 0.7: passengers, bags and
    /// cargo of an average flight are about 70 % of the structural limit by mass).
    pub load_factor: f64,
    /// Contingency fuel as a fraction of the trip fuel (default 0.05, as ICAO Annex 6
    /// allows for most operators).
    pub contingency_fraction: f64,
    /// Final reserve: holding time, s (default 1800: 30 minutes, ICAO Annex 6).
    pub final_reserve_s: f64,
    /// Holding flight level and calibrated airspeed of the final reserve (default FL 15,
    /// 210 kt: 1,500 ft above an airfield near sea level, in the clean configuration).
    pub holding_flight_level: f64,
    pub holding_cas_kt: f64,
}

impl Default for MassEstimateRule {
    fn default() -> Self {
        MassEstimateRule {
            load_factor: 0.7,
            contingency_fraction: 0.05,
            final_reserve_s: 1800.0,
            holding_flight_level: 15.0,
            holding_cas_kt: 210.0,
        }
    }
}

impl MassEstimateRule {
    /// Checks the values; the error names the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        let check = |field: &'static str, v: f64, lo: f64, hi: f64, allowed: &'static str| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(ModelError::InvalidInput {
                    field,
                    value: v,
                    allowed,
                })
            }
        };
        check("load_factor", self.load_factor, 0.0, 1.0, "0 to 1")?;
        check(
            "contingency_fraction",
            self.contingency_fraction,
            0.0,
            0.5,
            "0 to 0.5",
        )?;
        check(
            "final_reserve_s",
            self.final_reserve_s,
            0.0,
            7200.0,
            "0 to 7200 s",
        )?;
        check(
            "holding_flight_level",
            self.holding_flight_level,
            0.0,
            250.0,
            "0 to 250",
        )?;
        check(
            "holding_cas_kt",
            self.holding_cas_kt,
            150.0,
            300.0,
            "150 to 300 kt",
        )?;
        Ok(())
    }
}

/// Why an estimate was capped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassCap {
    /// At the maximum take-off mass (Eq. 49).
    MaxTakeOff,
    /// At the maximum landing mass plus the trip fuel.
    MaxLanding,
}

/// An estimated take-off mass and its parts, kg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassEstimate {
    pub take_off_mass_kg: f64,
    pub operating_empty_mass_kg: f64,
    pub payload_kg: f64,
    pub reserve_fuel_kg: f64,
    /// The trip fuel at `take_off_mass_kg`.
    pub trip_fuel_kg: f64,
    /// Runs of the flight it took.
    pub iterations: u32,
    pub capped: Option<MassCap>,
}

/// Stop when the take-off mass changes by less than this, kg (far below what any input
/// of the estimate is known to).
const CONVERGED_KG: f64 = 0.5;
/// Most runs of the flight (with the secant step 3 runs are typical).
const MAX_RUNS: u32 = 12;

/// The fuel flow of the final-reserve hold at a mass, kg/s.
fn holding_fuel_flow_kg_s(
    aircraft: &Aircraft,
    rule: &MassEstimateRule,
    mass_kg: f64,
    options: &ModelOptions,
) -> Result<f64, ModelError> {
    let p = pressure_from_flight_level(rule.holding_flight_level);
    let mach = mach_from_cas(rule.holding_cas_kt * KNOT_M_S, p);
    let state = FlightState::steady(mass_kg, mach, rule.holding_flight_level);
    Ok(evaluate(aircraft, &state, options)?.fuel_flow_kg_s)
}

/// Solves take-off mass = OEM + payload + reserve(trip) + trip(take-off mass), where
/// `trip_fuel_kg(m)` runs the flight from take-off mass `m` and returns its trip fuel.
/// An error from `trip_fuel_kg` ends the estimate with that error.
pub fn estimate_take_off_mass(
    aircraft: &Aircraft,
    masses: &TypeMasses,
    rule: &MassEstimateRule,
    options: &ModelOptions,
    mut trip_fuel_kg: impl FnMut(f64) -> Result<f64, ModelError>,
) -> Result<MassEstimate, ModelError> {
    rule.validate()?;
    let payload = rule.load_factor * masses.max_payload_kg();
    let zero_fuel = masses.oem_kg + payload;
    // The final reserve is burnt at the end of the flight: at about the zero-fuel mass.
    let final_reserve =
        holding_fuel_flow_kg_s(aircraft, rule, zero_fuel, options)? * rule.final_reserve_s;
    let mtom = aircraft.mtom_kg;
    let target = |trip: f64| -> (f64, Option<MassCap>) {
        let m = zero_fuel + final_reserve + (1.0 + rule.contingency_fraction) * trip;
        let landing_cap = masses.mlm_kg + trip;
        if m <= mtom.min(landing_cap) {
            (m, None)
        } else if mtom <= landing_cap {
            (mtom, Some(MassCap::MaxTakeOff))
        } else {
            (landing_cap, Some(MassCap::MaxLanding))
        }
    };
    // Start from a trip fuel of 5 % of MTOM (a medium-haul flight).
    let (mut mass, _) = target(0.05 * mtom);
    let mut iterations = 0;
    // The previous run's mass and residual (target − mass), for the secant step.
    let mut previous: Option<(f64, f64)> = None;
    loop {
        let trip = trip_fuel_kg(mass)?;
        iterations += 1;
        let (next, capped) = target(trip);
        let residual = next - mass;
        if residual.abs() < CONVERGED_KG || iterations >= MAX_RUNS {
            let reserve = final_reserve + rule.contingency_fraction * trip;
            return Ok(MassEstimate {
                take_off_mass_kg: mass,
                operating_empty_mass_kg: masses.oem_kg,
                payload_kg: payload,
                reserve_fuel_kg: reserve,
                trip_fuel_kg: trip,
                iterations,
                capped,
            });
        }
        let step = previous
            .and_then(|(m0, r0)| secant_root(m0, r0, mass, residual))
            .filter(|m| (zero_fuel..=mtom).contains(m));
        previous = Some((mass, residual));
        mass = step.unwrap_or(next);
    }
}

/// The root of the line through (m0, r0) and (m1, r1), if the line is not flat.
///
/// The trip fuel is close to linear in the take-off mass, so after two runs the secant
/// of the residual lands within a fraction of a kilogram of the fixed point, and the
/// third run only confirms it (plain fixed-point iteration contracts by the trip fuel's
/// share of the mass per run, which takes a run more on most flights). Near a cap the
/// residual has a kink; a secant step that leaves [zero-fuel mass, MTOM] falls back to
/// the fixed-point step.
fn secant_root(m0: f64, r0: f64, m1: f64, r1: f64) -> Option<f64> {
    let slope = (r1 - r0) / (m1 - m0);
    let root = m1 - r1 / slope;
    (slope.is_finite() && slope != 0.0 && root.is_finite()).then_some(root)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_table_covers_the_database() {
        let db = AircraftDatabase::embedded();
        let t = MassTable::embedded();
        assert!(t.missing_from(db).is_empty(), "{:?}", t.missing_from(db));
        // Every type's maximum landing mass is below its MTOM (Eq. 49) and its OEM is a
        // plausible share of it (jet transports: 45–65 %).
        for a in db.iter() {
            let m = t.get(a.icao()).unwrap();
            assert!(
                m.mlm_kg < 1.02 * a.mtom_kg,
                "{} {m:?} {}",
                a.icao(),
                a.mtom_kg
            );
            let share = m.oem_kg / a.mtom_kg;
            assert!((0.4..0.7).contains(&share), "{} {share}", a.icao());
        }
        let a320 = t.get("a320").unwrap();
        assert!((a320.max_payload_kg() - (a320.mzfm_kg - a320.oem_kg)).abs() < 1e-9);
    }

    #[test]
    fn the_estimate_is_self_consistent() {
        // A stand-in for the flight: trip fuel in proportion to the take-off mass (as in
        // cruise, Eq. 2), 6 % of it.
        let db = AircraftDatabase::embedded();
        let a = db.get("A320").unwrap();
        let masses = *MassTable::embedded().get("A320").unwrap();
        let rule = MassEstimateRule::default();
        let options = ModelOptions::default();
        let e = estimate_take_off_mass(a, &masses, &rule, &options, |m| Ok(0.06 * m)).unwrap();
        let hold = holding_fuel_flow_kg_s(a, &rule, masses.oem_kg + e.payload_kg, &options)
            .unwrap()
            * 1800.0;
        // The fixed point: m = OEM + payload + 1.05 trip(m) + hold, trip(m) = 0.06 m.
        let exact = (masses.oem_kg + 0.7 * masses.max_payload_kg() + hold) / (1.0 - 1.05 * 0.06);
        assert!((e.take_off_mass_kg - exact).abs() < 1.0, "{e:?} vs {exact}");
        assert!((e.trip_fuel_kg - 0.06 * e.take_off_mass_kg).abs() < 1e-6);
        // A linear trip fuel: the secant through the first two runs is the fixed point,
        // and the third run confirms it.
        assert!(e.capped.is_none() && e.iterations == 3, "{e:?}");
        // A 30-minute hold of an A320 at 1,500 ft burns about a tonne (the final reserve
        // airlines plan for the type is 1.0–1.2 t at typical landing masses; here at
        // the zero-fuel mass, ~57 t).
        assert!((850.0..1300.0).contains(&hold), "{hold}");
    }

    #[test]
    fn the_estimate_is_capped_at_mtom_and_at_the_landing_mass() {
        let db = AircraftDatabase::embedded();
        let a = db.get("A320").unwrap();
        let masses = *MassTable::embedded().get("A320").unwrap();
        let options = ModelOptions::default();
        let full = MassEstimateRule {
            load_factor: 1.0,
            ..MassEstimateRule::default()
        };
        // A long flight: 25 % of the mass as trip fuel hits MTOM.
        let e = estimate_take_off_mass(a, &masses, &full, &options, |m| Ok(0.25 * m)).unwrap();
        assert_eq!(e.capped, Some(MassCap::MaxTakeOff));
        assert!((e.take_off_mass_kg - a.mtom_kg).abs() < 1e-9);
        // A hop with full payload of a type whose landing mass is close to its
        // zero-fuel mass: the landing mass limits the take-off mass.
        let tight = TypeMasses {
            mlm_kg: masses.mzfm_kg + 200.0,
            ..masses
        };
        let e = estimate_take_off_mass(a, &tight, &full, &options, |_| Ok(300.0)).unwrap();
        assert_eq!(e.capped, Some(MassCap::MaxLanding), "{e:?}");
        assert!((e.take_off_mass_kg - (tight.mlm_kg + 300.0)).abs() < 1e-9);
        // A failing flight fails the estimate; a bad rule is named.
        let err = estimate_take_off_mass(a, &masses, &full, &options, |_| {
            Err(ModelError::InvalidInput {
                field: "test",
                value: 0.0,
                allowed: "never",
            })
        });
        assert!(err.is_err());
        let bad = MassEstimateRule {
            load_factor: 1.5,
            ..full
        };
        let e = estimate_take_off_mass(a, &masses, &bad, &options, |m| Ok(0.05 * m));
        assert!(matches!(
            e,
            Err(ModelError::InvalidInput {
                field: "load_factor",
                ..
            })
        ));
    }

    #[test]
    fn bad_mass_tables_are_refused() {
        assert!(MassTable::from_csv_str("icao,oem_kg,mzfm_kg,mlm_kg\nX,50,40,60\n").is_err());
        assert!(MassTable::from_csv_str("icao,oem,mzfm,mlm\n").is_err());
        assert!(MassTable::from_csv_str("icao,oem_kg,mzfm_kg,mlm_kg\nX,a,40,60\n").is_err());
    }
}

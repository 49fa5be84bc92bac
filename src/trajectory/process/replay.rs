//! The cleaned stream of a record, kept to integrate it again from another initial
//! mass without cleaning it again (the fleet's mass estimate runs a flight 3–4 times).
//!
//! Everything before the integration stage (time bookkeeping, the garbage and spike
//! tests, the rates) depends on the aircraft, the options and the samples, never on the
//! mass: the points it hands to the integration are the same for every initial mass.
//! A `Cleaned` record holds them in order, each with the number of rows pushed before it
//! was handed on, so a replay gives the integration the same calls in the same order:
//! the same results to the bit as pushing the samples again (tested).

use super::{FlightProcessor, TrajectoryOptions};
use crate::aircraft::Aircraft;
use crate::error::ModelError;
use crate::trajectory::integrate::Derived;

/// The points a `FlightProcessor` handed to its integration, in order (see the module
/// documentation). Made by `FlightProcessor::record_cleaned` and `take_cleaned`.
pub struct Cleaned {
    /// Each point with the rows pushed when it was handed on (its tag is the caller's:
    /// the k-th point handed on is the k-th row pushed).
    points: Vec<(u64, Derived<()>)>,
    /// Rows pushed in all.
    rows: u64,
    options: TrajectoryOptions,
    /// The aircraft's ICAO code, checked at the replay.
    aircraft: String,
}

impl Cleaned {
    /// Rows of the record.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    pub(super) fn record<T>(&mut self, rows: u64, d: &Derived<T>) {
        self.points.push((rows, d.with_tag(())));
    }
}

impl<'a, T> FlightProcessor<'a, T> {
    /// Keeps the points handed to the integration from now on (call before the first
    /// `push`), for `take_cleaned`.
    pub fn record_cleaned(&mut self) {
        self.tape = Some(Cleaned {
            points: Vec::new(),
            rows: 0,
            options: self.options,
            aircraft: self.aircraft.icao().to_string(),
        });
    }

    /// The points recorded since `record_cleaned`, after `finish`.
    pub fn take_cleaned(&mut self) -> Option<Cleaned> {
        let mut tape = self.tape.take()?;
        tape.rows = self.window.end();
        Some(tape)
    }

    /// A processor that integrates `cleaned` from `initial_mass_kg`: as if the samples
    /// of the record were pushed again into `FlightProcessor::new(aircraft,
    /// initial_mass_kg, options)`, with the tags `tags` (one per row, in order). `take`
    /// is called after each point (as after each `push`) to take the results; call
    /// `finish` after, as after the last `push`.
    pub fn replay(
        aircraft: &'a Aircraft,
        initial_mass_kg: f64,
        cleaned: &Cleaned,
        tags: impl IntoIterator<Item = T>,
        mut take: impl FnMut(&mut Self),
    ) -> Result<Self, ModelError> {
        if cleaned.aircraft != aircraft.icao() {
            return Err(ModelError::InvalidInput {
                field: "aircraft",
                value: f64::NAN,
                allowed: "the aircraft the cleaned record was made with",
            });
        }
        let mut p = FlightProcessor::new(aircraft, initial_mass_kg, cleaned.options)?;
        let mut tags = tags.into_iter();
        let mut counted = 0u64;
        for (rows, d) in &cleaned.points {
            while counted < *rows {
                p.integrator.count_row();
                counted += 1;
            }
            let Some(tag) = tags.next() else { break };
            p.integrator.route(d.with_tag(tag));
            take(&mut p);
        }
        while counted < cleaned.rows {
            p.integrator.count_row();
            counted += 1;
        }
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::trajectory::synthetic::sample_flight_samples;
    use crate::trajectory::PointOutput;

    /// Every output (with its tag) and the summary, as Debug text: every number to
    /// the bit, NaN included.
    fn drained(p: &mut FlightProcessor<usize>, out: &mut Vec<(PointOutput, usize)>) {
        while let Some(o) = p.next_output() {
            out.push(o);
        }
    }

    #[test]
    fn a_replay_is_the_run_from_the_samples_to_the_bit() {
        let db = AircraftDatabase::embedded();
        let a320 = db.get("A320").unwrap();
        let mut rows = sample_flight_samples();
        // Bad rows and a gap, so that the cleaning has something to do.
        rows[300].flight_level = f64::NAN;
        rows[301].time_s = rows[299].time_s;
        rows.drain(1000..1400);
        let options = TrajectoryOptions {
            lto: true,
            ..TrajectoryOptions::default()
        };
        let mut first = FlightProcessor::new(a320, 70_000.0, options).unwrap();
        first.record_cleaned();
        for (i, s) in rows.iter().enumerate() {
            first.push(*s, i);
        }
        first.finish();
        let cleaned = first.take_cleaned().unwrap();
        assert_eq!(cleaned.rows(), rows.len() as u64);
        for mass in [55_000.0, 70_000.0, 77_000.0] {
            let (mut direct, mut replayed) = (Vec::new(), Vec::new());
            let mut p = FlightProcessor::new(a320, mass, options).unwrap();
            for (i, s) in rows.iter().enumerate() {
                p.push(*s, i);
                drained(&mut p, &mut direct);
            }
            p.finish();
            drained(&mut p, &mut direct);
            let mut r =
                FlightProcessor::replay(a320, mass, &cleaned, 0.., |r| drained(r, &mut replayed))
                    .unwrap();
            r.finish();
            drained(&mut r, &mut replayed);
            assert_eq!(direct.len(), rows.len());
            assert_eq!(format!("{direct:?}"), format!("{replayed:?}"), "{mass}");
            assert_eq!(format!("{:?}", p.summary()), format!("{:?}", r.summary()));
        }
        // The mass is checked as by `new`; another aircraft is refused.
        assert!(FlightProcessor::<usize>::replay(a320, 1.0, &cleaned, 0.., |_| ()).is_err());
        let b738 = db.get("B738").unwrap();
        assert!(FlightProcessor::<usize>::replay(b738, 70e3, &cleaned, 0.., |_| ()).is_err());
    }
}

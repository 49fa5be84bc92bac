//! Many flights at once: rows of many aircraft told apart by a flight id (interleaved
//! or grouped), put into records, and the records run on a pool of threads with the
//! results in a fixed order (the same for any number of threads).
//!
//! The C ABI's `psm_fleet_run` and the Python `psmodel.fleet` run through here; the CLI
//! assembles its records itself (`assemble`: bounded memory for files of any size).

use super::flight::{run_flight, FleetData, FleetOptions, FlightInput, FlightResult};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The rows of each flight id, in the order of the ids' first rows; within a record,
/// in input order. (One ahash look-up per row: the ids come from the caller's data, so
/// the hasher is keyed at random, as the assembler's.)
pub fn records_by_id(ids: &[u64]) -> Vec<Vec<usize>> {
    let mut index: HashMap<u64, usize, ahash::RandomState> = HashMap::default();
    let mut records: Vec<Vec<usize>> = Vec::new();
    for (row, id) in ids.iter().enumerate() {
        let k = *index.entry(*id).or_insert_with(|| {
            records.push(Vec::new());
            records.len() - 1
        });
        records[k].push(row);
    }
    records
}

/// Runs every record (`run_flight`) on `threads` threads (0: one per core) and returns
/// each record's outcomes, in the order of `records`. Thread-safe; the results do not
/// depend on the number of threads (each record is computed by one thread alone).
pub fn run_records(
    data: &FleetData,
    options: &FleetOptions,
    records: &[FlightInput],
    threads: usize,
    keep_points: bool,
) -> Vec<Vec<FlightResult>> {
    let threads = match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
    .clamp(1, records.len().max(1));
    if threads == 1 {
        return records
            .iter()
            .map(|r| run_flight(data, options, r, keep_points))
            .collect();
    }
    let next = AtomicUsize::new(0);
    let mut done: Vec<(usize, Vec<FlightResult>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(record) = records.get(k) else {
                            return mine;
                        };
                        mine.push((k, run_flight(data, options, record, keep_points)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| match w.join() {
                Ok(results) => results,
                // A panic in a worker is a bug: carry it to the caller (the C ABI's
                // panic boundary turns it into a status).
                Err(panic) => std::panic::resume_unwind(panic),
            })
            .collect()
    });
    done.sort_by_key(|(k, _)| *k);
    done.into_iter().map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::fleet::{EmissionIndices, MassRule, MassTable, TypeTable};
    use crate::trajectory::synthetic::sample_flight_csv;
    use crate::trajectory::{ColumnMap, Sample, TrajectoryOptions};

    #[test]
    fn rows_are_grouped_by_id_in_the_order_of_first_appearance() {
        let records = records_by_id(&[7, 3, 7, 7, 9, 3]);
        assert_eq!(records, vec![vec![0, 2, 3], vec![1, 5], vec![4]]);
        assert!(records_by_id(&[]).is_empty());
    }

    #[test]
    fn any_thread_count_gives_the_same_results_in_the_same_order() {
        let text = sample_flight_csv();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let map = ColumnMap::from_header(&refs).unwrap();
        let samples: Vec<Sample> = reader
            .records()
            .step_by(20)
            .map(|r| {
                let r = r.unwrap();
                map.parse_row(|i| r.get(i))
            })
            .collect();
        let records: Vec<FlightInput> = ["A320", "AT76", "A19N", "B738", "QQQQ"]
            .iter()
            .map(|t| FlightInput {
                designator: t.to_string(),
                samples: samples.clone(),
                ..FlightInput::default()
            })
            .collect();
        let (db, types, masses) = (
            AircraftDatabase::embedded(),
            TypeTable::embedded(),
            MassTable::embedded(),
        );
        let data = FleetData {
            database: db,
            types: &types,
            masses: &masses,
        };
        let options = FleetOptions {
            trajectory: TrajectoryOptions::default(),
            mass: MassRule::FractionOfMtom(0.8),
            emissions: EmissionIndices::default(),
        };
        let one = run_records(&data, &options, &records, 1, false);
        let three = run_records(&data, &options, &records, 3, false);
        // Debug text compares every number to the bit (and NaN, unlike `==`).
        assert_eq!(format!("{one:?}"), format!("{three:?}"));
        let status: Vec<&str> = one.iter().map(|r| r[0].status.name()).collect();
        assert_eq!(
            status,
            [
                "computed",
                "not_modelled",
                "computed",
                "computed",
                "unknown_type"
            ]
        );
        // The same as one flight run alone.
        let alone = run_flight(&data, &options, &records[3], false);
        assert_eq!(format!("{:?}", one[3]), format!("{alone:?}"));
    }
}

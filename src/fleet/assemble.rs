//! Rows of many aircraft, interleaved in time or grouped by flight, put together into
//! flights with bounded memory.
//!
//! Each row belongs to the flight of its key (a flight id, or icao24 + callsign). A
//! flight is finished, and handed on, when
//! - its aircraft has been silent for `silence_s` of record time: the latest time read
//!   (from any flight) has moved on by that much since the flight's last row arrived;
//! - a row of its key arrives more than `silence_s` after its last row (the same
//!   aircraft and callsign on a later flight: a new flight starts);
//! - more than `max_rows_behind` rows of other flights have arrived since its last row
//!   (files grouped by flight whose times go back, where record time says nothing);
//! - or the input ends.
//!
//! Memory is the rows of the flights in progress. Flights come out in a deterministic
//! order: as they finish, those finishing together in the order their first rows came.

use std::collections::HashMap;

/// Default silence that ends a flight, s of record time (an hour: longer than the
/// coverage holes of most regional receiver networks; a longer hole splits the flight).
pub const DEFAULT_SILENCE_S: f64 = 3600.0;
/// Default number of rows of other flights after which a quiet flight is finished.
pub const DEFAULT_MAX_ROWS_BEHIND: u64 = 2_000_000;

/// A flight put together: its key, its rows as the caller gathered them (`F`, e.g. a
/// vector of samples), and its place in the input (the index of its first row).
#[derive(Debug, Clone, PartialEq)]
pub struct AssembledFlight<F> {
    pub key: String,
    pub first_row: u64,
    pub rows: F,
}

#[derive(Debug)]
struct Open<F> {
    key: String,
    first_row: u64,
    /// Latest time of its rows, s (−∞ until a row with a time).
    last_time_s: f64,
    /// Record time when its last row arrived, s.
    last_seen_at_s: f64,
    /// Rows read (of any flight) when its last row arrived.
    last_seen_row: u64,
    rows: F,
}

/// Puts interleaved rows together into flights (see the module documentation).
///
/// The flights in progress are kept in slots, found by key through one hash look-up per
/// row (ahash: keys come from the input file, so the hasher is keyed at random against
/// crafted collisions); a slot is reused once its flight is finished.
#[derive(Debug)]
pub struct FlightAssembler<F> {
    silence_s: f64,
    max_rows_behind: u64,
    slot_of: HashMap<Box<str>, usize, ahash::RandomState>,
    slots: Vec<Option<Open<F>>>,
    free: Vec<usize>,
    /// Latest time read, s.
    record_time_s: f64,
    /// Record time of the next scan for silent flights, s.
    next_scan_s: f64,
    /// Row count of the next scan for flights left behind.
    next_row_scan: u64,
    rows: u64,
}

impl<F: Default> FlightAssembler<F> {
    /// `silence_s` > 0 and `max_rows_behind` ≥ 1 (checked by the caller's options).
    pub fn new(silence_s: f64, max_rows_behind: u64) -> Self {
        FlightAssembler {
            silence_s,
            max_rows_behind: max_rows_behind.max(1),
            slot_of: HashMap::default(),
            slots: Vec::new(),
            free: Vec::new(),
            record_time_s: f64::NEG_INFINITY,
            next_scan_s: f64::NEG_INFINITY,
            next_row_scan: max_rows_behind.max(1),
            rows: 0,
        }
    }

    /// Flights in progress.
    pub fn open_flights(&self) -> usize {
        self.slot_of.len()
    }

    /// Adds a row of flight `key` at `time_s` (NaN: not known; the row stays with its
    /// flight): `add` puts the row into its flight's `F` (a new flight starts from
    /// `F::default()`). Flights that this row finishes are appended to `finished`.
    pub fn push(
        &mut self,
        key: &str,
        time_s: f64,
        add: impl FnOnce(&mut F),
        finished: &mut Vec<AssembledFlight<F>>,
    ) {
        let index = self.rows;
        self.rows += 1;
        if time_s > self.record_time_s {
            self.record_time_s = time_s;
        }
        let record_time = self.record_time_s;
        let fresh = |key: String| Open {
            key,
            first_row: index,
            last_time_s: f64::NEG_INFINITY,
            last_seen_at_s: record_time,
            last_seen_row: index,
            rows: F::default(),
        };
        let slot = match self.slot_of.get(key) {
            Some(&slot) => {
                let open = &mut self.slots[slot];
                // The same key long after its last row: a new flight in the same slot.
                if open
                    .as_ref()
                    .is_some_and(|o| time_s - o.last_time_s > self.silence_s)
                {
                    if let Some(o) = open.take() {
                        finished.push(close(o));
                    }
                }
                if open.is_none() {
                    *open = Some(fresh(key.to_string()));
                }
                slot
            }
            None => {
                let open = Some(fresh(key.to_string()));
                let slot = match self.free.pop() {
                    Some(slot) => {
                        self.slots[slot] = open;
                        slot
                    }
                    None => {
                        self.slots.push(open);
                        self.slots.len() - 1
                    }
                };
                self.slot_of.insert(key.into(), slot);
                slot
            }
        };
        if let Some(flight) = self.slots[slot].as_mut() {
            if time_s > flight.last_time_s {
                flight.last_time_s = time_s;
            }
            flight.last_seen_at_s = record_time;
            flight.last_seen_row = index;
            add(&mut flight.rows);
        }
        // Scans for finished flights, often enough to bound memory, rarely enough to
        // cost nothing per row: every eighth of the silence in record time, and every
        // eighth of the row limit.
        let by_time = record_time >= self.next_scan_s;
        let by_rows = self.rows >= self.next_row_scan;
        if by_time || by_rows {
            self.next_scan_s = record_time + self.silence_s / 8.0;
            self.next_row_scan = self.rows + (self.max_rows_behind / 8).max(1);
            self.scan(finished);
        }
    }

    /// Finishes the flights that are silent or left behind.
    fn scan(&mut self, finished: &mut Vec<AssembledFlight<F>>) {
        let (now, rows) = (self.record_time_s, self.rows);
        let (silence, behind) = (self.silence_s, self.max_rows_behind);
        let mut done: Vec<(u64, usize)> = self
            .slots
            .iter()
            .enumerate()
            .filter_map(|(slot, o)| o.as_ref().map(|o| (slot, o)))
            .filter(|(_, o)| {
                now - o.last_seen_at_s > silence || rows - 1 - o.last_seen_row > behind
            })
            .map(|(slot, o)| (o.first_row, slot))
            .collect();
        done.sort_unstable();
        for (_, slot) in done {
            if let Some(o) = self.slots[slot].take() {
                self.slot_of.remove(o.key.as_str());
                self.free.push(slot);
                finished.push(close(o));
            }
        }
    }

    /// Finishes every flight still in progress, in the order of their first rows.
    pub fn finish(self) -> Vec<AssembledFlight<F>> {
        let mut all: Vec<AssembledFlight<F>> =
            self.slots.into_iter().flatten().map(close).collect();
        all.sort_unstable_by_key(|f| f.first_row);
        all
    }
}

fn close<F>(o: Open<F>) -> AssembledFlight<F> {
    AssembledFlight {
        key: o.key,
        first_row: o.first_row,
        rows: o.rows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs rows (key, time) through an assembler; returns the flights as (key, times).
    fn assemble(rows: &[(&str, f64)], silence: f64, behind: u64) -> Vec<(String, Vec<f64>)> {
        let mut a = FlightAssembler::new(silence, behind);
        let mut out = Vec::new();
        let mut max_open = 0;
        for &(k, t) in rows {
            a.push(k, t, |v: &mut Vec<f64>| v.push(t), &mut out);
            max_open = max_open.max(a.open_flights());
        }
        out.extend(a.finish());
        out.into_iter().map(|f| (f.key, f.rows)).collect()
    }

    #[test]
    fn interleaved_rows_become_flights_in_a_fixed_order() {
        let rows = [
            ("A", 0.0),
            ("B", 1.0),
            ("A", 2.0),
            ("C", 2.5),
            ("B", 3.0),
            ("A", 4.0),
        ];
        let f = assemble(&rows, 100.0, 1000);
        assert_eq!(
            f,
            vec![
                ("A".into(), vec![0.0, 2.0, 4.0]),
                ("B".into(), vec![1.0, 3.0]),
                ("C".into(), vec![2.5]),
            ]
        );
    }

    #[test]
    fn silence_finishes_a_flight_and_bounds_memory() {
        // 50 aircraft, each flying 200 s, one after another, two at a time overlapping;
        // with 60 s of silence, at most a few flights are open at once.
        let mut rows = Vec::new();
        let keys: Vec<String> = (0..50).map(|k| format!("K{k}")).collect();
        for (k, key) in keys.iter().enumerate() {
            for s in 0..200 {
                rows.push((key.as_str(), 100.0 * k as f64 + s as f64));
            }
        }
        rows.sort_by(|a, b| a.1.total_cmp(&b.1));
        let mut a = FlightAssembler::new(60.0, 1_000_000);
        let mut out = Vec::new();
        let mut max_open = 0;
        for &(k, t) in &rows {
            a.push(k, t, |v: &mut Vec<f64>| v.push(t), &mut out);
            max_open = max_open.max(a.open_flights());
        }
        out.extend(a.finish());
        assert_eq!(out.len(), 50);
        assert!(max_open <= 4, "{max_open}");
        assert!(out.iter().all(|f| f.rows.len() == 200));
        // In the order they finished: the same as they started here.
        let order: Vec<&str> = out.iter().map(|f| f.key.as_str()).collect();
        assert_eq!(order, keys.iter().map(String::as_str).collect::<Vec<_>>());
    }

    #[test]
    fn the_same_key_after_a_long_silence_is_a_new_flight() {
        let f = assemble(
            &[("A", 0.0), ("A", 10.0), ("A", 5000.0), ("A", 5010.0)],
            3600.0,
            10,
        );
        assert_eq!(
            f,
            vec![
                ("A".into(), vec![0.0, 10.0]),
                ("A".into(), vec![5000.0, 5010.0])
            ]
        );
    }

    #[test]
    fn grouped_files_whose_times_go_back_finish_by_row_count() {
        // Flight A from 1000 s, then flight B from 0 s: record time says nothing, the
        // row limit finishes A once 5 rows of B have come.
        let mut rows = vec![];
        for s in 0..10 {
            rows.push(("A", 1000.0 + s as f64));
        }
        for s in 0..20 {
            rows.push(("B", s as f64));
        }
        let mut a = FlightAssembler::new(3600.0, 5);
        let mut out = Vec::new();
        let mut finished_at = None;
        for (n, &(k, t)) in rows.iter().enumerate() {
            a.push(k, t, |v: &mut Vec<f64>| v.push(t), &mut out);
            if finished_at.is_none() && !out.is_empty() {
                finished_at = Some(n);
            }
        }
        out.extend(a.finish());
        assert_eq!(out.len(), 2);
        assert_eq!((out[0].key.as_str(), out[0].rows.len()), ("A", 10));
        assert!(
            finished_at.is_some_and(|n| n <= 10 + 5 + 2),
            "{finished_at:?}"
        );
        // Rows without a time stay with their flight.
        let f = assemble(&[("A", 0.0), ("A", f64::NAN), ("A", 2.0)], 10.0, 100);
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].1.len(), 3);
    }
}

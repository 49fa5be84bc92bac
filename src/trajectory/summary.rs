//! The summary of a record and of each flight in it: trip fuel, fuel and time by
//! phase, cruise averages, and what was bridged, filtered or put on the ground.
//!
//! Phases, reasons and ground reasons are counted in arrays indexed by their enums
//! (`Totals`, `FlightSummary::phase_totals`); the maps by name are filled once, when
//! the summary is written out.

use super::phases::Phase;
use super::status::{BadData, GroundReason};
use serde::Serialize;
use std::collections::BTreeMap;

/// Why a flight starts where it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FlightStart {
    /// The first row of the record.
    #[default]
    RecordStart,
    /// The departure after a ground stop (on the ground longer than
    /// `GROUND_STOP_S`, or a gap that starts on or near the ground).
    GroundStop,
    /// After an interval no flight can have (`MAX_FLIGHT_INTERVAL_S`).
    LongInterval,
}

/// One flight of a record: from its first row to the departure of the next (a record
/// split at its ground stops), at the initial mass the user gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightSummary {
    /// 1, 2, …
    pub flight: u32,
    pub start_reason: FlightStart,
    /// Time of the first and last integrated point, s (the record's time base; Unix
    /// seconds for ISO 8601 timestamps).
    pub start_time_s: f64,
    pub end_time_s: f64,
    pub duration_s: f64,
    pub initial_mass_kg: f64,
    pub final_mass_kg: f64,
    /// Initial minus final mass, kg; the flight's phase fuels add up to it.
    pub trip_fuel_kg: f64,
    /// Input rows of the flight.
    pub points: u64,
    pub points_bridged: u64,
    pub points_filtered: u64,
    pub points_computed: u64,
    pub points_lto: u64,
    pub points_ground: u64,
    pub lto_added_fuel_kg: f64,
    pub lto_added_time_s: f64,
    /// By phase name (ground, take_off, climb, cruise, descent, approach).
    pub phases: BTreeMap<String, PhaseTotals>,
    #[serde(skip)]
    pub phase_totals: [PhaseTotals; 7],
}

/// Per-flight counts, added up as rows come out.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct FlightCounts {
    pub points: u64,
    pub bridged: u64,
    pub filtered: u64,
    pub computed: u64,
    pub lto: u64,
    pub ground: u64,
}

/// Fuel and time of one phase.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PhaseTotals {
    pub fuel_kg: f64,
    pub time_s: f64,
    /// Points labelled with this phase that entered the integration.
    pub points: u64,
}

/// Everything `psmodel flight` prints at the end (and writes with `--summary-json`).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Summary {
    pub aircraft: String,
    pub initial_mass_kg: f64,
    pub final_mass_kg: f64,
    /// Initial minus final mass, kg (every kilogram is attributed to a phase).
    pub trip_fuel_kg: f64,
    /// Time from the first to the last point with a valid time, s.
    pub duration_s: f64,
    /// Input rows.
    pub points: u64,
    /// Points with bad data, bridged.
    pub points_bridged: u64,
    /// Points outside the relaxed envelope excluded with `filter_envelope`, bridged.
    pub points_filtered: u64,
    /// Points computed with the clean-configuration model and integrated.
    pub points_computed: u64,
    /// Points whose fuel flow came from Section 8 (`lto`, and the take-off roll).
    pub points_lto: u64,
    pub points_ground: u64,
    /// Points that violate at least one limit of the relaxed envelope.
    pub points_outside_envelope: u64,
    /// Bridged points by reason.
    pub bridged_by_reason: BTreeMap<String, u64>,
    /// Ground points whose airspeed alone would not say so, by reason
    /// (`on_ground_flag`, `ground_no_altitude`, `stale_speed`).
    pub ground_by_reason: BTreeMap<String, u64>,
    /// Longest interval the integration had to span (gaps and bridged runs), s.
    pub longest_interval_s: f64,
    /// Integration intervals longer than `LONG_INTERVAL_S` (status `long_interval`).
    pub long_intervals: u64,
    /// Points where the mass was held at the floor (status `mass_floor`).
    pub points_at_mass_floor: u64,
    /// Integrated (or filtered) points with too few neighbours for the spike test
    /// (status `spike_unchecked`).
    pub points_spike_unchecked: u64,
    /// By phase name (ground, take_off, climb, cruise, descent, approach).
    pub phases: BTreeMap<String, PhaseTotals>,
    /// Time-weighted means over the computed cruise points (NaN without cruise).
    pub cruise_mean_overall_efficiency_in_service: f64,
    pub cruise_mean_lift_to_drag: f64,
    pub cruise_mean_fuel_flow_kg_s: f64,
    /// Section 8 fuel and time added for parts of the LTO cycle missing from the record
    /// (`lto` only), included in `trip_fuel_kg` and the phase totals.
    pub lto_added_fuel_kg: f64,
    pub lto_added_time_s: f64,
    /// Plain-language warnings (e.g. most points bridged: check the units).
    pub warnings: Vec<String>,
    /// The phases, bridged reasons and ground reasons indexed by their enums
    /// (`Phase::index`, `BadData as usize`, `GroundReason as usize`): the maps above
    /// are these, written out by name.
    #[serde(skip)]
    pub phase_totals: [PhaseTotals; 7],
    #[serde(skip)]
    pub bridged_counts: [u64; BadData::ALL.len()],
    #[serde(skip)]
    pub ground_counts: [u64; GroundReason::ALL.len()],
    /// The flights of the record, in order (one for a record without a ground stop).
    /// The fields above are totals over them: `trip_fuel_kg`, `duration_s`, the phases
    /// and the counts are sums, `final_mass_kg` is the last flight's.
    pub flights: Vec<FlightSummary>,
}

/// Running sums behind the summary.
#[derive(Debug, Clone, Default)]
pub(crate) struct Totals {
    pub phases: [PhaseTotals; 7],
    pub cruise_weight_s: f64,
    pub cruise_eta_s: f64,
    pub cruise_ld_s: f64,
    pub cruise_ff_s: f64,
    pub first_time_s: Option<f64>,
    pub last_time_s: Option<f64>,
}

impl Totals {
    pub fn add(&mut self, phase: Phase, fuel_kg: f64, time_s: f64) {
        let p = &mut self.phases[phase.index()];
        p.fuel_kg += fuel_kg;
        p.time_s += time_s;
    }

    pub fn add_cruise(&mut self, weight_s: f64, eta: f64, lift_to_drag: f64, fuel_flow_kg_s: f64) {
        self.cruise_weight_s += weight_s;
        self.cruise_eta_s += weight_s * eta;
        self.cruise_ld_s += weight_s * lift_to_drag;
        self.cruise_ff_s += weight_s * fuel_flow_kg_s;
    }

    pub fn phase_map(&self) -> BTreeMap<String, PhaseTotals> {
        phase_map(&self.phases)
    }

    /// Adds another flight's sums (phases and cruise sums) into these.
    pub fn merge(&mut self, other: &Totals) {
        for (a, b) in self.phases.iter_mut().zip(other.phases.iter()) {
            a.fuel_kg += b.fuel_kg;
            a.time_s += b.time_s;
            a.points += b.points;
        }
        self.cruise_weight_s += other.cruise_weight_s;
        self.cruise_eta_s += other.cruise_eta_s;
        self.cruise_ld_s += other.cruise_ld_s;
        self.cruise_ff_s += other.cruise_ff_s;
    }

    pub fn cruise_means(&self) -> (f64, f64, f64) {
        if self.cruise_weight_s > 0.0 {
            let w = self.cruise_weight_s;
            (
                self.cruise_eta_s / w,
                self.cruise_ld_s / w,
                self.cruise_ff_s / w,
            )
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        }
    }
}

/// The phases by name, for writing out.
pub fn phase_map(phases: &[PhaseTotals; 7]) -> BTreeMap<String, PhaseTotals> {
    Phase::ALL
        .iter()
        .filter(|p| **p != Phase::Unknown)
        .map(|p| (p.name().to_string(), phases[p.index()]))
        .collect()
}

/// Counts by reason, for writing out (reasons with no point left out).
pub fn reason_map(bridged: &[u64; BadData::ALL.len()]) -> BTreeMap<String, u64> {
    BadData::ALL
        .iter()
        .zip(bridged.iter())
        .filter(|(_, n)| **n > 0)
        .map(|(b, n)| (b.name().to_string(), *n))
        .collect()
}

/// Ground reasons by name, for writing out.
pub fn ground_map(ground: &[u64; GroundReason::ALL.len()]) -> BTreeMap<String, u64> {
    GroundReason::ALL
        .iter()
        .zip(ground.iter())
        .filter(|(_, n)| **n > 0)
        .map(|(g, n)| (g.name().to_string(), *n))
        .collect()
}

/// A duration as h:mm:ss; beyond 10,000 h in seconds with an exponent, like the
/// messages' numbers (`psmodel::error::MessageValue`).
pub fn hours_minutes_seconds(x: f64) -> String {
    if !(x.is_finite() && x.abs() < 3.6e7) {
        return format!("{} s", crate::error::MessageValue(x));
    }
    let sign = if x < 0.0 { "-" } else { "" };
    let x = x.abs();
    format!(
        "{sign}{:>2}:{:02}:{:02}",
        (x / 3600.0) as u64,
        ((x % 3600.0) / 60.0) as u64,
        (x % 60.0) as u64
    )
}

impl Summary {
    /// The summary as an aligned text table.
    pub fn to_table(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(s, "Flight summary ({})", self.aircraft);
        let h = hours_minutes_seconds;
        let _ = writeln!(s, "  initial mass        {:>10.0} kg", self.initial_mass_kg);
        let _ = writeln!(s, "  final mass          {:>10.0} kg", self.final_mass_kg);
        let _ = writeln!(s, "  trip fuel           {:>10.0} kg", self.trip_fuel_kg);
        let _ = writeln!(
            s,
            "  duration            {:>10}   ({} s)",
            h(self.duration_s),
            crate::error::MessageValue(self.duration_s.round())
        );
        if self.lto_added_time_s > 0.0 {
            let _ = writeln!(
                s,
                "  LTO added (Sec. 8)  {:>10.0} kg over {:.0} s not in the record",
                self.lto_added_fuel_kg, self.lto_added_time_s
            );
        }
        let _ = writeln!(
            s,
            "  phase          fuel kg     time    points  mean fuel flow kg/h"
        );
        for (name, p) in Phase::ALL
            .iter()
            .filter_map(|ph| self.phases.get(ph.name()).map(|p| (ph.name(), p)))
        {
            if p.time_s == 0.0 && p.points == 0 {
                continue;
            }
            let rate = if p.time_s > 0.0 {
                p.fuel_kg / p.time_s * 3600.0
            } else {
                0.0
            };
            let _ = writeln!(
                s,
                "  {:<12} {:>9.0} {:>10} {:>8}  {:>10.0}",
                name,
                p.fuel_kg,
                h(p.time_s),
                p.points,
                rate
            );
        }
        if self.cruise_mean_lift_to_drag.is_finite() {
            let _ = writeln!(
                s,
                "  cruise means: L/D {:.2}, overall efficiency {:.3}, fuel flow {:.0} kg/h",
                self.cruise_mean_lift_to_drag,
                self.cruise_mean_overall_efficiency_in_service,
                self.cruise_mean_fuel_flow_kg_s * 3600.0
            );
        }
        let _ = writeln!(
            s,
            "  points: {} in total, {} computed, {} LTO, {} ground, {} bridged, {} filtered ({} outside the envelope, {} spike_unchecked)",
            self.points,
            self.points_computed,
            self.points_lto,
            self.points_ground,
            self.points_bridged,
            self.points_filtered,
            self.points_outside_envelope,
            self.points_spike_unchecked
        );
        if !self.bridged_by_reason.is_empty() {
            let list: Vec<String> = self
                .bridged_by_reason
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect();
            let _ = writeln!(s, "  bridged: {}", list.join(", "));
        }
        if !self.ground_by_reason.is_empty() {
            let list: Vec<String> = self
                .ground_by_reason
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect();
            let _ = writeln!(s, "  on the ground by: {}", list.join(", "));
        }
        let _ = writeln!(
            s,
            "  longest interval integrated: {} s",
            crate::error::MessageValue(self.longest_interval_s.round())
        );
        if self.flights.len() > 1 {
            let _ = writeln!(
                s,
                "  flight  start (s)        duration    trip fuel kg  initial kg  final kg  points  bridged"
            );
            for f in &self.flights {
                let _ = writeln!(
                    s,
                    "  {:>6}  {:<15}  {:>10}  {:>12.0}  {:>10.0}  {:>8.0}  {:>6}  {:>7}",
                    f.flight,
                    crate::error::MessageValue(f.start_time_s).to_string(),
                    h(f.duration_s),
                    f.trip_fuel_kg,
                    f.initial_mass_kg,
                    f.final_mass_kg,
                    f.points,
                    f.points_bridged
                );
            }
        }
        for w in &self.warnings {
            let _ = writeln!(s, "  warning: {w}");
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 11, item 5: a record spanning 1e300 s printed
    /// `duration 18446744073709551615:36:00`.
    #[test]
    fn huge_durations_print_with_an_exponent() {
        assert_eq!(hours_minutes_seconds(6689.0), " 1:51:29");
        assert_eq!(hours_minutes_seconds(1e300), "1e300 s");
        assert_eq!(hours_minutes_seconds(f64::INFINITY), "inf s");
        let s = Summary {
            duration_s: 1e300,
            ..Summary::default()
        };
        let table = s.to_table();
        assert!(table.contains("1e300 s   (1e300 s)"), "{table}");
        assert!(!table.contains("18446744073709551615"));
    }
}

//! A synthetic but realistic A320 flight of about two hours, with its exact ("true")
//! kinematics and a 1 Hz recording of it with recorder-like noise and quantisation.
//!
//! It is the project's embedded sample (`data/sample_flight.csv`, written by
//! `cargo run --example make_sample_flight`) and the ground truth for choosing the
//! smoothing window (`cargo run --release --example smoothing_study`).
//!
//! The flight: taxi out, take-off roll, initial climb at 160 kt, 248 kt to FL100,
//! acceleration to 290 kt, climb at 290 kt/M0.78 to FL350, cruise, a step climb to
//! FL370, descent at M0.78/280 kt, 248 kt below FL100, a 3° approach at 137 kt, roll-out
//! and taxi in. Speeds follow a first-order autopilot law with acceleration limits;
//! vertical speed follows a schedule with a 4-s lag and exponential level capture. The
//! temperature (ISA +8 K at the surface to ISA +2 K at altitude, slowly varying) and the
//! wind (westerly, 4 m/s at the surface to 40 m/s at cruise) are smooth fields.
//!
//! The recording: pressure altitude quantised to 25 ft (Mode S) with 6-ft turbulence and
//! 5-ft white noise; Mach to 0.001 from a true airspeed with 0.5 m/s turbulence (5-s
//! correlation); CAS and ground speed to 1 kt; track and heading to 0.1°; static air
//! temperature ±0.2 K to 0.25 K; wind ±0.8 m/s and ±3°. Four defects typical of real
//! records: a duplicated row, a 30-s dropout, a 1,200-ft altitude spike and an empty
//! Mach cell.

use crate::air_data::{cas_from_mach_m_s, mach_from_cas};
use crate::atmosphere::{isa_temperature_k, pressure_from_flight_level, speed_of_sound_m_s};
use crate::constants::KNOT_M_S;
use crate::kinematics::{ground_vector, rate_of_climb_from_flight_level_rate, tailwind_m_s};
use std::fmt::Write;

/// Start of the sample flight: 2024-05-14T06:00:00Z, Unix seconds.
pub const START_UNIX_S: i64 = 1_715_666_400;
/// Departure and arrival field pressure altitudes, ft.
pub const DEPARTURE_ELEVATION_FT: f64 = 364.0;
pub const ARRIVAL_ELEVATION_FT: f64 = 500.0;
/// Take-off mass the sample is meant for, kg (65 t at the start of cruise at FL350).
pub const SAMPLE_INITIAL_MASS_KG: f64 = 68_000.0;

/// The exact state at one second.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthPoint {
    pub time_s: f64,
    pub flight_level: f64,
    pub mach: f64,
    pub true_airspeed_m_s: f64,
    pub calibrated_airspeed_m_s: f64,
    /// Geometric rate of climb (Eq. 15 with constant g), m/s.
    pub rate_of_climb_m_s: f64,
    pub true_airspeed_rate_m_s2: f64,
    pub air_temperature_k: f64,
    pub wind_speed_m_s: f64,
    pub wind_from_deg: f64,
    pub heading_deg: f64,
    pub track_deg: f64,
    pub groundspeed_m_s: f64,
    pub tailwind_m_s: f64,
    /// Rate of change of the wind vector along the heading (Eq. 13's dV_w/dt), m/s².
    pub tailwind_rate_m_s2: f64,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub on_ground: bool,
}

/// SplitMix64 with Box–Muller: deterministic on every platform, no dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

fn isa_deviation_k(h_ft: f64, t_s: f64) -> f64 {
    8.0 - 6.0 * (h_ft / 36_000.0).min(1.0) + 1.5 * (std::f64::consts::TAU * t_s / 5400.0).sin()
}

fn wind(h_ft: f64, t_s: f64) -> (f64, f64) {
    let x = (h_ft / 34_000.0).clamp(0.0, 1.0);
    let speed = 4.0 + 36.0 * x.powf(1.3) + 3.0 * (t_s / 1700.0).sin();
    let from = 270.0 - 20.0 * x + 10.0 * (t_s / 3000.0).sin();
    (speed.max(0.0), from)
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Stage {
    TaxiOut,
    Roll,
    Climb,
    Cruise1,
    Step,
    Cruise2,
    Descent,
    Approach,
    Rollout,
    TaxiIn,
    Done,
}

/// Internal state of the simulation (0.1-s steps).
struct Sim {
    t: f64,
    h_ft: f64,
    vs_fpm: f64,
    /// Calibrated airspeed in flight, ground speed on the ground, kt.
    speed_kt: f64,
    track_deg: f64,
    lat: f64,
    lon: f64,
    stage: Stage,
    stage_start: f64,
}

const DT: f64 = 0.1;
const CLIMB_END_T_OFFSET: f64 = 25.0 * 60.0;
const CRUISE1_S: f64 = 28.0 * 60.0;
const CRUISE2_S: f64 = 27.0 * 60.0;

fn cas_for_mach_kt(mach: f64, h_ft: f64) -> f64 {
    cas_from_mach_m_s(mach, pressure_from_flight_level(h_ft / 100.0)) / KNOT_M_S
}

fn approach(x: f64, target: f64, rate: f64, dt: f64) -> f64 {
    let d = target - x;
    x + d.clamp(-rate * dt, rate * dt)
}

impl Sim {
    fn airborne(&self) -> bool {
        !matches!(
            self.stage,
            Stage::TaxiOut | Stage::Roll | Stage::Rollout | Stage::TaxiIn | Stage::Done
        ) || (self.stage == Stage::Roll && self.h_ft > DEPARTURE_ELEVATION_FT + 0.01)
    }

    /// Target (vertical speed fpm, speed kt, speed rate kt/s, track deg) of this stage.
    fn step(&mut self) {
        let h = self.h_ft;
        let agl_dep = h - DEPARTURE_ELEVATION_FT;
        let agl_arr = h - ARRIVAL_ELEVATION_FT;
        let in_stage = self.t - self.stage_start;
        let capture = |target_ft: f64, max_fpm: f64| -> f64 {
            ((target_ft - h) * 6.0).clamp(-max_fpm, max_fpm)
        };
        let mut next = self.stage;
        let (vs_cmd, speed_target, speed_rate, track_target): (f64, f64, f64, f64);
        match self.stage {
            Stage::TaxiOut => {
                vs_cmd = 0.0;
                let moving = !(150.0..190.0).contains(&in_stage) && in_stage < 330.0;
                speed_target = if moving { 14.0 } else { 0.0 };
                speed_rate = 1.0;
                track_target = if in_stage < 200.0 { 160.0 } else { 250.0 };
                if in_stage >= 360.0 {
                    next = Stage::Roll;
                    self.track_deg = 250.0;
                }
            }
            Stage::Roll => {
                // Ground roll at ~4.3 kt/s to 145 kt CAS, rotate, lift-off.
                let rotated = self.speed_kt >= 145.0;
                vs_cmd = if rotated { 2500.0 } else { 0.0 };
                speed_target = 160.0;
                speed_rate = if rotated { 1.0 } else { 4.3 };
                track_target = 250.0;
                if agl_dep > 35.0 {
                    next = Stage::Climb;
                }
            }
            Stage::Climb => {
                let mach_cas = cas_for_mach_kt(0.78, h);
                let schedule: f64 = if agl_dep < 1500.0 {
                    160.0
                } else if agl_dep < 3000.0 {
                    210.0
                } else if h < 10_000.0 {
                    // Pilots hold a couple of knots below the 250-kt limit.
                    248.0
                } else {
                    290.0
                };
                speed_target = schedule.min(mach_cas);
                let accelerating = speed_target - self.speed_kt > 5.0;
                let vs_sched = if h < 10_000.0 {
                    2500.0
                } else if h < 20_000.0 {
                    2200.0
                } else if h < 30_000.0 {
                    1600.0
                } else {
                    900.0
                };
                let vs = if accelerating && agl_dep > 1500.0 {
                    1000.0
                } else {
                    vs_sched
                };
                vs_cmd = capture(35_000.0, vs);
                speed_rate = if agl_dep < 1500.0 { 1.0 } else { 0.7 };
                track_target = if agl_dep < 3000.0 { 250.0 } else { 110.0 };
                if (h - 35_000.0).abs() < 5.0 && in_stage > 60.0 {
                    next = Stage::Cruise1;
                }
                let _ = CLIMB_END_T_OFFSET;
            }
            Stage::Cruise1 | Stage::Cruise2 => {
                let level = if self.stage == Stage::Cruise1 {
                    35_000.0
                } else {
                    37_000.0
                };
                vs_cmd = capture(level, 1000.0);
                speed_target = cas_for_mach_kt(0.78, h);
                speed_rate = 0.5;
                track_target = if self.stage == Stage::Cruise1 {
                    110.0
                } else {
                    95.0
                };
                let limit = if self.stage == Stage::Cruise1 {
                    CRUISE1_S
                } else {
                    CRUISE2_S
                };
                if in_stage >= limit {
                    next = if self.stage == Stage::Cruise1 {
                        Stage::Step
                    } else {
                        Stage::Descent
                    };
                }
            }
            Stage::Step => {
                vs_cmd = capture(37_000.0, 1000.0);
                speed_target = cas_for_mach_kt(0.78, h);
                speed_rate = 0.5;
                track_target = 110.0;
                if (h - 37_000.0).abs() < 5.0 && in_stage > 30.0 {
                    next = Stage::Cruise2;
                }
            }
            Stage::Descent => {
                let mach_cas = cas_for_mach_kt(0.78, h);
                let schedule: f64 = if h > 12_000.0 {
                    280.0
                } else if agl_arr > 4000.0 {
                    248.0
                } else {
                    210.0
                };
                speed_target = schedule.min(mach_cas);
                let decelerating = self.speed_kt - speed_target > 5.0;
                let vs = if h > 10_000.0 { 2300.0 } else { 1800.0 };
                let vs = if decelerating && h < 12_500.0 {
                    500.0
                } else {
                    vs
                };
                vs_cmd = capture(ARRIVAL_ELEVATION_FT + 3000.0, vs);
                speed_rate = 0.7;
                track_target = 95.0;
                if agl_arr < 3010.0 && !decelerating {
                    next = Stage::Approach;
                }
            }
            Stage::Approach => {
                // 3° glide path: −101 ft per NM, i.e. −1.69 ft/min per knot of ground speed.
                let gs_kt = self.speed_kt;
                vs_cmd = if agl_arr > 40.0 { -5.3 * gs_kt } else { -150.0 };
                speed_target = if agl_arr > 1000.0 {
                    180.0 - 43.0 * (3000.0 - agl_arr).max(0.0) / 2000.0
                } else {
                    137.0
                };
                speed_rate = 0.8;
                track_target = 95.0;
                if agl_arr <= 0.0 {
                    next = Stage::Rollout;
                    self.h_ft = ARRIVAL_ELEVATION_FT;
                    self.vs_fpm = 0.0;
                }
            }
            Stage::Rollout => {
                vs_cmd = 0.0;
                speed_target = 15.0;
                speed_rate = 4.0;
                track_target = 95.0;
                if self.speed_kt <= 16.0 {
                    next = Stage::TaxiIn;
                }
            }
            Stage::TaxiIn => {
                vs_cmd = 0.0;
                let moving = !(120.0..150.0).contains(&in_stage) && in_stage < 280.0;
                speed_target = if moving { 14.0 } else { 0.0 };
                speed_rate = 1.0;
                track_target = if in_stage < 100.0 { 95.0 } else { 10.0 };
                if in_stage >= 300.0 {
                    next = Stage::Done;
                }
            }
            Stage::Done => return,
        }
        // Vertical speed: 4-s lag; on the ground it is zero.
        if self.airborne() || vs_cmd > 0.0 {
            self.vs_fpm += (vs_cmd - self.vs_fpm) * (DT / 4.0);
            self.h_ft += self.vs_fpm / 60.0 * DT;
        }
        // Speed: first-order (10-s) approach to the target, with a rate limit.
        let wanted_rate = ((speed_target - self.speed_kt) / 10.0).clamp(-speed_rate, speed_rate);
        self.speed_kt = if matches!(self.stage, Stage::Roll | Stage::Rollout) {
            approach(self.speed_kt, speed_target, speed_rate, DT)
        } else {
            (self.speed_kt + wanted_rate * DT).max(0.0)
        };
        // Track: rate-one turn (3°/s) the short way round; taxi turns at 10°/s.
        let turn = if self.airborne() { 3.0 } else { 10.0 };
        let d = (track_target - self.track_deg + 540.0).rem_euclid(360.0) - 180.0;
        self.track_deg = (self.track_deg + d.clamp(-turn * DT, turn * DT)).rem_euclid(360.0);
        self.t += DT;
        if next != self.stage {
            self.stage = next;
            self.stage_start = self.t;
        }
    }

    /// The exact quantities at the current instant (rates filled in by the caller).
    fn truth(&self) -> TruthPoint {
        let fl = self.h_ft / 100.0;
        let p = pressure_from_flight_level(fl);
        let t_air = isa_temperature_k(fl) + isa_deviation_k(self.h_ft, self.t);
        let a = speed_of_sound_m_s(t_air);
        let (w, from) = wind(self.h_ft, self.t);
        let on_ground = !self.airborne();
        let roc = rate_of_climb_from_flight_level_rate(
            self.vs_fpm / 6000.0,
            t_air,
            isa_temperature_k(fl),
            crate::constants::G_ISA_M_S2,
        );
        let (tas, mach, cas, heading, gs, track);
        if on_ground {
            // Ground speed is the controlled quantity; the nose points along the track and
            // the airspeed is the ground speed less the tail wind (never negative).
            gs = self.speed_kt * KNOT_M_S;
            track = self.track_deg;
            heading = track;
            tas = (gs - tailwind_m_s(heading, w, from)).max(0.0);
            mach = tas / a;
            cas = cas_from_mach_m_s(mach, p);
        } else {
            cas = self.speed_kt * KNOT_M_S;
            mach = mach_from_cas(cas, p);
            tas = mach * a;
            let vh = (tas * tas - roc * roc).max(0.0).sqrt();
            // Crab into the wind so that the ground track is the commanded one.
            let across = -w * (from - self.track_deg).to_radians().sin();
            let crab = (-across / vh).clamp(-1.0, 1.0).asin().to_degrees();
            heading = (self.track_deg + crab).rem_euclid(360.0);
            let (g, tr) = ground_vector(tas, vh / tas, heading, w, from);
            gs = g;
            track = tr;
        }
        TruthPoint {
            time_s: self.t,
            flight_level: fl,
            mach,
            true_airspeed_m_s: tas,
            calibrated_airspeed_m_s: cas,
            rate_of_climb_m_s: if on_ground { 0.0 } else { roc },
            true_airspeed_rate_m_s2: 0.0,
            air_temperature_k: t_air,
            wind_speed_m_s: w,
            wind_from_deg: from,
            heading_deg: heading,
            track_deg: track,
            groundspeed_m_s: gs,
            tailwind_m_s: tailwind_m_s(heading, w, from),
            tailwind_rate_m_s2: 0.0,
            latitude_deg: self.lat,
            longitude_deg: self.lon,
            on_ground,
        }
    }
}

/// The exact flight at 1 Hz (rates by central differences on the 0.1-s grid).
pub fn sample_flight_truth() -> Vec<TruthPoint> {
    let mut sim = Sim {
        t: 0.0,
        h_ft: DEPARTURE_ELEVATION_FT,
        vs_fpm: 0.0,
        speed_kt: 0.0,
        track_deg: 160.0,
        lat: 50.0333,
        lon: 8.5706,
        stage: Stage::TaxiOut,
        stage_start: 0.0,
    };
    let mut fine: Vec<TruthPoint> = Vec::new();
    let r_earth = 6_371_000.0;
    while sim.stage != Stage::Done && sim.t < 4.0 * 3600.0 {
        let p = sim.truth();
        // Position from the ground vector.
        let d = p.groundspeed_m_s * DT / r_earth;
        sim.lat += (d * p.track_deg.to_radians().cos()).to_degrees();
        sim.lon += (d * p.track_deg.to_radians().sin() / sim.lat.to_radians().cos()).to_degrees();
        fine.push(p);
        sim.step();
    }
    let per_s = (1.0 / DT).round() as usize;
    let mut out = Vec::with_capacity(fine.len() / per_s + 1);
    let mut k = 0;
    while k < fine.len() {
        let mut p = fine[k];
        p.time_s = (k / per_s) as f64;
        let (a, b) = (k.saturating_sub(1), (k + 1).min(fine.len() - 1));
        let span = (b - a) as f64 * DT;
        p.true_airspeed_rate_m_s2 = (fine[b].true_airspeed_m_s - fine[a].true_airspeed_m_s) / span;
        // The wind-rate term of Eq. (13): the change of the wind vector along the heading.
        let towards = |q: &TruthPoint| {
            let f = q.wind_from_deg.to_radians();
            (-q.wind_speed_m_s * f.sin(), -q.wind_speed_m_s * f.cos())
        };
        let ((e0, n0), (e1, n1)) = (towards(&fine[a]), towards(&fine[b]));
        let h = p.heading_deg.to_radians();
        p.tailwind_rate_m_s2 = ((e1 - e0) * h.sin() + (n1 - n0) * h.cos()) / span;
        out.push(p);
        k += per_s;
    }
    out
}

/// One recorded row (what a flight-data export holds), already quantised.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedRow {
    /// Seconds after `START_UNIX_S`.
    pub time_s: f64,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub pressure_altitude_ft: f64,
    /// NaN for the deliberately empty cell.
    pub mach: f64,
    pub calibrated_airspeed_kt: f64,
    pub groundspeed_kt: f64,
    pub track_deg: f64,
    pub heading_deg: f64,
    pub air_temperature_k: f64,
    pub wind_speed_m_s: f64,
    pub wind_direction_deg: f64,
}

fn quantise(x: f64, q: f64) -> f64 {
    (x / q).round() * q
}

/// The recorder: noise, quantisation and the four defects (see the module doc).
pub fn record(truth: &[TruthPoint], seed: u64) -> Vec<RecordedRow> {
    let mut rng = Rng(seed);
    let (mut turb_v, mut turb_h) = (0.0, 0.0);
    let (av, ah) = ((-1.0f64 / 5.0).exp(), (-1.0f64 / 3.0).exp());
    let mut rows = Vec::with_capacity(truth.len() + 1);
    let n = truth.len() as f64;
    let (dup_at, gap_from, spike_at, empty_at) = (
        (0.2 * n) as usize,
        (0.4 * n) as usize,
        (0.55 * n) as usize,
        (0.7 * n) as usize,
    );
    for (k, p) in truth.iter().enumerate() {
        turb_v = av * turb_v + (1.0 - av * av).sqrt() * 0.5 * rng.normal();
        turb_h = ah * turb_h + (1.0 - ah * ah).sqrt() * 6.0 * rng.normal();
        let airborne = !p.on_ground;
        let tas = p.true_airspeed_m_s + if airborne { turb_v } else { 0.0 };
        let mach = tas / speed_of_sound_m_s(p.air_temperature_k);
        let h = p.flight_level * 100.0 + if airborne { turb_h } else { 0.0 } + 5.0 * rng.normal();
        let cas = cas_from_mach_m_s(mach, pressure_from_flight_level(p.flight_level)) / KNOT_M_S;
        let mut row = RecordedRow {
            time_s: p.time_s,
            latitude_deg: (p.latitude_deg * 1e5).round() / 1e5,
            longitude_deg: (p.longitude_deg * 1e5).round() / 1e5,
            pressure_altitude_ft: quantise(h, 25.0),
            mach: quantise(mach, 0.001),
            calibrated_airspeed_kt: quantise(cas, 1.0),
            groundspeed_kt: quantise(p.groundspeed_m_s / KNOT_M_S + 0.3 * rng.normal(), 1.0)
                .max(0.0)
                + 0.0,
            track_deg: quantise(p.track_deg, 0.1).rem_euclid(360.0),
            heading_deg: quantise(p.heading_deg, 0.1).rem_euclid(360.0),
            air_temperature_k: quantise(p.air_temperature_k + 0.2 * rng.normal(), 0.25),
            wind_speed_m_s: quantise((p.wind_speed_m_s + 0.8 * rng.normal()).max(0.0), 0.1),
            wind_direction_deg: quantise(p.wind_from_deg + 3.0 * rng.normal(), 1.0)
                .rem_euclid(360.0),
        };
        if (gap_from..gap_from + 30).contains(&k) {
            continue;
        }
        if k == spike_at {
            row.pressure_altitude_ft += 1200.0;
        }
        if k == empty_at {
            row.mach = f64::NAN;
        }
        rows.push(row.clone());
        if k == dup_at {
            rows.push(row);
        }
    }
    rows
}

/// Column names of the sample file, in order.
pub const SAMPLE_COLUMNS: [&str; 12] = [
    "timestamp",
    "latitude_deg",
    "longitude_deg",
    "pressure_altitude_ft",
    "mach",
    "calibrated_airspeed_kt",
    "groundspeed_kt",
    "track_deg",
    "heading_deg",
    "air_temperature_k",
    "wind_speed_m_s",
    "wind_direction_deg",
];

fn iso_timestamp(unix_s: i64) -> String {
    let t = time::OffsetDateTime::from_unix_timestamp(unix_s).expect("in range");
    format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z",
        t.year(),
        t.month() as u8,
        t.day(),
        t.hour(),
        t.minute(),
        t.second()
    )
}

/// The sample file's rows as samples, read with the CLI's column mapping (the
/// header's names): the embedded sample flight for tests and examples.
pub fn sample_flight_samples() -> Vec<super::Sample> {
    let text = sample_flight_csv();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = reader
        .headers()
        .expect("the sample's header")
        .iter()
        .map(String::from)
        .collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let map = super::ColumnMap::from_header(&refs).expect("the sample's columns");
    reader
        .records()
        .map(|r| {
            let r = r.expect("a sample row");
            map.parse_row(|i| r.get(i))
        })
        .collect()
}

/// The sample file's text (`data/sample_flight.csv`).
pub fn sample_flight_csv() -> String {
    let rows = record(&sample_flight_truth(), 20_240_514);
    let mut s = String::with_capacity(rows.len() * 110);
    s.push_str(&SAMPLE_COLUMNS.join(","));
    s.push('\n');
    for r in &rows {
        let mach = if r.mach.is_nan() {
            String::new()
        } else {
            format!("{:.3}", r.mach)
        };
        let _ = writeln!(
            s,
            "{},{:.5},{:.5},{:.0},{},{:.0},{:.0},{:.1},{:.1},{:.2},{:.1},{:.0}",
            iso_timestamp(START_UNIX_S + r.time_s as i64),
            r.latitude_deg,
            r.longitude_deg,
            r.pressure_altitude_ft,
            mach,
            r.calibrated_airspeed_kt,
            r.groundspeed_kt,
            r.track_deg,
            r.heading_deg,
            r.air_temperature_k,
            r.wind_speed_m_s,
            r.wind_direction_deg
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flight_shape() {
        let t = sample_flight_truth();
        let dur = t.last().unwrap().time_s;
        assert!((6_600.0..8_400.0).contains(&dur), "{dur} s");
        let top = t.iter().map(|p| p.flight_level).fold(0.0, f64::max);
        assert!((369.0..371.0).contains(&top), "{top}");
        let m_cruise = t
            .iter()
            .filter(|p| (p.flight_level - 350.0).abs() < 0.5)
            .map(|p| p.mach);
        let m: Vec<f64> = m_cruise.collect();
        assert!(
            m.iter().all(|x| (x - 0.78).abs() < 0.01),
            "{:?}",
            m.iter().fold(0.0f64, |a, b| a.max(*b))
        );
        // 250 kt below FL100 in climb, a speed schedule, and it lands and stops.
        assert!(t
            .iter()
            .filter(|p| p.flight_level < 95.0 && !p.on_ground)
            .all(|p| p.calibrated_airspeed_m_s < 256.0 * KNOT_M_S));
        assert!(t.last().unwrap().on_ground && t.last().unwrap().groundspeed_m_s < 8.0);
        assert!(t.iter().all(|p| p.true_airspeed_rate_m_s2.abs() < 2.5));
    }
}

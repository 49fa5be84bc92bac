//! The same flight given through every input-column variant gives the same result.
//!
//! A 20-minute flight (climb, level, descent, with a wind and a warm atmosphere) is
//! written as CSV text with each speed, altitude, temperature, time, wind and vertical
//! column choice, read with `ColumnMap`, and processed; the trip fuel must agree.

use psmodel::air_data::cas_from_mach_m_s;
use psmodel::atmosphere::{isa_temperature_k, pressure_from_flight_level, speed_of_sound_m_s};
use psmodel::constants::{FOOT_M, KNOT_M_S};
use psmodel::kinematics::ground_vector;
use psmodel::trajectory::{ColumnMap, FlightProcessor, PointOutput, Summary, TrajectoryOptions};
use psmodel::AircraftDatabase;

struct Truth {
    t: f64,
    fl: f64,
    mach: f64,
    temp_k: f64,
    dfl_dt: f64,
    wind_speed: f64,
    wind_from: f64,
    heading: f64,
}

const ISA_DEV: f64 = 7.5;
const START_UNIX: f64 = 1_715_666_400.0;

fn truth() -> Vec<Truth> {
    (0..=600)
        .map(|i| {
            let t = i as f64 * 2.0;
            // Climb FL 250 → 350 over 600 s (smooth ends), level, descent from 900 s.
            let s = |x: f64| x * x * (3.0 - 2.0 * x);
            let ds = |x: f64| 6.0 * x * (1.0 - x);
            let (fl, dfl) = if t < 600.0 {
                (250.0 + 100.0 * s(t / 600.0), 100.0 * ds(t / 600.0) / 600.0)
            } else if t < 900.0 {
                (350.0, 0.0)
            } else {
                let x = (t - 900.0) / 300.0;
                (350.0 - 60.0 * s(x), -60.0 * ds(x) / 300.0)
            };
            let mach = 0.74 + 0.04 * s((t / 600.0).min(1.0));
            Truth {
                t,
                fl,
                mach,
                temp_k: isa_temperature_k(fl) + ISA_DEV,
                dfl_dt: dfl,
                wind_speed: 20.0 + 10.0 * (t / 1200.0),
                wind_from: 250.0 + 20.0 * (t / 1200.0),
                heading: 80.0 + 30.0 * (t / 1200.0),
            }
        })
        .collect()
}

/// CSV text with the given columns; `f` gives each value of a point as text.
fn csv_text(columns: &[&str], f: impl Fn(&Truth, &str) -> String) -> String {
    let mut s = columns.join(",") + "\n";
    for p in truth() {
        let row: Vec<String> = columns.iter().map(|c| f(&p, c)).collect();
        s += &(row.join(",") + "\n");
    }
    s
}

fn value(p: &Truth, column: &str) -> String {
    let p_pa = pressure_from_flight_level(p.fl);
    let tas = p.mach * speed_of_sound_m_s(p.temp_k);
    let u = -p.wind_speed * p.wind_from.to_radians().sin();
    let v = -p.wind_speed * p.wind_from.to_radians().cos();
    // Geometric rate of climb by Eq. (15) with constant g (the test's reference).
    let roc = 100.0 * FOOT_M * p.temp_k / isa_temperature_k(p.fl) * p.dfl_dt;
    let cos_climb = (1.0 - (roc / tas).powi(2)).sqrt();
    let (gs, track) = ground_vector(tas, cos_climb, p.heading, p.wind_speed, p.wind_from);
    let x = match column {
        "time_s" => p.t,
        "timestamp" => {
            let t = time::OffsetDateTime::from_unix_timestamp((START_UNIX + p.t) as i64).unwrap();
            return format!(
                "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z",
                t.year(),
                t.month() as u8,
                t.day(),
                t.hour(),
                t.minute(),
                t.second()
            );
        }
        "flight_level" => p.fl,
        "pressure_altitude_ft" => p.fl * 100.0,
        "pressure_altitude_m" => p.fl * 100.0 * FOOT_M,
        "mach" => p.mach,
        "true_airspeed_m_s" => tas,
        "true_airspeed_kt" => tas / KNOT_M_S,
        "calibrated_airspeed_kt" => cas_from_mach_m_s(p.mach, p_pa) / KNOT_M_S,
        "groundspeed_kt" => gs / KNOT_M_S,
        "track_deg" => track,
        "heading_deg" => p.heading,
        "air_temperature_k" => p.temp_k,
        "isa_deviation_k" => ISA_DEV,
        "wind_speed_m_s" => p.wind_speed,
        "wind_direction_deg" => p.wind_from,
        "wind_u_m_s" => u,
        "wind_v_m_s" => v,
        "rate_of_climb_m_s" => roc,
        "vertical_rate_ft_min" => p.dfl_dt * 6000.0,
        _ => panic!("no column {column}"),
    };
    format!("{x}")
}

fn run(text: &str) -> (Vec<PointOutput>, Summary) {
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let map = ColumnMap::from_header(&refs).unwrap();
    let mut options = TrajectoryOptions::default();
    options.model.constant_gravity = true;
    let mut p = FlightProcessor::new(a320, 65_000.0, options).unwrap();
    let mut out = Vec::new();
    for record in reader.records() {
        let record = record.unwrap();
        p.push(map.parse_row(|i| record.get(i)), ());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    (out, p.summary().clone())
}

fn assert_same(
    a: &(Vec<PointOutput>, Summary),
    b: &(Vec<PointOutput>, Summary),
    tol: f64,
    thrust_tol_n: f64,
    what: &str,
) {
    let (fa, fb) = (a.1.trip_fuel_kg, b.1.trip_fuel_kg);
    assert!(
        (fa / fb - 1.0).abs() < tol,
        "{what}: trip fuel {fa} vs {fb}"
    );
    assert_eq!(a.0.len(), b.0.len());
    for (x, y) in a.0.iter().zip(&b.0) {
        assert!(
            (x.thrust_n - y.thrust_n).abs() <= thrust_tol_n,
            "{what} t={}: {} {}",
            x.time_s,
            x.thrust_n,
            y.thrust_n
        );
        if tol <= 1e-6 {
            assert_eq!(x.phase, y.phase, "{what} t={}", x.time_s);
        }
    }
}

#[test]
fn speed_altitude_temperature_and_time_variants_agree() {
    let base = run(&csv_text(
        &["time_s", "flight_level", "mach", "air_temperature_k"],
        value,
    ));
    assert!(base.1.points_bridged == 0 && base.1.points_computed == 601);
    // 20 min at 65 t, climbing and descending: a plausible 0.6–1.2 t.
    assert!(
        (600.0..1200.0).contains(&base.1.trip_fuel_kg),
        "{}",
        base.1.trip_fuel_kg
    );
    let variants: [&[&str]; 5] = [
        &[
            "timestamp",
            "pressure_altitude_ft",
            "true_airspeed_m_s",
            "isa_deviation_k",
        ],
        &[
            "time_s",
            "pressure_altitude_m",
            "true_airspeed_kt",
            "air_temperature_k",
        ],
        &[
            "time_s",
            "flight_level",
            "calibrated_airspeed_kt",
            "isa_deviation_k",
        ],
        &[
            "time_s",
            "flight_level",
            "mach",
            "air_temperature_k",
            "rate_of_climb_m_s",
        ],
        &[
            "time_s",
            "flight_level",
            "mach",
            "air_temperature_k",
            "vertical_rate_ft_min",
        ],
    ];
    for (k, cols) in variants.iter().enumerate() {
        let other = run(&csv_text(cols, value));
        // Unit conversions are exact to rounding. The given climb rates differ from the
        // smoothed slope of the smooth series by the window's curvature bias only, which
        // is largest at the one-sided ends (≈ 0.3 m/s there: 2 kN of thrust).
        let (tol, thrust_n) = if k >= 3 {
            (2e-3, 2_500.0)
        } else {
            (1e-9, 1e-4)
        };
        assert_same(&base, &other, tol, thrust_n, &cols.join("+"));
    }
}

#[test]
fn wind_variants_agree() {
    let with_heading = run(&csv_text(
        &[
            "time_s",
            "flight_level",
            "mach",
            "air_temperature_k",
            "heading_deg",
            "wind_speed_m_s",
            "wind_direction_deg",
        ],
        value,
    ));
    let no_wind = run(&csv_text(
        &["time_s", "flight_level", "mach", "air_temperature_k"],
        value,
    ));
    // The wind terms of Eq. (13) matter: a changing tail wind and the mass-loss term.
    let tw = with_heading.0[300].tailwind_m_s;
    assert!(tw > 5.0, "{tw}");
    assert!(
        (with_heading.1.trip_fuel_kg - no_wind.1.trip_fuel_kg).abs() > 0.05,
        "wind has no effect"
    );
    let variants: [&[&str]; 3] = [
        &[
            "time_s",
            "flight_level",
            "mach",
            "air_temperature_k",
            "heading_deg",
            "wind_u_m_s",
            "wind_v_m_s",
        ],
        // Ground speed and track with the wind: Eq. (14) and the crab angle.
        &[
            "time_s",
            "flight_level",
            "groundspeed_kt",
            "track_deg",
            "air_temperature_k",
            "wind_speed_m_s",
            "wind_direction_deg",
        ],
        // Airspeed with the track: the heading from the wind triangle.
        &[
            "time_s",
            "flight_level",
            "mach",
            "track_deg",
            "air_temperature_k",
            "wind_speed_m_s",
            "wind_direction_deg",
        ],
    ];
    for (k, cols) in variants.iter().enumerate() {
        let other = run(&csv_text(cols, value));
        // With a ground speed, V follows from V cos θ only once θ is known, so dV/dt is
        // the slope of V cos θ: it differs by d(V(1 − cos θ))/dt < 4e-3 m/s² (250 N).
        // The heading from the track takes V cos θ ≈ V for the crab angle (1e-6).
        let (tol, thrust_n) = match k {
            1 => (2e-4, 250.0),
            2 => (1e-6, 0.1),
            _ => (1e-9, 1e-4),
        };
        assert_same(&with_heading, &other, tol, thrust_n, &cols.join("+"));
        let tw_other = other.0[300].tailwind_m_s;
        assert!((tw_other - tw).abs() < 1e-3, "{tw_other} {tw}");
    }
}

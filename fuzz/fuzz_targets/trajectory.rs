//! The trajectory processor (`psmodel::trajectory::run_trajectory`) fed arbitrary rows:
//! times that repeat, jump or go back, levels and speeds anywhere, NaN, infinities and
//! huge values in the levels and speeds, every option. The invariants of docs/flight.md:
//! one output per input row, in order; every mass finite and positive; mass + fuel
//! burned = initial mass at every row; the phase fuels add up to the trip fuel, which is
//! initial − final mass; an integrated point has a finite fuel flow.
//!
//! Times stay finite and below 1e7 s apart for now: issue 11.2 (times 1e305 s apart give
//! an infinite mass) is being fixed separately; widen `time_step_s` once it is.
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel::trajectory::{run_trajectory, Sample, Speed, TrajectoryOptions};
use psmodel::AircraftDatabase;

struct Cursor<'a>(&'a [u8]);

impl Cursor<'_> {
    fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    fn u16(&mut self) -> Option<u16> {
        Some(u16::from_le_bytes([self.u8()?, self.u8()?]))
    }
    fn raw_f64(&mut self) -> Option<f64> {
        let mut b = [0; 8];
        for x in &mut b {
            *x = self.u8()?;
        }
        Some(f64::from_le_bytes(b))
    }
}

fn time_step_s(c: &mut Cursor) -> Option<f64> {
    let step = c.u16()? as i16;
    Some(match step {
        i16::MIN => 5e6, // a long gap
        s => f64::from(s) * 0.01,
    })
}

fuzz_target!(|data: &[u8]| {
    let mut c = Cursor(data);
    let (Some(flags), Some(type_index), Some(mass), Some(window)) =
        (c.u8(), c.u8(), c.u8(), c.u8())
    else {
        return;
    };
    let db = AircraftDatabase::embedded();
    let aircraft = db.by_index(type_index as usize % db.len()).unwrap();
    // 0.5 to 1.0 MTOM: away from the 0.3 MTOM floor, where issue 11.3 (the added
    // take-off fuel is not clamped) is being fixed separately.
    let initial_mass_kg = aircraft.mtom_kg * (0.5 + 0.5 * f64::from(mass) / 255.0);
    let options = TrajectoryOptions {
        smoothing_window_s: f64::from(window % 121),
        lto: flags & 1 != 0,
        filter_envelope: flags & 2 != 0,
        taxi_fuel: flags & 4 != 0,
        ..TrajectoryOptions::default()
    };
    let mut samples = Vec::new();
    let mut time_s = 0.0;
    while let (Some(kind), Some(dt)) = (c.u8(), time_step_s(&mut c)) {
        let (Some(level), Some(speed)) = (c.u16(), c.u16()) else {
            break;
        };
        time_s += dt;
        let mut flight_level = f64::from(level) / 130.0;
        let mut speed_value = f64::from(speed) / 65535.0;
        if kind & 0x10 != 0 {
            flight_level = c.raw_f64().unwrap_or(f64::NAN);
        }
        if kind & 0x20 != 0 {
            speed_value = c.raw_f64().unwrap_or(f64::NAN);
        }
        let speed = match (flags >> 3) % 3 {
            0 => Speed::Mach(speed_value),
            1 => Speed::TrueAirspeed(speed_value * 330.0),
            _ => Speed::CalibratedAirspeed(speed_value * 200.0),
        };
        let mut s = Sample::new(time_s, flight_level, speed);
        if kind & 0x40 != 0 {
            s.latitude_deg = Some(f64::from(kind & 0x0f) * 6.0 - 45.0);
        }
        samples.push(s);
    }
    let Ok((outputs, summary)) =
        run_trajectory(aircraft, initial_mass_kg, samples.clone(), options)
    else {
        return;
    };
    assert_eq!(outputs.len(), samples.len());
    assert_eq!(summary.points as usize, samples.len());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * initial_mass_kg;
    for (o, s) in outputs.iter().zip(&samples) {
        assert_eq!(o.time_s.to_bits(), s.time_s.to_bits());
        assert!(o.mass_kg.is_finite() && o.mass_kg > 0.0, "{o:?}");
        assert!(o.fuel_burned_kg.is_finite(), "{o:?}");
        assert!(
            close(o.mass_kg + o.fuel_burned_kg, initial_mass_kg),
            "{o:?}"
        );
        if o.status.is_integrated() {
            assert!(
                o.fuel_flow_kg_s.is_finite() && o.fuel_flow_kg_s >= 0.0,
                "{o:?}"
            );
        }
    }
    // A record split at ground stops is several flights, each from the initial mass:
    // each has trip = initial − final and its phases add up to it; the record's trip
    // fuel is their sum.
    for f in &summary.flights {
        assert!(
            close(f.trip_fuel_kg, f.initial_mass_kg - f.final_mass_kg),
            "{f:?}"
        );
        let phases: f64 = f.phases.values().map(|p| p.fuel_kg).sum();
        assert!(
            (phases - f.trip_fuel_kg).abs() <= 1e-6 * initial_mass_kg,
            "{f:?}"
        );
    }
    let trips: f64 = summary.flights.iter().map(|f| f.trip_fuel_kg).sum();
    assert!(close(summary.trip_fuel_kg, trips));
    if summary.flights.len() <= 1 {
        assert!(close(
            summary.trip_fuel_kg,
            summary.initial_mass_kg - summary.final_mass_kg
        ));
    }
    let phases: f64 = summary.phases.values().map(|p| p.fuel_kg).sum();
    assert!(
        (phases - summary.trip_fuel_kg).abs() <= 1e-6 * initial_mass_kg,
        "phases {phases} trip {}",
        summary.trip_fuel_kg
    );
});

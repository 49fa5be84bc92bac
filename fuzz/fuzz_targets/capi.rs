//! The C ABI (`psm_*`, compiled from capi/src as this package's rlib: see Cargo.toml)
//! called in arbitrary sequences with arbitrary arguments, as a C program could: any bit
//! pattern in the structs of numbers, NULL or present columns, handles made and freed.
//! Never `PSM_ERR_INTERNAL` (a caught panic), always a short NUL-terminated message;
//! every `PSM_OK` result finite where it should be; `psm_point_evaluate_array` row by row the
//! same bits as `psm_point_evaluate`. AddressSanitizer (cargo fuzz's default) checks that
//! nothing is written outside the buffers given.
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel_capi::*;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

struct Cursor<'a>(&'a [u8]);

impl Cursor<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    fn f64(&mut self) -> f64 {
        // Mostly plausible numbers, sometimes any bit pattern.
        let tag = self.u8();
        if tag < 0x40 {
            let mut b = [0; 8];
            b.iter_mut().for_each(|x| *x = self.u8());
            f64::from_le_bytes(b)
        } else {
            let v = u16::from_le_bytes([self.u8(), self.u8()]);
            f64::from(v) * [1e-4, 1e-2, 1.0, 10.0][tag as usize % 4]
        }
    }
    /// A plain-old-data struct of f64 and u32 fields filled from the input.
    fn pod<T: Copy>(&mut self, mut value: T) -> T {
        let size = std::mem::size_of::<T>();
        let bytes =
            unsafe { std::slice::from_raw_parts_mut((&mut value as *mut T).cast::<u8>(), size) };
        for chunk in bytes.chunks_mut(8) {
            if self.u8() % 2 == 0 {
                let x = self.f64().to_le_bytes();
                chunk.copy_from_slice(&x[..chunk.len()]);
            } else {
                // A small integer in the low half: a kind, a 0/1 flag.
                chunk.fill(0);
                chunk[0] = self.u8() % 4;
                if chunk.len() == 8 {
                    chunk[4] = self.u8() % 4;
                }
            }
        }
        value
    }
}

fn check(status: PsmStatus) -> PsmStatus {
    assert_ne!(status, PsmStatus::PsmErrInternal, "a panic was caught");
    let message = unsafe { CStr::from_ptr(psm_last_error_message()) };
    assert!(message.to_bytes().len() < LAST_ERROR_CAPACITY);
    if status != PsmStatus::PsmOk {
        assert!(
            !message.to_bytes().is_empty(),
            "{status:?} without a message"
        );
    }
    status
}

/// `count` columns of `rows` values each, some NULL.
fn columns(c: &mut Cursor, count: usize, rows: usize) -> (Vec<Vec<f64>>, Vec<*const f64>) {
    let data: Vec<Vec<f64>> = (0..count)
        .map(|_| (0..rows).map(|_| c.f64()).collect())
        .collect();
    let mask = u16::from_le_bytes([c.u8(), c.u8()]);
    let pointers = data
        .iter()
        .enumerate()
        .map(|(i, col)| {
            if mask & (1 << (i % 16)) != 0 {
                null()
            } else {
                col.as_ptr()
            }
        })
        .collect();
    (data, pointers)
}

/// An output struct whose fields are all pointers (one column each), each set from
/// `pointers` in field order.
unsafe fn with_pointers<T>(mut value: T, pointers: &[*const u8]) -> T {
    let base = (&mut value as *mut T).cast::<*const u8>();
    for (i, p) in pointers.iter().enumerate() {
        unsafe { base.add(i).write(*p) };
    }
    value
}

fuzz_target!(|data: &[u8]| {
    let mut c = Cursor(data);
    let mut handles: Vec<*mut PsmAircraft> = Vec::new();
    for _ in 0..32 {
        if c.0.is_empty() {
            break;
        }
        let handle = if handles.is_empty() || c.u8() % 8 == 0 {
            null()
        } else {
            handles[c.u8() as usize % handles.len()] as *const PsmAircraft
        };
        let options = if c.u8() % 4 == 0 {
            c.pod(psm_options_default())
        } else {
            psm_options_default()
        };
        match c.u8() % 9 {
            0 => {
                let code: Vec<u8> = (0..c.u8() % 8)
                    .map(|_| c.u8())
                    .filter(|&b| b != 0)
                    .collect();
                let code = if c.u8() % 2 == 0 {
                    let n = psm_database_count();
                    let mut p = null();
                    check(unsafe { psm_database_code(c.u8() as usize % (n + 2), &mut p) });
                    if p.is_null() {
                        CString::new(code).unwrap()
                    } else {
                        unsafe { CStr::from_ptr(p) }.into()
                    }
                } else {
                    CString::new(code).unwrap()
                };
                let mut h = null_mut();
                if check(unsafe { psm_aircraft_new(code.as_ptr(), &mut h) }) == PsmStatus::PsmOk {
                    let mut info = PsmAircraftInfo::default();
                    assert_eq!(
                        check(unsafe { psm_aircraft_info(h, &mut info) }),
                        PsmStatus::PsmOk
                    );
                    handles.push(h);
                    if handles.len() > 3 {
                        unsafe { psm_aircraft_free(handles.remove(0)) };
                    }
                }
            }
            1 => {
                let state = c.pod(psm_flight_state_steady(65_000.0, 0.78, 350.0));
                let mut r = PsmPointResult::default();
                if check(unsafe { psm_point_evaluate(handle, &state, &options, &mut r) })
                    == PsmStatus::PsmOk
                {
                    for x in [
                        r.lift_coefficient,
                        r.drag_coefficient,
                        r.thrust_n,
                        r.overall_efficiency_new,
                        r.fuel_flow_kg_s,
                    ] {
                        assert!(x.is_finite(), "{state:?} -> {r:?}");
                    }
                    assert!(r.fuel_flow_kg_s >= 0.0, "{r:?}");
                }
            }
            2 => {
                let rows = c.u8() as usize % 9;
                let states: Vec<PsmFlightState> = (0..rows)
                    .map(|_| c.pod(psm_flight_state_steady(65_000.0, 0.78, 350.0)))
                    .collect();
                let mut results = vec![PsmPointResult::default(); rows];
                let mut statuses = vec![u32::MAX; rows];
                let st = check(unsafe {
                    psm_point_evaluate_array(
                        handle,
                        &options,
                        rows,
                        states.as_ptr(),
                        results.as_mut_ptr(),
                        statuses.as_mut_ptr(),
                    )
                });
                if matches!(st, PsmStatus::PsmOk | PsmStatus::PsmErrRowsFailed) {
                    for ((s, r), &status) in states.iter().zip(&results).zip(&statuses) {
                        let mut one = PsmPointResult::default();
                        let single = unsafe { psm_point_evaluate(handle, s, &options, &mut one) };
                        assert_eq!(single as u32, status, "{s:?}");
                        if single == PsmStatus::PsmOk {
                            // Bit for bit ({:?} prints each f64 in its shortest exact form).
                            assert_eq!(format!("{one:?}"), format!("{r:?}"));
                        }
                    }
                }
            }
            3 => {
                let rows = c.u8() as usize % 9;
                let (_inputs, pointers) = columns(&mut c, 15, rows);
                let mut input: PsmBatchInput = unsafe { std::mem::zeroed() };
                input.mass_kg = pointers[0];
                input.flight_level = pointers[1];
                input.mach = pointers[2];
                input.true_airspeed_m_s = pointers[3];
                input.calibrated_airspeed_m_s = pointers[4];
                input.equivalent_airspeed_m_s = pointers[5];
                input.isa_deviation_k = pointers[6];
                input.air_temperature_k = pointers[7];
                input.rate_of_climb_m_s = pointers[8];
                input.true_airspeed_rate_m_s2 = pointers[9];
                input.tailwind_m_s = pointers[10];
                input.tailwind_rate_m_s2 = pointers[11];
                input.latitude_deg = pointers[12];
                input.groundspeed_m_s = pointers[13];
                input.track_deg = pointers[14];
                input.relaxed_limits = u32::from(c.u8() % 3);
                let slots = std::mem::size_of::<PsmBatchOutput>() / std::mem::size_of::<usize>();
                let mut outputs: Vec<Vec<u64>> = (0..slots).map(|_| vec![0; rows]).collect();
                let mask = u64::from_le_bytes([c.u8(), c.u8(), c.u8(), c.u8(), 0, 0, 0, 0]);
                let out_pointers: Vec<*const u8> = outputs
                    .iter_mut()
                    .enumerate()
                    .map(|(i, col)| {
                        if i > 0 && mask & (1 << i) != 0 {
                            null()
                        } else {
                            col.as_mut_ptr().cast_const().cast()
                        }
                    })
                    .collect();
                let output: PsmBatchOutput =
                    unsafe { with_pointers(std::mem::zeroed(), &out_pointers) };
                check(unsafe { psm_batch_evaluate(handle, &options, rows, &input, &output) });
            }
            4 => {
                let state = c.pod(psm_flight_state_steady(65_000.0, 0.78, 350.0));
                let mut flags = 0;
                check(unsafe {
                    psm_limits_check(handle, &state, &options, u32::from(c.u8() % 3), &mut flags)
                });
                let (m, dt, mach, fl) = (c.f64(), c.f64() - 30.0, c.f64(), c.f64());
                let mut e = PsmEnvelope::default();
                check(unsafe { psm_envelope_compute(handle, m, dt, u32::from(c.u8() % 3), mach, &mut e) });
                let (mut thrust, mut climb) = (0.0, 0.0);
                check(unsafe {
                    psm_climb_capability_compute(
                        handle,
                        m,
                        dt,
                        u32::from(c.u8() % 2),
                        mach,
                        fl,
                        &mut thrust,
                        &mut climb,
                    )
                });
            }
            5 => {
                let (a, b, t) = (c.f64(), c.f64(), c.f64());
                let mut x = 0.0;
                check(unsafe { psm_pressure_from_flight_level(a, &mut x) });
                check(unsafe { psm_flight_level_from_pressure(b, &mut x) });
                check(unsafe { psm_isa_temperature_from_flight_level(a, &mut x) });
                let mut p = PsmAirProperties::default();
                check(unsafe { psm_air_properties_compute(b, t, &mut p) });
                let mut s = PsmAirspeeds::default();
                for f in [
                    psm_airspeeds_from_mach
                        as unsafe extern "C" fn(f64, f64, f64, *mut PsmAirspeeds) -> PsmStatus,
                    psm_airspeeds_from_true_airspeed,
                    psm_airspeeds_from_calibrated_airspeed,
                    psm_airspeeds_from_equivalent_airspeed,
                ] {
                    if check(unsafe { f(a, b, t, &mut s) }) == PsmStatus::PsmOk {
                        assert!(
                            s.mach > 0.0 && s.mach < 1.0 && s.calibrated_airspeed_m_s.is_finite(),
                            "{s:?}"
                        );
                    }
                }
            }
            6 => {
                let mut x = 0.0;
                check(unsafe { psm_flight_idle_compute(handle, c.f64(), &mut x) });
                let mut lto = PsmLto::default();
                check(unsafe { psm_lto_compute(handle, &mut lto) });
                let mut code = null();
                check(unsafe { psm_aircraft_code(handle, &mut code) });
            }
            7 | 8 => {
                let rows = c.u8() as usize % 24;
                let (mut inputs, mut pointers) = columns(&mut c, 17, rows);
                // Times mostly increasing, as recorded; sometimes as given.
                if c.u8() % 4 != 0 {
                    let mut t = 0.0;
                    for x in inputs[0].iter_mut() {
                        t += x.abs().min(600.0);
                        *x = t;
                    }
                    pointers[0] = inputs[0].as_ptr();
                }
                let on_ground: Vec<u8> = (0..rows).map(|_| c.u8()).collect();
                // By field name, so that a field added to the struct cannot shift the
                // columns onto other fields.
                let mut input: PsmFlightInput = unsafe { std::mem::zeroed() };
                input.time_s = pointers[0];
                input.flight_level = pointers[1];
                input.mach = pointers[2];
                input.true_airspeed_m_s = pointers[3];
                input.calibrated_airspeed_m_s = pointers[4];
                input.groundspeed_m_s = pointers[5];
                input.air_temperature_k = pointers[6];
                input.isa_deviation_k = pointers[7];
                input.rate_of_climb_m_s = pointers[8];
                input.vertical_rate_ft_min = pointers[9];
                input.wind_speed_m_s = pointers[10];
                input.wind_from_deg = pointers[11];
                input.wind_u_m_s = pointers[12];
                input.wind_v_m_s = pointers[13];
                input.latitude_deg = pointers[14];
                input.heading_deg = pointers[15];
                input.track_deg = pointers[16];
                if c.u8() % 2 == 0 {
                    input.on_ground = on_ground.as_ptr();
                }
                let slots = std::mem::size_of::<PsmFlightOutput>() / std::mem::size_of::<usize>();
                let mut outputs: Vec<Vec<u64>> = (0..slots).map(|_| vec![0; rows]).collect();
                let mask = u32::from_le_bytes([c.u8(), c.u8(), c.u8(), 0]);
                let out_pointers: Vec<*const u8> = outputs
                    .iter_mut()
                    .enumerate()
                    .map(|(i, col)| {
                        if mask & (1 << i) != 0 {
                            null()
                        } else {
                            col.as_mut_ptr().cast_const().cast()
                        }
                    })
                    .collect();
                let output: PsmFlightOutput =
                    unsafe { with_pointers(std::mem::zeroed(), &out_pointers) };
                let mut flight_options = psm_flight_options_default();
                flight_options.model = options;
                if c.u8() % 3 == 0 {
                    flight_options = c.pod(flight_options);
                }
                let mass = c.f64() * 10.0;
                let mut summary: PsmFlightSummary = unsafe { std::mem::zeroed() };
                let st = check(unsafe {
                    psm_flight_run(
                        handle,
                        &flight_options,
                        mass,
                        rows,
                        &input,
                        &output,
                        &mut summary,
                    )
                });
                if st == PsmStatus::PsmOk {
                    assert_eq!(summary.points as usize, rows);
                    assert!(
                        summary.final_mass_kg.is_finite() && summary.final_mass_kg > 0.0,
                        "{summary:?}"
                    );
                    assert!(summary.warnings.contains(&0), "warnings are NUL-terminated");
                }
            }
            _ => unreachable!(),
        }
    }
    for h in handles {
        unsafe { psm_aircraft_free(h) };
    }
});

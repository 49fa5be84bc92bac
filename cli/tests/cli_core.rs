//! End-to-end tests of `psmodel aircraft`, `point`, `batch` and `limits`.

use std::process::Command;

fn psmodel(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
        .args(args)
        .output()
        .expect("psmodel runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn aircraft_lists_all_types_as_json() {
    let (code, out, _) = psmodel(&["aircraft", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 67);
    let a320 = rows.iter().find(|r| r["icao"] == "A320").unwrap();
    // Eq. (49): MTOM from ψ₆.
    assert!((a320["mtom_kg"].as_f64().unwrap() - 73_549.0).abs() < 5.0);
    assert_eq!(a320["wing_area_m2"].as_f64().unwrap(), 122.4);
}

#[test]
fn point_json_gives_cruise_numbers() {
    let (code, out, err) = psmodel(&[
        "point",
        "--aircraft",
        "A320",
        "--mass-kg",
        "65000",
        "--mach",
        "0.78",
        "--flight-level",
        "350",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let r = &v["result"];
    let ff = r["fuel_flow_kg_s"].as_f64().unwrap();
    // Published A320 cruise fuel flow at these conditions: 2.2–2.7 t/h.
    assert!((2.2..2.7).contains(&(ff * 3.6)), "{ff}");
    // ISA FL350: 23842 Pa, 218.81 K.
    assert!((r["static_pressure_pa"].as_f64().unwrap() - 23_842.3).abs() < 1.0);
    assert!((r["air_temperature_k"].as_f64().unwrap() - 218.808).abs() < 0.01);
    // Both efficiencies are shown: in-service = 0.975 × clean.
    let eta = r["overall_efficiency_new"].as_f64().unwrap();
    let eta_is = r["overall_efficiency_in_service"].as_f64().unwrap();
    assert!((eta_is / eta - 0.975).abs() < 1e-12);
    assert_eq!(v["limits"], "");
}

#[test]
fn point_rejects_bad_input_with_a_named_field() {
    let (code, _, err) = psmodel(&[
        "point",
        "--aircraft",
        "A320",
        "--mass-kg",
        "-1",
        "--mach",
        "0.78",
        "--flight-level",
        "350",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("mass_kg") && err.contains("-1"), "{err}");
    let (code, _, err) = psmodel(&[
        "point",
        "--aircraft",
        "A32O",
        "--mass-kg",
        "65000",
        "--mach",
        "0.78",
        "--flight-level",
        "350",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean A320"), "{err}");
}

#[test]
fn batch_keeps_every_row_in_order_with_status() {
    let dir = std::env::temp_dir().join(format!("psm_batch_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("in.csv");
    let output = dir.join("out.csv");
    std::fs::write(
        &input,
        "aircraft,mass_kg,mach,flight_level,air_temperature_k,rate_of_climb_m_s,tas_rate_m_s2,latitude_deg,note\n\
         A320,65000,0.78,350,,,,,a\n\
         A320,65000,0.78,350,228.81,,,,b\n\
         XXXX,65000,0.78,350,,,,,c\n\
         A320,65000,NaN,350,,,,,d\n\
         A320,65000,0.6,200,,-15,,,e\n\
         A320,65000,0.78,350,,,,0,f\n",
    )
    .unwrap();
    let (code, _, err) = psmodel(&[
        "batch",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let mut reader = csv::Reader::from_path(&output).unwrap();
    let headers = reader.headers().unwrap().clone();
    let expected: Vec<&str> = "aircraft,mass_kg,mach,flight_level,air_temperature_k,rate_of_climb_m_s,tas_rate_m_s2,latitude_deg,note,lift_coefficient,drag_coefficient,lift_to_drag,thrust_n,thrust_coefficient,overall_efficiency_in_service,fuel_flow_kg_s,flight_idle,status"
        .split(',')
        .collect();
    assert_eq!(headers.iter().collect::<Vec<_>>(), expected);
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 6);
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let num = |r: &csv::StringRecord, name: &str| r[col(name)].parse::<f64>().unwrap();
    assert_eq!(
        rows.iter()
            .map(|r| r[col("note")].to_string())
            .collect::<String>(),
        "abcdef"
    );
    // Row a: same numbers as the library.
    let ac = psmodel::AircraftDatabase::embedded().get("A320").unwrap();
    let lib = psmodel::evaluate(
        ac,
        &psmodel::FlightState::steady(65_000.0, 0.78, 350.0),
        &Default::default(),
    )
    .unwrap();
    assert_eq!(&rows[0][col("status")], "ok");
    assert!((num(&rows[0], "fuel_flow_kg_s") - lib.fuel_flow_kg_s).abs() < 1e-12);
    assert!(
        (num(&rows[0], "overall_efficiency_in_service") - lib.overall_efficiency_in_service).abs()
            < 1e-12
    );
    assert!((num(&rows[0], "thrust_n") - lib.thrust_n).abs() < 1e-6);
    // Row b: 10 K warmer burns more.
    assert!(num(&rows[1], "fuel_flow_kg_s") > num(&rows[0], "fuel_flow_kg_s"));
    // Rows c, d: errors name the problem, numeric fields empty.
    assert!(rows[2][col("status")].contains("unknown aircraft"));
    assert!(rows[2][col("fuel_flow_kg_s")].is_empty());
    assert!(
        rows[3][col("status")].contains("mach"),
        "{}",
        &rows[3][col("status")]
    );
    // Row e: descent at idle.
    assert_eq!(&rows[4][col("flight_idle")], "true");
    // Row f: latitude 0 → lower g → slightly less fuel than constant g.
    assert!(num(&rows[5], "fuel_flow_kg_s") < num(&rows[0], "fuel_flow_kg_s"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn limits_json_reports_ceilings() {
    let (code, out, err) = psmodel(&[
        "limits",
        "--aircraft",
        "A320",
        "--mass-kg",
        "65000",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let aero = v["aerodynamic_ceiling"]["flight_level"].as_f64().unwrap();
    let sc = v["service_ceiling_flight_level_at_m_do"].as_f64().unwrap();
    // Same numbers as the library's envelope.
    let ac = psmodel::AircraftDatabase::embedded().get("A320").unwrap();
    let e = psmodel::limits::Envelope::new(ac, 65_000.0, psmodel::Atmosphere::ISA).unwrap();
    assert!((aero - e.aerodynamic_ceiling().flight_level).abs() < 1e-9);
    assert!((sc - e.service_ceiling_flight_level(ac.record.m_do).unwrap()).abs() < 1e-9);
    // A320 at 65 t: both ceilings near FL400 (FCOM-typical), below FL_MO = 410.
    assert!(
        (390.0..410.0).contains(&aero) && (390.0..410.0).contains(&sc),
        "{aero} {sc}"
    );
    assert_eq!(v["cabin_pressure_flight_level"].as_f64().unwrap(), 410.0);
    assert_eq!(v["levels"].as_array().unwrap().len(), 9);
}

//! Reference trajectory for the FMU tests: drives `psmodel::integration::integrate_mass`
//! directly (not through the FMU code) over a time grid and prints the outputs as JSON.
//!
//! stdin: a JSON object with `aircraft_type`, `initial_mass`, optional
//! `deterioration_factor`, `lower_calorific_value`, `flight_idle_floor`,
//! `constant_gravity`, `relaxed_limits`, `max_substep` (s), `temperature_input`
//! ("isa_deviation", the default, or "air_temperature"), `mode` ("hold" or
//! "linear"), `times` (n + 1 communication points) and `inputs` (each FMU input name →
//! n + 1 values, the value at each point; missing inputs take the FMU's start values).
//!
//! mode "hold" mirrors a co-simulation master: the inputs of t_k are held over
//! [t_k, t_k+1], and row k+1 is the point at t_k+1 computed with the inputs of t_k
//! (row 0: inputs and mass at t_0). mode "linear" is a trajectory computation: inputs
//! vary linearly over each interval and row k uses the inputs of t_k.
//!
//! stdout: a JSON object, output name → n + 1 values.

use psmodel::integration::integrate_mass;
use psmodel::limits::check_state;
use psmodel::{evaluate, AirTemperature, AircraftDatabase, FlightState, ModelOptions};
use serde_json::{json, Map, Value};
use std::io::Read;
use std::process::ExitCode;

fn number(spec: &Value, key: &str, default: f64) -> Result<f64, String> {
    match spec.get(key) {
        None => Ok(default),
        Some(v) => v.as_f64().ok_or_else(|| format!("{key} must be a number")),
    }
}

fn flag(spec: &Value, key: &str, default: bool) -> Result<bool, String> {
    match spec.get(key) {
        None => Ok(default),
        Some(v) => v
            .as_bool()
            .ok_or_else(|| format!("{key} must be a boolean")),
    }
}

/// Start values of the FMU inputs (as documented in fmu/README.md).
const INPUTS: [(&str, f64); 9] = [
    ("mach", 0.78),
    ("flight_level", 350.0),
    ("isa_deviation", 0.0),
    ("air_temperature", 288.15),
    ("rate_of_climb", 0.0),
    ("true_airspeed_rate", 0.0),
    ("tailwind", 0.0),
    ("tailwind_rate", 0.0),
    ("latitude", 45.0),
];

fn state_at(inputs: &[Vec<f64>], k: usize, mass_kg: f64, air_temperature: bool) -> FlightState {
    let u = |i: usize| inputs[i][k];
    // The FMU's documented rule: temperature_input names the input used.
    let temperature = if air_temperature {
        AirTemperature::Kelvin(u(3))
    } else {
        AirTemperature::IsaDeviation(u(2))
    };
    FlightState {
        mass_kg,
        mach: u(0),
        flight_level: u(1),
        temperature,
        rate_of_climb_m_s: u(4),
        true_airspeed_rate_m_s2: u(5),
        tailwind_m_s: u(6),
        tailwind_rate_m_s2: u(7),
        latitude_deg: Some(u(8)),
        ground_track: None,
    }
}

fn run() -> Result<Value, String> {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| e.to_string())?;
    let spec: Value = serde_json::from_str(&text).map_err(|e| format!("stdin: {e}"))?;
    let code = spec["aircraft_type"].as_str().unwrap_or("A320");
    let aircraft = AircraftDatabase::embedded()
        .get(code)
        .map_err(|e| e.to_string())?;
    let defaults = ModelOptions::default();
    let options = ModelOptions {
        deterioration_factor: number(&spec, "deterioration_factor", defaults.deterioration_factor)?,
        lower_calorific_value_j_kg: number(
            &spec,
            "lower_calorific_value",
            defaults.lower_calorific_value_j_kg,
        )?,
        flight_idle_floor: flag(&spec, "flight_idle_floor", true)?,
        constant_gravity: flag(&spec, "constant_gravity", false)?,
    };
    let relaxed = flag(&spec, "relaxed_limits", false)?;
    let max_substep = number(&spec, "max_substep", 60.0)?;
    let air = match spec["temperature_input"]
        .as_str()
        .unwrap_or("isa_deviation")
    {
        "isa_deviation" => false,
        "air_temperature" => true,
        other => return Err(format!("temperature_input '{other}' is not an item")),
    };
    let linear = match spec["mode"].as_str().unwrap_or("hold") {
        "hold" => false,
        "linear" => true,
        other => return Err(format!("unknown mode {other}")),
    };
    let times: Vec<f64> = spec["times"]
        .as_array()
        .ok_or("times must be an array")?
        .iter()
        .map(|t| t.as_f64().ok_or("times must be numbers"))
        .collect::<Result<_, _>>()?;
    let n = times.len();
    if n < 1 {
        return Err("times is empty".into());
    }
    let mut inputs = Vec::new();
    for (name, start) in INPUTS {
        let column = match spec["inputs"].get(name) {
            None => vec![start; n],
            Some(v) => v
                .as_array()
                .ok_or(format!("inputs.{name} must be an array"))?
                .iter()
                .map(|x| x.as_f64().ok_or(format!("inputs.{name} must be numbers")))
                .collect::<Result<Vec<_>, _>>()?,
        };
        if column.len() != n {
            return Err(format!(
                "inputs.{name} has {} values, times {n}",
                column.len()
            ));
        }
        inputs.push(column);
    }

    let names = [
        "mass",
        "fuel_burned",
        "fuel_flow",
        "thrust",
        "overall_efficiency_in_service",
        "lift_to_drag",
        "lift_coefficient",
        "drag_coefficient",
        "thrust_coefficient",
        "true_airspeed",
        "static_air_temperature",
        "flight_idle",
        "model_status",
        "envelope_status",
    ];
    let mut rows: Vec<Vec<f64>> = vec![Vec::with_capacity(n); names.len()];
    let mut record = |state: &FlightState, burned: f64| -> Result<(), String> {
        let p = evaluate(aircraft, state, &options).map_err(|e| e.to_string())?;
        let limits = check_state(aircraft, state, &p, relaxed);
        let values = [
            state.mass_kg,
            burned,
            p.fuel_flow_kg_s,
            p.thrust_n,
            p.overall_efficiency_in_service,
            p.lift_to_drag,
            p.lift_coefficient,
            p.drag_coefficient,
            p.thrust_coefficient,
            p.true_airspeed_m_s,
            p.air_temperature_k,
            p.flight_idle as u8 as f64,
            p.flags.bits() as f64,
            limits.bits() as f64,
        ];
        for (row, v) in rows.iter_mut().zip(values) {
            row.push(v);
        }
        Ok(())
    };

    let initial_mass = number(&spec, "initial_mass", 65_000.0)?;
    let mut mass = initial_mass;
    record(&state_at(&inputs, 0, mass, air), 0.0)?;
    for k in 0..n - 1 {
        let h = times[k + 1] - times[k];
        let start = state_at(&inputs, k, mass, air);
        let end = if linear {
            state_at(&inputs, k + 1, mass, air)
        } else {
            start
        };
        let substeps = psmodel_fmu::model::substeps(h, max_substep);
        let step = integrate_mass(aircraft, &start, &end, h, mass, &options, substeps)
            .map_err(|e| format!("step {k} at t = {}: {e}", times[k]))?;
        mass = step.final_mass_kg;
        let at_end = if linear {
            state_at(&inputs, k + 1, mass, air)
        } else {
            state_at(&inputs, k, mass, air)
        };
        record(&at_end, initial_mass - mass)?;
    }
    let mut out = Map::new();
    out.insert("time".into(), json!(times));
    for (name, row) in names.iter().zip(rows) {
        out.insert((*name).into(), json!(row));
    }
    Ok(Value::Object(out))
}

fn main() -> ExitCode {
    match run() {
        Ok(v) => {
            println!("{v}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-reference: {e}");
            ExitCode::FAILURE
        }
    }
}

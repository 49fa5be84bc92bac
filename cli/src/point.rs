//! `psmodel point`: one flight point with every intermediate quantity.

use super::common::{DatabaseArgs, OptionArgs};
use psmodel::air_data::Airspeeds;
use psmodel::limits::check_state;
use psmodel::{evaluate, AirTemperature, FlightState};

/// Arguments of `psmodel point`.
#[derive(clap::Args)]
pub struct Args {
    /// ICAO aircraft type, e.g. A320.
    #[arg(long)]
    pub aircraft: String,
    /// Aircraft mass, kg.
    #[arg(long, allow_negative_numbers = true)]
    pub mass_kg: f64,
    /// Flight Mach number.
    #[arg(long, allow_negative_numbers = true)]
    pub mach: f64,
    /// Flight level (pressure altitude / 100 ft).
    #[arg(long, allow_negative_numbers = true)]
    pub flight_level: f64,
    /// Static air temperature, K (default: ISA).
    #[arg(
        long,
        conflicts_with = "isa_deviation_k",
        allow_negative_numbers = true
    )]
    pub air_temperature_k: Option<f64>,
    /// Deviation from the ISA temperature, K.
    #[arg(long, allow_negative_numbers = true)]
    pub isa_deviation_k: Option<f64>,
    /// True rate of climb, m/s (negative in descent).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub rate_of_climb_m_s: f64,
    /// Rate of change of true airspeed, m/s².
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub tas_rate_m_s2: f64,
    /// Tail-wind component, m/s (Eq. 12).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub tailwind_m_s: f64,
    /// Rate of change of the tail wind, m/s² (Eq. 13).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub tailwind_rate_m_s2: f64,
    /// Latitude, degrees (default: constant ISA gravity).
    #[arg(long, allow_negative_numbers = true)]
    pub latitude_deg: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub options: OptionArgs,
    #[command(flatten)]
    pub database: DatabaseArgs,
}

pub fn run(args: &Args) -> Result<(), String> {
    let db = args.database.load()?;
    let aircraft = db.get(&args.aircraft).map_err(|e| e.to_string())?;
    let options = args.options.options()?;
    let temperature = match (args.air_temperature_k, args.isa_deviation_k) {
        (Some(t), _) => AirTemperature::Kelvin(t),
        (None, Some(d)) => AirTemperature::IsaDeviation(d),
        (None, None) => AirTemperature::Isa,
    };
    let state = FlightState {
        mass_kg: args.mass_kg,
        mach: args.mach,
        flight_level: args.flight_level,
        temperature,
        rate_of_climb_m_s: args.rate_of_climb_m_s,
        true_airspeed_rate_m_s2: args.tas_rate_m_s2,
        tailwind_m_s: args.tailwind_m_s,
        tailwind_rate_m_s2: args.tailwind_rate_m_s2,
        latitude_deg: args.latitude_deg,
        ground_track: None,
    };
    let p = evaluate(aircraft, &state, &options).map_err(|e| e.to_string())?;
    let limits = check_state(aircraft, &state, &p, false);
    let speeds = Airspeeds::from_mach(state.mach, p.static_pressure_pa, p.air_temperature_k);
    if args.json {
        let v = serde_json::json!({
            "aircraft": aircraft.icao(),
            "input": state,
            "options": options,
            "result": p,
            "calibrated_airspeed_m_s": speeds.calibrated_airspeed_m_s,
            "equivalent_airspeed_m_s": speeds.equivalent_airspeed_m_s,
            "model_flags": p.flags.to_string(),
            "limits": limits.to_string(),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let kt = psmodel::constants::KNOT_M_S;
    let rows: Vec<(&str, String)> = vec![
        (
            "aircraft",
            format!("{} (MTOM {:.0} kg)", aircraft.icao(), aircraft.mtom_kg),
        ),
        ("mass", format!("{:.1} kg", state.mass_kg)),
        (
            "Mach / flight level",
            format!("{} / FL{}", state.mach, state.flight_level),
        ),
        ("static pressure", format!("{:.1} Pa", p.static_pressure_pa)),
        ("air temperature", format!("{:.2} K", p.air_temperature_k)),
        ("density", format!("{:.5} kg/m3", p.density_kg_m3)),
        ("speed of sound", format!("{:.2} m/s", p.speed_of_sound_m_s)),
        (
            "dynamic viscosity",
            format!("{:.5e} Pa s", p.dynamic_viscosity_pa_s),
        ),
        (
            "true airspeed",
            format!(
                "{:.2} m/s ({:.1} kt)",
                p.true_airspeed_m_s,
                p.true_airspeed_m_s / kt
            ),
        ),
        (
            "calibrated airspeed",
            format!("{:.1} kt", speeds.calibrated_airspeed_m_s / kt),
        ),
        (
            "equivalent airspeed",
            format!("{:.1} kt", speeds.equivalent_airspeed_m_s / kt),
        ),
        ("gravity g_n", format!("{:.5} m/s2", p.gravity_m_s2)),
        (
            "climb angle",
            format!("{:.4} deg", p.climb_angle_rad.to_degrees()),
        ),
        (
            "Reynolds number (Eq 34)",
            format!("{:.4e}", p.reynolds_number),
        ),
        (
            "skin friction C_F (Eq 33)",
            format!("{:.6}", p.polar.skin_friction_coefficient),
        ),
        (
            "zero-lift drag Cd0 (Eq 32)",
            format!("{:.6}", p.polar.zero_lift_drag_coefficient),
        ),
        (
            "Oswald factor e_LS (Eq 35)",
            format!("{:.4}", p.polar.oswald_factor),
        ),
        (
            "lift-dependent drag K (Eq 38)",
            format!("{:.5}", p.polar.lift_dependent_drag_factor),
        ),
        (
            "crest-critical Mach (Eq 41)",
            format!("{:.4}", p.polar.crest_critical_mach),
        ),
        (
            "wave drag variable X (Eq 40)",
            format!("{:.4}", p.polar.wave_drag_variable),
        ),
        (
            "wave drag Cd_w (Eq 42/44)",
            format!("{:.6}", p.polar.wave_drag_coefficient),
        ),
        ("lift coefficient C_L", format!("{:.5}", p.lift_coefficient)),
        ("drag coefficient Cd", format!("{:.6}", p.drag_coefficient)),
        ("lift-to-drag L/D (Eq 45)", format!("{:.3}", p.lift_to_drag)),
        ("thrust (Eq 13)", format!("{:.1} N (total)", p.thrust_n)),
        (
            "thrust coefficient C_T (Eq 17)",
            format!("{:.6}", p.thrust_coefficient),
        ),
        (
            "(C_T)_etaB (Eq 28)",
            format!("{:.6}", p.efficiency.thrust_coefficient_at_best_efficiency),
        ),
        (
            "normalised thrust C_T/(C_T)_etaB",
            format!("{:.4}", p.efficiency.normalised_thrust),
        ),
        (
            "(eta_o)_B (Eq 27)",
            format!("{:.4}", p.efficiency.best_efficiency),
        ),
        (
            "overall efficiency (Eq 24)",
            format!("{:.4}", p.overall_efficiency_new),
        ),
        (
            "in-service efficiency (Eq 66)",
            format!("{:.4}", p.overall_efficiency_in_service),
        ),
        (
            "fuel flow (Eq 19)",
            format!(
                "{:.4} kg/s ({:.1} kg/h)",
                p.fuel_flow_kg_s,
                p.fuel_flow_kg_s * 3600.0
            ),
        ),
        (
            "flight-idle fuel flow (Eq 65)",
            format!("{:.4} kg/s", p.flight_idle_fuel_flow_kg_s),
        ),
        ("flight idle applied", format!("{}", p.flight_idle)),
        ("mass-loss iterations", format!("{}", p.iterations)),
        (
            "model flags",
            if p.flags.is_empty() {
                "none".into()
            } else {
                p.flags.to_string()
            },
        ),
        (
            "operating limits violated",
            if limits.is_empty() {
                "none".into()
            } else {
                limits.to_string()
            },
        ),
    ];
    for (name, value) in rows {
        println!("{name:<34} {value}");
    }
    Ok(())
}

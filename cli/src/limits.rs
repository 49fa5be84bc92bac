//! `psmodel limits`: the operating-envelope figures of Section 5 for one aircraft and mass.

use super::common::DatabaseArgs;
use psmodel::atmosphere::pressure_from_flight_level;
use psmodel::constants::FOOT_M;
use psmodel::constants::KNOT_M_S;
use psmodel::limits::{
    design_optimum, Envelope, ATC_SPEED_LIMIT_BELOW_FL, SERVICE_CEILING_SEARCH_MAX_FL,
};
use psmodel::Atmosphere;

/// Arguments of `psmodel limits`.
#[derive(clap::Args)]
pub struct Args {
    /// ICAO aircraft type, e.g. A320.
    #[arg(long)]
    pub aircraft: String,
    /// Aircraft mass, kg.
    #[arg(long, allow_negative_numbers = true)]
    pub mass_kg: f64,
    /// Constant deviation from the ISA temperature, K.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub isa_deviation_k: f64,
    /// Use footnote 12's relaxed boundaries (+20 % lift and throttle ratio).
    #[arg(long)]
    pub relaxed: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub database: DatabaseArgs,
}

/// Flight levels of the speed table.
const TABLE_LEVELS: [f64; 9] = [50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 390.0, 410.0];

/// Mach range allowed by the manoeuvre boundary at a flight level (a scan of Eq. 47 in
/// steps of 0.001 up to M_MO).
fn buffet_mach_range(e: &Envelope, flight_level: f64) -> Option<(f64, f64)> {
    let p = pressure_from_flight_level(flight_level);
    let m_mo = e.aircraft().record.m_mo;
    let mut range: Option<(f64, f64)> = None;
    for i in 100..=(m_mo * 1000.0).round() as i32 {
        let m = i as f64 / 1000.0;
        if e.manoeuvre_min_pressure_pa(m) <= p {
            range = Some(range.map_or((m, m), |(lo, _)| (lo, m)));
        }
    }
    range
}

/// A flight level for text, or where it lies outside the model's range (FL −20 to 650).
fn level_text(flight_level: f64) -> String {
    if flight_level >= SERVICE_CEILING_SEARCH_MAX_FL {
        format!("above FL{SERVICE_CEILING_SEARCH_MAX_FL:.0} (outside the model)")
    } else {
        format!("FL{flight_level:.1}")
    }
}

pub fn run(args: &Args) -> Result<(), String> {
    let db = args.database.load()?;
    let ac = db.get(&args.aircraft).map_err(|e| e.to_string())?;
    let mut e = Envelope::new(
        ac,
        args.mass_kg,
        Atmosphere::with_isa_deviation(args.isa_deviation_k),
    )
    .map_err(|e| e.to_string())?;
    if args.relaxed {
        e = e.relaxed();
    }
    let r = &ac.record;
    let d = design_optimum(ac);
    let aero = e.aerodynamic_ceiling();
    let aero_approx = e.aerodynamic_ceiling_approx();
    let sc_exact = e.service_ceiling_flight_level(r.m_do);
    let sc_approx = e.service_ceiling_approx_flight_level();
    let co = e.crossover();
    let rows: Vec<serde_json::Value> = TABLE_LEVELS
        .iter()
        .map(|&fl| {
            let range = buffet_mach_range(&e, fl);
            let max_speed = e.max_speed_max_mach(fl);
            let atc = (fl < ATC_SPEED_LIMIT_BELOW_FL).then(|| e.atc_max_mach(fl));
            let m = r.m_do.min(max_speed);
            serde_json::json!({
                "flight_level": fl,
                "manoeuvre_min_mach": range.map(|r| r.0),
                "manoeuvre_max_mach": range.map(|r| r.1),
                "max_operating_mach": max_speed,
                "atc_250_kt_max_mach": atc,
                "residual_climb_mach": m,
                "service_ceiling_residual_climb_m_s": e.residual_climb_rate_m_s(m, fl),
                "max_climb_thrust_n": e.max_climb_thrust_n(m, fl),
            })
        })
        .collect();
    if args.json {
        let v = serde_json::json!({
            "aircraft": ac.icao(),
            "mass_kg": args.mass_kg,
            "mtom_kg": ac.mtom_kg,
            "isa_deviation_k": args.isa_deviation_k,
            "relaxed": args.relaxed,
            "design_optimum": d,
            "aerodynamic_ceiling": aero,
            "aerodynamic_ceiling_approx": aero_approx,
            "service_ceiling_flight_level_at_m_do": sc_exact,
            "service_ceiling_approx_flight_level": sc_approx,
            "cabin_pressure_flight_level": e.cabin_pressure_flight_level(),
            "max_operating_eas_m_s": e.max_eas_m_s(),
            "max_operating_mach": r.m_mo,
            "crossover": co,
            "levels": rows,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    println!(
        "{} at {:.0} kg ({:.3} MTOM, MTOM {:.0} kg), ISA{:+} K{}",
        ac.icao(),
        args.mass_kg,
        args.mass_kg / ac.mtom_kg,
        ac.mtom_kg,
        args.isa_deviation_k,
        if args.relaxed {
            ", relaxed (footnote 12)"
        } else {
            ""
        }
    );
    println!(
        "design optimum (Eq 48)       M {:.3} FL{:.1} at {:.0} kg",
        d.point.mach, d.point.flight_level, d.mass_kg
    );
    println!(
        "aerodynamic ceiling (D1-D4)  M {:.3} {}   (Eqs 52-53: M {:.3} {})",
        aero.mach,
        level_text(aero.flight_level),
        aero_approx.mach,
        level_text(aero_approx.flight_level)
    );
    match sc_exact {
        Some(fl) => println!(
            "service ceiling at M_DO      {} (exact, Eq E2)   {} (approx, E7-E13)",
            level_text(fl),
            level_text(sc_approx)
        ),
        None => println!(
            "service ceiling at M_DO      none: 300 ft/min not reachable (approx {})",
            level_text(sc_approx)
        ),
    }
    println!(
        "cabin-pressure limit         FL{:.0}",
        e.cabin_pressure_flight_level()
    );
    println!(
        "max operating speed          {:.1} kt EAS (Eq 63) / M {:.2}, crossover FL{:.1} (Eq 62)",
        e.max_eas_m_s() / KNOT_M_S,
        r.m_mo,
        co.flight_level
    );
    println!();
    println!(
        "{:>6} {:>16} {:>10} {:>12} {:>20} {:>14}",
        "FL", "buffet Mach", "VMO/MMO", "250 kt CAS", "residual ROC ft/min", "max thrust kN"
    );
    for row in &rows {
        let range = match (
            row["manoeuvre_min_mach"].as_f64(),
            row["manoeuvre_max_mach"].as_f64(),
        ) {
            (Some(a), Some(b)) => format!("{a:.3}-{b:.3}"),
            _ => "none".to_string(),
        };
        let atc = row["atc_250_kt_max_mach"]
            .as_f64()
            .map_or("-".to_string(), |m| format!("M {m:.3}"));
        println!(
            "{:>6.0} {:>16} {:>10.3} {:>12} {:>20.0} {:>14.1}",
            row["flight_level"].as_f64().unwrap_or(f64::NAN),
            range,
            row["max_operating_mach"].as_f64().unwrap_or(f64::NAN),
            atc,
            row["service_ceiling_residual_climb_m_s"]
                .as_f64()
                .unwrap_or(f64::NAN)
                * 60.0
                / FOOT_M,
            row["max_climb_thrust_n"].as_f64().unwrap_or(f64::NAN) / 1000.0
        );
    }
    println!("(buffet range: Eq 47 with Appendix D; VMO/MMO: Eqs 60-63; 250 kt: Eq 64, below FL100;\n residual ROC and max climb thrust at min(M_DO, VMO/MMO), Eqs E1 and E6)");
    Ok(())
}

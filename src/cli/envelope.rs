//! `psmodel envelope`: flight level against Mach with the operating limits of Section 5
//! (like the paper's Figs 5–7), drawn as SVG from `psmodel::limits::Envelope`.

use super::common::DatabaseArgs;
use super::plot::{draw_envelope, EnvelopeCurves};
use psmodel::limits::{design_optimum, Envelope, ATC_SPEED_LIMIT_BELOW_FL};
use psmodel::Atmosphere;
use std::path::PathBuf;

/// Arguments of `psmodel envelope`.
#[derive(clap::Args)]
pub struct Args {
    /// ICAO aircraft type, e.g. A320.
    #[arg(long)]
    pub aircraft: String,
    /// Mass as a fraction of the maximum take-off mass (Eq. 49).
    #[arg(long, conflicts_with = "mass_kg")]
    pub mass_fraction: Option<f64>,
    /// Mass, kg.
    #[arg(long)]
    pub mass_kg: Option<f64>,
    /// Constant deviation from the ISA temperature, K.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub isa_deviation_k: f64,
    /// Footnote 12's relaxed boundaries (+20 % lift and throttle ratio).
    #[arg(long)]
    pub relaxed: bool,
    /// Output SVG file.
    #[arg(short, long, default_value = "envelope.svg")]
    pub output: PathBuf,
    #[command(flatten)]
    pub database: DatabaseArgs,
}

const MACH_STEP: f64 = 0.0025;

pub fn run(args: &Args) -> Result<(), String> {
    let db = args.database.load()?;
    let ac = db.get(&args.aircraft).map_err(|e| e.to_string())?;
    let mass_kg = match (args.mass_kg, args.mass_fraction) {
        (Some(m), _) => m,
        (None, Some(f)) if f.is_finite() && f > 0.0 && f <= 1.2 => f * ac.mtom_kg,
        (None, Some(f)) => {
            return Err(format!(
                "--mass-fraction = {f} is invalid (allowed: 0 < fraction <= 1.2 of MTOM)"
            ))
        }
        (None, None) => return Err("give --mass-fraction or --mass-kg".into()),
    };
    let mut env = Envelope::new(
        ac,
        mass_kg,
        Atmosphere::with_isa_deviation(args.isa_deviation_k),
    )
    .map_err(|e| e.to_string())?;
    if args.relaxed {
        env = env.relaxed();
    }
    let r = &ac.record;
    let m_max = (r.m_mo + 0.04).min(0.99);
    let machs: Vec<f64> = (0..)
        .map(|i| 0.2 + i as f64 * MACH_STEP)
        .take_while(|m| *m <= m_max + 1e-9)
        .collect();
    let fl_top = (r.fl_mo + 60.0).max(450.0);
    let within = |fl: f64| fl.is_finite() && (0.0..=fl_top).contains(&fl);

    let manoeuvre: Vec<(f64, f64)> = machs
        .iter()
        .map(|&m| (m, env.manoeuvre_max_flight_level(m)))
        .filter(|(_, fl)| within(*fl))
        .collect();
    let ceiling: Vec<(f64, f64)> = machs
        .iter()
        .filter_map(|&m| env.service_ceiling_flight_level(m).map(|fl| (m, fl)))
        .filter(|(_, fl)| within(*fl) && *fl < 650.0)
        .collect();
    let cabin = env.cabin_pressure_flight_level();
    // Maximum speed: (V_EAS)_MO below the crossover, M_MO above it (vertical line).
    let mut max_speed: Vec<(f64, f64)> = machs
        .iter()
        .filter(|&&m| m <= r.m_mo)
        .filter_map(|&m| env.max_speed_min_flight_level(m).map(|fl| (m, fl)))
        .filter(|(_, fl)| within(*fl))
        .collect();
    max_speed.push((r.m_mo, env.crossover().flight_level.max(0.0)));
    max_speed.push((r.m_mo, fl_top));
    let atc: Vec<(f64, f64)> = machs
        .iter()
        .map(|&m| (m, env.atc_min_flight_level(m)))
        .filter(|(_, fl)| within(*fl) && *fl <= ATC_SPEED_LIMIT_BELOW_FL)
        .collect();
    let d = design_optimum(ac);

    let mut curves = vec![
        (
            "manoeuvre boundary, 1.3 g (Eq. 47)".to_string(),
            manoeuvre,
            0,
            false,
        ),
        (
            "service ceiling, 300 ft/min (Eq. E2)".to_string(),
            ceiling,
            1,
            false,
        ),
        (
            format!("cabin-pressure limit, FL {cabin:.0} (Eq. 58)"),
            vec![(machs[0], cabin), (m_max, cabin)],
            2,
            true,
        ),
        (
            format!(
                "VMO {:.0} kt EAS / MMO {:.2} (Eqs 59-63)",
                env.max_eas_m_s() / psmodel::constants::KNOT_M_S,
                r.m_mo
            ),
            max_speed,
            3,
            false,
        ),
        ("250 kt CAS below FL 100 (Eq. 64)".to_string(), atc, 4, true),
    ];
    curves.retain(|c| c.1.len() >= 2);
    let title = format!(
        "{} operating envelope: {:.0} kg ({:.2} MTOM), ISA{:+.0} K{}",
        r.icao,
        mass_kg,
        mass_kg / ac.mtom_kg,
        args.isa_deviation_k,
        if args.relaxed {
            ", relaxed (footnote 12)"
        } else {
            ""
        }
    );
    let plot = EnvelopeCurves {
        title,
        curves,
        markers: vec![(
            format!(
                "design optimum M {:.3}, FL {:.0} (0.8 MTOM, Eq. 48)",
                d.point.mach, d.point.flight_level
            ),
            d.point.mach,
            d.point.flight_level,
        )],
        mach_range: (0.2, m_max),
        flight_level_range: (0.0, fl_top),
    };
    draw_envelope(&args.output, &plot)?;
    println!("wrote {}", args.output.display());
    Ok(())
}

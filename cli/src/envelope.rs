//! `psmodel envelope`: flight level against Mach with the operating limits of Section 5
//! (like the paper's Figs 5–7), drawn as SVG from `psmodel::limits::Envelope`.

use super::common::DatabaseArgs;
use super::plot::{draw_envelope, Curve, EnvelopeCurves, Line};
use psmodel::aircraft::{MAX_MASS_FRACTION, MIN_MASS_FRACTION};
use psmodel::engine::MIN_ENGINE_MACH;
use psmodel::error::MessageValue;
use psmodel::limits::{design_optimum, Envelope, ATC_SPEED_LIMIT_BELOW_FL};
use psmodel::performance::CLEAN_CONFIGURATION_MIN_FL;
use psmodel::ranges;
use psmodel::Atmosphere;
use std::path::PathBuf;

/// Arguments of `psmodel envelope`.
#[derive(clap::Args)]
pub struct Args {
    /// ICAO aircraft type, e.g. A320.
    #[arg(long)]
    pub aircraft: String,
    /// Mass as a fraction of the maximum take-off mass (Eq. 49).
    #[arg(long, conflicts_with = "mass_kg", allow_negative_numbers = true)]
    pub mass_fraction: Option<f64>,
    /// Mass, kg.
    #[arg(long, allow_negative_numbers = true)]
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
        (Some(m), _) => {
            ac.check_mass(m).map_err(|_| {
                let m = MessageValue(m);
                let (min, max) = ac.mass_range_kg();
                format!(
                    "--mass-kg = {m} is invalid (allowed: {min:.0} to {max:.0} kg, {} to {} times the {} MTOM)",
                    MIN_MASS_FRACTION,
                    MAX_MASS_FRACTION,
                    ac.icao()
                )
            })?;
            m
        }
        // The model's own mass range (`Aircraft::check_mass`: 0.2 to 1.5 MTOM and
        // `ranges::MASS_KG`), as for --mass-kg.
        (None, Some(f)) => {
            let m = f * ac.mtom_kg;
            ac.check_mass(m).map_err(|_| {
                format!(
                    "--mass-fraction = {} is invalid (allowed: {MIN_MASS_FRACTION} to {MAX_MASS_FRACTION} of the {} MTOM)",
                    MessageValue(f),
                    ac.icao()
                )
            })?;
            m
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
    // From the lowest Mach of the engine fit (Eqs 26–28) to just past M_MO, within the
    // model's Mach range.
    let m_max = (r.m_mo + 0.04).min(ranges::MACH.max);
    let mut machs: Vec<f64> = (0..)
        .map(|i| MIN_ENGINE_MACH + i as f64 * MACH_STEP)
        .take_while(|m| *m <= m_max + 1e-9)
        .collect();
    // M_MO itself, where the manoeuvre boundary's range ends.
    if let Some(k) = machs.iter().position(|m| *m > r.m_mo) {
        if (machs[k - 1] - r.m_mo).abs() > 1e-9 {
            machs.insert(k, r.m_mo);
        }
    }
    let fl_top = (r.fl_mo + 60.0).max(450.0);
    let within = |fl: f64| fl.is_finite() && (0.0..=fl_top).contains(&fl);

    // Appendix D's boundary holds above 3,000 ft and up to M_MO (Eq. D4): solid there,
    // dashed beyond.
    let (manoeuvre, manoeuvre_outside) = split_runs(
        machs
            .iter()
            .map(|&m| (m, env.manoeuvre_max_flight_level(m)))
            .filter(|(_, fl)| within(*fl)),
        |(m, fl)| fl >= CLEAN_CONFIGURATION_MIN_FL && m <= r.m_mo + 1e-12,
    );
    let ceiling: Vec<(f64, f64)> = machs
        .iter()
        .filter_map(|&m| env.service_ceiling_flight_level(m).map(|fl| (m, fl)))
        // (The top of the model's range means "climbs everywhere": no ceiling drawn.)
        .filter(|(_, fl)| within(*fl) && *fl < ranges::FLIGHT_LEVEL.max)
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

    let curve = |label: String, segments: Vec<Vec<(f64, f64)>>, colour, line| Curve {
        label,
        segments,
        colour,
        line,
    };
    let mut curves = vec![
        curve(
            "manoeuvre boundary, 1.3 g (Eq. 47, App. D)".to_string(),
            manoeuvre,
            0,
            Line::Thick,
        ),
        curve(
            "manoeuvre boundary outside App. D's range (below FL 30, above MMO)".to_string(),
            manoeuvre_outside,
            0,
            Line::Dashed,
        ),
        curve(
            "service ceiling, 300 ft/min (Eq. E2)".to_string(),
            vec![ceiling],
            1,
            Line::Thick,
        ),
        curve(
            format!("cabin-pressure limit, FL {cabin:.0} (Eq. 58)"),
            vec![vec![(machs[0], cabin), (m_max, cabin)]],
            2,
            Line::Thin,
        ),
        curve(
            format!(
                "VMO {:.0} kt EAS / MMO {:.2} (Eqs 59-63)",
                env.max_eas_m_s() / psmodel::constants::KNOT_M_S,
                r.m_mo
            ),
            vec![max_speed],
            3,
            Line::Thick,
        ),
        curve(
            "250 kt CAS below FL 100 (Eq. 64)".to_string(),
            vec![atc],
            4,
            Line::Thin,
        ),
    ];
    for c in &mut curves {
        c.segments.retain(|s| s.len() >= 2);
    }
    curves.retain(|c| !c.segments.is_empty());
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
    super::flight::write_ignoring_broken_pipe(
        &mut std::io::stdout().lock(),
        &format!("wrote {}\n", args.output.display()),
    )
}

type Polyline = Vec<(f64, f64)>;

/// Splits a polyline into runs inside and outside a region; neighbouring runs share
/// their end point so that the drawn line has no hole.
fn split_runs(
    points: impl Iterator<Item = (f64, f64)>,
    inside: impl Fn((f64, f64)) -> bool,
) -> (Vec<Polyline>, Vec<Polyline>) {
    let (mut ins, mut outs): (Vec<Polyline>, Vec<Polyline>) = (vec![], vec![]);
    let mut last: Option<((f64, f64), bool)> = None;
    for p in points {
        let here = inside(p);
        let runs = if here { &mut ins } else { &mut outs };
        match last {
            Some((_, was)) if was == here => {
                if let Some(run) = runs.last_mut() {
                    run.push(p);
                }
            }
            Some((q, _)) => runs.push(vec![q, p]),
            None => runs.push(vec![p]),
        }
        last = Some((p, here));
    }
    (ins, outs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_share_their_ends() {
        let pts = [
            (0.0, 10.0),
            (1.0, 40.0),
            (2.0, 50.0),
            (3.0, 20.0),
            (4.0, 10.0),
        ];
        let (ins, outs) = split_runs(pts.into_iter(), |(_, y)| y >= 30.0);
        assert_eq!(ins, vec![vec![(0.0, 10.0), (1.0, 40.0), (2.0, 50.0)]]);
        assert_eq!(
            outs,
            vec![
                vec![(0.0, 10.0)],
                vec![(2.0, 50.0), (3.0, 20.0), (4.0, 10.0)]
            ]
        );
    }
}

//! `psmodel aircraft`: the types in the database with key data.

use super::common::DatabaseArgs;

/// Arguments of `psmodel aircraft`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub database: DatabaseArgs,
    /// Print every column of every type as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> Result<(), String> {
    let db = args.database.load()?;
    if args.json {
        let rows: Vec<serde_json::Value> = db
            .iter()
            .map(|a| {
                let mut v = serde_json::to_value(&a.record).expect("records serialise");
                v["mtom_kg"] = serde_json::json!(a.mtom_kg);
                v["aspect_ratio"] = serde_json::json!(a.aspect_ratio);
                v
            })
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    println!(
        "{:<5} {:>9} {:>8} {:>6} {:>5} {:>6} {:>6} {:>5} {:>5} {:>5} {:>8}",
        "type",
        "MTOM_kg",
        "S_m2",
        "span_m",
        "BPR",
        "M_DO",
        "CL_DO",
        "ηo_DO",
        "FL_MO",
        "M_MO",
        "winglets"
    );
    for a in db.iter() {
        let r = &a.record;
        println!(
            "{:<5} {:>9.0} {:>8.1} {:>6.2} {:>5.1} {:>6.3} {:>6.3} {:>5.3} {:>5.0} {:>5.2} {:>8}",
            r.icao,
            a.mtom_kg,
            r.wing_area_m2,
            r.wing_span_m,
            r.nominal_bpr,
            r.m_do,
            r.c_l_do,
            r.eta_o_do,
            r.fl_mo,
            r.m_mo,
            if r.winglets == 1 { "yes" } else { "no" }
        );
    }
    println!(
        "{} aircraft types (Poll & Schumann 2025, Tables 1 and 2)",
        db.len()
    );
    Ok(())
}

//! `psmodel flight` (being built; see the flight-profile issue).

/// Arguments of `psmodel flight`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<(), String> {
    Err("psmodel flight is not built yet".into())
}

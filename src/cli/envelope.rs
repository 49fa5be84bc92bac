//! `psmodel envelope` (being built; see the flight-profile issue).

/// Arguments of `psmodel envelope`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<(), String> {
    Err("psmodel envelope is not built yet".into())
}

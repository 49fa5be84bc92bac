//! `psmodel point`.

/// Arguments of `psmodel point`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<(), String> {
    Err("psmodel point is not built yet".into())
}

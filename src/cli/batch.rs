//! `psmodel batch`.

/// Arguments of `psmodel batch`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<(), String> {
    Err("psmodel batch is not built yet".into())
}

//! `psmodel aircraft`.

/// Arguments of `psmodel aircraft`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<(), String> {
    Err("psmodel aircraft is not built yet".into())
}

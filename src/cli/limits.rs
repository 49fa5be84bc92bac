//! `psmodel limits`.

/// Arguments of `psmodel limits`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<(), String> {
    Err("psmodel limits is not built yet".into())
}

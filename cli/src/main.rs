//! `psmodel` — the command-line face of the Poll–Schumann model.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

// The subcommands: thin adapters over the library (no physics here).
mod aircraft;
mod batch;
mod common;
mod envelope;
mod fleet;
mod flight;
mod limits;
mod number;
mod plot;
mod point;
mod table_input;
mod table_output;

#[derive(Parser)]
#[command(
    name = "psmodel",
    version,
    about = "Poll-Schumann aircraft performance model (Aeronaut. J. 2025, part 3)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the aircraft types in the database with key data.
    Aircraft(aircraft::Args),
    /// Evaluate one flight point and show every intermediate quantity.
    Point(point::Args),
    /// Evaluate every row of a CSV file (one output row per input row).
    Batch(batch::Args),
    /// Operating-envelope figures for an aircraft and mass.
    Limits(limits::Args),
    /// Fuel, thrust and efficiency along a recorded or planned trajectory.
    Flight(flight::Args),
    /// Fuel and emissions inventory of many flights (rows of many aircraft).
    Fleet(fleet::Args),
    /// Draw the operating envelope (flight level against Mach) as SVG.
    Envelope(envelope::Args),
}

fn main() -> ExitCode {
    // Writing into a closed pipe (`psmodel aircraft | head`) ends the program quietly, as
    // Unix tools do, instead of panicking in `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Aircraft(a) => aircraft::run(a),
        Command::Point(a) => point::run(a),
        Command::Batch(a) => batch::run(a),
        Command::Limits(a) => limits::run(a),
        Command::Flight(a) => flight::run(a),
        Command::Fleet(a) => fleet::run(a),
        Command::Envelope(a) => envelope::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("psmodel: error: {message}");
            ExitCode::from(2)
        }
    }
}

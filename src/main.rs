//! `psmodel` — the command-line face of the Poll–Schumann model.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cli;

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
    Aircraft(cli::aircraft::Args),
    /// Evaluate one flight point and show every intermediate quantity.
    Point(cli::point::Args),
    /// Evaluate every row of a CSV file (one output row per input row).
    Batch(cli::batch::Args),
    /// Operating-envelope figures for an aircraft and mass.
    Limits(cli::limits::Args),
    /// Fuel, thrust and efficiency along a recorded or planned trajectory.
    Flight(cli::flight::Args),
    /// Draw the operating envelope (flight level against Mach) as SVG.
    Envelope(cli::envelope::Args),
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
        Command::Aircraft(a) => cli::aircraft::run(a),
        Command::Point(a) => cli::point::run(a),
        Command::Batch(a) => cli::batch::run(a),
        Command::Limits(a) => cli::limits::run(a),
        Command::Flight(a) => cli::flight::run(a),
        Command::Envelope(a) => cli::envelope::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("psmodel: error: {message}");
            ExitCode::from(2)
        }
    }
}

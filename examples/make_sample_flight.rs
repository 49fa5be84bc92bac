//! Writes the embedded sample trajectory, `data/sample_flight.csv`: a synthetic A320
//! flight of about two hours recorded at 1 Hz with recorder-like noise, quantisation and
//! four typical defects (see `psmodel::trajectory::synthetic` for the full description).
//!
//! Run from the repository root: `cargo run --example make_sample_flight`.
//! The test `sample_flight_file_is_regenerated_exactly` fails if the file and this
//! program disagree.

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "data/sample_flight.csv".to_string());
    let text = psmodel::trajectory::synthetic::sample_flight_csv();
    if let Err(e) = std::fs::write(&path, &text) {
        eprintln!("make_sample_flight: {path}: {e}");
        std::process::exit(1);
    }
    eprintln!("wrote {path}: {} rows", text.lines().count() - 1);
}

//! Times the whole-flight pipeline in process on a CSV record (default: the sample
//! flight), thread CPU time per run, best of N. For profiling, not a test.
//! `cargo run --release --example flight_timing -- [FILE] [RUNS]`
use psmodel::aircraft::AircraftDatabase;
use psmodel::trajectory::{run_trajectory, ColumnMap, Sample, TrajectoryOptions};

fn thread_cpu_s() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// One run, a function of its own for `valgrind --toggle-collect=*one_run*`.
#[inline(never)]
fn one_run(
    ac: &psmodel::aircraft::Aircraft,
    mass: f64,
    samples: &[Sample],
) -> (
    Vec<psmodel::trajectory::PointOutput>,
    psmodel::trajectory::Summary,
) {
    run_trajectory(
        ac,
        mass,
        samples.iter().cloned(),
        TrajectoryOptions::default(),
    )
    .unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).map_or("data/sample_flight.csv", |s| s.as_str());
    let runs: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(50);
    let text = std::fs::read_to_string(path).expect("read");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let map = ColumnMap::from_header(&header).expect("columns");
    let samples: Vec<Sample> = lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            map.parse_row(|i| cells.get(i).copied())
        })
        .collect();
    let ac = AircraftDatabase::embedded().get("A320").unwrap();
    let mass = 0.8 * ac.mtom_kg;
    let mut best = f64::INFINITY;
    let mut fuel = 0.0;
    for _ in 0..runs {
        let t0 = thread_cpu_s();
        let (out, summary) = one_run(ac, mass, &samples);
        let dt = thread_cpu_s() - t0;
        best = best.min(dt);
        fuel = summary.trip_fuel_kg;
        std::hint::black_box(out);
    }
    println!(
        "{} points: best {:.3} ms ({:.0} ns/point), trip fuel {:.9} kg",
        samples.len(),
        best * 1e3,
        best * 1e9 / samples.len() as f64,
        fuel
    );
}

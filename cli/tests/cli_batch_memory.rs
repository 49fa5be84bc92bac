//! Memory of `psmodel batch` follows the data, not the longest row: a 64 MiB cell costs
//! no more than a short file. (Its own test binary: the peak resident size of the
//! children of this process is measured.)

use std::io::Write;
use std::process::Command;

/// Largest resident set of the waited-for children of this process, kB.
fn children_peak_rss_kb() -> i64 {
    // SAFETY: getrusage writes into the zeroed struct it is given.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: as above.
    assert_eq!(
        unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) },
        0
    );
    usage.ru_maxrss
}

#[test]
fn a_64_mib_cell_does_not_cost_its_size_in_memory() {
    let dir = std::env::temp_dir().join(format!("psm_batch_memory_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("in.csv");
    // Written in pieces, so that this process stays small too (a child starts with the
    // resident size of its parent).
    let mut file = std::io::BufWriter::new(std::fs::File::create(&input).unwrap());
    file.write_all(b"aircraft,mass_kg,mach,flight_level,note\nA320,65000,0.78,350,")
        .unwrap();
    let piece = vec![b'n'; 1 << 20];
    for _ in 0..64 {
        file.write_all(&piece).unwrap();
    }
    file.write_all(&b"\nA320,65000,0.78,350,x\n".repeat(2000))
        .unwrap();
    file.flush().unwrap();
    drop(file);
    let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
        .arg("batch")
        .arg(&input)
        .arg("-o")
        .arg(dir.join("out.csv"))
        .output()
        .expect("psmodel runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("2001 rows, 2000 ok, 1 with errors"),
        "{stderr}"
    );
    // The cell alone is 65,536 kB; the program runs in a few MB. 24 MB leaves room for
    // the allocator and the reader's 1 MiB row buffer.
    let peak_kb = children_peak_rss_kb();
    assert!(peak_kb < 24_000, "peak resident size {peak_kb} kB");
    std::fs::remove_dir_all(&dir).ok();
}

//! Numbers in error messages of the CLI: a huge or tiny argument is shown in scientific
//! notation (`psmodel::error::MessageValue`), so a message stays short and still names
//! the option.

#[test]
fn cli_arguments_huge_or_tiny_are_short_in_messages() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["flight", "--initial-mass-kg", "1e300"],
            "--initial-mass-kg = 1e300 is invalid (allowed: 22065 to 110323 kg",
        ),
        (
            &["flight", "--smoothing-s=-2.5e-200"],
            "--smoothing-s = -2.5e-200 is invalid",
        ),
        (
            &["envelope", "--aircraft", "A320", "--mass-kg", "1e300"],
            "--mass-kg = 1e300 is invalid (allowed: 14710 to 110323 kg",
        ),
        (
            &["envelope", "--aircraft", "A320", "--mass-fraction", "3e15"],
            "--mass-fraction = 3e15 is invalid",
        ),
    ];
    for (args, expected) in cases {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_psmodel"))
            .args(args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(err.len() < 300, "{args:?}: {} bytes: {err}", err.len());
    }
}

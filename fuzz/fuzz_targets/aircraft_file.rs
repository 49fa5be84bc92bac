//! The aircraft database: a user's CSV (arbitrary text) and look-ups of arbitrary codes.
//! A database that loads holds only valid aircraft, each found by its own code; an error
//! names something (never an empty message, never the fake cell "row 0").
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel::AircraftDatabase;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    if mode % 2 == 0 {
        // A code looked up in the embedded database.
        match AircraftDatabase::embedded().get(text) {
            Ok(a) => assert!(a.icao().eq_ignore_ascii_case(text.trim())),
            Err(e) => assert!(e.to_string().len() < 200, "{e}"),
        }
        return;
    }
    match AircraftDatabase::from_csv_str(text) {
        Ok(db) => {
            assert!(!db.is_empty());
            for a in db.iter() {
                assert!(a.mtom_kg.is_finite() && a.mtom_kg > 0.0, "{a:?}");
                assert!(a.aspect_ratio.is_finite() && a.x_do.is_finite(), "{a:?}");
                assert_eq!(db.get(a.icao()).unwrap().icao(), a.icao());
            }
        }
        Err(e) => {
            let m = e.to_string();
            assert!(!m.is_empty() && !m.contains("row 0"), "{m}");
        }
    }
});

//! `capi/src/aircraft_info.rs` is generated from the core's table of the aircraft
//! record's columns (`psmodel::aircraft::NUMERIC_COLUMNS`): cbindgen needs the C struct
//! written out in the source, so this test writes it (the integer columns first, then
//! the real ones, each in CSV order, then the derived quantities) and fails when the
//! committed file differs (regenerate with
//! `cargo test -p psmodel-capi regenerate -- --ignored`, which also regenerates the
//! header).

use super::flags_mirror::{assert_generated, doc, write_generated};
use psmodel::aircraft::NUMERIC_COLUMNS;
use std::fmt::Write;

/// The quantities derived from the record that `PsmAircraftInfo` also carries: name,
/// doc, and how they are read from `aircraft`.
const DERIVED: [(&str, &str, &str); 4] = [
    (
        "mtom_kg",
        "Maximum take-off mass from ψ₆, Eq. (49), kg.",
        "aircraft.mtom_kg",
    ),
    (
        "aspect_ratio",
        "Aspect ratio s²/S_ref, Eq. (31), dimensionless.",
        "aircraft.aspect_ratio",
    ),
    (
        "reference_length_m",
        "Characteristic length S_ref^½ of Eq. (34), m.",
        "aircraft.reference_length_m",
    ),
    (
        "max_operating_eas_m_s",
        "Maximum operating equivalent airspeed (V_EAS)_MO, Eq. (63), m/s.",
        "max_operating_eas_m_s(aircraft)",
    ),
];

/// The text of `capi/src/aircraft_info.rs`.
pub fn aircraft_info_source() -> String {
    let mut out = String::from(
        "//! The aircraft record as a C struct. Generated from the core's column table\n\
         //! (`psmodel::aircraft::NUMERIC_COLUMNS`) by `capi/src/tests/aircraft_mirror.rs`;\n\
         //! do not edit: regenerate with `cargo test -p psmodel-capi regenerate -- --ignored`.\n\n\
         use psmodel::aircraft::Aircraft;\n\
         use psmodel::limits::max_operating_eas_m_s;\n\n",
    );
    let columns: Vec<_> = NUMERIC_COLUMNS
        .iter()
        .filter(|c| c.integer)
        .chain(NUMERIC_COLUMNS.iter().filter(|c| !c.integer))
        .collect();
    doc(
        &mut out,
        "",
        "Every value of one aircraft's row of Tables 1 and 2 (units as in data/aircraft.csv; \
         the integer columns first) and the quantities derived from it.",
    );
    out.push_str("#[repr(C)]\n#[derive(Debug, Clone, Copy, PartialEq, Default)]\n");
    out.push_str("pub struct PsmAircraftInfo {\n");
    for c in &columns {
        doc(&mut out, "    ", c.doc.trim());
        let ty = if c.integer { "u32" } else { "f64" };
        let _ = writeln!(out, "    pub {}: {ty},", c.name);
    }
    for (name, text, _) in DERIVED {
        doc(&mut out, "    ", text);
        let _ = writeln!(out, "    pub {name}: f64,");
    }
    out.push_str("}\n\nimpl PsmAircraftInfo {\n");
    out.push_str("    /// The values of `aircraft`.\n");
    out.push_str("    pub fn of(aircraft: &Aircraft) -> PsmAircraftInfo {\n");
    out.push_str("        let r = &aircraft.record;\n        PsmAircraftInfo {\n");
    for c in &columns {
        if c.integer {
            let _ = writeln!(out, "            {0}: u32::from(r.{0}),", c.name);
        } else {
            let _ = writeln!(out, "            {0}: r.{0},", c.name);
        }
    }
    for (name, _, expr) in DERIVED {
        let _ = writeln!(out, "            {name}: {expr},");
    }
    out.push_str("        }\n    }\n}\n");
    out
}

/// Writes the generated file (called by `regenerate`).
pub fn write_aircraft_info_source() {
    write_generated("aircraft_info.rs", &aircraft_info_source());
}

#[test]
fn aircraft_info_source_is_generated_from_the_core_table() {
    assert_generated("aircraft_info.rs", &aircraft_info_source());
}

//! The committed C header is exactly what cbindgen generates from capi/src/ now, and its
//! version macros match Cargo.toml.

use std::path::PathBuf;

/// The `capi` package.
fn package() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The repository (the header lives in its `include/`).
fn root() -> PathBuf {
    package().join("..")
}

fn generate() -> String {
    let config = cbindgen::Config::from_file(package().join("cbindgen.toml"))
        .expect("cbindgen.toml is readable");
    // Only this package is parsed, so nothing of the core leaks into the header.
    let bindings = cbindgen::Builder::new()
        .with_src(package().join("src/lib.rs"))
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("the header is UTF-8")
}

fn committed() -> String {
    std::fs::read_to_string(root().join("include/psmodel.h")).expect("include/psmodel.h exists")
}

#[test]
fn committed_header_is_up_to_date() {
    let fresh = generate();
    let old = committed();
    if fresh != old {
        let line = fresh
            .lines()
            .zip(old.lines())
            .position(|(a, b)| a != b)
            .map_or(fresh.lines().count().min(old.lines().count()), |i| i)
            + 1;
        panic!(
            "include/psmodel.h is out of date (first difference at line {line}); regenerate \
             it with `cargo test -p psmodel-capi regenerate -- --ignored`"
        );
    }
}

/// Writes the header (run on purpose, never in the normal test run).
#[test]
#[ignore]
fn regenerate() {
    // The generated Rust mirror first: the header is generated from the source files.
    super::flags_mirror::write_flags_source();
    super::aircraft_mirror::write_aircraft_info_source();
    std::fs::write(root().join("include/psmodel.h"), generate()).unwrap();
}

/// The value of `#define NAME value` in the header.
fn define(header: &str, name: &str) -> String {
    let prefix = format!("#define {name} ");
    header
        .lines()
        .find_map(|l| l.strip_prefix(&prefix))
        .unwrap_or_else(|| panic!("{name} is not defined in the header"))
        .trim()
        .to_string()
}

#[test]
fn version_macros_match_cargo_toml() {
    let h = committed();
    assert_eq!(
        define(&h, "PSM_VERSION_MAJOR"),
        env!("CARGO_PKG_VERSION_MAJOR")
    );
    assert_eq!(
        define(&h, "PSM_VERSION_MINOR"),
        env!("CARGO_PKG_VERSION_MINOR")
    );
    assert_eq!(
        define(&h, "PSM_VERSION_PATCH"),
        env!("CARGO_PKG_VERSION_PATCH")
    );
    assert_eq!(
        define(&h, "PSM_VERSION_STRING"),
        format!("\"{}\"", env!("CARGO_PKG_VERSION"))
    );
    assert_eq!(crate::version::VERSION_NUMBER, crate::psm_version_number());
}

/// The field names of `typedef struct NAME { ... } NAME;` in the header.
fn struct_fields(header: &str, name: &str) -> Vec<String> {
    let start = header
        .find(&format!("typedef struct {name} {{"))
        .unwrap_or_else(|| panic!("struct {name} not in the header"));
    let body = &header[start..];
    let end = body.find(&format!("}} {name};")).unwrap();
    body[..end]
        .lines()
        .skip(1)
        .map(str::trim)
        .filter(|l| l.ends_with(';') && !l.starts_with('*') && !l.starts_with("/*"))
        .map(|l| {
            l.trim_end_matches(';')
                .rsplit([' ', '*'])
                .next()
                .unwrap()
                .to_string()
        })
        .collect()
}

/// `NAME = value` lines of an enum in the header.
fn enum_values(header: &str, name: &str) -> Vec<(String, u64)> {
    let start = header.find(&format!("enum {name}\n")).unwrap();
    let body = &header[start..];
    let end = body.find("};").unwrap();
    body[..end]
        .lines()
        .map(str::trim)
        .filter_map(|l| {
            let (n, v) = l.trim_end_matches(',').split_once(" = ")?;
            let v = v.trim_matches(|c| c == '(' || c == ')');
            let value = match v.split_once(" << ") {
                Some((a, b)) => a.parse::<u64>().unwrap() << b.parse::<u64>().unwrap(),
                None => v.parse().unwrap(),
            };
            Some((n.to_string(), value))
        })
        .collect()
}

#[test]
fn flag_names_and_bits_are_the_cores() {
    let h = committed();
    let model = enum_values(&h, "PsmModelFlag");
    assert_eq!(model.len(), psmodel::ModelFlags::ALL.len());
    for (flag, name) in psmodel::ModelFlags::ALL {
        let c_name = format!("PSM_MODEL_FLAG_{}", name.to_uppercase());
        assert!(
            model.contains(&(c_name.clone(), u64::from(flag.bits()))),
            "{c_name} = {} missing",
            flag.bits()
        );
    }
    let limits = enum_values(&h, "PsmLimitFlag");
    assert_eq!(limits.len(), psmodel::LimitFlags::ALL.len());
    for (flag, name) in psmodel::LimitFlags::ALL {
        let c_name = format!("PSM_LIMIT_FLAG_{}", name.to_uppercase());
        assert!(
            limits.contains(&(c_name.clone(), u64::from(flag.bits()))),
            "{c_name}"
        );
    }
    let status = enum_values(&h, "PsmStatus");
    assert_eq!(status.len(), crate::PsmStatus::ALL.len());
    assert!(status.contains(&("PSM_OK".into(), 0)));
    assert!(status.contains(&("PSM_ERR_INTERNAL".into(), 99)));
}

/// Leaf field names of a Debug-printed struct (nested structs flattened).
fn debug_leaves(debug: &str) -> Vec<String> {
    let mut out = Vec::new();
    for part in debug.split([',', '{']) {
        if let Some((name, value)) = part.split_once(": ") {
            let name = name.trim().rsplit(' ').next().unwrap().to_string();
            let value = value.trim();
            if !value.ends_with('{') && !value.chars().next().unwrap().is_uppercase()
                || value.starts_with("ModelFlags")
            {
                out.push(name);
            }
        }
    }
    out
}

#[test]
fn every_core_result_quantity_is_in_the_c_result_and_the_batch_output() {
    let h = committed();
    let result = struct_fields(&h, "PsmPointResult");
    let batch = struct_fields(&h, "PsmBatchOutput");
    // The batch output has a column for every result field, plus status and limits.
    let mut expected = vec!["status".to_string(), "limit_flags".to_string()];
    expected.extend(result.iter().cloned());
    assert_eq!(batch, expected);
    // Every leaf of the core's PointResult has a C field (renamed where the C name
    // must say more, or dropped where it duplicates a top-level field).
    let a = psmodel::AircraftDatabase::embedded().get("A320").unwrap();
    let p = psmodel::evaluate(
        a,
        &psmodel::FlightState::steady(65_000.0, 0.78, 350.0),
        &psmodel::ModelOptions::default(),
    )
    .unwrap();
    let leaves = debug_leaves(&format!("{p:?}"));
    assert!(leaves.len() >= 30, "{leaves:?}");
    for leaf in leaves {
        let c_name = match leaf.as_str() {
            "best_efficiency" => "best_overall_efficiency",
            "flags" => "model_flags",
            // efficiency.overall_efficiency is the engine map's value.
            "overall_efficiency" => "map_overall_efficiency",
            other => other,
        };
        assert!(
            result.iter().any(|f| f == c_name),
            "core field {leaf} has no C field"
        );
    }
}

#[test]
fn every_symbol_has_the_prefix() {
    let h = committed();
    for line in h.lines() {
        if let Some(rest) = line.strip_prefix("typedef struct ") {
            assert!(rest.starts_with("Psm"), "{line}");
        }
        if line.starts_with("enum ") {
            assert!(line.starts_with("enum Psm"), "{line}");
        }
        if let Some(rest) = line.strip_prefix("#define ") {
            // Macros, and the aliases of the 0.2 names (`#define psm_old psm_new`).
            let alias = rest.split(' ').collect::<Vec<_>>();
            assert!(
                rest.starts_with("PSM")
                    || (alias.len() == 2 && alias.iter().all(|n| n.starts_with("psm_"))),
                "{line}"
            );
        }
        let declaration = !line.starts_with([' ', '#', '/', '*', '}']);
        if declaration && line.contains('(') {
            let name = line
                .split('(')
                .next()
                .unwrap()
                .rsplit(['*', ' '])
                .next()
                .unwrap();
            assert!(name.starts_with("psm_"), "{line}");
        }
    }
    assert!(h.contains("#ifndef PSMODEL_H") && h.contains("extern \"C\" {"));
}

//! modelDescription.xml, written with quick-xml from the variable table, and the GUID.
//!
//! The GUID is a 128-bit FNV-1a hash of the description written with an empty GUID:
//! any change to a variable, unit or capability changes it, and the binary (which
//! computes the same hash) refuses an XML of another build at fmi2Instantiate.

use crate::variables::{
    start_item_value, Causality, EnumType, Start, VarType, Variable, ENUM_TYPES, LOG_CATEGORIES,
    MODEL_IDENTIFIER, MODEL_NAME, UNITS, VARIABLES, VR_FUEL_BURNED, VR_INITIAL_MASS, VR_MASS,
};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::io;
use std::sync::OnceLock;

/// Crate version, written into the XML (`version`, `generationTool`).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Default experiment written into the XML: one hour of flight in 10 s steps.
pub const DEFAULT_START_TIME_S: f64 = 0.0;
pub const DEFAULT_STOP_TIME_S: f64 = 3600.0;
pub const DEFAULT_STEP_SIZE_S: f64 = 10.0;

/// Length of a GUID string, `{8-4-4-4-12}`.
const GUID_LEN: usize = 38;

/// The GUID of this build (computed once, kept in static storage: no heap, so nothing
/// is left behind when the library is unloaded).
pub fn guid() -> &'static str {
    static GUID: OnceLock<[u8; GUID_LEN]> = OnceLock::new();
    hash_of_description(&GUID, write_xml)
}

/// The hash, as a GUID string, of the description that `write` gives with an empty
/// identifier; computed once into `cell`.
fn hash_of_description(
    cell: &'static OnceLock<[u8; GUID_LEN]>,
    write: fn(&str) -> io::Result<String>,
) -> &'static str {
    let bytes = cell.get_or_init(|| {
        let text = write("").expect("writing XML to memory cannot fail");
        let mut out = [0; GUID_LEN];
        out.copy_from_slice(format_guid(fnv1a_128(text.as_bytes())).as_bytes());
        out
    });
    std::str::from_utf8(bytes).unwrap_or_default()
}

/// The complete modelDescription.xml of this build.
pub fn model_description_xml() -> String {
    write_xml(guid()).expect("writing XML to memory cannot fail")
}

fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

fn format_guid(h: u128) -> String {
    let s = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
}

/// Shortest decimal that reads back as the same f64 (never NaN/INF: table values).
fn real(x: f64) -> String {
    debug_assert!(x.is_finite());
    format!("{x}")
}

fn boolean(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

/// What the FMI 2.0 and 3.0 descriptions share: the attributes of the root element
/// after the version and the build's identifier, and its first children in order.
fn write_root(
    w: &mut Writer<Vec<u8>>,
    fmi_version: &str,
    identifier: (&str, &str),
    extra: &[(&str, &str)],
    inner: impl FnOnce(&mut Writer<Vec<u8>>) -> io::Result<()>,
) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let description = format!(
        "Poll-Schumann aircraft performance model (Aeronautical Journal 2025, part 3): \
         thrust, engine efficiency and fuel flow from the flight state, with the mass \
         integrated over the simulation (psmodel {VERSION})"
    );
    let tool = format!("psmodel-fmu {VERSION}");
    w.create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", fmi_version),
            ("modelName", MODEL_NAME),
            identifier,
            ("description", description.as_str()),
            ("version", VERSION),
            ("license", "MIT OR Apache-2.0"),
            ("generationTool", tool.as_str()),
            ("variableNamingConvention", "flat"),
        ])
        .with_attributes(extra.iter().copied())
        .write_inner_content(inner)?;
    Ok(())
}

/// The finished document: the writer's bytes and a final newline.
fn finish(w: Writer<Vec<u8>>) -> io::Result<String> {
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    String::from_utf8(bytes).map_err(io::Error::other)
}

fn write_xml(guid: &str) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_root(
        &mut w,
        "2.0",
        ("guid", guid),
        &[("numberOfEventIndicators", "0")],
        |w| {
            write_co_simulation(w)?;
            write_units(w)?;
            write_type_definitions(w)?;
            write_log_categories(w)?;
            write_default_experiment(w)?;
            write_variables(w)?;
            write_structure(w)
        },
    )?;
    finish(w)
}

fn write_co_simulation(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    // Honest flags: any step size (the model is algebraic plus an ODE integrated with
    // sub-steps), linear input interpolation (first input derivatives), no output
    // derivatives, FMU state supported;
    // Rust allocates with its own allocator, hence canNotUseMemoryManagementFunctions.
    w.create_element("CoSimulation")
        .with_attributes([
            ("modelIdentifier", MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "true"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ])
        .write_empty()?;
    Ok(())
}

fn write_units(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for u in UNITS {
                w.create_element("Unit")
                    .with_attribute(("name", u.name))
                    .write_inner_content(|w| {
                        let exps: Vec<(String, String)> = u
                            .base
                            .iter()
                            .map(|(k, e)| (k.to_string(), e.to_string()))
                            .collect();
                        let mut el = w.create_element("BaseUnit");
                        for (k, e) in &exps {
                            el = el.with_attribute((k.as_str(), e.as_str()));
                        }
                        if u.factor != 1.0 {
                            el = el.with_attribute(("factor", real(u.factor).as_str()));
                        }
                        el.write_empty()?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// One `<SimpleType>` per Enumeration, its items from their source (the aircraft from
/// the embedded database).
fn write_type_definitions(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("TypeDefinitions")
        .write_inner_content(|w| {
            for t in ENUM_TYPES {
                w.create_element("SimpleType")
                    .with_attributes([("name", t.name()), ("description", t.description())])
                    .write_inner_content(|w| {
                        w.create_element("Enumeration")
                            .write_inner_content(|w| write_items(w, t))?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// The `<Item>`s of an Enumeration type (FMI 2.0 and 3.0 alike).
fn write_items(w: &mut Writer<Vec<u8>>, t: EnumType) -> io::Result<()> {
    for item in t.items() {
        let value = item.value.to_string();
        w.create_element("Item")
            .with_attributes([
                ("name", item.name),
                ("value", value.as_str()),
                ("description", item.description.as_str()),
            ])
            .write_empty()?;
    }
    Ok(())
}

fn write_log_categories(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, description) in LOG_CATEGORIES {
            w.create_element("Category")
                .with_attributes([("name", name), ("description", description)])
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn write_default_experiment(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("DefaultExperiment")
        .with_attributes([
            ("startTime", real(DEFAULT_START_TIME_S).as_str()),
            ("stopTime", real(DEFAULT_STOP_TIME_S).as_str()),
            ("stepSize", real(DEFAULT_STEP_SIZE_S).as_str()),
        ])
        .write_empty()?;
    Ok(())
}

/// Attributes of a variable (its type element in FMI 2.0), each as written.
type Attributes = Vec<(&'static str, String)>;

/// What the quantity is: declared type, unit, relativeQuantity.
fn quantity_attributes(v: &Variable) -> Attributes {
    let mut attrs = Attributes::new();
    if let VarType::Enumeration(t) = v.var_type {
        attrs.push(("declaredType", t.name().to_string()));
    }
    if let Some(u) = v.unit {
        attrs.push(("unit", u.to_string()));
    }
    if v.relative_quantity() {
        attrs.push(("relativeQuantity", "true".to_string()));
    }
    attrs
}

/// The declared range: min, max.
fn range_attributes(v: &Variable) -> Attributes {
    let mut attrs = Attributes::new();
    if let Some(m) = v.min {
        attrs.push(("min", real(m)));
    }
    if let Some(m) = v.max {
        attrs.push(("max", real(m)));
    }
    attrs
}

/// The start value as an attribute value (an Enumeration's by its item value).
fn start_value(v: &Variable) -> Option<String> {
    match v.start {
        Start::None => None,
        Start::Real(x) => Some(real(x)),
        Start::Boolean(b) => Some(boolean(b).to_string()),
        Start::String(s) => Some(s.to_string()),
        Start::Item(_) => Some(
            start_item_value(v)
                .expect("start item exists (tested)")
                .to_string(),
        ),
    }
}

fn write_variables(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("ModelVariables")
        .write_inner_content(|w| {
            for v in &VARIABLES {
                let vr = v.value_reference.to_string();
                let mut el = w.create_element("ScalarVariable").with_attributes([
                    ("name", v.name),
                    ("valueReference", vr.as_str()),
                    ("description", v.description),
                    ("causality", v.causality.xml_name()),
                    ("variability", v.variability.xml_name()),
                ]);
                if let Some(initial) = v.initial() {
                    el = el.with_attribute(("initial", initial));
                }
                el.write_inner_content(|w| {
                    let mut attrs = quantity_attributes(v);
                    attrs.extend(start_value(v).map(|s| ("start", s)));
                    attrs.extend(range_attributes(v));
                    w.create_element(v.var_type.xml_name())
                        .with_attributes(attrs.iter().map(|(k, x)| (*k, x.as_str())))
                        .write_empty()?;
                    Ok(())
                })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// `dependencies` and `dependenciesKind` of an output in `<Outputs>` (`initial` false)
/// or `<InitialUnknowns>` (true), `known` naming a variable as the FMI version does
/// (FMI 2.0: index, 3.0: value reference); `None`: no attributes, i.e. on every known.
/// The mass and the fuel burned are integrated: no direct feedthrough from any input;
/// at the start time the mass is `initial_mass` (linear, factor 1: "constant") and the
/// fuel burned 0 (none).
fn dependencies(vr: u32, initial: bool, known: fn(u32) -> String) -> Option<(String, String)> {
    match (initial, vr) {
        (true, VR_MASS) => Some((known(VR_INITIAL_MASS), "constant".into())),
        (_, VR_MASS | VR_FUEL_BURNED) => Some((String::new(), String::new())),
        _ => None,
    }
}

/// The outputs with their `<Unknown>` elements' attributes for one list.
fn unknowns(
    reference: (&'static str, fn(u32) -> String),
    initial: bool,
) -> impl Iterator<Item = Attributes> {
    let (key, known) = reference;
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(move |v| {
            let mut attrs = vec![(key, known(v.value_reference))];
            if let Some((deps, kinds)) = dependencies(v.value_reference, initial, known) {
                attrs.push(("dependencies", deps));
                attrs.push(("dependenciesKind", kinds));
            }
            attrs
        })
}

/// FMI 2.0 names a variable in the ModelStructure by its 1-based index (the value
/// reference is the table index).
fn fmi2_index(vr: u32) -> String {
    (vr as usize + 1).to_string()
}

fn write_structure(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    // Every output is an initial unknown (initial="calculated").
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            for (list, initial) in [("Outputs", false), ("InitialUnknowns", true)] {
                w.create_element(list).write_inner_content(|w| {
                    for attrs in unknowns(("index", fmi2_index), initial) {
                        w.create_element("Unknown")
                            .with_attributes(attrs.iter().map(|(k, x)| (*k, x.as_str())))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            }
            Ok(())
        })?;
    Ok(())
}

// ---- FMI 3.0 ------------------------------------------------------------------------

/// Value reference of the FMI 3.0 description's independent variable `time` (FMI 3.0
/// requires one; value references are one space there, so it follows the table's).
pub const VR_TIME_FMI3: u32 = VARIABLES.len() as u32;

/// The FMI 3.0 `instantiationToken` of this build: the same hash over the FMI 3.0
/// description written without it (static storage, no heap).
pub fn instantiation_token() -> &'static str {
    static TOKEN: OnceLock<[u8; GUID_LEN]> = OnceLock::new();
    hash_of_description(&TOKEN, write_xml3)
}

/// The complete FMI 3.0 modelDescription.xml of this build, from the same table.
pub fn model_description_xml3() -> String {
    write_xml3(instantiation_token()).expect("writing XML to memory cannot fail")
}

/// The FMI 3.0 element name of a variable's type.
fn xml3_type(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Enumeration(_) => "Enumeration",
    }
}

fn write_xml3(token: &str) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_root(&mut w, "3.0", ("instantiationToken", token), &[], |w| {
        w.create_element("CoSimulation")
            .with_attributes([
                ("modelIdentifier", MODEL_IDENTIFIER),
                ("needsExecutionTool", "false"),
                ("canBeInstantiatedOnlyOncePerProcess", "false"),
                ("canGetAndSetFMUState", "true"),
                ("canSerializeFMUState", "true"),
                ("providesDirectionalDerivatives", "false"),
                ("providesAdjointDerivatives", "false"),
                ("canHandleVariableCommunicationStepSize", "true"),
                ("maxOutputDerivativeOrder", "0"),
                ("providesIntermediateUpdate", "false"),
                ("canReturnEarlyAfterIntermediateUpdate", "false"),
                ("hasEventMode", "false"),
                ("providesEvaluateDiscreteStates", "false"),
            ])
            .write_empty()?;
        write_units(w)?;
        w.create_element("TypeDefinitions")
            .write_inner_content(|w| {
                for t in ENUM_TYPES {
                    w.create_element("EnumerationType")
                        .with_attributes([("name", t.name()), ("description", t.description())])
                        .write_inner_content(|w| write_items(w, t))?;
                }
                Ok(())
            })?;
        write_log_categories(w)?;
        write_default_experiment(w)?;
        write_variables3(w)?;
        write_structure3(w)
    })?;
    finish(w)
}

fn write_variables3(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("ModelVariables")
        .write_inner_content(|w| {
            let time_vr = VR_TIME_FMI3.to_string();
            w.create_element("Float64")
                .with_attributes([
                    ("name", "time"),
                    ("valueReference", time_vr.as_str()),
                    ("description", "Simulation time"),
                    ("causality", "independent"),
                    ("variability", "continuous"),
                    ("unit", "s"),
                ])
                .write_empty()?;
            for v in &VARIABLES {
                let mut attrs: Attributes = vec![
                    ("name", v.name.to_string()),
                    ("valueReference", v.value_reference.to_string()),
                    ("description", v.description.to_string()),
                    ("causality", v.causality.xml_name().to_string()),
                    ("variability", v.variability.xml_name().to_string()),
                ];
                attrs.extend(v.initial().map(|i| ("initial", i.to_string())));
                attrs.extend(quantity_attributes(v));
                attrs.extend(range_attributes(v));
                let el = w
                    .create_element(xml3_type(v.var_type))
                    .with_attributes(attrs.iter().map(|(k, x)| (*k, x.as_str())));
                match (v.start, start_value(v)) {
                    // FMI 3.0 gives a String's start as a child element.
                    (Start::String(_), Some(s)) => {
                        el.write_inner_content(|w| {
                            w.create_element("Start")
                                .with_attribute(("value", s.as_str()))
                                .write_empty()?;
                            Ok(())
                        })?;
                    }
                    (_, start) => {
                        el.with_attributes(start.as_deref().map(|s| ("start", s)))
                            .write_empty()?;
                    }
                }
            }
            Ok(())
        })?;
    Ok(())
}

/// FMI 3.0 ModelStructure: as the FMI 2.0 one, with value references instead of
/// indices.
fn write_structure3(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            for (element, initial) in [("Output", false), ("InitialUnknown", true)] {
                for attrs in unknowns(("valueReference", |vr: u32| vr.to_string()), initial) {
                    w.create_element(element)
                        .with_attributes(attrs.iter().map(|(k, x)| (*k, x.as_str())))
                        .write_empty()?;
                }
            }
            Ok(())
        })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{by_name, VarType, N_VARIABLES};
    use quick_xml::events::BytesStart;
    use quick_xml::{Reader, XmlVersion};
    use std::collections::HashMap;

    fn attrs(e: &BytesStart) -> HashMap<String, String> {
        e.attributes()
            .map(|a| {
                let a = a.unwrap();
                (
                    a.key.0.to_string(),
                    a.normalized_value(XmlVersion::Explicit1_0)
                        .unwrap()
                        .into_owned(),
                )
            })
            .collect()
    }

    /// Parses the XML back and checks every variable against the table.
    #[test]
    fn xml_agrees_with_the_table() {
        let xml = model_description_xml();
        let mut reader = Reader::from_str(&xml);
        let mut current: Option<HashMap<String, String>> = None;
        let mut seen = Vec::new();
        let mut outputs = Vec::new();
        let mut initial_unknowns = Vec::new();
        let mut section = String::new();
        let mut root = HashMap::new();
        let mut units = Vec::new();
        let mut items: Vec<(String, String, String)> = Vec::new();
        let mut simple_type = String::new();
        loop {
            match reader.read_event().unwrap() {
                Event::Eof => break,
                Event::Start(e) | Event::Empty(e) => {
                    let name = e.name().0.to_string();
                    let a = attrs(&e);
                    match name.as_str() {
                        "fmiModelDescription" => root = a,
                        "Unit" => units.push(a["name"].clone()),
                        "SimpleType" => simple_type = a["name"].clone(),
                        "Item" => {
                            items.push((simple_type.clone(), a["name"].clone(), a["value"].clone()))
                        }
                        "ScalarVariable" => current = Some(a),
                        "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
                            if current.is_some() =>
                        {
                            let sv = current.take().expect("type element inside ScalarVariable");
                            seen.push((name, sv, a));
                        }
                        "Outputs" | "InitialUnknowns" => section = name,
                        "Unknown" => {
                            let i: usize = a["index"].parse().unwrap();
                            let deps = (
                                a.get("dependencies").cloned(),
                                a.get("dependenciesKind").cloned(),
                            );
                            if section == "Outputs" {
                                outputs.push((i, deps))
                            } else {
                                initial_unknowns.push((i, deps))
                            }
                        }
                        _ => {}
                    }
                }
                _ => {}
            }
        }
        assert_eq!(root["fmiVersion"], "2.0");
        assert_eq!(root["guid"], guid());
        assert_eq!(seen.len(), N_VARIABLES);
        assert_eq!(units.len(), UNITS.len());
        // The Enumeration items are the database's aircraft in its order, 1, 2, …
        let db = psmodel::AircraftDatabase::embedded();
        let aircraft: Vec<_> = items.iter().filter(|i| i.0 == "AircraftType").collect();
        assert_eq!(aircraft.len(), db.len());
        for (k, (item, a)) in aircraft.iter().zip(db.iter()).enumerate() {
            assert_eq!(
                (item.1.as_str(), item.2.clone()),
                (a.icao(), (k + 1).to_string())
            );
        }
        assert_eq!(items.len(), db.len() + 2);
        for (i, (ty, sv, el)) in seen.iter().enumerate() {
            let v = by_name(&sv["name"]).expect("variable in the table");
            assert_eq!(v.value_reference as usize, i);
            assert_eq!(sv["valueReference"], v.value_reference.to_string());
            assert_eq!(ty, v.var_type.xml_name());
            assert_eq!(sv["causality"], v.causality.xml_name());
            assert_eq!(sv["variability"], v.variability.xml_name());
            assert_eq!(sv.get("initial").map(String::as_str), v.initial());
            assert_eq!(el.get("unit").map(String::as_str), v.unit);
            let relative = el.get("relativeQuantity").map(String::as_str);
            assert_eq!(relative == Some("true"), v.relative_quantity());
            match v.start {
                Start::None => assert!(!el.contains_key("start")),
                Start::Real(x) => assert_eq!(el["start"].parse::<f64>().unwrap(), x),
                Start::Boolean(b) => assert_eq!(el["start"], boolean(b)),
                Start::String(s) => assert_eq!(el["start"], s),
                Start::Item(_) => {
                    assert_eq!(el["start"], start_item_value(v).unwrap().to_string());
                    match v.var_type {
                        VarType::Enumeration(t) => assert_eq!(el["declaredType"], t.name()),
                        _ => panic!("{}", v.name),
                    }
                }
            }
            assert_eq!(el.get("min").map(|m| m.parse::<f64>().unwrap()), v.min);
            assert_eq!(el.get("max").map(|m| m.parse::<f64>().unwrap()), v.max);
            if v.var_type != VarType::Real {
                assert!(!el.contains_key("unit"));
            }
        }
        let expected: Vec<usize> = VARIABLES
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| i + 1)
            .collect();
        let indices = |l: &[(usize, _)]| l.iter().map(|(i, _)| *i).collect::<Vec<_>>();
        assert_eq!(indices(&outputs), expected);
        assert_eq!(indices(&initial_unknowns), expected);
        // No direct feedthrough to the integrated outputs; at the start the mass is
        // initial_mass and the fuel burned 0; the others depend on every known.
        let none = (Some(String::new()), Some(String::new()));
        type Attrs = (Option<String>, Option<String>);
        let deps_of = |l: &[(usize, Attrs)], vr: u32| {
            l.iter()
                .find(|(i, _)| *i == vr as usize + 1)
                .unwrap()
                .1
                .clone()
        };
        assert_eq!(deps_of(&outputs, VR_MASS), none);
        assert_eq!(deps_of(&outputs, VR_FUEL_BURNED), none);
        assert_eq!(deps_of(&initial_unknowns, VR_FUEL_BURNED), none);
        assert_eq!(
            deps_of(&initial_unknowns, VR_MASS),
            (
                Some((VR_INITIAL_MASS + 1).to_string()),
                Some("constant".to_string())
            )
        );
        assert_eq!(
            VARIABLES[VR_INITIAL_MASS as usize].causality,
            Causality::Parameter
        );
        let with_deps = outputs
            .iter()
            .chain(&initial_unknowns)
            .filter(|(_, d)| d.0.is_some())
            .count();
        assert_eq!(with_deps, 4);
        assert!(!xml.contains("=\"NaN") && !xml.contains("INF\"") && !xml.contains("inf\""));
    }

    #[test]
    fn guid_is_stable_and_shaped() {
        let g = guid();
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        assert_eq!(g, format_guid(fnv1a_128(write_xml("").unwrap().as_bytes())));
        // FNV-1a 128 of the empty input is the offset basis.
        assert_eq!(fnv1a_128(b""), 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d);
        // Published test vector: FNV-1a-128("a").
        assert_eq!(fnv1a_128(b"a"), 0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964);
    }

    /// The FMI 3.0 description lists every variable of the table under its value
    /// reference and FMI 3.0 type, plus the independent `time`, and its token is the
    /// hash of the description written without it.
    #[test]
    fn fmi3_description_agrees_with_the_table() {
        let xml = model_description_xml3();
        let mut reader = Reader::from_str(&xml);
        let mut seen = Vec::new();
        let mut root = HashMap::new();
        let mut outputs = 0;
        loop {
            match reader.read_event().unwrap() {
                Event::Eof => break,
                Event::Start(e) | Event::Empty(e) => {
                    let name = e.name().0.to_string();
                    let a = attrs(&e);
                    match name.as_str() {
                        "fmiModelDescription" => root = a,
                        "Float64" | "Int32" | "Boolean" | "String" | "Enumeration" => {
                            seen.push((name, a))
                        }
                        "Output" => outputs += 1,
                        _ => {}
                    }
                }
                _ => {}
            }
        }
        assert_eq!(root["fmiVersion"], "3.0");
        assert_eq!(root["instantiationToken"], instantiation_token());
        assert_ne!(instantiation_token(), guid());
        assert_eq!(seen.len(), N_VARIABLES + 1);
        assert_eq!(seen[0].1["name"], "time");
        assert_eq!(seen[0].1["valueReference"], VR_TIME_FMI3.to_string());
        for (ty, a) in &seen[1..] {
            let v = by_name(&a["name"]).unwrap();
            assert_eq!(a["valueReference"], v.value_reference.to_string());
            assert_eq!(ty, xml3_type(v.var_type));
        }
        let n_outputs = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(outputs, n_outputs);
    }
}

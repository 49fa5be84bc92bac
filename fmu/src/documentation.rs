//! `documentation/index.html` of the FMU, generated from the variable table and the
//! flag tables of the core, so that it always lists what the binary serves.

use crate::model::{
    MODEL_STATUS_INVALID_INPUT, MODEL_STATUS_NO_SOLUTION, MODEL_STATUS_OTHER_ERROR,
};
use crate::model_description::{guid, DEFAULT_STEP_SIZE_S, DEFAULT_STOP_TIME_S, VERSION};
use crate::variables::{Causality, Start, VarType, ENUM_TYPES, VARIABLES};
use psmodel::{LimitFlags, ModelFlags};
use std::fmt::Write;

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

fn variables_table(out: &mut String, causality: Causality) {
    out.push_str(
        "<table>\n<tr><th>name</th><th>type</th><th>unit</th><th>start</th>\
         <th>range</th><th>description</th></tr>\n",
    );
    for v in VARIABLES.iter().filter(|v| v.causality == causality) {
        let start = match v.start {
            Start::None => String::new(),
            Start::Real(x) => format!("{x}"),
            Start::Boolean(b) => b.to_string(),
            Start::String(s) => format!("\"{s}\""),
            Start::Item(name) => name.to_string(),
        };
        let range = match (v.var_type, v.min, v.max) {
            (VarType::Enumeration(t), _, _) => format!("{} (below)", t.name()),
            (_, Some(a), Some(b)) => format!("{a} … {b}"),
            _ => String::new(),
        };
        let _ = writeln!(
            out,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(v.name),
            v.var_type.xml_name(),
            escape(v.unit.unwrap_or("")),
            escape(&start),
            escape(&range),
            escape(v.description)
        );
    }
    out.push_str("</table>\n");
}

/// The whole documentation page.
pub fn index_html() -> String {
    let mut o = String::new();
    o.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>PollSchumann FMU</title>\n<style>body{font-family:sans-serif;max-width:60em;\
         margin:auto;padding:1em}table{border-collapse:collapse}td,th{border:1px solid #999;\
         padding:0.2em 0.5em;text-align:left;vertical-align:top}</style>\n</head>\n<body>\n",
    );
    let _ = write!(
        o,
        "<h1>PollSchumann — FMI 2.0 Co-Simulation FMU</h1>\n\
         <p>Version {VERSION}, GUID <code>{}</code>.</p>\n",
        guid()
    );
    o.push_str(
        "<p>The Poll–Schumann aircraft performance model for the full flight profile:\
         D.I.A. Poll and U. Schumann, <em>An estimation method for the fuel burn and other \
         performance characteristics of civil transport aircraft; part 3 full flight profile \
         when the trajectory is specified</em>, The Aeronautical Journal (2025), \
         doi:10.1017/aer.2024.141. From the flight state (Mach number, flight level, air \
         temperature, rate of climb, acceleration, wind, latitude) it computes the required \
         thrust, the lift-to-drag ratio, the overall engine efficiency and the fuel flow of one \
         of 67 aircraft types, and integrates the aircraft mass over the simulation with \
         dm/dt = −fuel flow.</p>\n",
    );
    o.push_str("<h2>Stepping</h2>\n<ul>\n");
    o.push_str(
        "<li><code>fmi2DoStep(t, h)</code> integrates the mass from t to t + h with the \
         classical 4th-order Runge–Kutta scheme in sub-steps of at most \
         <code>max_substep</code>. The inputs vary linearly over the step with the first \
         derivatives given by <code>fmi2SetRealInputDerivatives</code> \
         (canInterpolateInputs = true; order 1 only; the derivatives apply to the next \
         step only and are 0 unless set), otherwise they are held. Every output is set at \
         t + h for the integrated mass and the inputs extrapolated to t + h. With \
         derivatives the outputs at t + h are those of a trajectory computation with inputs \
         linear between the points; without, a master that samples after each step sees \
         the outputs at t + h computed with the inputs of t (the usual one-step lag of \
         direct feedthrough in co-simulation).</li>\n\
         <li>Any step size is accepted (canHandleVariableCommunicationStepSize = true).</li>\n\
         <li>Before initialisation ends the outputs are computed with \
         <code>mass = initial_mass</code>; <code>fmi2ExitInitializationMode</code> fails with \
         fmi2Error if that first point cannot be evaluated.</li>\n\
         <li>Aircraft: the Enumeration <code>aircraft</code> (one item per type of the \
         database) unless the String <code>aircraft_type</code> is set to a type code, which \
         then wins; setting it back to \"\" returns to <code>aircraft</code>.</li>\n\
         <li>Temperature: the parameter <code>temperature_input</code> says which input gives \
         it: <code>isa_deviation</code> (ISA + that deviation, the start) or \
         <code>air_temperature</code>.</li>\n\
         <li>Gravity: g(latitude, height) of the paper's Appendix A unless \
         <code>constant_gravity</code> is true (then 9.80665 m/s², latitude ignored).</li>\n\
         <li>Inputs are checked by fmi2SetReal (finite, within the ranges below: fmi2Error \
         otherwise, nothing set). A combination the model cannot evaluate (e.g. a climb angle \
         of 30° or more, mass used up) makes fmi2DoStep return fmi2Discard with a logged \
         reason; the FMU then reports fmi2Terminated = true and the last successful time \
         through fmi2GetBooleanStatus/fmi2GetRealStatus, so the master stops cleanly.</li>\n\
         <li>FMU state get/set and serialisation are supported; instances are independent.</li>\n",
    );
    let _ = write!(
        o,
        "<li>Default experiment: 0 to {DEFAULT_STOP_TIME_S} s in steps of {DEFAULT_STEP_SIZE_S} s.</li>\n</ul>\n"
    );
    o.push_str("<h2>Parameters</h2>\n");
    variables_table(&mut o, Causality::Parameter);
    o.push_str("<h2>Inputs</h2>\n");
    variables_table(&mut o, Causality::Input);
    o.push_str("<h2>Outputs</h2>\n");
    variables_table(&mut o, Causality::Output);

    o.push_str(
        "<h2><code>model_status</code></h2>\n<p>0: the point is inside the model's range. \
         Positive: a bit-set of conditions under which a result is still given but lies outside \
         the fitted range or uses a special branch:</p>\n<table>\n<tr><th>bit value</th><th>name</th></tr>\n",
    );
    for (flag, name) in ModelFlags::ALL {
        let _ = writeln!(o, "<tr><td>{}</td><td>{name}</td></tr>", flag.bits());
    }
    let _ = write!(
        o,
        "</table>\n<p>Negative: the point could not be evaluated (the other outputs keep their \
         last values and fmi2GetReal of them returns fmi2Discard): {MODEL_STATUS_INVALID_INPUT} \
         invalid input (the log names the field, the value and the allowed range), \
         {MODEL_STATUS_NO_SOLUTION} reserved (a failed iteration: never set), {MODEL_STATUS_OTHER_ERROR} other error.</p>\n"
    );
    o.push_str(
        "<h2><code>envelope_status</code></h2>\n<p>Bit-set of the operating limits of \
         Section 5 that the point violates (<code>relaxed_limits</code> raises the lift and \
         throttle limits by 20 %, footnote 12):</p>\n<table>\n<tr><th>bit value</th><th>name</th></tr>\n",
    );
    for (flag, name) in LimitFlags::ALL {
        let _ = writeln!(o, "<tr><td>{}</td><td>{name}</td></tr>", flag.bits());
    }
    o.push_str("</table>\n");
    for t in ENUM_TYPES {
        let _ = write!(
            o,
            "<h2>Enumeration <code>{}</code></h2>\n<p>{}</p>\n<table>\n\
             <tr><th>value</th><th>item</th><th>description</th></tr>\n",
            t.name(),
            escape(t.description())
        );
        for item in t.items() {
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>",
                item.value,
                escape(item.name),
                escape(&item.description)
            );
        }
        o.push_str("</table>\n");
    }
    o.push_str(
        "<h2>Log categories</h2>\n<p>Warnings, discards, errors and fatal errors are \
         logged from the start (whatever loggingOn says). <code>logCalls</code> traces the \
         state-changing calls, only when named in fmi2SetDebugLogging.</p>\n</body>\n</html>\n",
    );
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_lists_every_variable_and_flag() {
        let html = index_html();
        for v in &VARIABLES {
            assert!(
                html.contains(&format!("<code>{}</code>", v.name)),
                "{}",
                v.name
            );
        }
        for (_, name) in ModelFlags::ALL {
            assert!(html.contains(name));
        }
        for (_, name) in LimitFlags::ALL {
            assert!(html.contains(name));
        }
        assert!(html.contains("doi:10.1017/aer.2024.141"));
        assert!(html.contains(guid()));
    }

    #[test]
    fn readme_lists_every_flag_with_its_bit() {
        let readme = include_str!("../README.md");
        for (flag, name) in ModelFlags::ALL {
            assert!(
                readme.contains(&format!("{} `{name}`", flag.bits())),
                "{name}"
            );
        }
        for (flag, name) in LimitFlags::ALL {
            assert!(
                readme.contains(&format!("{} `{name}`", flag.bits())),
                "{name}"
            );
        }
    }

    #[test]
    fn readme_lists_every_variable() {
        let readme = include_str!("../README.md");
        for v in &VARIABLES {
            assert!(
                readme.contains(&format!("`{}`", v.name)),
                "README lacks {}",
                v.name
            );
        }
    }
}

//! The one table of the FMU's variables.
//!
//! `modelDescription.xml`, the documentation page, the Get/Set dispatch and the start
//! values restored by `fmi2Reset` are all produced from [`VARIABLES`], so they cannot
//! disagree. The value reference of a variable is its index in the table (checked by a
//! test), which makes the dispatch a bounds-checked array access. The two Enumeration
//! types ([`EnumType`]) take their items from the same places: the aircraft from the
//! embedded database, the temperature choice from [`TEMPERATURE_INPUT_ITEMS`].

use psmodel::ranges::{self, InputRange};
use psmodel::AircraftDatabase;

/// The FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    /// An Integer-valued variable of a declared Enumeration type (fmi2Get/SetInteger).
    Enumeration(EnumType),
}

impl VarType {
    /// The element name used in modelDescription.xml.
    pub fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration(_) => "Enumeration",
        }
    }

    /// The type of the fmi2Get/Set functions that access it (Enumerations are Integers).
    pub fn access_type(self) -> VarType {
        match self {
            VarType::Enumeration(_) => VarType::Integer,
            t => t,
        }
    }
}

/// An Enumeration type of modelDescription.xml (`<SimpleType>`). Item values are 1, 2, …
/// in item order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnumType {
    /// One item per aircraft of the embedded database, in database order.
    Aircraft,
    /// Which temperature input is used.
    TemperatureInput,
}

/// One item of an Enumeration type.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumItem {
    pub name: &'static str,
    pub value: i32,
    pub description: String,
}

/// Item value of `temperature_input`: ISA at the flight level plus `isa_deviation`.
pub const TEMPERATURE_FROM_ISA_DEVIATION: i32 = 1;
/// Item value of `temperature_input`: `air_temperature` as given.
pub const TEMPERATURE_FROM_AIR_TEMPERATURE: i32 = 2;

/// The items of `TemperatureInput` (name, description), values 1, 2.
pub const TEMPERATURE_INPUT_ITEMS: [(&str, &str); 2] = [
    (
        "isa_deviation",
        "ISA temperature at the flight level plus the isa_deviation input",
    ),
    ("air_temperature", "The air_temperature input as given"),
];

impl EnumType {
    /// The SimpleType name.
    pub fn name(self) -> &'static str {
        match self {
            EnumType::Aircraft => "AircraftType",
            EnumType::TemperatureInput => "TemperatureInput",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            EnumType::Aircraft => {
                "Aircraft type of the embedded database (Tables 1 and 2 of the paper), by ICAO code"
            }
            EnumType::TemperatureInput => "Which input gives the static air temperature",
        }
    }

    /// Number of items; the valid values are 1 to this.
    pub fn item_count(self) -> usize {
        match self {
            EnumType::Aircraft => AircraftDatabase::embedded().len(),
            EnumType::TemperatureInput => TEMPERATURE_INPUT_ITEMS.len(),
        }
    }

    /// Whether `value` is the value of an item.
    #[inline]
    pub fn contains(self, value: i32) -> bool {
        value >= 1 && value as usize <= self.item_count()
    }

    /// The item name of `value`, if it is one.
    pub fn item_name(self, value: i32) -> Option<&'static str> {
        if !self.contains(value) {
            return None;
        }
        let i = value as usize - 1;
        Some(match self {
            EnumType::Aircraft => AircraftDatabase::embedded().by_index(i)?.icao(),
            EnumType::TemperatureInput => TEMPERATURE_INPUT_ITEMS[i].0,
        })
    }

    /// The value of the item called `name` (exactly), if any.
    pub fn value_of(self, name: &str) -> Option<i32> {
        (1..=self.item_count() as i32).find(|&v| self.item_name(v) == Some(name))
    }

    /// Every item, in value order, with its description (for the XML and the docs).
    pub fn items(self) -> Vec<EnumItem> {
        match self {
            EnumType::Aircraft => AircraftDatabase::embedded()
                .iter()
                .enumerate()
                .map(|(i, a)| EnumItem {
                    name: a.icao(),
                    value: i as i32 + 1,
                    description: format!(
                        "{} (first flight {}, MTOM {:.0} kg)",
                        a.icao(),
                        a.record.first_flight_year,
                        a.mtom_kg
                    ),
                })
                .collect(),
            EnumType::TemperatureInput => TEMPERATURE_INPUT_ITEMS
                .iter()
                .enumerate()
                .map(|(i, (name, description))| EnumItem {
                    name,
                    value: i as i32 + 1,
                    description: description.to_string(),
                })
                .collect(),
        }
    }
}

/// Every Enumeration type, in the order of `<TypeDefinitions>`.
pub const ENUM_TYPES: [EnumType; 2] = [EnumType::Aircraft, EnumType::TemperatureInput];

/// FMI causality (only the ones this FMU uses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

impl Causality {
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// FMI variability (only the ones this FMU uses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Parameters: set before initialisation, constant afterwards.
    Fixed,
    /// Real inputs and outputs.
    Continuous,
    /// Integer and Boolean outputs (they change only at communication points).
    Discrete,
}

impl Variability {
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
            Variability::Discrete => "discrete",
        }
    }
}

/// Start value of a variable (outputs have none: they are calculated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Boolean(bool),
    String(&'static str),
    /// An Enumeration's start, by item name (its value is looked up).
    Item(&'static str),
}

/// One scalar variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    /// Unit name (defined in [`UNITS`]); `None` for dimensionless quantities.
    pub unit: Option<&'static str>,
    /// Inclusive bounds checked by fmi2SetReal (Real only): every value inside is
    /// accepted. The core model may reject a combination of values inside them (e.g. a
    /// climb angle above 30°, a mass outside 0.2–1.5 MTOM of the type) at evaluation.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
}

impl Variable {
    /// FMI `relativeQuantity`: a temperature difference, so that a master converting
    /// units (K to °C) does not apply the offset.
    pub fn relative_quantity(&self) -> bool {
        self.value_reference == VR_ISA_DEVIATION
    }

    /// Whether fmi2SetReal accepts `x` (Real variables): finite and inside the declared
    /// range, which is the whole accepted range (no sentinel values inside it).
    #[inline]
    pub fn accepts(&self, x: f64) -> bool {
        x.is_finite() && !self.min.is_some_and(|m| x < m) && !self.max.is_some_and(|m| x > m)
    }

    /// The FMI `initial` attribute: exact for parameters, calculated for outputs,
    /// none for inputs (FMI 2.0 section 2.2.7, the only legal choices here).
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality {
            Causality::Parameter => Some("exact"),
            Causality::Input => None,
            Causality::Output => Some("calculated"),
        }
    }
}

/// The model identifier: the name of the shared library inside the FMU and of the FMU.
pub const MODEL_IDENTIFIER: &str = "PollSchumann";
/// The model name in modelDescription.xml.
pub const MODEL_NAME: &str = "PollSchumann";

/// A unit and its exponents of the SI base units (kg, m, s, K, rad) and its factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub base: &'static [(&'static str, i32)],
    /// value in SI = factor × value in this unit.
    pub factor: f64,
    pub description: &'static str,
}

/// Every unit used by a variable (a test checks the two lists agree).
pub const UNITS: &[UnitDef] = &[
    UnitDef {
        name: "kg",
        base: &[("kg", 1)],
        factor: 1.0,
        description: "kilogram",
    },
    UnitDef {
        name: "kg/s",
        base: &[("kg", 1), ("s", -1)],
        factor: 1.0,
        description: "kilogram per second",
    },
    UnitDef {
        name: "N",
        base: &[("kg", 1), ("m", 1), ("s", -2)],
        factor: 1.0,
        description: "newton",
    },
    UnitDef {
        name: "m/s",
        base: &[("m", 1), ("s", -1)],
        factor: 1.0,
        description: "metre per second",
    },
    UnitDef {
        name: "m/s2",
        base: &[("m", 1), ("s", -2)],
        factor: 1.0,
        description: "metre per second squared",
    },
    UnitDef {
        name: "K",
        base: &[("K", 1)],
        factor: 1.0,
        description: "kelvin",
    },
    UnitDef {
        name: "s",
        base: &[("s", 1)],
        factor: 1.0,
        description: "second",
    },
    UnitDef {
        name: "J/kg",
        base: &[("m", 2), ("s", -2)],
        factor: 1.0,
        description: "joule per kilogram",
    },
    UnitDef {
        name: "deg",
        base: &[("rad", 1)],
        factor: std::f64::consts::PI / 180.0,
        description: "degree of arc",
    },
    UnitDef {
        // Flight level: pressure altitude in hundreds of feet, 1 FL = 30.48 m.
        name: "FL",
        base: &[("m", 1)],
        factor: 30.48,
        description: "flight level (pressure altitude in hundreds of feet)",
    },
];

// Value references, one per variable, equal to the index in `VARIABLES`.
pub const VR_AIRCRAFT_TYPE: u32 = 0;
pub const VR_INITIAL_MASS: u32 = 1;
pub const VR_DETERIORATION_FACTOR: u32 = 2;
pub const VR_LOWER_CALORIFIC_VALUE: u32 = 3;
pub const VR_FLIGHT_IDLE_FLOOR: u32 = 4;
pub const VR_CONSTANT_GRAVITY: u32 = 5;
pub const VR_RELAXED_LIMITS: u32 = 6;
pub const VR_MAX_SUBSTEP: u32 = 7;
pub const VR_MACH: u32 = 8;
pub const VR_FLIGHT_LEVEL: u32 = 9;
pub const VR_ISA_DEVIATION: u32 = 10;
pub const VR_AIR_TEMPERATURE: u32 = 11;
pub const VR_RATE_OF_CLIMB: u32 = 12;
pub const VR_TRUE_AIRSPEED_RATE: u32 = 13;
pub const VR_TAILWIND: u32 = 14;
pub const VR_TAILWIND_RATE: u32 = 15;
pub const VR_LATITUDE: u32 = 16;
pub const VR_THRUST: u32 = 17;
pub const VR_OVERALL_EFFICIENCY_IN_SERVICE: u32 = 18;
pub const VR_FUEL_FLOW: u32 = 19;
pub const VR_MASS: u32 = 20;
pub const VR_FUEL_BURNED: u32 = 21;
pub const VR_LIFT_TO_DRAG: u32 = 22;
pub const VR_LIFT_COEFFICIENT: u32 = 23;
pub const VR_DRAG_COEFFICIENT: u32 = 24;
pub const VR_THRUST_COEFFICIENT: u32 = 25;
pub const VR_TRUE_AIRSPEED: u32 = 26;
pub const VR_STATIC_AIR_TEMPERATURE: u32 = 27;
pub const VR_FLIGHT_IDLE: u32 = 28;
pub const VR_ENVELOPE_STATUS: u32 = 29;
pub const VR_MODEL_STATUS: u32 = 30;
pub const VR_AIRCRAFT: u32 = 31;
pub const VR_TEMPERATURE_INPUT: u32 = 32;

/// The value references of the inputs (they follow each other; a test checks).
pub const INPUTS: std::ops::RangeInclusive<u32> = VR_MACH..=VR_LATITUDE;

/// Number of variables (= one past the largest value reference).
pub const N_VARIABLES: usize = 33;

const fn parameter(
    name: &'static str,
    value_reference: u32,
    var_type: VarType,
    start: Start,
    unit: Option<&'static str>,
    range: (Option<f64>, Option<f64>),
    description: &'static str,
) -> Variable {
    Variable {
        name,
        value_reference,
        var_type,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start,
        unit,
        min: range.0,
        max: range.1,
        description,
    }
}

/// The declared `(min, max)` of a core range (`psmodel::ranges`). FMI bounds are
/// inclusive, so a range that excludes its minimum cannot be declared this way (the
/// build fails).
const fn core_range(range: InputRange) -> (Option<f64>, Option<f64>) {
    assert!(!range.min_exclusive, "an FMI minimum is inclusive");
    (Some(range.min), Some(range.max))
}

const fn input(
    name: &'static str,
    value_reference: u32,
    start: f64,
    unit: Option<&'static str>,
    range: InputRange,
    description: &'static str,
) -> Variable {
    let (min, max) = core_range(range);
    Variable {
        name,
        value_reference,
        var_type: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        start: Start::Real(start),
        unit,
        min,
        max,
        description,
    }
}

const fn output(
    name: &'static str,
    value_reference: u32,
    var_type: VarType,
    unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        value_reference,
        var_type,
        causality: Causality::Output,
        variability: match var_type {
            VarType::Real => Variability::Continuous,
            _ => Variability::Discrete,
        },
        start: Start::None,
        unit,
        min: None,
        max: None,
        description,
    }
}

/// The variables, in value-reference order.
///
/// Input and option ranges are the core's (`psmodel::ranges`, the table its checks
/// use); a test checks that the core accepts the bounds and rejects values just outside.
pub const VARIABLES: [Variable; N_VARIABLES] = [
    parameter(
        "aircraft_type",
        VR_AIRCRAFT_TYPE,
        VarType::String,
        Start::String(""),
        None,
        (None, None),
        "ICAO type code of an aircraft of the embedded database (case-insensitive); when not empty it wins over the aircraft parameter",
    ),
    parameter(
        "initial_mass",
        VR_INITIAL_MASS,
        VarType::Real,
        Start::Real(65_000.0),
        Some("kg"),
        // The core's mass range excludes 0, which an inclusive FMI minimum cannot say:
        // 1 kg instead (the type's own 0.2–1.5 MTOM is checked at evaluation).
        (Some(1.0), Some(ranges::MASS_KG.max)),
        "Aircraft mass at the start time (the model needs 0.2 to 1.5 times the type's MTOM)",
    ),
    parameter(
        "deterioration_factor",
        VR_DETERIORATION_FACTOR,
        VarType::Real,
        Start::Real(psmodel::constants::DEFAULT_DETERIORATION_FACTOR),
        None,
        core_range(ranges::DETERIORATION_FACTOR),
        "In-service multiplier on the overall efficiency, Eq. (66)",
    ),
    parameter(
        "lower_calorific_value",
        VR_LOWER_CALORIFIC_VALUE,
        VarType::Real,
        Start::Real(psmodel::constants::LCV_JET_A1_J_KG),
        Some("J/kg"),
        core_range(ranges::LOWER_CALORIFIC_VALUE_J_KG),
        "Lower calorific value of the fuel (Jet A-1: 43.13 MJ/kg)",
    ),
    parameter(
        "flight_idle_floor",
        VR_FLIGHT_IDLE_FLOOR,
        VarType::Boolean,
        Start::Boolean(true),
        None,
        (None, None),
        "Raise the fuel flow to flight idle in descent (Section 7, Eq. 65)",
    ),
    parameter(
        "constant_gravity",
        VR_CONSTANT_GRAVITY,
        VarType::Boolean,
        Start::Boolean(false),
        None,
        (None, None),
        "Use the constant ISA gravity 9.80665 m/s2 instead of g(latitude, height) of Appendix A",
    ),
    parameter(
        "relaxed_limits",
        VR_RELAXED_LIMITS,
        VarType::Boolean,
        Start::Boolean(false),
        None,
        (None, None),
        "Raise the lift and throttle limits of envelope_status by 20 % (footnote 12)",
    ),
    parameter(
        "max_substep",
        VR_MAX_SUBSTEP,
        VarType::Real,
        Start::Real(60.0),
        Some("s"),
        (Some(1.0e-3), Some(3600.0)),
        "Longest Runge-Kutta sub-step of the mass integration inside one fmi2DoStep",
    ),
    input(
        "mach",
        VR_MACH,
        0.78,
        None,
        ranges::MACH,
        "Flight Mach number",
    ),
    input(
        "flight_level",
        VR_FLIGHT_LEVEL,
        350.0,
        Some("FL"),
        ranges::FLIGHT_LEVEL,
        "Flight level: pressure altitude in hundreds of feet (ISA pressure by definition)",
    ),
    input(
        "isa_deviation",
        VR_ISA_DEVIATION,
        0.0,
        Some("K"),
        ranges::ISA_DEVIATION_K,
        "Static air temperature minus the ISA temperature; used when temperature_input = isa_deviation",
    ),
    input(
        "air_temperature",
        VR_AIR_TEMPERATURE,
        288.15,
        Some("K"),
        ranges::AIR_TEMPERATURE_K,
        "Static air temperature; used when temperature_input = air_temperature",
    ),
    input(
        "rate_of_climb",
        VR_RATE_OF_CLIMB,
        0.0,
        Some("m/s"),
        ranges::RATE_OF_CLIMB_M_S,
        "True (geometric) rate of climb, negative in descent",
    ),
    input(
        "true_airspeed_rate",
        VR_TRUE_AIRSPEED_RATE,
        0.0,
        Some("m/s2"),
        ranges::TRUE_AIRSPEED_RATE_M_S2,
        "Rate of change of the true airspeed",
    ),
    input(
        "tailwind",
        VR_TAILWIND,
        0.0,
        Some("m/s"),
        ranges::TAILWIND_M_S,
        "Tail-wind component along the heading, Eq. (12) (negative: headwind)",
    ),
    input(
        "tailwind_rate",
        VR_TAILWIND_RATE,
        0.0,
        Some("m/s2"),
        ranges::TAILWIND_RATE_M_S2,
        "Rate of change of the tail-wind component, Eq. (13)",
    ),
    input(
        "latitude",
        VR_LATITUDE,
        45.0,
        Some("deg"),
        ranges::LATITUDE_DEG,
        "Geodetic latitude for local gravity (ignored when constant_gravity is true)",
    ),
    output(
        "thrust",
        VR_THRUST,
        VarType::Real,
        Some("N"),
        "Total required net thrust of all engines, Eq. (13)",
    ),
    output(
        "overall_efficiency_in_service",
        VR_OVERALL_EFFICIENCY_IN_SERVICE,
        VarType::Real,
        None,
        "In-service overall engine efficiency thrust*TAS/(fuel_flow*LCV), Eqs (1), (24), (66)",
    ),
    output(
        "fuel_flow",
        VR_FUEL_FLOW,
        VarType::Real,
        Some("kg/s"),
        "Total fuel mass flow, Eq. (19) or flight idle, Eq. (65)",
    ),
    output(
        "mass",
        VR_MASS,
        VarType::Real,
        Some("kg"),
        "Aircraft mass, integrated over the steps with dm/dt = -fuel_flow",
    ),
    output(
        "fuel_burned",
        VR_FUEL_BURNED,
        VarType::Real,
        Some("kg"),
        "Fuel burned since the start time",
    ),
    output(
        "lift_to_drag",
        VR_LIFT_TO_DRAG,
        VarType::Real,
        None,
        "Lift-to-drag ratio, Eq. (45)",
    ),
    output(
        "lift_coefficient",
        VR_LIFT_COEFFICIENT,
        VarType::Real,
        None,
        "Lift coefficient, Eqs (9) and (16)",
    ),
    output(
        "drag_coefficient",
        VR_DRAG_COEFFICIENT,
        VarType::Real,
        None,
        "Drag coefficient, Eq. (39)",
    ),
    output(
        "thrust_coefficient",
        VR_THRUST_COEFFICIENT,
        VarType::Real,
        None,
        "Total thrust coefficient, Eq. (17)",
    ),
    output(
        "true_airspeed",
        VR_TRUE_AIRSPEED,
        VarType::Real,
        Some("m/s"),
        "True airspeed",
    ),
    output(
        "static_air_temperature",
        VR_STATIC_AIR_TEMPERATURE,
        VarType::Real,
        Some("K"),
        "Static air temperature used (air_temperature, or ISA + isa_deviation)",
    ),
    output(
        "flight_idle",
        VR_FLIGHT_IDLE,
        VarType::Boolean,
        None,
        "True when the fuel flow is the flight-idle value (Section 7)",
    ),
    output(
        "envelope_status",
        VR_ENVELOPE_STATUS,
        VarType::Integer,
        None,
        "Bit-set of violated operating limits (Section 5): 1 manoeuvre, 2 thrust, 4 service_ceiling, 8 cabin_pressure, 16 max_eas, 32 max_mach, 64 atc_250_kt",
    ),
    output(
        "model_status",
        VR_MODEL_STATUS,
        VarType::Integer,
        None,
        "0 ok; > 0 bit-set of out-of-model conditions (see documentation); < 0 the point could not be evaluated: -1 invalid input, -2 no solution, -3 other error",
    ),
    parameter(
        "aircraft",
        VR_AIRCRAFT,
        VarType::Enumeration(EnumType::Aircraft),
        Start::Item("A320"),
        None,
        (None, None),
        "Aircraft type of the embedded database (used when aircraft_type is empty)",
    ),
    parameter(
        "temperature_input",
        VR_TEMPERATURE_INPUT,
        VarType::Enumeration(EnumType::TemperatureInput),
        Start::Item("isa_deviation"),
        None,
        (None, None),
        "Which input gives the static air temperature: isa_deviation or air_temperature",
    ),
];

/// The variable with this value reference, if any.
#[inline]
pub fn by_value_reference(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(vr as usize)
}

/// The closed range fmi2SetReal accepts at each value reference before
/// fmi2ExitInitializationMode (Real inputs and parameters) and afterwards (Real inputs
/// only): the variable's declared range ([`Variable::accepts`]), NaN bounds where no
/// Real may be set. A table, so that the Set on every step of a master is two
/// comparisons per value.
pub const SET_REAL_RANGES_INITIALISING: [(f64, f64); N_VARIABLES] = set_real_ranges(true);
/// See [`SET_REAL_RANGES_INITIALISING`].
pub const SET_REAL_RANGES_RUNNING: [(f64, f64); N_VARIABLES] = set_real_ranges(false);

const fn set_real_ranges(initialising: bool) -> [(f64, f64); N_VARIABLES] {
    let mut ranges = [(f64::NAN, f64::NAN); N_VARIABLES];
    let mut i = 0;
    while i < N_VARIABLES {
        let v = &VARIABLES[i];
        let settable = match v.causality {
            Causality::Input => true,
            Causality::Parameter => initialising,
            Causality::Output => false,
        };
        if settable && matches!(v.var_type, VarType::Real) {
            // Finite bounds, so that NaN and the infinities fail a comparison.
            let min = match v.min {
                Some(m) => m,
                None => f64::MIN,
            };
            let max = match v.max {
                Some(m) => m,
                None => f64::MAX,
            };
            ranges[i] = (min, max);
        }
        i += 1;
    }
    ranges
}

/// Whether every `values[k]` may be set at `vrs[k]` by fmi2SetReal with these ranges.
#[inline]
pub fn set_real_allowed(ranges: &[(f64, f64); N_VARIABLES], vrs: &[u32], values: &[f64]) -> bool {
    vrs.iter().zip(values).fold(true, |ok, (&vr, &x)| {
        let (min, max) = ranges
            .get(vr as usize)
            .copied()
            .unwrap_or((f64::NAN, f64::NAN));
        ok & (x >= min) & (x <= max)
    })
}

/// The variable with this name, if any.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// The unit definition with this name, if any.
pub fn unit(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

/// The value of an Enumeration start value (`None` for other kinds).
pub fn start_item_value(v: &Variable) -> Option<i32> {
    match (v.var_type, v.start) {
        (VarType::Enumeration(t), Start::Item(name)) => t.value_of(name),
        _ => None,
    }
}

/// Log categories declared in modelDescription.xml, in bit order.
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    ("logStatusWarning", "Warnings"),
    (
        "logStatusDiscard",
        "Discarded steps and unavailable outputs",
    ),
    (
        "logStatusError",
        "Errors: illegal calls, bad arguments, invalid values",
    ),
    ("logStatusFatal", "Fatal errors (internal faults)"),
    ("logCalls", "Trace of the state-changing FMI calls"),
];

#[cfg(test)]
mod tests {
    use super::*;
    use psmodel::performance::validate_state;
    use psmodel::{AirTemperature, FlightState};

    #[test]
    fn value_reference_is_the_table_index() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.value_reference as usize, i, "{}", v.name);
            assert_eq!(by_value_reference(i as u32), Some(v));
            assert_eq!(by_name(v.name), Some(v));
        }
        assert!(by_value_reference(N_VARIABLES as u32).is_none());
    }

    #[test]
    fn the_inputs_follow_each_other() {
        let inputs: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.value_reference)
            .collect();
        assert_eq!(inputs, INPUTS.collect::<Vec<_>>());
    }

    #[test]
    fn names_are_unique_and_flat() {
        for (i, a) in VARIABLES.iter().enumerate() {
            assert!(a
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_'));
            assert!(!a.description.is_empty(), "{}", a.name);
            for b in &VARIABLES[i + 1..] {
                assert_ne!(a.name, b.name);
            }
        }
    }

    /// The SetReal tables say what the variable table says: Real, settable in that
    /// phase, and `accepts` the value.
    #[test]
    fn set_real_tables_agree_with_the_variables() {
        let probes = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1e300,
            -150.0,
            -80.0,
            -20.0,
            0.0,
            1e-3,
            0.5,
            0.99,
            1.0,
            150.0,
            350.0,
            3600.0,
            65_000.0,
            4.3e7,
            2e6,
            1e300,
        ];
        for (initialising, table) in [
            (true, &SET_REAL_RANGES_INITIALISING),
            (false, &SET_REAL_RANGES_RUNNING),
        ] {
            for v in &VARIABLES {
                let settable = v.var_type == VarType::Real
                    && match v.causality {
                        Causality::Input => true,
                        Causality::Parameter => initialising,
                        Causality::Output => false,
                    };
                for x in probes {
                    let vr = v.value_reference;
                    assert_eq!(
                        set_real_allowed(table, &[vr], &[x]),
                        settable && v.accepts(x),
                        "{} = {x} (initialising: {initialising})",
                        v.name
                    );
                }
            }
            assert!(!set_real_allowed(table, &[N_VARIABLES as u32], &[0.5]));
            assert!(set_real_allowed(
                table,
                &[VR_MACH, VR_LATITUDE],
                &[0.5, 10.0]
            ));
            assert!(!set_real_allowed(
                table,
                &[VR_MACH, VR_LATITUDE],
                &[0.5, 100.0]
            ));
        }
    }

    #[test]
    fn every_unit_is_defined_and_every_definition_used() {
        for v in &VARIABLES {
            if let Some(u) = v.unit {
                assert!(unit(u).is_some(), "{} uses undefined unit {u}", v.name);
            }
        }
        for u in UNITS {
            assert!(
                VARIABLES.iter().any(|v| v.unit == Some(u.name)),
                "unit {} is unused",
                u.name
            );
        }
    }

    #[test]
    fn start_values_match_types_and_ranges() {
        for v in &VARIABLES {
            match (v.var_type, v.start, v.causality) {
                (_, Start::None, Causality::Output) => {}
                (VarType::Real, Start::Real(x), _) => {
                    assert!(v.min.is_none_or(|m| x >= m), "{}", v.name);
                    assert!(v.max.is_none_or(|m| x <= m), "{}", v.name);
                }
                (VarType::Boolean, Start::Boolean(_), Causality::Parameter) => {}
                (VarType::String, Start::String(_), Causality::Parameter) => {}
                (VarType::Enumeration(t), Start::Item(name), Causality::Parameter) => {
                    assert!(t.value_of(name).is_some(), "{}: {name}", v.name)
                }
                other => panic!("{}: {other:?}", v.name),
            }
            if v.var_type != VarType::Real {
                assert!(v.min.is_none() && v.max.is_none(), "{}", v.name);
                assert_ne!(v.variability, Variability::Continuous, "{}", v.name);
            }
        }
    }

    /// The aircraft items are the database, in its order; the temperature items are
    /// numbered 1, 2 as the constants say.
    #[test]
    fn enumeration_items_come_from_their_sources() {
        let db = AircraftDatabase::embedded();
        let items = EnumType::Aircraft.items();
        assert_eq!(items.len(), db.len());
        for (item, a) in items.iter().zip(db.iter()) {
            assert_eq!(item.name, a.icao());
            assert_eq!(EnumType::Aircraft.value_of(a.icao()), Some(item.value));
            assert!(item.description.starts_with(a.icao()));
        }
        assert_eq!(
            db.by_index(start_item_value(&VARIABLES[VR_AIRCRAFT as usize]).unwrap() as usize - 1)
                .unwrap()
                .icao(),
            "A320"
        );
        let t = EnumType::TemperatureInput;
        assert_eq!(
            t.value_of("isa_deviation"),
            Some(TEMPERATURE_FROM_ISA_DEVIATION)
        );
        assert_eq!(
            t.value_of("air_temperature"),
            Some(TEMPERATURE_FROM_AIR_TEMPERATURE)
        );
        assert!(!t.contains(0) && !t.contains(3) && !EnumType::Aircraft.contains(68));
    }

    #[test]
    fn envelope_status_description_matches_the_core_flags() {
        let d = by_value_reference(VR_ENVELOPE_STATUS).unwrap().description;
        for (flag, name) in psmodel::LimitFlags::ALL {
            assert!(d.contains(&format!("{} {name}", flag.bits())), "{name}");
        }
    }

    /// The input bounds are the core's: the core accepts each bound (where the core's
    /// range is closed) and rejects a value just outside it.
    #[test]
    fn input_bounds_agree_with_the_core_validation() {
        let base = FlightState::steady(65_000.0, 0.5, 100.0);
        let with = |vr: u32, x: f64| -> FlightState {
            let mut s = base;
            match vr {
                VR_MACH => s.mach = x,
                VR_FLIGHT_LEVEL => s.flight_level = x,
                VR_ISA_DEVIATION => s.temperature = AirTemperature::IsaDeviation(x),
                VR_AIR_TEMPERATURE => s.temperature = AirTemperature::Kelvin(x),
                VR_RATE_OF_CLIMB => s.rate_of_climb_m_s = x,
                VR_TRUE_AIRSPEED_RATE => s.true_airspeed_rate_m_s2 = x,
                VR_TAILWIND => s.tailwind_m_s = x,
                VR_TAILWIND_RATE => s.tailwind_rate_m_s2 = x,
                VR_LATITUDE => s.latitude_deg = Some(x),
                VR_INITIAL_MASS => s.mass_kg = x,
                _ => unreachable!(),
            }
            s
        };
        let checked = [
            VR_MACH,
            VR_FLIGHT_LEVEL,
            VR_ISA_DEVIATION,
            VR_AIR_TEMPERATURE,
            VR_RATE_OF_CLIMB,
            VR_TRUE_AIRSPEED_RATE,
            VR_TAILWIND,
            VR_TAILWIND_RATE,
            VR_LATITUDE,
            VR_INITIAL_MASS,
        ];
        for vr in checked {
            let v = by_value_reference(vr).unwrap();
            let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
            let eps = 1e-9 * hi.abs().max(1.0);
            assert!(
                validate_state(&with(vr, hi + eps)).is_err(),
                "{} above",
                v.name
            );
            assert!(validate_state(&with(vr, hi)).is_ok(), "{} at max", v.name);
            assert!(validate_state(&with(vr, lo)).is_ok(), "{} at min", v.name);
            // The initial mass is accepted down to 1 kg (the type's 0.2 MTOM floor is a
            // combination checked at evaluation); every input's minimum is the core's.
            if vr != VR_INITIAL_MASS {
                let eps = 1e-9 * lo.abs().max(1e-3);
                assert!(
                    validate_state(&with(vr, lo - eps)).is_err(),
                    "{} below",
                    v.name
                );
            }
        }
        // The option ranges are the core's too.
        let o = psmodel::ModelOptions::default();
        for (vr, set) in [
            (VR_DETERIORATION_FACTOR, 0usize),
            (VR_LOWER_CALORIFIC_VALUE, 1usize),
        ] {
            let v = by_value_reference(vr).unwrap();
            let opt = |x: f64| {
                let mut o = o;
                if set == 0 {
                    o.deterioration_factor = x
                } else {
                    o.lower_calorific_value_j_kg = x
                }
                o.validate()
            };
            let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
            assert!(opt(lo).is_ok() && opt(hi).is_ok(), "{}", v.name);
            assert!(opt(lo * (1.0 - 1e-9)).is_err(), "{}", v.name);
            assert!(opt(hi * (1.0 + 1e-9)).is_err(), "{}", v.name);
        }
    }
}

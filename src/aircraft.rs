//! The aircraft database: the 67 types of Tables 1 and 2, one record each.
//!
//! The CSV in `data/aircraft.csv` is turned into a constant table by `build.rs`, so the
//! default needs no file, no parsing and no heap (a library that is loaded and unloaded
//! many times leaves nothing behind); a user's CSV with the same columns can be loaded
//! instead. Every value is range-checked, and an error names the row, the column and
//! the value.

use crate::constants::{GAMMA, G_ISA_M_S2, P_TP_ISA_PA};
use crate::csv_rows::CsvRows;
use crate::error::ModelError;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::ffi::CStr;
use std::fmt;
use std::sync::OnceLock;

/// The embedded database text (Tables 1 and 2 of the paper).
pub const EMBEDDED_CSV: &str = include_str!("../data/aircraft.csv");

/// Longest ICAO type code, bytes.
pub const MAX_ICAO_LEN: usize = 8;

/// An ICAO type designator of 1 to 8 bytes, stored inline (with a terminating NUL, so
/// that C callers can be handed a pointer): an [`Aircraft`] owns no heap memory.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct IcaoCode {
    /// The code, then NUL bytes.
    bytes: [u8; MAX_ICAO_LEN + 1],
}

impl IcaoCode {
    /// The code `s` (at most 8 bytes, no NUL; checked at compile time in constants).
    pub const fn from_ascii(s: &str) -> IcaoCode {
        let src = s.as_bytes();
        assert!(
            src.len() <= MAX_ICAO_LEN,
            "an ICAO code has at most 8 bytes"
        );
        let mut bytes = [0u8; MAX_ICAO_LEN + 1];
        let mut i = 0;
        while i < src.len() {
            assert!(src[i] != 0, "an ICAO code has no NUL byte");
            bytes[i] = src[i];
            i += 1;
        }
        IcaoCode { bytes }
    }

    /// The code, or `None` when it is longer than 8 bytes or holds a NUL.
    pub fn new(s: &str) -> Option<IcaoCode> {
        (s.len() <= MAX_ICAO_LEN && !s.as_bytes().contains(&0)).then(|| Self::from_ascii(s))
    }

    fn len(&self) -> usize {
        self.bytes
            .iter()
            .position(|&b| b == 0)
            .unwrap_or(MAX_ICAO_LEN)
    }

    pub fn as_str(&self) -> &str {
        // Built from a &str cut at its end: valid UTF-8.
        std::str::from_utf8(&self.bytes[..self.len()]).unwrap_or_default()
    }

    /// The code as a NUL-terminated C string that lives as long as `self`.
    pub fn as_c_str(&self) -> &CStr {
        CStr::from_bytes_until_nul(&self.bytes).unwrap_or_default()
    }
}

impl std::ops::Deref for IcaoCode {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl fmt::Display for IcaoCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for IcaoCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

impl PartialEq<str> for IcaoCode {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for IcaoCode {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<IcaoCode> for &str {
    fn eq(&self, other: &IcaoCode) -> bool {
        *self == other.as_str()
    }
}

impl Serialize for IcaoCode {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for IcaoCode {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let s = Cow::<'de, str>::deserialize(deserializer)?;
        IcaoCode::new(&s).ok_or_else(|| serde::de::Error::custom(ICAO_RULE))
    }
}

/// What a valid `icao` cell is (for messages).
const ICAO_RULE: &str = "must be a type code of 1 to 8 characters";

/// The numeric columns of the aircraft record, once, in CSV order after `icao`: each
/// column's doc, name (= the CSV header), type and physically possible range. It
/// generates the record struct, `COLUMNS`, `NUMERIC_COLUMNS` (which the C mirror in
/// `capi/src/aircraft_info.rs` is generated from) and the values the checks read.
macro_rules! aircraft_record {
    ($($(#[doc = $doc:literal])+ $name:ident: $ty:ty, $min:expr, $max:expr;)*) => {
        /// One row of the CSV, exactly as written (units in the column names).
        ///
        /// Table 1 (engines; thrust and fuel flows are total-aircraft values) and Table 2
        /// (airframe and design optimum).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct AircraftRecord {
            /// ICAO aircraft type designator, e.g. "A320".
            pub icao: IcaoCode,
            $($(#[doc = $doc])+ pub $name: $ty,)*
        }

        /// Column names in CSV order; the CSV header must match them exactly.
        pub const COLUMNS: [&str; 1 + NUMERIC_COLUMN_COUNT] = ["icao", $(stringify!($name)),*];

        /// Every numeric column with its doc, its kind and its range, in CSV order.
        pub const NUMERIC_COLUMNS: [NumericColumn; NUMERIC_COLUMN_COUNT] = [$(NumericColumn {
            name: stringify!($name),
            doc: concat!($($doc),+),
            integer: <$ty as ColumnType>::INTEGER,
            min: $min,
            max: $max,
        }),*];

        impl AircraftRecord {
            /// The numeric values in the order of `NUMERIC_COLUMNS`.
            pub fn numeric_values(&self) -> [f64; NUMERIC_COLUMN_COUNT] {
                [$(f64::from(self.$name)),*]
            }
        }
    };
}

/// Number of numeric columns (all but `icao`).
pub const NUMERIC_COLUMN_COUNT: usize = 27;

/// One numeric column of the aircraft record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericColumn {
    /// Field and CSV header name.
    pub name: &'static str,
    /// Meaning and unit.
    pub doc: &'static str,
    /// An integer column (a year, a 0/1 flag) rather than a real number.
    pub integer: bool,
    /// Smallest and largest physically possible value; outside is refused.
    pub min: f64,
    pub max: f64,
}

/// Whether a column's type is an integer (for `NumericColumn::integer`).
trait ColumnType {
    const INTEGER: bool;
}
impl ColumnType for u8 {
    const INTEGER: bool = true;
}
impl ColumnType for u16 {
    const INTEGER: bool = true;
}
impl ColumnType for f64 {
    const INTEGER: bool = false;
}

aircraft_record! {
    /// Year of first flight of the type.
    first_flight_year: u16, 1950.0, 2100.0;
    /// Nominal engine overall pressure ratio (OPR).
    nominal_opr: f64, 2.0, 100.0;
    /// Nominal engine bypass ratio (BPR), used by Eq. (29).
    nominal_bpr: f64, 0.0, 20.0;
    /// Maximum take-off static thrust (F00)_ISA, all engines, kN.
    max_takeoff_thrust_kn: f64, 1.0, 5000.0;
    /// Fuel flow at maximum take-off thrust, all engines, kg/s (Section 8).
    max_takeoff_fuel_flow_kg_s: f64, 0.01, 50.0;
    /// Fuel flow at flight idle, sea-level static, all engines, kg/s (Eq. 65).
    flight_idle_fuel_flow_kg_s: f64, 0.001, 10.0;
    /// Engine characteristic Mach number M_EC (Eq. E4).
    m_ec: f64, 0.2, 1.0;
    /// Engine characteristic throttle ratio TR_EC (Eq. E4).
    tr_ec: f64, 1.0, 20.0;
    /// Overall efficiency at the design optimum (η_o)_DO.
    eta_o_do: f64, 0.01, 0.8;
    /// η₁ of the engine paper (Ref. 6); kept for completeness, unused here.
    eta_1: f64, 0.01, 0.8;
    /// Total thrust coefficient at the design optimum (C_T)_DO (= drag coefficient).
    c_t_do: f64, 0.001, 0.2;
    /// Turbine entry temperature at maximum continuous climb (TET)_MCC, K.
    tet_mcc_k: f64, 700.0, 2500.0;
    /// Reference wing area S_ref (Airbus definition), m².
    wing_area_m2: f64, 5.0, 2000.0;
    /// Wing span s, m.
    wing_span_m: f64, 5.0, 150.0;
    /// Maximum fuselage width b_f, m.
    fuselage_width_m: f64, 0.5, 15.0;
    /// Wing quarter-chord sweep Λ_w, degrees.
    sweep_deg: f64, 0.0, 60.0;
    /// Zero-lift drag factor ψ₀ of Eq. (32).
    psi_0: f64, 1.0, 30.0;
    /// Weight parameter ψ₆ of Eq. (49) (gives MTOM).
    psi_6: f64, 0.05, 3.0;
    /// Design optimum Mach number M_DO.
    m_do: f64, 0.3, 0.95;
    /// Reynolds number at the design optimum (R^ac)_DO (check value, Eq. 34).
    reynolds_do: f64, 1e6, 1e10;
    /// Lift coefficient at the design optimum (C_L)_DO.
    c_l_do: f64, 0.1, 1.5;
    /// Technology-level Mach number (M_TF)^ac of Eq. (41).
    m_tf: f64, 0.4, 1.2;
    /// Wave-drag coefficient j₁ of Eq. (42).
    j_1: f64, 0.0, 1.0;
    /// Wave-drag onset j₂ of Eq. (42).
    j_2: f64, 0.3, 1.5;
    /// Maximum certified flight level (FL)_MO (cabin-pressure limit, Eq. 58).
    fl_mo: f64, 100.0, 650.0;
    /// Maximum operating Mach number M_MO.
    m_mo: f64, 0.3, 1.2;
    /// 1 if e_LS of Eq. (35) is multiplied by 1.075 (winglets; see the CSV header).
    winglets: u8, 0.0, 1.0;
}

/// Lightest and heaviest mass accepted for a type, as fractions of its MTOM.
pub const MIN_MASS_FRACTION: f64 = 0.2;
pub const MAX_MASS_FRACTION: f64 = 1.5;

/// Winglet multiplier on e_LS (see `AircraftRecord::winglets`).
pub const WINGLET_OSWALD_FACTOR: f64 = 1.075;

/// An aircraft ready for evaluation: the record plus quantities derived once.
#[derive(Debug, Clone, PartialEq)]
pub struct Aircraft {
    pub record: AircraftRecord,
    /// Maximum take-off mass from ψ₆, Eq. (49), kg.
    pub mtom_kg: f64,
    /// Aspect ratio AR = s²/S_ref, Eq. (31).
    pub aspect_ratio: f64,
    /// Fuselage interference δ₂ = 2 (b_f/s)², Eq. (36).
    pub delta_2: f64,
    /// cos Λ_w.
    pub cos_sweep: f64,
    /// Characteristic length l = S_ref^½, m (Eq. 34).
    pub reference_length_m: f64,
    /// Wave-drag variable at the design optimum X_DO, Eq. (43).
    pub x_do: f64,
    /// Engine exponent η₂ = 0.65 (1 − 0.035 BPR), Eq. (29).
    pub eta_2: f64,
    /// Oswald multiplier: 1.075 with winglets, else 1.
    pub oswald_multiplier: f64,
}

impl Aircraft {
    /// Builds an aircraft from a record after checking every value. `row` is for messages.
    pub fn from_record(record: AircraftRecord, row: usize) -> Result<Aircraft, ModelError> {
        validate(&record, row)?;
        let r = &record;
        let cos_sweep = r.sweep_deg.to_radians().cos();
        let mtom_kg =
            r.psi_6 * 0.5 * GAMMA * P_TP_ISA_PA * r.m_do * r.m_do * r.wing_area_m2 / G_ISA_M_S2;
        let x_do = r.m_do * cos_sweep / (r.m_tf - 0.10 * r.c_l_do / (cos_sweep * cos_sweep));
        Ok(Aircraft {
            mtom_kg,
            aspect_ratio: r.wing_span_m * r.wing_span_m / r.wing_area_m2,
            delta_2: 2.0 * (r.fuselage_width_m / r.wing_span_m).powi(2),
            cos_sweep,
            reference_length_m: r.wing_area_m2.sqrt(),
            x_do,
            eta_2: 0.65 * (1.0 - 0.035 * r.nominal_bpr),
            oswald_multiplier: if r.winglets == 1 {
                WINGLET_OSWALD_FACTOR
            } else {
                1.0
            },
            record,
        })
    }

    /// ICAO type code.
    pub fn icao(&self) -> &str {
        self.record.icao.as_str()
    }

    /// ICAO type code as a NUL-terminated C string that lives as long as `self`.
    pub fn icao_c_str(&self) -> &CStr {
        self.record.icao.as_c_str()
    }

    /// The masses possible for this type, kg: 0.2 to 1.5 MTOM (operating empty masses
    /// are ~0.5 MTOM; anything outside is a unit or data error).
    #[inline]
    pub fn mass_range_kg(&self) -> (f64, f64) {
        (
            MIN_MASS_FRACTION * self.mtom_kg,
            MAX_MASS_FRACTION * self.mtom_kg,
        )
    }

    /// Checks that a mass is possible for this type (`mass_range_kg`); the error names
    /// the type, its MTOM and the range in kg.
    #[inline]
    pub fn check_mass(&self, mass_kg: f64) -> Result<f64, ModelError> {
        let (min, max) = self.mass_range_kg();
        if mass_kg.is_finite() && mass_kg >= min && mass_kg <= max {
            Ok(mass_kg)
        } else {
            Err(self.mass_error(mass_kg))
        }
    }

    #[cold]
    fn mass_error(&self, mass_kg: f64) -> ModelError {
        ModelError::MassOutOfRange {
            value: mass_kg,
            aircraft: self.icao().to_string(),
            mtom_kg: self.mtom_kg,
        }
    }
}

fn validate(r: &AircraftRecord, row: usize) -> Result<(), ModelError> {
    let bad = |column: &str, value: String, reason: String| ModelError::Database {
        row,
        column: column.to_string(),
        value,
        reason,
    };
    if r.icao.trim().is_empty() {
        return Err(bad("icao", r.icao.to_string(), ICAO_RULE.into()));
    }
    for (column, value) in NUMERIC_COLUMNS.iter().zip(r.numeric_values()) {
        let (lo, hi) = (column.min, column.max);
        if !(value.is_finite() && value >= lo && value <= hi) {
            return Err(bad(
                column.name,
                value.to_string(),
                format!("outside the physically possible range [{lo}, {hi}]"),
            ));
        }
    }
    if r.flight_idle_fuel_flow_kg_s >= r.max_takeoff_fuel_flow_kg_s {
        return Err(bad(
            "flight_idle_fuel_flow_kg_s",
            r.flight_idle_fuel_flow_kg_s.to_string(),
            "must be below max_takeoff_fuel_flow_kg_s".into(),
        ));
    }
    if r.fuselage_width_m >= r.wing_span_m {
        return Err(bad(
            "fuselage_width_m",
            r.fuselage_width_m.to_string(),
            "must be below wing_span_m".into(),
        ));
    }
    if r.m_mo < r.m_do {
        return Err(bad(
            "m_mo",
            r.m_mo.to_string(),
            "must not be below m_do".into(),
        ));
    }
    let cos2 = r.sweep_deg.to_radians().cos().powi(2);
    if r.m_tf - 0.10 * r.c_l_do / cos2 <= 0.0 {
        return Err(bad(
            "m_tf",
            r.m_tf.to_string(),
            "gives a non-positive crest-critical Mach number at (C_L)_DO (Eq. 41)".into(),
        ));
    }
    Ok(())
}

/// Largest aircraft CSV file read, bytes.
const MAX_CSV_BYTES: u64 = 16 * 1024 * 1024;

// The rows of data/aircraft.csv as `const EMBEDDED_RECORDS: [AircraftRecord; N]`.
include!(concat!(env!("OUT_DIR"), "/aircraft_table.rs"));

/// Number of aircraft in the embedded database.
pub const EMBEDDED_COUNT: usize = EMBEDDED_RECORDS.len();

/// A set of aircraft, looked up by ICAO code.
#[derive(Debug, Clone)]
pub struct AircraftDatabase {
    /// Borrowed from a static for the embedded database, owned for a user's file.
    aircraft: Cow<'static, [Aircraft]>,
}

impl AircraftDatabase {
    /// The embedded database. Its aircraft are derived from the constant records on
    /// first use into static storage: no parsing and no heap, so nothing is left
    /// behind when a shared library holding it is unloaded.
    pub fn embedded() -> &'static AircraftDatabase {
        static AIRCRAFT: OnceLock<[Aircraft; EMBEDDED_COUNT]> = OnceLock::new();
        static DB: OnceLock<AircraftDatabase> = OnceLock::new();
        DB.get_or_init(|| {
            let aircraft = AIRCRAFT.get_or_init(|| {
                std::array::from_fn(|i| {
                    Aircraft::from_record(EMBEDDED_RECORDS[i].clone(), i + 1)
                        .expect("the embedded aircraft database is valid (checked by tests)")
                })
            });
            AircraftDatabase {
                aircraft: Cow::Borrowed(aircraft),
            }
        })
    }

    /// Parses a CSV text with the columns of `COLUMNS` ('#' lines are comments).
    pub fn from_csv_str(text: &str) -> Result<AircraftDatabase, ModelError> {
        Self::parse(text, None)
    }

    /// Reads and parses a CSV file.
    pub fn from_csv_path(
        path: impl AsRef<std::path::Path>,
    ) -> Result<AircraftDatabase, ModelError> {
        let path = path.as_ref();
        let io = |e: std::io::Error| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        // A database is a few kB; reading at most 16 MiB keeps /dev/zero or a FIFO from
        // exhausting memory.
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(
            &mut std::io::Read::take(std::fs::File::open(path).map_err(io)?, MAX_CSV_BYTES + 1),
            &mut bytes,
        )
        .map_err(io)?;
        let source = path.display().to_string();
        let bad = |reason: String| ModelError::DatabaseFile {
            source: Some(source.clone()),
            reason,
        };
        if bytes.len() as u64 > MAX_CSV_BYTES {
            return Err(bad(format!(
                "the file is larger than {} MiB: not an aircraft database",
                MAX_CSV_BYTES >> 20
            )));
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let line = 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
            bad(format!(
                "the file is not UTF-8 text (line {line}, byte {at})"
            ))
        })?;
        Self::parse(&text, Some(&source))
    }

    /// Parses `text`; `source` (the file, if any) is named in file-level errors.
    fn parse(text: &str, source: Option<&str>) -> Result<AircraftDatabase, ModelError> {
        let bad = |reason: String| ModelError::DatabaseFile {
            source: source.map(str::to_string),
            reason,
        };
        let mut reader = CsvRows::new(text.as_bytes()).comment(Some(b'#')).trim(true);
        let unreadable = |e: std::io::Error| bad(format!("unreadable: {e}"));
        let mut headers = csv::StringRecord::new();
        match reader.next_text_row(&mut headers).map_err(unreadable)? {
            None => return Err(bad("it is empty: no header row and no aircraft rows".into())),
            Some(Err(e)) => return Err(bad(format!("unreadable header: {e}"))),
            Some(Ok(_)) => {}
        }
        if let Some(missing) = COLUMNS.iter().find(|c| !headers.iter().any(|h| h == **c)) {
            return Err(bad(format!("the header has no column '{missing}'")));
        }
        let mut aircraft: Vec<Aircraft> = Vec::new();
        let mut record = csv::StringRecord::new();
        let mut row = 0;
        while let Some(read) = reader.next_text_row(&mut record).map_err(unreadable)? {
            row += 1;
            let span = read.map_err(|e| bad(format!("row {row} is unreadable: {e}")))?;
            if record.len() != headers.len() {
                let hint = span
                    .quote_warning()
                    .map_or(String::new(), |w| format!(" ({w})"));
                return Err(bad(format!(
                    "row {row} ({}) has {} fields, the header has {}{hint}",
                    span.describe(),
                    record.len(),
                    headers.len()
                )));
            }
            let parsed: AircraftRecord = record
                .deserialize(Some(&headers))
                .map_err(|e| describe_field_error(&e, &record, &headers, row))?;
            if aircraft
                .iter()
                .any(|a| a.record.icao.eq_ignore_ascii_case(&parsed.icao))
            {
                return Err(ModelError::Database {
                    row,
                    column: "icao".into(),
                    value: parsed.icao.to_string(),
                    reason: "duplicate aircraft type".into(),
                });
            }
            aircraft.push(Aircraft::from_record(parsed, row)?);
        }
        if aircraft.is_empty() {
            return Err(bad("it has a header but no aircraft rows".into()));
        }
        Ok(AircraftDatabase {
            aircraft: Cow::Owned(aircraft),
        })
    }

    /// The aircraft with this ICAO code (case-insensitive), or an error with suggestions
    /// (none for an empty code).
    pub fn get(&self, code: &str) -> Result<&Aircraft, ModelError> {
        let wanted = code.trim();
        self.aircraft
            .iter()
            .find(|a| a.record.icao.eq_ignore_ascii_case(wanted))
            .ok_or_else(|| ModelError::UnknownAircraft {
                code: code.to_string(),
                suggestions: if wanted.is_empty() {
                    Vec::new()
                } else {
                    self.suggest(wanted)
                },
            })
    }

    /// The three known codes nearest to `code` (edit distance, then alphabetical). Only
    /// the first [`SUGGESTION_CHARS`] characters of `code` are compared, so that the
    /// work is bounded however long the code is.
    pub fn suggest(&self, code: &str) -> Vec<String> {
        let wanted: Vec<char> = code
            .chars()
            .take(SUGGESTION_CHARS)
            .map(|c| c.to_ascii_uppercase())
            .collect();
        let mut scored: Vec<(usize, &str)> = self
            .aircraft
            .iter()
            .map(|a| {
                let icao = a.record.icao.as_str();
                (edit_distance(&wanted, icao), icao)
            })
            .collect();
        scored.sort();
        scored
            .into_iter()
            .take(3)
            .map(|(_, c)| c.to_string())
            .collect()
    }

    pub fn len(&self) -> usize {
        self.aircraft.len()
    }

    pub fn is_empty(&self) -> bool {
        self.aircraft.is_empty()
    }

    /// The position of the aircraft with this ICAO code (case-insensitive), if any.
    pub fn position(&self, code: &str) -> Option<usize> {
        let wanted = code.trim();
        self.aircraft
            .iter()
            .position(|a| a.record.icao.eq_ignore_ascii_case(wanted))
    }

    pub fn iter(&self) -> impl Iterator<Item = &Aircraft> {
        self.aircraft.iter()
    }

    /// The aircraft at a position (database order), if any.
    pub fn by_index(&self, index: usize) -> Option<&Aircraft> {
        self.aircraft.get(index)
    }
}

/// Turns a serde field error into one naming the row, column and value.
fn describe_field_error(
    error: &csv::Error,
    record: &csv::StringRecord,
    headers: &csv::StringRecord,
    row: usize,
) -> ModelError {
    let field = match error.kind() {
        // A code that is too long is reported by IcaoCode without a field position.
        csv::ErrorKind::Deserialize { err, .. } if err.to_string().contains(ICAO_RULE) => {
            headers.iter().position(|h| h == "icao").map(|i| i as u64)
        }
        csv::ErrorKind::Deserialize { err, .. } => err.field(),
        _ => None,
    };
    match field {
        Some(index) => {
            let index = index as usize;
            ModelError::Database {
                row,
                column: headers.get(index).unwrap_or("").to_string(),
                value: record.get(index).unwrap_or("").to_string(),
                reason: if headers.get(index) == Some("icao") {
                    ICAO_RULE.into()
                } else {
                    "not a valid number".into()
                },
            }
        }
        None => ModelError::Database {
            row,
            column: String::new(),
            value: String::new(),
            reason: error.to_string(),
        },
    }
}

/// Characters of an unknown code compared for suggestions: twice the longest code a
/// database may hold (8), so that a near miss is still found.
pub const SUGGESTION_CHARS: usize = 16;

/// Levenshtein distance between `a` (upper case) and a known code `b` (compared in upper
/// case); O(len(a) · len(b)) with two rows of memory.
fn edit_distance(a: &[char], b: &str) -> usize {
    let b: Vec<char> = b.chars().map(|c| c.to_ascii_uppercase()).collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, &ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cost = usize::from(ca != cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_database_has_all_67_types() {
        let db = AircraftDatabase::embedded();
        assert_eq!(db.len(), 67);
        assert_eq!(db.iter().filter(|a| a.record.winglets == 1).count(), 14);
    }

    /// The table build.rs generated is the CSV as serde reads it, row for row.
    #[test]
    fn generated_table_equals_the_parsed_csv() {
        let parsed = AircraftDatabase::from_csv_str(EMBEDDED_CSV).unwrap();
        let embedded = AircraftDatabase::embedded();
        assert_eq!(parsed.len(), EMBEDDED_COUNT);
        for (a, b) in parsed.iter().zip(embedded.iter()) {
            assert_eq!(a, b, "{}", a.icao());
        }
        assert!(matches!(embedded.aircraft, Cow::Borrowed(_)));
        assert_eq!(
            embedded.position("b738"),
            Some(embedded.iter().position(|a| a.icao() == "B738").unwrap())
        );
        assert_eq!(embedded.get("A320").unwrap().icao_c_str(), c"A320");
    }

    #[test]
    fn icao_codes_are_1_to_8_bytes() {
        assert_eq!(IcaoCode::new("B77W").unwrap(), "B77W");
        assert_eq!(IcaoCode::new("ABCDEFGH").unwrap().as_c_str(), c"ABCDEFGH");
        assert!(IcaoCode::new("ABCDEFGHI").is_none());
        assert!(IcaoCode::new("A\0").is_none());
        let text = format!(
            "{}\n{}\n",
            header(),
            A320_ROW.replacen("A320", "A320NEOXX", 1)
        );
        let e = AircraftDatabase::from_csv_str(&text)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("icao") && e.contains("A320NEOXX") && e.contains("1 to 8"),
            "{e}"
        );
    }

    #[test]
    fn mtom_from_psi6() {
        // Eq. (49) for the A320: ψ6 = 0.656, M_DO = 0.753, S = 122.4 m² → 73.5 t.
        let a = AircraftDatabase::embedded().get("a320").unwrap();
        assert!((a.mtom_kg - 73_547.0).abs() < 20.0, "{}", a.mtom_kg);
    }

    #[test]
    fn unknown_code_suggests_neighbours() {
        let err = AircraftDatabase::embedded().get("A32O").unwrap_err();
        match &err {
            ModelError::UnknownAircraft { suggestions, .. } => {
                assert!(suggestions.contains(&"A320".to_string()), "{suggestions:?}");
            }
            other => panic!("{other:?}"),
        }
        assert!(err.to_string().contains("did you mean"));
        // Even a code far from all others gets the nearest three.
        assert_eq!(AircraftDatabase::embedded().suggest("XYZW").len(), 3);
    }

    fn header() -> String {
        COLUMNS.join(",")
    }

    const A320_ROW: &str = "A320,1987,27,5.6,225,2.15,0.22,0.701,5.59,0.309,0.358,0.0347,1529,122.4,34.10,3.95,25.0,8.40,0.656,0.753,5.59E+07,0.590,0.750,0.073,0.869,410,0.82,0";

    #[test]
    fn user_csv_loads() {
        let db = AircraftDatabase::from_csv_str(&format!("{}\n{}\n", header(), A320_ROW)).unwrap();
        assert_eq!(db.len(), 1);
    }

    #[test]
    fn user_csv_errors_name_row_column_value() {
        // Missing column.
        let text = format!("{}\n{}\n", header().replace(",psi_6", ""), A320_ROW);
        let e = AircraftDatabase::from_csv_str(&text)
            .unwrap_err()
            .to_string();
        assert_eq!(e, "aircraft CSV text: the header has no column 'psi_6'");
        // Not a number.
        let text = format!("{}\n{}\n", header(), A320_ROW.replace(",8.40,", ",eight,"));
        let e = AircraftDatabase::from_csv_str(&text)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("row 1") && e.contains("psi_0") && e.contains("eight"),
            "{e}"
        );
        // Duplicate.
        let text = format!("{}\n{}\n{}\n", header(), A320_ROW, A320_ROW);
        let e = AircraftDatabase::from_csv_str(&text)
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 2") && e.contains("duplicate"), "{e}");
        // Duplicates differing only in case are duplicates too (look-up ignores case).
        let lower = A320_ROW.replacen("A320", "a320", 1);
        let text = format!("{}\n{}\n{}\n", header(), A320_ROW, lower);
        let e = AircraftDatabase::from_csv_str(&text)
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 2") && e.contains("duplicate"), "{e}");
        // Physically impossible: negative wing area.
        let text = format!(
            "{}\n{}\n",
            header(),
            A320_ROW.replace(",122.4,", ",-122.4,")
        );
        let e = AircraftDatabase::from_csv_str(&text)
            .unwrap_err()
            .to_string();
        assert!(e.contains("wing_area_m2") && e.contains("-122.4"), "{e}");
    }

    #[test]
    fn unreadable_files_are_data_errors() {
        let path = std::env::temp_dir().join(format!("psm_not_utf8_{}.csv", std::process::id()));
        std::fs::write(&path, [0xff, 0xfe, b'\n']).unwrap();
        let e = AircraftDatabase::from_csv_path(&path).unwrap_err();
        assert!(e.to_string().contains("not UTF-8"), "{e}");
        std::fs::remove_file(&path).ok();
        let e = AircraftDatabase::from_csv_path("/dev/zero").unwrap_err();
        assert!(e.to_string().contains("larger than 16 MiB"), "{e}");
        let e = AircraftDatabase::from_csv_path("/nonexistent/x.csv").unwrap_err();
        assert!(matches!(e, ModelError::Io { .. }));
    }

    #[test]
    fn an_empty_code_says_so_and_a_huge_one_costs_and_shows_little() {
        let db = AircraftDatabase::embedded();
        for empty in ["", "   "] {
            let e = db.get(empty).unwrap_err();
            assert_eq!(
                e.to_string(),
                "the aircraft type code is empty (expected an ICAO type designator such as \
                 A320)"
            );
        }
        // A million characters: only the first 16 are compared, and the message shows
        // the code shortened with its length.
        let huge = format!("A32O{}", "X".repeat(999_996));
        let e = db.get(&huge).unwrap_err();
        let ModelError::UnknownAircraft { suggestions, .. } = &e else {
            panic!("{e:?}");
        };
        assert_eq!(suggestions, &db.suggest(&huge[..16]));
        assert_eq!(suggestions[0], "A320");
        assert_eq!(
            e.to_string(),
            format!(
                "unknown aircraft type 'A32O{}…' (1000000 characters); did you mean {}?",
                "X".repeat(20),
                suggestions.join(", ")
            )
        );
    }

    #[test]
    fn file_level_errors_name_the_file_and_the_problem_not_a_cell() {
        let dir = std::env::temp_dir().join(format!("psm_db_errors_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let load = |name: &str, bytes: &[u8]| {
            let path = dir.join(name);
            std::fs::write(&path, bytes).unwrap();
            let e = AircraftDatabase::from_csv_path(&path).unwrap_err();
            assert!(matches!(e, ModelError::DatabaseFile { .. }), "{e:?}");
            let text = e.to_string();
            let prefix = format!("aircraft file '{}': ", path.display());
            assert!(text.starts_with(&prefix), "{text}");
            assert!(
                !text.contains("row 0") && !text.contains("column ''"),
                "{text}"
            );
            text[prefix.len()..].to_string()
        };
        let row = format!("{}\n{}\n", header(), A320_ROW);
        let mut latin1 = row.clone().into_bytes();
        latin1.extend(b"# caf\xe9\n");
        assert_eq!(
            load("latin1.csv", &latin1),
            format!(
                "the file is not UTF-8 text (line 3, byte {})",
                row.len() + 5
            )
        );
        assert_eq!(
            load("empty.csv", b""),
            "it is empty: no header row and no aircraft rows"
        );
        assert_eq!(
            load("header.csv", header().as_bytes()),
            "it has a header but no aircraft rows"
        );
        // A stray quote on line 3 merges the rows after it: the error says where.
        let mut text = format!("{}\n{}\n\"{}\n", header(), A320_ROW, A320_ROW);
        for _ in 0..5 {
            text.push_str(A320_ROW);
            text.push('\n');
        }
        let e = load("quote.csv", text.as_bytes());
        assert!(
            e.starts_with("row 2 (lines 3 to 8) has 1 fields, the header has 28")
                && e.contains("a quoted field opened on line 3"),
            "{e}"
        );
        // A cell beyond 1 MiB is a row error, not memory for it.
        let huge = format!("{}\n{},{}\n", header(), "A".repeat(2 << 20), &A320_ROW[5..]);
        let e = load("huge.csv", huge.as_bytes());
        assert!(
            e.starts_with("row 1 is unreadable: the row on line 2 is"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn edit_distance_basics() {
        let d = |a: &str, b: &str| edit_distance(&a.chars().collect::<Vec<_>>(), b);
        assert_eq!(d("A320", "a320"), 0);
        assert_eq!(d("A32O", "A320"), 1);
        assert_eq!(d("B77", "B77W"), 1);
        assert_eq!(d("KITTEN", "SITTING"), 3);
        assert_eq!(d("", "E190"), 4);
    }
}

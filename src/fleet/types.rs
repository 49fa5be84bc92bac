//! Which modelled type a flight's aircraft type designator stands for.
//!
//! A designator is one of the database's types, a synonym listed in
//! `data/aircraft_synonyms.csv` (a shortened, stretched or re-engined variant of a
//! modelled type, which stands in for it), a type listed there as not modelled
//! (turboprops, pistons, helicopters, business jets, families the paper does not cover),
//! or unknown. Fleet inventories report the last two per flight and count them; they are
//! never computed.

use crate::aircraft::{Aircraft, AircraftDatabase};
use crate::error::ModelError;

/// The embedded synonyms table.
pub const EMBEDDED_SYNONYMS_CSV: &str = include_str!("../../data/aircraft_synonyms.csv");

/// Longest designator looked up: ICAO designators have 2 to 4 characters; anything much
/// longer is not one (and is not worth the work of a lookup).
const MAX_DESIGNATOR_LEN: usize = 16;

/// One row of the synonyms table.
#[derive(Debug, Clone, PartialEq)]
pub struct Synonym {
    /// The ICAO designator (upper case).
    pub icao: String,
    /// The modelled type that stands in, or `None`: not modelled.
    pub modelled_as: Option<String>,
    /// Why (the variant's relation to the stand-in, or why it is not modelled).
    pub reason: String,
}

/// How a designator was resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolution<'a> {
    /// One of the database's types.
    Modelled(&'a Aircraft),
    /// A synonym: `aircraft` stands in for the designator.
    Synonym {
        aircraft: &'a Aircraft,
        reason: &'a str,
    },
    /// A known type the model does not cover.
    NotModelled { reason: &'a str },
    /// Not in the database nor in the synonyms table (or empty).
    Unknown,
}

impl Resolution<'_> {
    /// The status word written per flight: `modelled`, `synonym`, `not_modelled`,
    /// `unknown_type`.
    pub fn name(&self) -> &'static str {
        match self {
            Resolution::Modelled(_) => "modelled",
            Resolution::Synonym { .. } => "synonym",
            Resolution::NotModelled { .. } => "not_modelled",
            Resolution::Unknown => "unknown_type",
        }
    }

    /// The aircraft to compute with, if any.
    pub fn aircraft(&self) -> Option<&Aircraft> {
        match *self {
            Resolution::Modelled(a) | Resolution::Synonym { aircraft: a, .. } => Some(a),
            _ => None,
        }
    }
}

/// The synonyms table, checked against a database.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeTable {
    synonyms: Vec<Synonym>,
}

impl TypeTable {
    /// The embedded table (parsed anew: it is small, and nothing is kept in a static).
    pub fn embedded() -> TypeTable {
        TypeTable::from_csv_str(EMBEDDED_SYNONYMS_CSV)
            .expect("the embedded synonyms table is valid (tested)")
    }

    /// Reads a table with the header `icao,modelled_as,reason` (`#` lines are comments).
    pub fn from_csv_str(text: &str) -> Result<TypeTable, ModelError> {
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header = reader
            .headers()
            .map_err(|e| data_error(0, &e.to_string()))?;
        if header.iter().collect::<Vec<_>>() != ["icao", "modelled_as", "reason"] {
            return Err(data_error(0, "the header must be icao,modelled_as,reason"));
        }
        let mut synonyms: Vec<Synonym> = Vec::new();
        for (k, record) in reader.records().enumerate() {
            let row = k + 1;
            let record = record.map_err(|e| data_error(row, &e.to_string()))?;
            let icao = record[0].to_ascii_uppercase();
            if icao.is_empty() || synonyms.iter().any(|s| s.icao == icao) {
                return Err(data_error(row, "empty or repeated designator"));
            }
            let target = record[1].to_ascii_uppercase();
            synonyms.push(Synonym {
                icao,
                modelled_as: (!target.is_empty()).then_some(target),
                reason: record[2].to_string(),
            });
        }
        Ok(TypeTable { synonyms })
    }

    /// Every row.
    pub fn synonyms(&self) -> &[Synonym] {
        &self.synonyms
    }

    /// Checks that every stand-in is in `db` and no synonym shadows one of its types.
    pub fn check_against(&self, db: &AircraftDatabase) -> Result<(), ModelError> {
        for (k, s) in self.synonyms.iter().enumerate() {
            if db.get(&s.icao).is_ok() {
                return Err(data_error(k + 1, "the designator is a modelled type"));
            }
            if let Some(t) = &s.modelled_as {
                if db.get(t).is_err() {
                    return Err(data_error(k + 1, "modelled_as is not in the database"));
                }
            }
        }
        Ok(())
    }

    /// What `designator` (any case, surrounding spaces ignored) stands for in `db`.
    pub fn resolve<'a>(&'a self, db: &'a AircraftDatabase, designator: &str) -> Resolution<'a> {
        let code = designator.trim();
        if code.is_empty() || code.len() > MAX_DESIGNATOR_LEN {
            return Resolution::Unknown;
        }
        // `db.get` without its error (whose suggestions cost an edit distance to every
        // type, for each flight of a type that is not modelled).
        let modelled = |code: &str| db.iter().find(|a| a.icao().eq_ignore_ascii_case(code));
        if let Some(a) = modelled(code) {
            return Resolution::Modelled(a);
        }
        let Some(s) = self
            .synonyms
            .iter()
            .find(|s| s.icao.eq_ignore_ascii_case(code))
        else {
            return Resolution::Unknown;
        };
        match s.modelled_as.as_deref().map(|t| modelled(t.trim())) {
            Some(Some(aircraft)) => Resolution::Synonym {
                aircraft,
                reason: &s.reason,
            },
            // A stand-in missing from a user's database: the type is not modelled there.
            Some(None) | None => Resolution::NotModelled { reason: &s.reason },
        }
    }
}

fn data_error(row: usize, message: &str) -> ModelError {
    ModelError::Database {
        row,
        column: String::new(),
        value: String::new(),
        reason: format!("aircraft synonyms: {message}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_table_is_consistent_with_the_database() {
        let db = AircraftDatabase::embedded();
        let t = TypeTable::embedded();
        t.check_against(db).unwrap();
        assert!(t.synonyms().len() > 90, "{}", t.synonyms().len());
        // Every stand-in is a type of the same maker family: spot checks.
        for (code, stand_in) in [
            ("A19N", "A20N"),
            ("B3XM", "B39M"),
            ("CRJ7", "CRJ9"),
            ("MD88", "MD82"),
            ("RJ85", "RJ1H"),
        ] {
            match t.resolve(db, code) {
                Resolution::Synonym { aircraft, reason } => {
                    assert_eq!(aircraft.icao(), stand_in);
                    assert!(!reason.is_empty());
                }
                other => panic!("{code}: {other:?}"),
            }
        }
    }

    #[test]
    fn designators_resolve_to_their_kind() {
        let db = AircraftDatabase::embedded();
        let t = TypeTable::embedded();
        assert!(matches!(t.resolve(db, " a320 "), Resolution::Modelled(a) if a.icao() == "A320"));
        assert_eq!(t.resolve(db, "AT76").name(), "not_modelled");
        assert_eq!(t.resolve(db, "C172").name(), "not_modelled");
        assert_eq!(t.resolve(db, "ZZZZ").name(), "unknown_type");
        assert_eq!(t.resolve(db, "").name(), "unknown_type");
        // A long string is not a designator and costs no search.
        assert_eq!(t.resolve(db, &"A".repeat(1 << 20)).name(), "unknown_type");
        assert_eq!(
            t.resolve(db, "A19N").aircraft().map(|a| a.icao()),
            Some("A20N")
        );
        assert!(t.resolve(db, "AT76").aircraft().is_none());
    }

    #[test]
    fn bad_tables_are_refused() {
        assert!(TypeTable::from_csv_str("code,as,why\n").is_err());
        assert!(TypeTable::from_csv_str("icao,modelled_as,reason\nX,A320,a\nx,A320,b\n").is_err());
        let t = TypeTable::from_csv_str("icao,modelled_as,reason\nXYZ1,NOPE,a\n").unwrap();
        assert!(t.check_against(AircraftDatabase::embedded()).is_err());
        let t = TypeTable::from_csv_str("icao,modelled_as,reason\nA320,A321,a\n").unwrap();
        assert!(t.check_against(AircraftDatabase::embedded()).is_err());
    }
}

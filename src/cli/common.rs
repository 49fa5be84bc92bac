//! Helpers shared by the subcommands: loading the database, picking an aircraft.

use psmodel::AircraftDatabase;

/// The embedded database, or a user's CSV when `path` is given.
pub fn database(path: Option<&std::path::Path>) -> Result<std::borrow::Cow<'static, AircraftDatabase>, String> {
    match path {
        None => Ok(std::borrow::Cow::Borrowed(AircraftDatabase::embedded())),
        Some(p) => AircraftDatabase::from_csv_path(p)
            .map(std::borrow::Cow::Owned)
            .map_err(|e| e.to_string()),
    }
}

//! A case that optimises several devices on one cable: `[cable]`, up to four `[[devices]]`
//! whose parameters may be ranges (`position = [0.05, 0.5]`: free) and a case's optimisation
//! sections (`[objective]`, `[requirement]`, `[robust]`, `[sweep]`, `[solver]`, `[spec]`).
//!
//! Read by the one reader ([`super::read`]): the devices by [`super::device`], the sections
//! by [`super::validate`], so that every field, objective, requirement and setting means
//! what it means for one device.

use super::system::DeviceTemplate;
use super::types::{CaseError, Problem};

/// A checked several-device case: the checked file itself ([`super::CheckedFile`]), its
/// devices a `[[devices]]` list or the one-device form's one entry.
pub type ListCase = super::CheckedFile;

/// Parses and checks a several-device case to optimise (at least one free parameter).
/// `source` names it in messages.
pub fn parse_list_case(text: &str, source: &str) -> Result<ListCase, CaseError> {
    require_free(parse_list_design(text, source)?, source)
}

/// `case` if one of its parameters is free: a list to optimise.
pub fn require_free(case: ListCase, source: &str) -> Result<ListCase, CaseError> {
    if !case.devices.iter().any(DeviceTemplate::has_free) {
        return Err(CaseError {
            file: source.into(),
            problems: vec![Problem {
                path: "devices".into(),
                message: "every parameter is fixed: give at least one [lo, hi] range to optimise (a fixed configuration is for `spec`, `simulate`, `modes --system` and `frf --system`)".into(),
            }],
        });
    }
    Ok(case)
}

/// Parses and checks a several-device case whose parameters may all be fixed: a fixed
/// configuration for `spec` and `simulate`, or a result's case read back. A fixed one
/// without an `[objective]` reports the weakest of cable modes 1 to
/// [`FIXED_OBJECTIVE_MODES`](super::validate::FIXED_OBJECTIVE_MODES).
/// The one-device form (`[device]` + `[design]`) is read as a one-entry list.
pub fn parse_list_design(text: &str, source: &str) -> Result<ListCase, CaseError> {
    super::read(text, source, true)
}

/// Reads and checks a several-device case file to optimise.
pub fn load_list_case(path: &std::path::Path) -> Result<ListCase, CaseError> {
    let (text, source) = super::read_case_file(path)?;
    parse_list_case(&text, &source)
}

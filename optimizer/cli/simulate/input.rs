//! What `simulate` reads: a one-device or device-list result (one cable of a bridge's), or a
//! fixed case; a device list as the one-device case of its element's device and the devices
//! beside it.

use crate::case::Case;
use crate::cli::args::SimulateArgs;
use crate::cli::error::CliError;
use crate::cli::spec::ListEntry;
use crate::refine::Design;
use crate::simulate::plan::ListDesign;

/// What simulate reads: the case and the design (for a device list, its element's
/// device's, and the list), and a device list's own entry (its case and result, which its
/// specification's amplitude study is built from).
pub(super) type Input = ((Case, Design, Option<ListDesign>), Option<ListEntry>);

/// The input file read, the case's `[mr]` (and a list's) replaced by `--mr FILE`'s where
/// given.
pub(super) fn load(a: &SimulateArgs) -> Result<Input, CliError> {
    let ((mut case, design, list), mut entry) = load_input(a)?;
    if let Some(path) = &a.mr {
        let file = path.display().to_string();
        let text = crate::case::read_input(path)
            .map_err(|e| CliError::Input(format!("--mr {file}: cannot be read: {e}")))?;
        let settings = crate::case::read_mr_file(&text, &file)
            .map_err(|e| CliError::Input(format!("--mr: {e}")))?;
        if let Some(e) = entry.as_mut() {
            e.case.mr = Some(settings.clone());
        }
        case.file.mr = Some(settings);
    }
    Ok(((case, design, list), entry))
}

fn load_input(a: &SimulateArgs) -> Result<Input, CliError> {
    use crate::cli::spec::{Cable, read_cables};
    let file = a.input.display().to_string();
    let text = crate::case::read_input(&a.input)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let cables = read_cables(&a.input, &text, &file, "simulate")?;
    let ids: Vec<Option<String>> = cables.iter().map(|c| c.id().map(str::to_string)).collect();
    let pick = one_cable(a, &file, &ids)?;
    let cable = cables.into_iter().nth(pick).expect("picked from the list");
    for w in cable.warnings() {
        eprintln!("cabledamp: warning: {w}");
    }
    match cable {
        Cable::One(e) => Ok(((e.case, e.design, None), None)),
        Cable::List(entry) => {
            let nominal = &entry.result.evaluation.scenarios
                [crate::design::nearest_nominal(entry.case.tension_factors.iter().copied())];
            let (case, design, list) = crate::design::list_element(
                &entry.case,
                &entry.result.evaluation.values,
                (&nominal.spectrum, &nominal.system),
                &file,
            )
            .map_err(CliError::Input)?;
            Ok(((case, design, Some(list)), Some(entry)))
        }
    }
}

/// The cable of a result that simulate takes: the only one, or `--cable ID` of a bridge's.
pub(super) fn one_cable(
    a: &SimulateArgs,
    file: &str,
    ids: &[Option<String>],
) -> Result<usize, CliError> {
    let known = || {
        ids.iter()
            .flatten()
            .map(String::as_str)
            .collect::<Vec<_>>()
            .join(", ")
    };
    match &a.cable {
        None if ids.len() == 1 => Ok(0),
        None => Err(CliError::Input(format!(
            "{file}: a whole-bridge result of {} cables: say which with --cable ID (one of {})",
            ids.len(),
            known()
        ))),
        Some(id) => ids
            .iter()
            .position(|c| c.as_deref() == Some(id.as_str()))
            .ok_or_else(|| {
                CliError::Input(format!(
                    "--cable: `{}` is not a cable of {file} (its cables: {})",
                    crate::case::rules::printable(id),
                    if ids.iter().all(Option::is_none) {
                        "one, without an id".to_string()
                    } else {
                        known()
                    }
                ))
            }),
    }
}

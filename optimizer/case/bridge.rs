//! Whole-bridge cases: one case file, many cables. The cables come inline as `[[cables]]`
//! tables or from a CSV file (`cables_csv`, relative to the case file); everything else
//! (device, design ranges, objective, requirement, scenarios) is shared. Each cable becomes
//! an ordinary single-cable case, checked by the same code, and carries its own standalone
//! case text so that a result can be re-specified without the CSV file.

use super::types::{CaseError, Problem};
use super::{Case, parse};
use std::collections::BTreeSet;
use std::path::Path;

/// One cable of a case file, as a checked single-cable case.
#[derive(Clone, Debug, PartialEq)]
pub struct CableCase<C = Case> {
    /// The cable's id in the schedule (None for a single-cable file).
    pub id: Option<String>,
    /// The case of this cable (a one-device [`Case`], or a device list's case).
    pub case: C,
    /// A standalone case file for this cable (the file itself for a single cable).
    pub text: String,
}

/// Fields a cable row may have: `id` and the physical `[cable]` fields of the case schema.
fn cable_fields() -> Vec<&'static str> {
    let mut fields = vec!["id"];
    fields.extend(super::physical_cable_fields());
    fields
}

fn problem(path: impl Into<String>, message: impl Into<String>) -> Problem {
    Problem {
        path: path.into(),
        message: message.into(),
    }
}

/// Cable rows of a CSV file: (path prefix for messages, row as a TOML table).
fn csv_rows(text: &str, file: &str, problems: &mut Vec<Problem>) -> Vec<(String, toml::Table)> {
    let known = cable_fields();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((_, header)) = lines.next() else {
        problems.push(problem(
            format!("cables_csv ({file})"),
            "is empty: a header line and one row per cable are needed",
        ));
        return Vec::new();
    };
    let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    for c in &columns {
        if !known.contains(&c.as_str()) {
            problems.push(problem(
                format!("cables_csv ({file}) header"),
                format!("unknown column `{c}` (known: {})", known.join(", ")),
            ));
        }
    }
    if !columns.iter().any(|c| c == "id") {
        problems.push(problem(
            format!("cables_csv ({file}) header"),
            "needs an `id` column",
        ));
    }
    let mut rows = Vec::new();
    for (line, text) in lines {
        let cells: Vec<&str> = text.split(',').map(str::trim).collect();
        let prefix = format!("cables_csv ({file}) line {line}");
        if cells.len() != columns.len() {
            problems.push(problem(
                &prefix,
                format!("has {} values for {} columns", cells.len(), columns.len()),
            ));
            continue;
        }
        let mut row = toml::Table::new();
        let mut bad = false;
        for (column, cell) in columns.iter().zip(&cells) {
            // An empty cell leaves an optional field out (a stay without bending data).
            if cell.is_empty() && column != "id" {
                continue;
            }
            if column == "id" || super::is_text_cable_field(column) {
                row.insert(column.clone(), toml::Value::String(cell.to_string()));
            } else if known.contains(&column.as_str()) {
                match cell.parse::<f64>() {
                    Ok(v) => {
                        row.insert(column.clone(), toml::Value::Float(v));
                    }
                    Err(_) => {
                        bad = true;
                        problems.push(problem(
                            format!("{prefix}.{column}"),
                            format!("`{cell}` is not a number"),
                        ));
                    }
                }
            }
        }
        if !bad {
            rows.push((prefix, row));
        }
    }
    rows
}

/// The id of a cable row, and whether it is usable (present, file-name safe, unique); the
/// problems are pushed.
fn row_id(
    value: Option<toml::Value>,
    prefix: &str,
    ids: &mut BTreeSet<String>,
    problems: &mut Vec<Problem>,
) -> (String, bool) {
    let id = match value {
        Some(toml::Value::String(id)) if !id.trim().is_empty() => id.trim().to_string(),
        Some(toml::Value::String(_)) | None => {
            problems.push(problem(
                format!("{prefix}.id"),
                "is missing (every cable needs an id)",
            ));
            return (String::new(), false);
        }
        Some(other) => {
            problems.push(problem(
                format!("{prefix}.id"),
                format!("{} is not a string", super::shown(&other)),
            ));
            return (String::new(), false);
        }
    };
    if !id
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
    {
        problems.push(problem(
            format!("{prefix}.id"),
            format!("`{id}` may only hold letters, digits, '-', '_' and '.' (it names files)"),
        ));
        return (id, false);
    }
    if !ids.insert(id.clone()) {
        problems.push(problem(
            format!("{prefix}.id"),
            format!("`{id}` is used twice"),
        ));
        return (id, false);
    }
    (id, true)
}

/// Parses a case file that may list many cables. `dir` resolves `cables_csv`.
pub fn parse_cables(text: &str, source: &str, dir: &Path) -> Result<Vec<CableCase>, CaseError> {
    parse_cables_with(text, source, dir, parse)
}

/// [`parse_cables`] with the parser of one cable's standalone case: [`parse`], or the device
/// lists' [`super::devices::parse_list_case`].
pub fn parse_cables_with<C>(
    text: &str,
    source: &str,
    dir: &Path,
    parse: impl Fn(&str, &str) -> Result<C, CaseError>,
) -> Result<Vec<CableCase<C>>, CaseError> {
    let fail = |problems: Vec<Problem>| CaseError {
        file: source.into(),
        problems,
    };
    let table: toml::Table = match toml::from_str(text) {
        Ok(t) => t,
        // The single-cable parser words the TOML error.
        Err(_) => {
            return parse(text, source).map(|case| {
                vec![CableCase {
                    id: None,
                    case,
                    text: text.into(),
                }]
            });
        }
    };
    if !table.contains_key("cables") && !table.contains_key("cables_csv") {
        let case = parse(text, source)?;
        return Ok(vec![CableCase {
            id: None,
            case,
            text: text.into(),
        }]);
    }
    let mut problems = Vec::new();
    if table.contains_key("cable") {
        problems.push(problem(
            "cable",
            "a case lists either one [cable] or many ([[cables]] or cables_csv), not both",
        ));
    }
    let mut rows: Vec<(String, toml::Table)> = Vec::new();
    match table.get("cables") {
        None => {}
        Some(toml::Value::Array(items)) => {
            for (i, item) in items.iter().enumerate() {
                match item {
                    toml::Value::Table(t) => rows.push((format!("cables[{i}]"), t.clone())),
                    other => problems.push(problem(
                        format!("cables[{i}]"),
                        format!("{} is not a table", super::shown(other)),
                    )),
                }
            }
        }
        Some(other) => problems.push(problem(
            "cables",
            format!(
                "{} is not a list of tables ([[cables]])",
                super::shown(other)
            ),
        )),
    }
    match table.get("cables_csv") {
        None => {}
        Some(toml::Value::String(name)) => {
            let path = dir.join(name);
            match super::read_input(&path) {
                Ok(csv) => rows.extend(csv_rows(&csv, name, &mut problems)),
                Err(e) => problems.push(problem(
                    "cables_csv",
                    format!("cannot read {}: {e}", path.display()),
                )),
            }
        }
        Some(other) => problems.push(problem(
            "cables_csv",
            format!("{} is not a file name", super::shown(other)),
        )),
    }
    if rows.is_empty() && problems.is_empty() {
        problems.push(problem("cables", "lists no cable"));
    }

    if rows.len() > crate::model::limits::MAX_CABLES {
        problems.push(problem(
            "cables",
            format!(
                "{} cables: at most {} per case (split the bridge into several cases)",
                rows.len(),
                crate::model::limits::MAX_CABLES
            ),
        ));
        return Err(fail(problems));
    }
    let mut ids = BTreeSet::new();
    let mut out = Vec::new();
    let mut seen = BTreeSet::new();
    for (prefix, mut row) in rows {
        // A bad id is reported, and the row's other fields are still checked.
        let (id, id_ok) = row_id(row.remove("id"), &prefix, &mut ids, &mut problems);
        let mut single = table.clone();
        single.remove("cables");
        single.remove("cables_csv");
        single.remove("cable");
        single.insert("cable".into(), toml::Value::Table(row));
        let standalone = format!(
            "# Cable {id} of {source}, as a standalone case.\n{}",
            toml::to_string(&single).expect("a TOML table serialises")
        );
        match parse(&standalone, source) {
            Ok(case) if id_ok => out.push(CableCase {
                id: Some(id),
                case,
                text: standalone,
            }),
            Ok(_) => {}
            Err(e) => {
                for p in e.problems {
                    // Cable fields are this row's; shared fields are reported once.
                    let path = match p.path.strip_prefix("cable") {
                        Some(rest) if id.is_empty() => format!("{prefix}{rest}"),
                        Some(rest) => format!("{prefix} ({id}){rest}"),
                        // A device's physical field converts through this cable's data.
                        None if p.path.starts_with("devices") => {
                            format!("{prefix} ({id}): {}", p.path)
                        }
                        None => p.path.clone(),
                    };
                    if seen.insert((path.clone(), p.message.clone())) {
                        problems.push(problem(path, p.message));
                    }
                }
            }
        }
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(fail(problems))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHARED: &str = "[device]\nkind = \"tmd\"\n[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n";

    #[test]
    fn inline_cables_become_single_cable_cases() {
        let text = format!(
            "name = \"b\"\n{SHARED}[[cables]]\nid = \"A1\"\nlength_m = 80.0\nmass_per_m = 60.0\ntension_n = 3e6\naxial_stiffness_n = 1.5e9\ndiameter_m = 0.16\n\
             [[cables]]\nid = \"A2\"\nlength_m = 120.0\nmass_per_m = 80.0\ntension_n = 4e6\naxial_stiffness_n = 2e9\ninclination_deg = 30.0\ndiameter_m = 0.18\n"
        );
        let cables = parse_cables(&text, "b.toml", Path::new(".")).unwrap();
        assert_eq!(cables.len(), 2);
        assert_eq!(cables[1].id.as_deref(), Some("A2"));
        let c = cables[1].case.file.cable.physical().unwrap();
        assert_eq!((c.length_m, c.inclination_deg), (120.0, 30.0));
        // The standalone text parses to the same case.
        assert_eq!(parse(&cables[1].text, "b.toml").unwrap(), cables[1].case);
    }

    #[test]
    fn cable_problems_name_the_row_and_shared_ones_appear_once() {
        let text = format!(
            "{}[[cables]]\nid = \"A1\"\nlength_m = -80.0\nmass_per_m = 60.0\ntension_n = 3e6\naxial_stiffness_n = 1.5e9\ndiameter_m = 0.16\n\
             [[cables]]\nid = \"A1\"\nlength_m = 80.0\nmass_per_m = 60.0\ntension_n = 3e6\naxial_stiffness_n = 1.5e9\ndiameter_m = 0.16\n\
             [[cables]]\nid = \"A3\"\nlength_m = 80.0\nmass_per_m = 60.0\ntension_n = 3e6\naxial_stiffness_n = 1.5e9\ndiameter_m = 0.16\n",
            SHARED.replace("position = 0.5", "position = 1.5")
        );
        let err = parse_cables(&text, "b.toml", Path::new(".")).unwrap_err();
        let paths: Vec<&str> = err.problems.iter().map(|p| p.path.as_str()).collect();
        assert!(paths.contains(&"cables[0] (A1).length_m"), "{paths:?}");
        assert!(paths.contains(&"cables[1].id"), "{paths:?}");
        assert_eq!(
            paths.iter().filter(|p| **p == "design.position").count(),
            1,
            "{paths:?}"
        );
    }

    #[test]
    fn csv_cables_are_read_relative_to_the_case() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("c.csv"),
            "# fan\nid,length_m,mass_per_m,tension_n,axial_stiffness_n,inclination_deg,diameter_m\nS1,50,40,2e6,1e9,60,0.14\nS2,60,x,2e6,1e9,55,0.14\n",
        )
        .unwrap();
        // A top-level key goes before the first [section].
        let text = format!("cables_csv = \"c.csv\"\n{SHARED}");
        let err = parse_cables(&text, "b.toml", dir.path()).unwrap_err();
        assert_eq!(err.problems.len(), 1, "{:?}", err.problems);
        assert_eq!(err.problems[0].path, "cables_csv (c.csv) line 4.mass_per_m");
        std::fs::write(
            dir.path().join("c.csv"),
            "id,length_m,mass_per_m,tension_n,axial_stiffness_n,inclination_deg,diameter_m\nS1,50,40,2e6,1e9,60,0.14\n",
        )
        .unwrap();
        let cables = parse_cables(&text, "b.toml", dir.path()).unwrap();
        assert_eq!(
            cables[0]
                .case
                .file
                .cable
                .physical()
                .unwrap()
                .inclination_deg,
            60.0
        );
    }
}

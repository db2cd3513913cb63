//! What `simulate` reads: a one-device or device-list result (one cable of a bridge's), or a
//! fixed case; a device list as the one-device case of its element's device and the devices
//! beside it.

use crate::case::Case;
use crate::case::VarName;
use crate::cli::args::SimulateArgs;
use crate::cli::error::CliError;
use crate::model::DeviceKind;
use crate::refine::Design;
use crate::simulate::plan::ListDesign;
use crate::simulate::plant::PassiveKind;

/// The case and the design of the input file (for a device list, its element's device's,
/// and the list), the case's `[mr]` replaced by `--mr FILE`'s where given.
pub(super) fn load(a: &SimulateArgs) -> Result<(Case, Design, Option<ListDesign>), CliError> {
    let (mut case, design, list) = load_input(a)?;
    if let Some(path) = &a.mr {
        let file = path.display().to_string();
        let text = crate::case::read_input(path)
            .map_err(|e| CliError::Input(format!("--mr {file}: cannot be read: {e}")))?;
        let settings = crate::case::read_mr_file(&text, &file)
            .map_err(|e| CliError::Input(format!("--mr: {e}")))?;
        case.file.mr = Some(settings);
    }
    Ok((case, design, list))
}

fn load_input(a: &SimulateArgs) -> Result<(Case, Design, Option<ListDesign>), CliError> {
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
        Cable::One(e) => Ok((e.case, e.design, None)),
        Cable::List(entry) => {
            let (case, design, list) = one_of_list(&entry, &file)?;
            Ok((case, design, Some(list)))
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

/// A device list as simulate takes it: the element goes in the first TMD (or tuned inerter,
/// whose inertance the same equations take as the mass), else the first plain viscous
/// damper; that device becomes a one-device case and design ([`element_case`]), every other
/// device is linear beside it.
pub(super) fn one_of_list(
    entry: &crate::cli::spec::ListEntry,
    file: &str,
) -> Result<(Case, Design, ListDesign), CliError> {
    let case = &entry.case;
    let values = &entry.result.evaluation.values;
    let cable = *case.cable.physical().ok_or_else(|| {
        CliError::Input(
            "simulate needs a physical cable (length_m, mass_per_m, tension_n, diameter_m)".into(),
        )
    })?;
    let plain = |i: usize| {
        let t = &case.devices[i];
        t.kind == DeviceKind::Viscous
            && t.value(&values[i], VarName::SupportStiffness).is_none()
            && t.value(&values[i], VarName::ParallelStiffness)
                .is_none_or(|k| k == 0.0)
    };
    let n = case.devices.len();
    let element = (0..n)
        .find(|&i| case.devices[i].kind.is_tuned())
        .or_else(|| (0..n).find(|&i| plain(i)))
        .ok_or_else(|| {
            CliError::Input(format!(
                "{file}: no device can carry the element: simulate puts it in a TMD, a tuned inerter or a viscous damper without springs"
            ))
        })?;
    let one = element_case(entry, element, file)?;
    let coords = crate::refine::Coordinates::new(&one, crate::refine::scenarios(&one).len());
    let design = coords.design(&[]);
    let t_over_l = cable.tension_n / cable.length_m;
    let mut beside = Vec::new();
    for (i, t) in case
        .devices
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != element)
    {
        let v = |name: VarName| t.value(&values[i], name);
        let position = v(VarName::Position).expect("every device has a position");
        let kind = match t.kind {
            DeviceKind::Tmd | DeviceKind::Inerter => {
                let tuned = crate::model::PhysicalTmd::from_ratios(
                    &cable,
                    v(VarName::MassRatio)
                        .or(v(VarName::InertanceRatio))
                        .unwrap_or(0.0),
                    v(VarName::FreqRatio).unwrap_or(0.0),
                    v(VarName::DampingRatio).unwrap_or(0.0),
                );
                PassiveKind::Tuned {
                    mass_kg: tuned.mass_kg,
                    stiffness_n_per_m: tuned.stiffness_n_per_m,
                    damping_n_s_per_m: tuned.damping_n_s_per_m,
                }
            }
            DeviceKind::Viscous => PassiveKind::Dashpot {
                damping_n_s_per_m: crate::model::viscous_coefficient_n_s_per_m(
                    &cable,
                    v(VarName::ViscousCoef).unwrap_or(0.0),
                ),
                parallel_n_per_m: v(VarName::ParallelStiffness).unwrap_or(0.0) * t_over_l,
                support_n_per_m: v(VarName::SupportStiffness).map(|k| k * t_over_l),
            },
            DeviceKind::Spring => PassiveKind::Spring {
                stiffness_n_per_m: v(VarName::Stiffness).unwrap_or(0.0) * t_over_l,
            },
            other => {
                return Err(CliError::Input(format!(
                    "{file}: {}: a `{other}` device has no time-domain model yet (simulate takes tmd, inerter, viscous and spring devices)",
                    t.path
                )));
            }
        };
        if matches!(kind, PassiveKind::Dashpot { damping_n_s_per_m, support_n_per_m: Some(_), .. } if damping_n_s_per_m <= 0.0)
        {
            return Err(CliError::Input(format!(
                "{file}: {}: a supported dashpot of coefficient 0 is a spring in series; simulate needs its coefficient above 0",
                t.path
            )));
        }
        beside.push((position, kind));
    }
    let nominal = crate::refine::problem::nearest_nominal(case.tension_factors.iter().copied());
    let spectrum = &entry.result.evaluation.scenarios[nominal].spectrum;
    let roots = (1..=spectrum.modes.len())
        .filter_map(|m| spectrum.cable(m).and_then(|x| x.s).map(|s| (m, s)))
        .collect();
    Ok((
        one,
        design,
        ListDesign {
            element,
            beside,
            roots,
        },
    ))
}

/// The one-device case of a list's element device: the list's checked case's cable and
/// sections, the objective the weakest of the list's cable modes, and the device's values
/// fixed (a tuned inerter's inertance ratio as a TMD's mass ratio: the same equations).
fn element_case(
    entry: &crate::cli::spec::ListEntry,
    element: usize,
    file: &str,
) -> Result<Case, CliError> {
    use crate::case::{DesignVar, VarSpec};
    use crate::model::{ClosedKind, Objective, ObjectiveKind};
    let t = &entry.case.devices[element];
    let source = format!("{file} ({})", t.path);
    let values = &entry.result.evaluation.values[element];
    let get = |name: VarName| t.value(values, name);
    let (kind, vars) = if t.kind == DeviceKind::Viscous {
        let vars = [VarName::Position, VarName::ViscousCoef].map(|n| (n, get(n)));
        (ClosedKind::Viscous, vars.to_vec())
    } else {
        let mass = get(VarName::MassRatio).or(get(VarName::InertanceRatio));
        let vars = vec![
            (VarName::Position, get(VarName::Position)),
            (VarName::MassRatio, mass),
            (VarName::FreqRatio, get(VarName::FreqRatio)),
            (VarName::DampingRatio, get(VarName::DampingRatio)),
        ];
        (ClosedKind::Tmd, vars)
    };
    let vars = vars
        .into_iter()
        .map(|(name, v)| {
            v.map(|v| DesignVar {
                name,
                spec: VarSpec::Fixed(v),
            })
            .ok_or_else(|| CliError::Input(format!("{source}: {name} has no value")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    // The list's case is the checked file already (ListCase): no second reading.
    let mut one = entry.case.clone().into_one_device(kind, vars);
    let modes = entry.case.objective.modes.clone();
    one.file.objective = Objective {
        kind: ObjectiveKind::MaxMinDamping,
        weights: vec![1.0; modes.len()],
        modes,
        required_zeta: 0.0,
    };
    Ok(one)
}

//! `cabledamp simulate`: a design in the time domain with its MR element (docs/model.md §12),
//! one or several control laws on the same excitation, in the layout of the dissertation's
//! Table 3-1.

use super::Given;
use super::args::{ExcitationChoice, MrModelChoice, SimulateArgs};
use super::error::CliError;
use super::output::{Table, write_json};
use super::progress::Progress;
use crate::case::Case;
use crate::export::plots::{Figure, Series, Style, render_svg};
use crate::export::sheet::sig;
use crate::model::limits;
use crate::model::mr::{CurrentLaw, MrModel, SPENCER_1997};
use crate::refine::{Design, nominal_scenario, scenarios};
use crate::simulate::Beside;
use crate::simulate::system::PassiveKind;
use crate::simulate::{
    BatchPoint, Control, DecayPoint, Excitation, Law, Prepared, Run, Setup, active_gain, lqg_for,
    predicted, prepare, run as simulate_run,
};
use rayon::prelude::*;
use serde_json::json;
use std::io::Write;
use std::process::ExitCode;

/// A device list's design as simulate takes it: the device that carries the element, as a
/// one-device case and design, and the others beside it.
struct List {
    /// The element's device (index in file order).
    element: usize,
    /// The others, linear as designed.
    beside: Vec<(f64, PassiveKind)>,
    /// The list's cable modes at the nominal tension: (number, S).
    roots: Vec<(usize, crate::model::Complex<f64>)>,
}

/// The case and the design of the input file (for a device list, its element's device's,
/// and the list).
fn load(a: &SimulateArgs) -> Result<(Case, Design, Option<List>), CliError> {
    let file = a.input.display().to_string();
    let text = crate::case::read_input(&a.input)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let json = a.input.extension().is_some_and(|e| e == "json");
    if (json && super::spec::is_layout_text(&text)) || (!json && super::spec::lists_devices(&text))
    {
        let entries = if json {
            super::spec::read_layout_result(&text, &file)?
        } else {
            vec![super::spec::fixed_layout(&text, &file, "simulate")?]
        };
        let ids: Vec<Option<String>> = entries.iter().map(|e| e.id.clone()).collect();
        let pick = one_cable(a, &file, &ids)?;
        let entry = entries.into_iter().nth(pick).expect("picked from the list");
        for w in &entry.warnings {
            eprintln!("cabledamp: warning: {w}");
        }
        let (case, design, list) = one_of_list(&entry, &file)?;
        return Ok((case, design, Some(list)));
    }
    if json {
        let entries = super::spec::read_result(&text, &file)?;
        let ids: Vec<Option<String>> = entries.iter().map(|e| e.0.cable_id.clone()).collect();
        let pick = one_cable(a, &file, &ids)?;
        let e = super::spec::entry(&entries[pick].0, &entries[pick].1)?;
        return Ok((e.case, e.design, None));
    }
    let (case, design) = super::spec::fixed_case(&text, &file, "simulate")?;
    Ok((case, design, None))
}

/// The cable of a result that simulate takes: the only one, or `--cable ID` of a bridge's.
fn one_cable(a: &SimulateArgs, file: &str, ids: &[Option<String>]) -> Result<usize, CliError> {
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
/// damper; that device becomes a one-device case and design (the list's case file with
/// `[device]` and `[design]` in place of `[[devices]]`), every other device is linear
/// beside it.
fn one_of_list(
    entry: &super::spec::LayoutEntry,
    file: &str,
) -> Result<(Case, Design, List), CliError> {
    let case = &entry.case;
    let values = &entry.result.evaluation.values;
    let cable = *case.cable.physical().ok_or_else(|| {
        CliError::Input(
            "simulate needs a physical cable (length_m, mass_per_m, tension_n, diameter_m)".into(),
        )
    })?;
    let plain = |i: usize| {
        let t = &case.devices[i];
        t.kind == "viscous"
            && t.value(&values[i], "support_stiffness").is_none()
            && t.value(&values[i], "parallel_stiffness")
                .is_none_or(|k| k == 0.0)
    };
    let n = case.devices.len();
    let element = (0..n)
        .find(|&i| matches!(case.devices[i].kind, "tmd" | "inerter"))
        .or_else(|| (0..n).find(|&i| plain(i)))
        .ok_or_else(|| {
            CliError::Input(format!(
                "{file}: no device can carry the element: simulate puts it in a TMD, a tuned inerter or a viscous damper without springs"
            ))
        })?;
    let t = &case.devices[element];
    let get = |name: &str| t.value(&values[element], name);
    let mut table: toml::Table = entry
        .text
        .strip_prefix('\u{feff}')
        .unwrap_or(&entry.text)
        .parse()
        .map_err(|e| CliError::Input(format!("{file}: case file: {e}")))?;
    table.remove("devices");
    let mut device = toml::Table::new();
    let mut design = toml::Table::new();
    let mut put = |k: &str, v: Option<f64>| {
        if let Some(v) = v {
            design.insert(k.into(), toml::Value::Float(v));
        }
    };
    put("position", get("position"));
    if t.kind == "viscous" {
        device.insert("kind".into(), "viscous".into());
        put("viscous_coef", get("viscous_coef"));
    } else {
        device.insert("kind".into(), "tmd".into());
        put("mass_ratio", get("mass_ratio").or(get("inertance_ratio")));
        put("freq_ratio", get("freq_ratio"));
        put("damping_ratio", get("damping_ratio"));
    }
    table.insert("device".into(), toml::Value::Table(device));
    table.insert("design".into(), toml::Value::Table(design));
    // The list's cable modes, as the one-device case lists them.
    let mut objective = toml::Table::new();
    objective.insert("kind".into(), "max-min-damping".into());
    objective.insert(
        "modes".into(),
        toml::Value::Array(
            case.objective
                .modes
                .iter()
                .map(|&m| toml::Value::Integer(m as i64))
                .collect(),
        ),
    );
    table.insert("objective".into(), toml::Value::Table(objective));
    let text = toml::to_string(&table).expect("a TOML table serialises");
    let (one, design) =
        super::spec::fixed_case(&text, &format!("{file} ({})", t.path), "simulate")?;
    let t_over_l = cable.tension_n / cable.length_m;
    let mut beside = Vec::new();
    for (i, t) in case
        .devices
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != element)
    {
        let v = |name: &str| t.value(&values[i], name);
        let position = v("position").expect("every device has a position");
        let kind = match t.kind {
            "tmd" | "inerter" => {
                let tuned = crate::model::PhysicalTmd::from_ratios(
                    &cable,
                    v("mass_ratio").or(v("inertance_ratio")).unwrap_or(0.0),
                    v("freq_ratio").unwrap_or(0.0),
                    v("damping_ratio").unwrap_or(0.0),
                );
                PassiveKind::Tuned {
                    mass_kg: tuned.mass_kg,
                    stiffness_n_per_m: tuned.stiffness_n_per_m,
                    damping_n_s_per_m: tuned.damping_n_s_per_m,
                }
            }
            "viscous" => PassiveKind::Dashpot {
                damping_n_s_per_m: crate::model::viscous_coefficient_n_s_per_m(
                    &cable,
                    v("viscous_coef").unwrap_or(0.0),
                ),
                parallel_n_per_m: v("parallel_stiffness").unwrap_or(0.0) * t_over_l,
                support_n_per_m: v("support_stiffness").map(|k| k * t_over_l),
            },
            "spring" => PassiveKind::Spring {
                stiffness_n_per_m: v("stiffness").unwrap_or(0.0) * t_over_l,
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
        List {
            element,
            beside,
            roots,
        },
    ))
}

/// The element and its current levels from the flags and the case.
fn element(a: &SimulateArgs, case: &Case) -> Result<(Option<MrModel>, Vec<f64>), CliError> {
    let levels = case
        .mr
        .as_ref()
        .map(|m| m.currents_a.clone())
        .unwrap_or_else(|| vec![0.0]);
    let from_case = case.mr.as_ref().and_then(|m| m.model.clone());
    let model = match a.mr_model {
        None => {
            if a.yield_force_n.is_some() || a.mr_c0_n_s_per_m.is_some() {
                return Err(CliError::Input(
                    "--yield-force-n/--mr-c0-n-s-per-m: say which model they belong to with --mr-model".into(),
                ));
            }
            from_case
        }
        Some(MrModelChoice::Viscous) => {
            if a.yield_force_n.is_some() {
                return Err(CliError::Input(
                    "--yield-force-n: a viscous element has no yield force; leave it out".into(),
                ));
            }
            a.mr_c0_n_s_per_m
                .map(|c| MrModel::Viscous { coef_n_s_per_m: c })
        }
        Some(MrModelChoice::Bingham) => {
            // --yield-force-n is F_y at --current-a (1 A without it), proportional to the
            // current, so that a law switching the coil switches the yield force.
            let per_a = |f: f64| CurrentLaw::Affine {
                at_zero: 0.0,
                per_a: f / a.current_a.filter(|i| *i > 0.0).unwrap_or(1.0),
            };
            let (c0, fy) = match &from_case {
                Some(MrModel::Bingham { c0, yield_force }) => (c0.clone(), yield_force.clone()),
                _ => (
                    CurrentLaw::Fixed(case.spec.mr_passive_n_s_per_m),
                    per_a(a.yield_force_n.ok_or_else(|| {
                        CliError::Input("--yield-force-n: a Bingham element needs its yield force (or a bingham [mr] section)".into())
                    })?),
                ),
            };
            Some(MrModel::Bingham {
                c0: a.mr_c0_n_s_per_m.map_or(c0, CurrentLaw::Fixed),
                yield_force: a.yield_force_n.map_or(fy, per_a),
            })
        }
        Some(MrModelChoice::BoucWen) => {
            if a.yield_force_n.is_some() || a.mr_c0_n_s_per_m.is_some() {
                return Err(CliError::Input(
                    "--yield-force-n/--mr-c0-n-s-per-m: the Bouc–Wen element takes its parameters from the case's [mr] (force_scale); leave them out".into(),
                ));
            }
            Some(match from_case {
                Some(m @ MrModel::BoucWen { .. }) => m,
                _ => MrModel::BoucWen {
                    params: SPENCER_1997,
                    force_scale: 1.0,
                    volts_per_a: 1.0,
                },
            })
        }
    };
    Ok((model, levels))
}

/// The laws of `--control`, each named once.
fn laws(text: &str, passive_current: f64, max_current: f64) -> Result<Vec<Control>, CliError> {
    let names: Vec<&str> = text.split(',').map(str::trim).collect();
    if let Some((_, twice)) = names
        .iter()
        .enumerate()
        .find(|(i, n)| names[..*i].contains(n))
    {
        return Err(CliError::Input(format!(
            "--control: `{twice}` is named twice: each law runs once on the same excitation"
        )));
    }
    names
        .into_iter()
        .map(|name| {
            Ok(match name.trim() {
                "passive" => Control::Passive { current_a: passive_current },
                "passive-off" => Control::Passive { current_a: 0.0 },
                "passive-on" => Control::Passive { current_a: max_current },
                "adaptive" => Control::Adaptive { bands: Vec::new(), omega: 0.0 },
                "clipped-lqg" => Control::ClippedLqg { max_current_a: max_current },
                "lyapunov" => Control::Lyapunov { max_current_a: max_current },
                "active" => Control::Active,
                other => {
                    return Err(CliError::Input(format!(
                        "--control: `{other}` is not a law (passive, passive-off, passive-on, adaptive, clipped-lqg, lyapunov, active)"
                    )));
                }
            })
        })
        .collect()
}

/// A law's name in reports; an element without a coil (viscous) has no current to name.
fn law_name(c: &Control, coil: bool) -> String {
    match c {
        Control::Passive { .. } if !coil => "passive (viscous)".into(),
        Control::Passive { current_a } => format!("passive {current_a} A"),
        Control::Adaptive { .. } => "adaptive".into(),
        Control::ClippedLqg { max_current_a } => format!("clipped-lqg (0/{max_current_a} A)"),
        Control::Lyapunov { max_current_a } => format!("lyapunov (0/{max_current_a} A)"),
        Control::Active => "active (ideal actuator)".into(),
    }
}

/// The combinations a command line asks for: one without `--batch`, else every combination
/// of the lists (each defaulting to its single-value flag).
fn batch_points(
    a: &SimulateArgs,
    given: &Given,
    passive_current: f64,
) -> Result<Vec<BatchPoint>, CliError> {
    let lists = ["amplitudes_m", "forces_n", "currents_a", "seeds"];
    if !a.batch {
        if let Some(id) = lists.iter().find(|id| given.has(id)) {
            return Err(CliError::Input(format!(
                "--{}: a list runs a batch; add --batch",
                id.replace('_', "-")
            )));
        }
        return Ok(vec![BatchPoint {
            current_a: passive_current,
            ..BatchPoint::default()
        }]);
    }
    let free_decay = matches!(a.excitation, ExcitationChoice::FreeDecay);
    let noise = matches!(a.excitation, ExcitationChoice::WhiteNoise);
    if free_decay {
        given.refuse(&["forces_n", "seeds"], "a free decay has no load")?;
    } else {
        given.refuse(&["amplitudes_m"], "a load sets its own amplitude")?;
    }
    if !noise {
        given.refuse(&["seeds"], "only white noise is seeded")?;
    }
    let or = |list: &Vec<f64>, one: Option<f64>| -> Vec<Option<f64>> {
        if list.is_empty() {
            vec![one]
        } else {
            list.iter().map(|&x| Some(x)).collect()
        }
    };
    let amplitudes = if free_decay {
        or(&a.amplitudes_m, a.amplitude_m)
    } else {
        vec![None]
    };
    let forces = if free_decay {
        vec![None]
    } else {
        or(&a.forces_n, Some(a.force_n))
    };
    let currents = if a.currents_a.is_empty() {
        vec![passive_current]
    } else {
        a.currents_a.clone()
    };
    let seeds: Vec<Option<u64>> = match (noise, a.seeds.is_empty()) {
        (false, _) => vec![None],
        (true, true) => vec![Some(a.seed)],
        (true, false) => a.seeds.iter().map(|&s| Some(s)).collect(),
    };
    let count = amplitudes.len() * forces.len() * currents.len() * seeds.len();
    if count > limits::MAX_SIM_BATCH_RUNS {
        return Err(CliError::Input(format!(
            "--batch: {count} combinations, more than {}",
            limits::MAX_SIM_BATCH_RUNS
        )));
    }
    let mut out = Vec::with_capacity(count);
    for &amplitude_m in &amplitudes {
        for &force_n in &forces {
            for &current_a in &currents {
                for &seed in &seeds {
                    out.push(BatchPoint {
                        amplitude_m,
                        force_n,
                        current_a,
                        seed,
                    });
                }
            }
        }
    }
    Ok(out)
}

/// Whether a law's run depends on the batch's current (the others run once per excitation).
fn takes_current(name: &str) -> bool {
    matches!(name.trim(), "passive" | "clipped-lqg" | "lyapunov")
}

/// One excitation of a batch, prepared: its setup, model, LQG and laws.
struct Prepared1 {
    point: BatchPoint,
    setup: Setup,
    prep: Prepared,
    lqg: Option<crate::simulate::Lqg>,
    active: Option<crate::simulate::Lqg>,
    controls: Vec<Control>,
}

/// Whether the element has a coil (anything but a dashpot); refuses a current above the case's
/// [mr] levels (a table's values would be held, clamped, without a word) and a law that
/// switches a coil on an element without one.
fn check_currents(
    a: &SimulateArgs,
    case: &Case,
    model: Option<&MrModel>,
    top_current_a: f64,
) -> Result<bool, CliError> {
    let coil = model.is_some_and(|m| !matches!(m, MrModel::Viscous { .. }));
    if let (Some(mr), true) = (&case.mr, a.mr_model.is_none()) {
        let top = mr
            .currents_a
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        if coil && top.is_finite() && top_current_a > top * (1.0 + 1e-12) {
            let flag = if a.currents_a.iter().any(|&i| i > top) {
                "--currents-a"
            } else {
                "--current-a"
            };
            return Err(CliError::Input(format!(
                "{flag}: {top_current_a:?} A is above the {top:?} A the case's [mr] element is characterised to (its current_a levels): its forces there are not known"
            )));
        }
    }
    if !coil {
        let names: Vec<&str> = a.control.split(',').map(str::trim).collect();
        if let Some(law) = names
            .iter()
            .find(|n| matches!(**n, "clipped-lqg" | "lyapunov" | "adaptive" | "passive-on"))
        {
            return Err(CliError::Input(format!(
                "--control {law}: a viscous element has no coil current to switch (give --mr-model bingham or bouc-wen, or an [mr] section)"
            )));
        }
    }
    Ok(coil)
}

/// Refuses a free-decay release amplitude above a tenth of the span: the model is linear in the
/// cable's geometry (the tension's change with the motion is not modelled).
fn check_amplitudes(a: &SimulateArgs, length_m: f64) -> Result<(), CliError> {
    let largest = limits::MAX_SIM_AMPLITUDE_PER_LENGTH * length_m;
    for (flag, x) in a
        .amplitude_m
        .iter()
        .map(|x| ("--amplitude-m", *x))
        .chain(a.amplitudes_m.iter().map(|x| ("--amplitudes-m", *x)))
    {
        if x > largest {
            return Err(CliError::Input(format!(
                "{flag}: {x:?} m is more than {} of the {length_m:?} m span ({} m): the cable model is linear in its displacement, far outside it there",
                limits::MAX_SIM_AMPLITUDE_PER_LENGTH,
                sig(largest, 4)
            )));
        }
    }
    Ok(())
}

/// Runs `simulate`.
pub fn run(a: &SimulateArgs, given: &Given, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let staged = super::output::staged_out(a.out.as_deref())?;
    let (case, design, list) = load(a)?;
    let cable = *case.cable.physical().ok_or_else(|| {
        CliError::Input(
            "simulate needs a physical cable (length_m, mass_per_m, tension_n, diameter_m)".into(),
        )
    })?;
    let (model, levels) = element(a, &case)?;
    // The cable's own damping: the case's intrinsic ratio when it gives one (the same
    // mass-proportional damping the modal analysis uses), else the flag.
    let cable_damping_ratio = if case.intrinsic_damping_ratio > 0.0 {
        given.refuse(
            &["cable_damping_ratio"],
            "the case's cable.intrinsic_damping_ratio sets the cable damping",
        )?;
        case.intrinsic_damping_ratio
    } else {
        a.cable_damping_ratio
    };
    // --yield-force-n is the yield force at --current-a, or at 1 A.
    let passive_current = a.current_a.unwrap_or(if a.yield_force_n.is_some() {
        1.0
    } else {
        levels[0]
    });
    let max_current = levels.iter().copied().fold(passive_current, f64::max);
    // One element for every run: its friction slider's stiffness is set at the highest
    // current any law or batch point commands.
    let top_current_a = a.currents_a.iter().copied().fold(max_current, f64::max);
    let coil = check_currents(a, &case, model.as_ref(), top_current_a)?;
    // The law names are checked before anything runs.
    laws(&a.control, passive_current, max_current)?;
    let points = batch_points(a, given, passive_current)?;
    let target: Vec<usize> = case
        .objective
        .modes
        .iter()
        .copied()
        .filter(|&m| m > 0)
        .collect();
    let mode = a
        .mode
        .unwrap_or_else(|| target.iter().copied().min().unwrap_or(1));
    if mode > a.shapes {
        return Err(CliError::Input(format!(
            "--mode {mode}: the Galerkin model of --shapes {} sines has no shape for it; give --shapes {} or more",
            a.shapes,
            2 * mode
        )));
    }
    let scens = scenarios(&case);
    let nominal = nominal_scenario(&scens);
    let spectrum = crate::roots::solve_modes(
        &design.system(&scens[nominal], nominal),
        case.modes.max(mode),
    );
    let omega0 = scens[nominal]
        .omega0_rad_s
        .unwrap_or_else(|| cable.omega0_rad_s());
    // A list's modes are the whole list's, not its element device's alone.
    let root_of = |m: usize| match &list {
        Some(l) => l.roots.iter().find(|r| r.0 == m).map(|r| r.1),
        None => spectrum.cable(m).and_then(|x| x.s),
    };
    let mode_hz = root_of(mode)
        .map(|s| s.im * omega0 / std::f64::consts::TAU)
        .ok_or_else(|| {
            CliError::Input(format!("--mode: mode {mode} of the design was not found"))
        })?;
    let top_hz = target
        .iter()
        .filter_map(|&m| root_of(m))
        .map(|s| s.im * omega0 / std::f64::consts::TAU)
        .fold(mode_hz, f64::max);
    let xi = |m: f64| -> Result<f64, CliError> {
        crate::case::rules::position(m / cable.length_m)
            .map_err(|e| CliError::Input(format!("--load-position-m: {m} m: {e}")))
    };
    let load_at = a.load_position_m.map(xi).transpose()?;
    if let Some(x) = load_at {
        let apart = (x - design.position).abs();
        if apart > 0.0 && apart < crate::simulate::model::MERGE_APART && !a.quiet {
            eprintln!(
                "simulate: --load-position-m {} m is {:.3e} m from the device: the load is applied at the device",
                a.load_position_m.unwrap_or_default(),
                apart * cable.length_m
            );
        }
    }
    match a.excitation {
        ExcitationChoice::FreeDecay => given.refuse(
            &["force_n", "frequency_hz", "load_position_m"],
            "a free decay has no load",
        )?,
        ExcitationChoice::Harmonic => given.refuse(
            &["amplitude_m", "mode"],
            "a harmonic load sets its own amplitude",
        )?,
        ExcitationChoice::WhiteNoise => given.refuse(
            &["amplitude_m", "mode"],
            "white noise sets its own amplitude",
        )?,
        ExcitationChoice::SteppedSine => {
            given.refuse(
                &["amplitude_m", "mode"],
                "a stepped sine sets its own amplitude",
            )?;
            given.refuse(
                &["frequency_hz"],
                "a stepped sine runs from --from-hz to --to-hz",
            )?;
        }
    }
    if !matches!(a.excitation, ExcitationChoice::SteppedSine) {
        given.refuse(&["from_hz", "to_hz", "steps"], "only a stepped sine steps")?;
    }
    let (from_hz, to_hz) = (
        a.from_hz.unwrap_or(0.8 * mode_hz),
        a.to_hz.unwrap_or(1.2 * mode_hz),
    );
    if matches!(a.excitation, ExcitationChoice::SteppedSine) && from_hz >= to_hz {
        return Err(CliError::Input(format!(
            "--from-hz {from_hz} must be below --to-hz {to_hz}"
        )));
    }
    let design_amplitude = case.spec.design_amplitude_m.unwrap_or(cable.diameter_m);
    check_amplitudes(a, cable.length_m)?;
    let excitation_of = |p: &BatchPoint| match a.excitation {
        ExcitationChoice::FreeDecay => Excitation::FreeDecay {
            mode,
            amplitude_m: p.amplitude_m.or(a.amplitude_m).unwrap_or(design_amplitude),
        },
        ExcitationChoice::Harmonic => Excitation::Harmonic {
            force_n: p.force_n.unwrap_or(a.force_n),
            freq_hz: a.frequency_hz.unwrap_or(mode_hz),
            at: load_at,
        },
        ExcitationChoice::SteppedSine => Excitation::SteppedSine {
            force_n: p.force_n.unwrap_or(a.force_n),
            from_hz,
            to_hz,
            steps: a.steps,
            at: load_at,
        },
        ExcitationChoice::WhiteNoise => Excitation::WhiteNoise {
            force_n: p.force_n.unwrap_or(a.force_n),
            band_hz: a.frequency_hz.unwrap_or(4.0 * top_hz),
            at: load_at.unwrap_or(0.3),
            seed: p.seed.unwrap_or(a.seed),
        },
    };
    // What the whole comparison's reader should know (beside each run's own warnings): said
    // in the summary and the JSON, --quiet or not.
    let mut warnings_all: Vec<String> = Vec::new();
    if let ExcitationChoice::SteppedSine = a.excitation {
        // The steady amplitude is read over each step's second half: the start of a step's
        // transient must have decayed by then (e⁻⁴ after four time constants 1/(ζω)).
        if let Some(s) = root_of(mode) {
            let tau = 1.0 / (-s.re * omega0).max(1e-12);
            let half = 0.5 * a.duration_s / a.steps as f64;
            if half < 4.0 * tau {
                warnings_all.push(format!(
                    "each step's second half lasts {half:.3} s, under four time constants of mode {mode} ({:.3} s): the step amplitudes still carry the transient; lengthen --duration-s",
                    4.0 * tau
                ));
            }
        }
    }
    let fastest = match a.excitation {
        ExcitationChoice::SteppedSine => top_hz.max(to_hz),
        _ => top_hz,
    };
    let sample_hz = (40.0 * fastest).max(100.0);
    if a.duration_s * sample_hz < 1.0 {
        return Err(CliError::Input(format!(
            "--duration-s: {:?} s is shorter than one output sample ({} s at {} samples/s)",
            a.duration_s,
            sig(1.0 / sample_hz, 4),
            sig(sample_hz, 4)
        )));
    }
    if a.duration_s * sample_hz > limits::MAX_SIM_SAMPLES {
        return Err(CliError::Input(format!(
            "--duration-s: {} s at {sample_hz:.0} samples/s is more than {} samples",
            a.duration_s,
            limits::MAX_SIM_SAMPLES
        )));
    }
    // A batch keeps no histories (one per run would not fit); it writes a table instead.
    let histories = staged.is_some() && !a.batch;
    let setup_of = |p: &BatchPoint| Setup {
        sines: a.shapes,
        cable_damping_ratio,
        element: model.clone(),
        pre_yield_m: 1e-3 * cable.diameter_m,
        top_current_a,
        excitation: excitation_of(p),
        duration_s: a.duration_s,
        sample_hz,
        sensors: vec![design.position, 0.5],
        lqr_weight: a
            .lqr_weight
            .unwrap_or(0.03 * cable.length_m / cable.tension_n),
        histories,
        beside: list
            .as_ref()
            .map(|l| Beside {
                devices: l.beside.clone(),
                release_root: root_of(mode),
            })
            .unwrap_or_default(),
    };
    let needs_lqg = a.control.split(',').any(|n| n.trim() == "clipped-lqg");
    let needs_active = a.control.split(',').any(|n| n.trim() == "active");
    let needs_schedule = a.control.split(',').any(|n| n.trim() == "adaptive");
    if needs_schedule && list.is_some() {
        return Err(CliError::Input(
            "--control adaptive: its current schedule is one device's amplitude study; a device list has none yet".into(),
        ));
    }
    if list.is_some() {
        warnings_all.push(
            "a device list: no `predicted` decay beside the simulated one (the amplitude study is one device's)".into(),
        );
    }
    let schedule = needs_schedule
        .then(|| schedule(&case, &design, mode, omega0, &spectrum))
        .transpose()?;
    // The LQG is the same for every excitation of a batch (the load point is fixed): built
    // once on the first combination's model.
    let base = setup_of(&points[0]);
    let prep0 = prepare(&case, &design, &base).map_err(|e| CliError::Input(e.to_string()))?;
    let lqg = needs_lqg
        .then(|| lqg_for(&prep0, &base))
        .transpose()
        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
    let active = needs_active
        .then(|| active_gain(&prep0, &base))
        .transpose()
        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
    let mut batch = Vec::with_capacity(points.len());
    for p in &points {
        let setup = setup_of(p);
        let prep = prepare(&case, &design, &setup).map_err(|e| CliError::Input(e.to_string()))?;
        let first_current = a.currents_a.first().is_none_or(|&c| c == p.current_a);
        let names: Vec<&str> = a
            .control
            .split(',')
            .filter(|n| first_current || takes_current(n))
            .collect();
        let on = if a.currents_a.is_empty() {
            max_current
        } else {
            p.current_a
        };
        let controls = laws(&names.join(","), p.current_a, on)?
            .into_iter()
            .map(|c| match (c, &schedule) {
                (Control::Adaptive { .. }, Some(s)) => s.clone(),
                (c, _) => c,
            })
            .collect();
        batch.push(Prepared1 {
            point: *p,
            setup,
            prep,
            lqg: lqg.clone(),
            active: active.clone(),
            controls,
        });
    }
    let jobs: Vec<(usize, usize)> = batch
        .iter()
        .enumerate()
        .flat_map(|(i, b)| (0..b.controls.len()).map(move |k| (i, k)))
        .collect();
    if jobs.len() > limits::MAX_SIM_BATCH_RUNS {
        return Err(CliError::Input(format!(
            "--batch: {} runs (combinations × laws), more than {}",
            jobs.len(),
            limits::MAX_SIM_BATCH_RUNS
        )));
    }
    if histories && jobs.len() as f64 * a.duration_s * sample_hz > limits::MAX_SIM_HISTORY_SAMPLES {
        return Err(CliError::Input(format!(
            "--control: {} runs of {} samples keep {:.3e} samples of histories with --out, more than {:.0e}: fewer laws, a shorter --duration-s, or --batch (no histories)",
            jobs.len(),
            (a.duration_s * sample_hz).round(),
            jobs.len() as f64 * a.duration_s * sample_hz,
            limits::MAX_SIM_HISTORY_SAMPLES
        )));
    }
    if !a.quiet {
        eprintln!(
            "simulate: {} run(s) of {} s, {} Galerkin coordinates",
            jobs.len(),
            a.duration_s,
            prep0.plant.cable.len()
        );
    }
    let progress = Progress::new(jobs.len() as u64, "simulate", a.quiet);
    let element = model.clone().unwrap_or(MrModel::Viscous {
        coef_n_s_per_m: prep0.design_coef,
    });
    let runs: Vec<Run> = jobs
        .par_iter()
        .map(|&(i, k)| {
            let b = &batch[i];
            let c = &b.controls[k];
            let law = Law {
                name: law_name(c, coil),
                control: c.clone(),
                lqg: match c {
                    Control::ClippedLqg { .. } => b.lqg.clone(),
                    Control::Active => b.active.clone(),
                    _ => None,
                },
            };
            let mut r = simulate_run(&b.prep, &b.setup, &law)?;
            r.excitation = b.setup.excitation.key().to_string();
            r.batch = a.batch.then_some(b.point);
            if let (Excitation::FreeDecay { mode, .. }, Control::Passive { current_a }, None) =
                (&b.setup.excitation, c, &list)
            {
                let amps: Vec<f64> = r.decay.iter().flatten().map(|p| p.amplitude_m).collect();
                let want = predicted(&case, &design, &b.prep, &element, *current_a, *mode, &amps);
                r.predicted = Some(
                    amps.iter()
                        .zip(want)
                        .filter_map(|(&a, z)| {
                            z.map(|zeta| DecayPoint {
                                amplitude_m: a,
                                zeta,
                            })
                        })
                        .collect(),
                );
            }
            progress.tick();
            Ok(r)
        })
        .collect::<Result<_, crate::simulate::SimError>>()
        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
    progress.finish();
    let setup = &batch[0].setup;
    warnings_all.extend(runs.iter().flat_map(|r| r.warnings.iter().cloned()));
    let mut doc = document(&case, &design, &prep0, setup, &runs, &warnings_all);
    if let Some(l) = &list {
        doc["device"]["index"] = json!(l.element);
        doc["beside"] = json!(
            prep0
                .plant
                .passive
                .iter()
                .map(|p| json!({"position": p.position, "position_m": p.position * prep0.plant.cable.length_m, "linear": p.kind}))
                .collect::<Vec<_>>()
        );
    }
    if let Some(staged) = staged {
        let mut files = files(&doc, &runs, setup, a.batch)?;
        if a.batch {
            files.push(("batch.csv".to_string(), batch_csv(&runs).into_bytes()));
        }
        staged
            .write(&files, &super::output::command_line())
            .map_err(CliError::output("--out"))?;
    }
    if a.json {
        write_json(out, &doc)?;
        return Ok(ExitCode::SUCCESS);
    }
    if a.batch {
        batch_table(out, &case, setup, &runs)?;
    } else {
        table(out, &case, setup, &runs)?;
    }
    for w in &warnings_all {
        writeln!(out, "warning: {w}")?;
    }
    Ok(ExitCode::SUCCESS)
}

/// A batch's runs, one row each.
fn batch_rows(runs: &[Run]) -> Vec<[String; 11]> {
    let opt = |x: Option<f64>, scale: f64| x.map_or(String::new(), |v| format!("{}", v * scale));
    runs.iter()
        .map(|r| {
            let p = r.batch.unwrap_or_default();
            let first = r.decay.as_ref().and_then(|d| d.first()).map(|d| d.zeta);
            [
                r.control.clone(),
                opt(p.amplitude_m, 1.0),
                opt(p.force_n, 1.0),
                format!("{}", p.current_a),
                p.seed.map_or(String::new(), |s| s.to_string()),
                format!("{:.6e}", r.sigma_disp_m),
                format!("{:.6e}", r.midspan_peak_m),
                format!("{:.6e}", r.rms_force_n),
                format!("{:.6e}", r.peak_force_n),
                format!("{:.6e}", r.max_stroke_m),
                first.map_or(String::new(), |z| format!("{z:.6e}")),
            ]
        })
        .collect()
}

const BATCH_COLUMNS: [&str; 11] = [
    "control",
    "amplitude_m",
    "force_n",
    "current_a",
    "seed",
    "sigma_disp_m",
    "midspan_peak_m",
    "rms_force_n",
    "peak_force_n",
    "max_stroke_m",
    "first_decay_zeta",
];

fn batch_csv(runs: &[Run]) -> String {
    let mut s = BATCH_COLUMNS.join(",");
    s.push('\n');
    for row in batch_rows(runs) {
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

fn batch_table(
    out: &mut dyn Write,
    case: &Case,
    setup: &Setup,
    runs: &[Run],
) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}: a batch of {} {} runs of {} s",
        case.name,
        runs.len(),
        setup.excitation.key(),
        setup.duration_s
    )?;
    let load = if matches!(setup.excitation, Excitation::FreeDecay { .. }) {
        "amplitude (mm)"
    } else {
        "force (N)"
    };
    let mut t = Table::new([
        "control",
        load,
        "current (A)",
        "seed",
        "sigma_disp (mm)",
        "mid-span peak (mm)",
        "F_rms (N)",
        "F_max (N)",
        "stroke (mm)",
        "first decay zeta (%)",
    ])
    .left_aligned(1);
    for r in runs {
        let p = r.batch.unwrap_or_default();
        t.push([
            r.control.clone(),
            p.amplitude_m
                .map(|x| format!("{:.2}", 1e3 * x))
                .or(p.force_n.map(|f| format!("{f}")))
                .unwrap_or_default(),
            format!("{}", p.current_a),
            p.seed.map_or(String::new(), |s| s.to_string()),
            format!("{:.4}", 1e3 * r.sigma_disp_m),
            format!("{:.3}", 1e3 * r.midspan_peak_m),
            format!("{:.2}", r.rms_force_n),
            format!("{:.2}", r.peak_force_n),
            format!("{:.2}", 1e3 * r.max_stroke_m),
            r.decay
                .as_ref()
                .and_then(|d| d.first())
                .map_or(String::new(), |d| format!("{:.3}", 100.0 * d.zeta)),
        ]);
    }
    t.write(out)
}

/// The adaptive law with the specification's amplitude-study schedule.
fn schedule(
    case: &Case,
    design: &Design,
    mode: usize,
    omega0: f64,
    spectrum: &crate::roots::Spectrum,
) -> Result<Control, CliError> {
    let spec = crate::export::build_spec(case, design, "simulate", None)
        .map_err(|e| CliError::Input(e.to_string()))?;
    let bands: Vec<(f64, f64)> = spec
        .amplitude
        .schedule
        .iter()
        .map(|b| (b.to_m, b.current_a))
        .collect();
    if bands.is_empty() {
        return Err(CliError::Input(
            "--control adaptive: the amplitude study found no current that slides at any amplitude"
                .into(),
        ));
    }
    let omega = spectrum
        .cable(mode)
        .and_then(|m| m.s)
        .map_or(omega0, |s| s.im * omega0);
    Ok(Control::Adaptive { bands, omega })
}

fn document(
    case: &Case,
    design: &Design,
    prep: &Prepared,
    setup: &Setup,
    runs: &[Run],
    warnings: &[String],
) -> serde_json::Value {
    let cable = case.cable.physical();
    json!({
        "cable": {
            "length_m": cable.map(|c| c.length_m),
            "mass_per_m": cable.map(|c| c.mass_per_m),
            "tension_n": cable.map(|c| c.tension_n),
            "lambda2": prep.plant.cable.lambda2,
            "omega0_rad_s": prep.omega0,
            "galerkin_coordinates": prep.plant.cable.len(),
            "sines": setup.sines,
            "cable_damping_ratio": setup.cable_damping_ratio,
        },
        "device": {
            "kind": design.kind().key(),
            "position": design.position,
            "mount": match prep.plant.mount {
                crate::simulate::system::Mount::Tmd { mass_kg, stiffness_n_per_m } => json!({"mass_kg": mass_kg, "stiffness_n_per_m": stiffness_n_per_m}),
                crate::simulate::system::Mount::Grounded => json!("grounded"),
            },
            "element": prep.plant.element.model.key(),
            "design_damping_n_s_per_m": prep.design_coef,
        },
        "runs": runs,
        "warnings": warnings,
    })
}

fn csv(r: &Run) -> String {
    let mut s = String::from("time_s,load_point_m,midspan_m,stroke_m,force_n,current_a\n");
    if let Some(h) = &r.histories {
        for i in 0..h.time_s.len() {
            s.push_str(&format!(
                "{},{},{},{},{},{}\n",
                h.time_s[i],
                h.load_point_m[i],
                h.midspan_m[i],
                h.stroke_m[i],
                h.force_n[i],
                h.current_a[i]
            ));
        }
    }
    s
}

fn files(
    doc: &serde_json::Value,
    runs: &[Run],
    setup: &Setup,
    batch: bool,
) -> Result<Vec<(String, Vec<u8>)>, CliError> {
    let mut files = vec![(
        "simulate.json".to_string(),
        serde_json::to_vec_pretty(doc).expect("JSON serialises"),
    )];
    let mut history = Figure::new(
        "Displacement at the load point (free decay: the antinode)",
        "t (s)",
        "v (m)",
    );
    for (i, r) in runs.iter().enumerate().filter(|_| !batch) {
        files.push((format!("history-{}.csv", i + 1), csv(r).into_bytes()));
        if let Some(h) = &r.histories {
            let step = (h.time_s.len() / 4000).max(1);
            history.series.push(Series::new(
                r.control.clone(),
                h.time_s
                    .iter()
                    .zip(&h.load_point_m)
                    .step_by(step)
                    .map(|(t, v)| (*t, *v))
                    .collect(),
                Style::Line,
            ));
        }
    }
    let mut figures = Vec::new();
    if !batch {
        figures.push(("time-history.svg", history));
    }
    if matches!(setup.excitation, Excitation::SteppedSine { .. }) {
        let mut frf = Figure::new(
            "Stepped sine: steady amplitude at the load point",
            "f (Hz)",
            "v (mm)",
        );
        for r in runs {
            if let Some(steps) = &r.stepped {
                frf.series.push(Series::new(
                    r.control.clone(),
                    steps
                        .iter()
                        .map(|s| (s.freq_hz, 1e3 * s.load_point_m))
                        .collect(),
                    Style::Line,
                ));
            }
        }
        figures.push(("stepped-sine.svg", frf));
    }
    if matches!(setup.excitation, Excitation::FreeDecay { .. }) {
        let mut zeta = Figure::new(
            "Damping against amplitude: free decay and prediction",
            "antinode amplitude (m)",
            "ζ (%)",
        );
        zeta.log_x = true;
        for r in runs {
            if let Some(d) = &r.decay {
                zeta.series.push(Series::new(
                    format!("{} (decay)", r.control),
                    d.iter().map(|p| (p.amplitude_m, 100.0 * p.zeta)).collect(),
                    Style::Circles,
                ));
            }
            if let Some(p) = &r.predicted {
                zeta.series.push(Series::new(
                    format!("{} (equivalent linearisation)", r.control),
                    p.iter().map(|p| (p.amplitude_m, 100.0 * p.zeta)).collect(),
                    Style::Line,
                ));
            }
        }
        figures.push(("zeta-amplitude.svg", zeta));
    }
    for (name, fig) in figures {
        // A figure without a point (a free decay too short for two cycles) is left out with a
        // note, as `run` leaves out its plots.
        let points = fig
            .series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .count();
        if points == 0 {
            eprintln!("simulate: {name} left out: nothing to plot (a run too short for its data)");
            continue;
        }
        let svg = render_svg(&fig)
            .map_err(|e| CliError::Other(anyhow::anyhow!("plotting {name}: {e}")))?;
        files.push((name.to_string(), svg.into_bytes()));
    }
    Ok(files)
}

fn table(out: &mut dyn Write, case: &Case, setup: &Setup, runs: &[Run]) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}: {} for {} s (Table 3-1 layout)",
        case.name,
        setup.excitation.key(),
        setup.duration_s
    )?;
    let mut t = Table::new([
        "control",
        "sigma_disp (mm)",
        "peak disp (mm)",
        "F_rms (N)",
        "F_max (N)",
        "stroke (mm)",
        "energy (J)",
        "balance",
    ])
    .left_aligned(1);
    for r in runs {
        t.push([
            r.control.clone(),
            format!("{:.4}", 1e3 * r.sigma_disp_m),
            format!("{:.3}", 1e3 * r.peak_disp_m),
            format!("{:.2}", r.rms_force_n),
            format!("{:.2}", r.peak_force_n),
            format!("{:.2}", 1e3 * r.max_stroke_m),
            format!("{:.4e}", r.energy_dissipated_j),
            format!("{:.1e}", r.energy_balance),
        ]);
    }
    t.write(out)?;
    for r in runs {
        if let Some(steps) = &r.stepped {
            let line: Vec<String> = steps
                .iter()
                .map(|s| format!("{:.3} Hz {:.3} mm", s.freq_hz, 1e3 * s.load_point_m))
                .collect();
            writeln!(
                out,
                "{}: steady amplitude at the load point per step: {}",
                r.control,
                line.join(", ")
            )?;
        }
    }
    for r in runs {
        if let (Some(d), Some(p)) = (&r.decay, &r.predicted) {
            let show = |v: &[DecayPoint]| {
                v.iter()
                    .step_by((v.len() / 6).max(1))
                    .map(|p| format!("{:.3} m {:.3} %", p.amplitude_m, 100.0 * p.zeta))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            writeln!(
                out,
                "{}: decay {}\n  predicted {}",
                r.control,
                show(d),
                show(p)
            )?;
        }
    }
    Ok(())
}

//! Every run of `simulate` planned from the flags and the input, and each refused before
//! anything runs: the element and its currents, the modes, the loading, the sampling, the
//! batch of combinations and laws.

use super::input::{List, load};
use crate::case::Case;
use crate::cli::Given;
use crate::cli::args::{ExcitationChoice, LawChoice, MrModelChoice, SimulateArgs};
use crate::cli::error::CliError;
use crate::export::sheet::sig;
use crate::model::limits;
use crate::model::mr::{CurrentLaw, MrModel, SPENCER_1997};
use crate::refine::{Design, nominal_scenario, scenarios};
use crate::simulate::Beside;
use crate::simulate::defaults;
use crate::simulate::{
    BatchPoint, Control, Excitation, Prepared, Setup, active_gain, lqg_for, prepare,
};

/// The element and its current levels from the flags and the case.
pub(super) fn element(
    a: &SimulateArgs,
    case: &Case,
) -> Result<(Option<MrModel>, Vec<f64>), CliError> {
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
pub(super) fn laws(
    chosen: &[LawChoice],
    passive_current: f64,
    max_current: f64,
) -> Result<Vec<Control>, CliError> {
    if let Some((_, twice)) = chosen
        .iter()
        .enumerate()
        .find(|(i, n)| chosen[..*i].contains(n))
    {
        return Err(CliError::Input(format!(
            "--control: `{}` is named twice: each law runs once on the same excitation",
            twice.name()
        )));
    }
    Ok(chosen
        .iter()
        .map(|law| match law {
            LawChoice::Passive => Control::Passive {
                current_a: passive_current,
            },
            LawChoice::PassiveOff => Control::Passive { current_a: 0.0 },
            LawChoice::PassiveOn => Control::Passive {
                current_a: max_current,
            },
            LawChoice::Adaptive => Control::Adaptive {
                bands: Vec::new(),
                omega: 0.0,
            },
            LawChoice::ClippedLqg => Control::ClippedLqg {
                max_current_a: max_current,
            },
            LawChoice::Lyapunov => Control::Lyapunov {
                max_current_a: max_current,
            },
            LawChoice::Active => Control::Active,
        })
        .collect())
}

/// A law's name in reports; an element without a coil (viscous) has no current to name.
pub(super) fn law_name(c: &Control, coil: bool) -> String {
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
pub(super) fn batch_points(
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

/// One excitation of a batch, prepared: its setup, model, LQG and laws.
pub(super) struct Prepared1 {
    pub(super) point: BatchPoint,
    pub(super) setup: Setup,
    pub(super) prep: Prepared,
    pub(super) lqg: Option<crate::simulate::Lqg>,
    pub(super) active: Option<crate::simulate::Lqg>,
    pub(super) controls: Vec<Control>,
}

/// Whether the element has a coil (anything but a dashpot); refuses a current above the case's
/// [mr] levels (a table's values would be held, clamped, without a word) and a law that
/// switches a coil on an element without one.
pub(super) fn check_currents(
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
    if let Some(law) = a.control.iter().find(|l| !coil && l.switches()) {
        return Err(CliError::Input(format!(
            "--control {}: a viscous element has no coil current to switch (give --mr-model bingham or bouc-wen, or an [mr] section)",
            law.name()
        )));
    }
    Ok(coil)
}

/// Refuses a free-decay release amplitude above a tenth of the span: the model is linear in the
/// cable's geometry (the tension's change with the motion is not modelled).
pub(super) fn check_amplitudes(a: &SimulateArgs, length_m: f64) -> Result<(), CliError> {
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

/// The element, its currents and the cable's own damping, from the flags and the case.
pub(super) struct Currents {
    /// The element (None: the design's dashpot).
    pub(super) model: Option<MrModel>,
    /// The current of the passive law, A.
    pub(super) passive: f64,
    /// The highest current of the case's levels (the switching laws' "on"), A.
    pub(super) max: f64,
    /// The highest current any law or batch point commands, A.
    pub(super) top: f64,
    /// Whether the element has a coil.
    pub(super) coil: bool,
    /// ζ of the bare cable's first mode.
    pub(super) cable_damping_ratio: f64,
}

pub(super) fn currents(a: &SimulateArgs, given: &Given, case: &Case) -> Result<Currents, CliError> {
    let (model, levels) = element(a, case)?;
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
    let passive = a.current_a.unwrap_or(if a.yield_force_n.is_some() {
        1.0
    } else {
        levels[0]
    });
    let max = levels.iter().copied().fold(passive, f64::max);
    // One element for every run: its friction slider's stiffness is set at the highest
    // current any law or batch point commands.
    let top = a.currents_a.iter().copied().fold(max, f64::max);
    let coil = check_currents(a, case, model.as_ref(), top)?;
    Ok(Currents {
        model,
        passive,
        max,
        top,
        coil,
        cable_damping_ratio,
    })
}

/// The modes the runs are set by: the released (or loaded) mode, the targets, ω0 and the
/// roots (a list's are the whole list's, not its element device's alone).
pub(super) struct Modes {
    pub(super) mode: usize,
    pub(super) omega0: f64,
    /// The one-device design's spectrum (the adaptive law's schedule).
    pub(super) spectrum: crate::roots::Spectrum,
    pub(super) roots: Vec<(usize, crate::model::Complex<f64>)>,
    pub(super) mode_hz: f64,
    /// The fastest target mode's frequency, Hz.
    pub(super) top_hz: f64,
}

impl Modes {
    fn root(&self, m: usize) -> Option<crate::model::Complex<f64>> {
        self.roots.iter().find(|r| r.0 == m).map(|r| r.1)
    }
}

pub(super) fn modes(
    a: &SimulateArgs,
    case: &Case,
    design: &Design,
    list: Option<&List>,
    cable: &crate::model::CableProperties,
) -> Result<Modes, CliError> {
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
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let spectrum = crate::roots::solve_modes(
        &design.system(&scens[nominal], nominal),
        case.modes.max(mode),
    );
    let omega0 = scens[nominal]
        .omega0_rad_s
        .unwrap_or_else(|| cable.omega0_rad_s());
    let roots: Vec<(usize, crate::model::Complex<f64>)> = match list {
        Some(l) => l.roots.clone(),
        None => (1..=case.modes.max(mode))
            .filter_map(|m| spectrum.cable(m).and_then(|x| x.s).map(|s| (m, s)))
            .collect(),
    };
    let hz = |s: crate::model::Complex<f64>| s.im * omega0 / std::f64::consts::TAU;
    let root = |m: usize| roots.iter().find(|r| r.0 == m).map(|r| r.1);
    let mode_hz = root(mode).map(hz).ok_or_else(|| {
        CliError::Input(format!("--mode: mode {mode} of the design was not found"))
    })?;
    let top_hz = target
        .iter()
        .filter_map(|&m| root(m))
        .map(hz)
        .fold(mode_hz, f64::max);
    Ok(Modes {
        mode,
        omega0,
        spectrum,
        roots,
        mode_hz,
        top_hz,
    })
}

/// Where and how the cable is loaded, checked against the excitation.
pub(super) struct Loading {
    /// The load point ξ, if given.
    pub(super) at: Option<f64>,
    pub(super) from_hz: f64,
    pub(super) to_hz: f64,
    /// The release amplitude without a flag, m.
    pub(super) design_amplitude: f64,
}

pub(super) fn loading(
    a: &SimulateArgs,
    given: &Given,
    case: &Case,
    design: &Design,
    modes: &Modes,
    cable: &crate::model::CableProperties,
) -> Result<Loading, CliError> {
    let xi = |m: f64| -> Result<f64, CliError> {
        crate::case::rules::position(m / cable.length_m)
            .map_err(|e| CliError::Input(format!("--load-position-m: {m} m: {e}")))
    };
    let at = a.load_position_m.map(xi).transpose()?;
    if let Some(x) = at {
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
        a.from_hz.unwrap_or(0.8 * modes.mode_hz),
        a.to_hz.unwrap_or(1.2 * modes.mode_hz),
    );
    if matches!(a.excitation, ExcitationChoice::SteppedSine) && from_hz >= to_hz {
        return Err(CliError::Input(format!(
            "--from-hz {from_hz} must be below --to-hz {to_hz}"
        )));
    }
    check_amplitudes(a, cable.length_m)?;
    Ok(Loading {
        at,
        from_hz,
        to_hz,
        design_amplitude: case.spec.design_amplitude_m.unwrap_or(cable.diameter_m),
    })
}

impl Loading {
    /// The excitation of batch point `p`.
    fn excitation(&self, a: &SimulateArgs, modes: &Modes, p: &BatchPoint) -> Excitation {
        match a.excitation {
            ExcitationChoice::FreeDecay => Excitation::FreeDecay {
                mode: modes.mode,
                amplitude_m: p
                    .amplitude_m
                    .or(a.amplitude_m)
                    .unwrap_or(self.design_amplitude),
            },
            ExcitationChoice::Harmonic => Excitation::Harmonic {
                force_n: p.force_n.unwrap_or(a.force_n),
                freq_hz: a.frequency_hz.unwrap_or(modes.mode_hz),
                at: self.at,
            },
            ExcitationChoice::SteppedSine => Excitation::SteppedSine {
                force_n: p.force_n.unwrap_or(a.force_n),
                from_hz: self.from_hz,
                to_hz: self.to_hz,
                steps: a.steps,
                at: self.at,
            },
            ExcitationChoice::WhiteNoise => Excitation::WhiteNoise {
                force_n: p.force_n.unwrap_or(a.force_n),
                band_hz: a.frequency_hz.unwrap_or(4.0 * modes.top_hz),
                at: self.at.unwrap_or(0.3),
                seed: p.seed.unwrap_or(a.seed),
            },
        }
    }
}

/// The output sampling rate: 40 samples per period of the fastest frequency in play (at least
/// 100 per second), checked against the duration; a stepped sine whose steps are too short
/// for its transient to decay gets a warning in `warnings`.
pub(super) fn sampling(
    a: &SimulateArgs,
    modes: &Modes,
    loading: &Loading,
    warnings: &mut Vec<String>,
) -> Result<f64, CliError> {
    if let ExcitationChoice::SteppedSine = a.excitation {
        let step_s = a.duration_s / a.steps as f64;
        if let Some((half, needed)) = modes
            .root(modes.mode)
            .and_then(|s| defaults::stepped_transient(s, modes.omega0, step_s))
        {
            warnings.push(format!(
                "each step's second half lasts {half:.3} s, under four time constants of mode {} ({needed:.3} s): the step amplitudes still carry the transient; lengthen --duration-s",
                modes.mode
            ));
        }
    }
    let fastest = match a.excitation {
        ExcitationChoice::SteppedSine => modes.top_hz.max(loading.to_hz),
        _ => modes.top_hz,
    };
    let sample_hz = defaults::sample_rate(fastest);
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
    Ok(sample_hz)
}

/// Everything the runs need, decided and checked before the first one starts.
pub(super) struct Plan {
    pub(super) case: Case,
    pub(super) design: Design,
    pub(super) list: Option<List>,
    pub(super) currents: Currents,
    /// One entry per batch combination.
    pub(super) batch: Vec<Prepared1>,
    /// The first combination's plant (the document's, and the LQG's).
    pub(super) prep0: Prepared,
    /// What the whole comparison's reader should know, beside each run's own warnings.
    pub(super) warnings: Vec<String>,
}

pub(super) fn plan(a: &SimulateArgs, given: &Given, writes: bool) -> Result<Plan, CliError> {
    let (case, design, list) = load(a)?;
    let cable = *case.cable.physical().ok_or_else(|| {
        CliError::Input(
            "simulate needs a physical cable (length_m, mass_per_m, tension_n, diameter_m)".into(),
        )
    })?;
    let currents = currents(a, given, &case)?;
    // The law names are checked before anything runs.
    laws(&a.control, currents.passive, currents.max)?;
    let points = batch_points(a, given, currents.passive)?;
    let modes = modes(a, &case, &design, list.as_ref(), &cable)?;
    let loading = loading(a, given, &case, &design, &modes, &cable)?;
    // Said in the summary and the JSON, --quiet or not.
    let mut warnings: Vec<String> = Vec::new();
    let sample_hz = sampling(a, &modes, &loading, &mut warnings)?;
    // A batch keeps no histories (one per run would not fit); it writes a table instead.
    let histories = writes && !a.batch;
    let setup_of = |p: &BatchPoint| Setup {
        sines: a.shapes,
        cable_damping_ratio: currents.cable_damping_ratio,
        element: currents.model.clone(),
        pre_yield_m: defaults::pre_yield_m(&cable),
        top_current_a: currents.top,
        excitation: loading.excitation(a, &modes, p),
        duration_s: a.duration_s,
        sample_hz,
        sensors: defaults::sensors(design.position),
        lqr_weight: a.lqr_weight.unwrap_or(defaults::lqr_weight(&cable)),
        histories,
        beside: list
            .as_ref()
            .map(|l| Beside {
                devices: l.beside.clone(),
                release_root: modes.root(modes.mode),
            })
            .unwrap_or_default(),
    };
    let needs = |law: LawChoice| a.control.contains(&law);
    if needs(LawChoice::Adaptive) && list.is_some() {
        return Err(CliError::Input(
            "--control adaptive: its current schedule is one device's amplitude study; a device list has none yet".into(),
        ));
    }
    if list.is_some() {
        warnings.push(
            "a device list: no `predicted` decay beside the simulated one (the amplitude study is one device's)".into(),
        );
    }
    let schedule = needs(LawChoice::Adaptive)
        .then(|| schedule(&case, &design, modes.mode, modes.omega0, &modes.spectrum))
        .transpose()?;
    // The LQG is the same for every excitation of a batch (the load point is fixed): built
    // once on the first combination's model.
    let base = setup_of(&points[0]);
    let prep0 = prepare(&case, &design, &base).map_err(|e| CliError::Input(e.to_string()))?;
    let lqg = needs(LawChoice::ClippedLqg)
        .then(|| lqg_for(&prep0, &base))
        .transpose()
        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
    let active = needs(LawChoice::Active)
        .then(|| active_gain(&prep0, &base))
        .transpose()
        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
    let mut batch = Vec::with_capacity(points.len());
    for p in &points {
        let setup = setup_of(p);
        let prep = prepare(&case, &design, &setup).map_err(|e| CliError::Input(e.to_string()))?;
        let first_current = a.currents_a.first().is_none_or(|&c| c == p.current_a);
        let names: Vec<LawChoice> = a
            .control
            .iter()
            .copied()
            .filter(|l| first_current || l.takes_current())
            .collect();
        let on = if a.currents_a.is_empty() {
            currents.max
        } else {
            p.current_a
        };
        let controls = laws(&names, p.current_a, on)?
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
    let plan = Plan {
        case,
        design,
        list,
        currents,
        batch,
        prep0,
        warnings,
    };
    check_jobs(a, &plan, sample_hz, histories)?;
    Ok(plan)
}

/// Every (combination, law) pair of a plan.
pub(super) fn jobs(plan: &Plan) -> Vec<(usize, usize)> {
    plan.batch
        .iter()
        .enumerate()
        .flat_map(|(i, b)| (0..b.controls.len()).map(move |k| (i, k)))
        .collect()
}

/// Refuses more runs than a batch may hold, or histories that would not fit.
pub(super) fn check_jobs(
    a: &SimulateArgs,
    plan: &Plan,
    sample_hz: f64,
    histories: bool,
) -> Result<(), CliError> {
    let count = jobs(plan).len();
    if count > limits::MAX_SIM_BATCH_RUNS {
        return Err(CliError::Input(format!(
            "--batch: {count} runs (combinations × laws), more than {}",
            limits::MAX_SIM_BATCH_RUNS
        )));
    }
    let samples = count as f64 * a.duration_s * sample_hz;
    if histories && samples > limits::MAX_SIM_HISTORY_SAMPLES {
        return Err(CliError::Input(format!(
            "--control: {count} runs of {} samples keep {samples:.3e} samples of histories with --out, more than {:.0e}: fewer laws, a shorter --duration-s, or --batch (no histories)",
            (a.duration_s * sample_hz).round(),
            limits::MAX_SIM_HISTORY_SAMPLES
        )));
    }
    Ok(())
}

/// The adaptive law with the specification's amplitude-study schedule.
pub(super) fn schedule(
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

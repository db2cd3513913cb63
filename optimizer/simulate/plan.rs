//! Every run of a simulation planned from its [`Request`] and its design, and each refused
//! before anything runs: the element and its currents, the modes the runs are set by (solved
//! on the design), the loading, the output sampling (and the stepped sine's transient check),
//! the batch of combinations and laws, each with its defaults (docs/simulation.md).
//!
//! The request is what `cabledamp simulate`'s flags say, after their defaults; which flags may
//! be given together is the command's to check. Messages name the flag a value came from.

use super::defaults;
use super::{
    BatchPoint, Beside, Control, Excitation, PreparedPlant, Setup, active_gain, lqg_for, prepare,
};
use crate::case::Case;
use crate::case::rules::sig;
pub use crate::design::ListDesign;
use crate::design::{Design, nominal_scenario, scenarios};
use crate::model::limits;
use crate::model::mr::{CurrentLaw, MrModel, SPENCER_1997};

/// The MR element's model a request names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ElementModel {
    /// A linear dashpot (the design's coefficient unless --mr-c0-n-s-per-m).
    Viscous,
    /// Bingham: C0·u̇ + F_y·sgn(u̇).
    Bingham,
    /// Spencer et al.'s 1997 Bouc–Wen model.
    BoucWen,
}

/// A control law a request names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum LawKind {
    /// The element at a fixed current (--current-a, else the case's first level).
    Passive,
    /// The element at 0 A.
    PassiveOff,
    /// The element at the case's highest current.
    PassiveOn,
    /// The current by the amplitude study's schedule.
    Adaptive,
    /// Clipped optimal (LQG) on/off.
    ClippedLqg,
    /// Lyapunov on/off.
    Lyapunov,
    /// The ideal actuator.
    Active,
}

impl LawKind {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            LawKind::Passive => "passive",
            LawKind::PassiveOff => "passive-off",
            LawKind::PassiveOn => "passive-on",
            LawKind::Adaptive => "adaptive",
            LawKind::ClippedLqg => "clipped-lqg",
            LawKind::Lyapunov => "lyapunov",
            LawKind::Active => "active",
        }
    }

    /// Whether its run depends on a batch's current (the others run once per excitation).
    pub fn takes_current(self) -> bool {
        matches!(
            self,
            LawKind::Passive | LawKind::ClippedLqg | LawKind::Lyapunov
        )
    }

    /// Whether it switches a coil (which a viscous element does not have).
    pub fn switches(self) -> bool {
        matches!(
            self,
            LawKind::ClippedLqg | LawKind::Lyapunov | LawKind::Adaptive | LawKind::PassiveOn
        )
    }
}

/// The excitation a request names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExcitationKind {
    /// Released from a mode of the linear design.
    FreeDecay,
    /// A harmonic point force (--load-position-m) or uniform load.
    Harmonic,
    /// Seeded band-limited white noise at a point.
    WhiteNoise,
    /// A harmonic point force or uniform load stepped through frequencies (--from-hz,
    /// --to-hz, --steps), each held for an equal share of --duration-s.
    SteppedSine,
}

/// What a simulation is asked for: the element, the laws, the excitation and the run's
/// length, as `cabledamp simulate`'s flags of the same names give them (docs/commands.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// The MR element's model (`None`: the case's [mr], else the design's dashpot).
    pub mr_model: Option<ElementModel>,
    /// Bingham F_y at `current_a` (1 A without it), N.
    pub yield_force_n: Option<f64>,
    /// Bingham C0 (or the viscous element's C), N·s/m.
    pub mr_c0_n_s_per_m: Option<f64>,
    /// The passive law's current, A.
    pub current_a: Option<f64>,
    /// The laws, each once.
    pub control: Vec<LawKind>,
    /// The excitation.
    pub excitation: ExcitationKind,
    /// Free decay: the mode released.
    pub mode: Option<usize>,
    /// Free decay: the antinode amplitude, m.
    pub amplitude_m: Option<f64>,
    /// Free decay: the mode it starts on (`None`: the linear design's).
    pub release: Option<super::Release>,
    /// Harmonic: the force amplitude; white noise: its RMS, N (`None`:
    /// [`defaults::FORCE_N`]).
    pub force_n: Option<f64>,
    /// Harmonic: the frequency; white noise: the band, Hz.
    pub frequency_hz: Option<f64>,
    /// Where a point load acts, m from the lower anchorage.
    pub load_position_m: Option<f64>,
    /// Stepped sine: the first frequency, Hz.
    pub from_hz: Option<f64>,
    /// Stepped sine: the last frequency, Hz.
    pub to_hz: Option<f64>,
    /// Stepped sine: the number of frequencies (`None`: [`defaults::STEPS`]).
    pub steps: Option<usize>,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Sines of the Galerkin model.
    pub shapes: usize,
    /// ζ of the bare cable's first mode, where the case gives no intrinsic damping (`None`:
    /// [`defaults::CABLE_DAMPING_RATIO`]).
    pub cable_damping_ratio: Option<f64>,
    /// The LQR's force weight R, m/N.
    pub lqr_weight: Option<f64>,
    /// White noise seed.
    pub seed: u64,
    /// A batch of every combination of the lists below.
    pub batch: bool,
    /// Batch: free-decay antinode amplitudes, m.
    pub amplitudes_m: Vec<f64>,
    /// Batch: load amplitudes or RMS forces, N.
    pub forces_n: Vec<f64>,
    /// Batch: coil currents, A.
    pub currents_a: Vec<f64>,
    /// Batch: white-noise seeds.
    pub seeds: Vec<u64>,
}

impl Request {
    fn force_n(&self) -> f64 {
        self.force_n.unwrap_or(defaults::FORCE_N)
    }

    fn steps(&self) -> usize {
        self.steps.unwrap_or(defaults::STEPS)
    }
}

/// Refuses the first of `flags` the request gives (a flag's name and whether it is given),
/// with the reason `why`.
fn refuse(flags: &[(&str, bool)], why: &str) -> Result<(), PlanError> {
    match flags.iter().find(|(_, given)| *given) {
        Some((flag, _)) => Err(PlanError::Input(format!("--{flag}: {why}; leave it out"))),
        None => Ok(()),
    }
}

/// Why a simulation cannot be planned.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The request or the design does not make a simulation (exit 2 at the command line).
    #[error("{0}")]
    Input(String),
    /// A set-up step failed on a valid request (the LQG's Riccati solve).
    #[error("{0}")]
    Failed(String),
}

/// The element and its current levels from the flags and the case.
fn element(a: &Request, case: &Case) -> Result<(Option<MrModel>, Vec<f64>), PlanError> {
    let levels = case
        .file
        .mr
        .as_ref()
        .map(|m| m.currents_a.clone())
        .unwrap_or_else(|| vec![0.0]);
    let from_case = case.file.mr.as_ref().and_then(|m| m.model.clone());
    let model = match a.mr_model {
        None => {
            if a.yield_force_n.is_some() || a.mr_c0_n_s_per_m.is_some() {
                return Err(PlanError::Input(
                    "--yield-force-n/--mr-c0-n-s-per-m: say which model they belong to with --mr-model".into(),
                ));
            }
            from_case
        }
        Some(ElementModel::Viscous) => {
            if a.yield_force_n.is_some() {
                return Err(PlanError::Input(
                    "--yield-force-n: a viscous element has no yield force; leave it out".into(),
                ));
            }
            a.mr_c0_n_s_per_m
                .map(|c| MrModel::Viscous { coef_n_s_per_m: c })
        }
        Some(ElementModel::Bingham) => {
            // --yield-force-n is F_y at --current-a (1 A without it), proportional to the
            // current, so that a law switching the coil switches the yield force.
            let per_a = |f: f64| CurrentLaw::Affine {
                at_zero: 0.0,
                per_a: f / a.current_a.filter(|i| *i > 0.0).unwrap_or(1.0),
            };
            let (c0, fy) = match &from_case {
                Some(MrModel::Bingham { c0, yield_force }) => (c0.clone(), yield_force.clone()),
                _ => (
                    CurrentLaw::Fixed(case.file.spec.mr_passive_n_s_per_m),
                    per_a(a.yield_force_n.ok_or_else(|| {
                        PlanError::Input("--yield-force-n: a Bingham element needs its yield force (or a bingham [mr] section)".into())
                    })?),
                ),
            };
            Some(MrModel::Bingham {
                c0: a.mr_c0_n_s_per_m.map_or(c0, CurrentLaw::Fixed),
                yield_force: a.yield_force_n.map_or(fy, per_a),
            })
        }
        Some(ElementModel::BoucWen) => {
            if a.yield_force_n.is_some() || a.mr_c0_n_s_per_m.is_some() {
                return Err(PlanError::Input(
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
fn laws(
    chosen: &[LawKind],
    passive_current: f64,
    max_current: f64,
) -> Result<Vec<Control>, PlanError> {
    if let Some((_, twice)) = chosen
        .iter()
        .enumerate()
        .find(|(i, n)| chosen[..*i].contains(n))
    {
        return Err(PlanError::Input(format!(
            "--control: `{}` is named twice: each law runs once on the same excitation",
            twice.name()
        )));
    }
    Ok(chosen
        .iter()
        .map(|law| match law {
            LawKind::Passive => Control::Passive {
                current_a: passive_current,
            },
            LawKind::PassiveOff => Control::Passive { current_a: 0.0 },
            LawKind::PassiveOn => Control::Passive {
                current_a: max_current,
            },
            LawKind::Adaptive => Control::Adaptive {
                bands: Vec::new(),
                omega: 0.0,
            },
            LawKind::ClippedLqg => Control::ClippedLqg {
                max_current_a: max_current,
            },
            LawKind::Lyapunov => Control::Lyapunov {
                max_current_a: max_current,
            },
            LawKind::Active => Control::Active,
        })
        .collect())
}

/// A law's name in reports; an element without a coil (viscous) has no current to name.
pub fn law_name(c: &Control, coil: bool) -> String {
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
fn batch_points(a: &Request, passive_current: f64) -> Result<Vec<BatchPoint>, PlanError> {
    let lists = [
        ("amplitudes-m", !a.amplitudes_m.is_empty()),
        ("forces-n", !a.forces_n.is_empty()),
        ("currents-a", !a.currents_a.is_empty()),
        ("seeds", !a.seeds.is_empty()),
    ];
    if !a.batch {
        if let Some((flag, _)) = lists.iter().find(|(_, given)| *given) {
            return Err(PlanError::Input(format!(
                "--{flag}: a list runs a batch; add --batch"
            )));
        }
        return Ok(vec![BatchPoint {
            current_a: passive_current,
            ..BatchPoint::default()
        }]);
    }
    let free_decay = matches!(a.excitation, ExcitationKind::FreeDecay);
    let noise = matches!(a.excitation, ExcitationKind::WhiteNoise);
    if free_decay {
        refuse(&[lists[1], lists[3]], "a free decay has no load")?;
    } else {
        refuse(&[lists[0]], "a load sets its own amplitude")?;
    }
    if !noise {
        refuse(&[lists[3]], "only white noise is seeded")?;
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
        or(&a.forces_n, Some(a.force_n()))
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
        return Err(PlanError::Input(format!(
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

/// One combination of a batch (one excitation), prepared: its setup, model, LQG and laws.
pub struct Combination {
    /// Its values of the batch's lists.
    pub point: BatchPoint,
    /// The run's set-up.
    pub setup: Setup,
    /// The plant.
    pub prep: PreparedPlant,
    /// The clipped-optimal law's LQG, if a law needs it.
    pub lqg: Option<super::Lqg>,
    /// The ideal actuator's gain, if a law needs it.
    pub active: Option<super::Lqg>,
    /// The laws it runs.
    pub controls: Vec<Control>,
}

/// Whether the element has a coil (anything but a dashpot); refuses a current above the case's
/// [mr] levels (a table's values would be held, clamped, without a word) and a law that
/// switches a coil on an element without one.
fn check_currents(
    a: &Request,
    case: &Case,
    model: Option<&MrModel>,
    top_current_a: f64,
) -> Result<bool, PlanError> {
    let coil = model.is_some_and(|m| !matches!(m, MrModel::Viscous { .. }));
    if let (Some(mr), true) = (&case.file.mr, a.mr_model.is_none()) {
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
            return Err(PlanError::Input(format!(
                "{flag}: {top_current_a:?} A is above the {top:?} A the case's [mr] element is characterised to (its current_a levels): its forces there are not known"
            )));
        }
    }
    if let Some(law) = a.control.iter().find(|l| !coil && l.switches()) {
        return Err(PlanError::Input(format!(
            "--control {}: a viscous element has no coil current to switch (give --mr-model bingham or bouc-wen, or an [mr] section)",
            law.name()
        )));
    }
    Ok(coil)
}

/// Refuses a free-decay release amplitude above a tenth of the span: the model is linear in the
/// cable's geometry (the tension's change with the motion is not modelled).
fn check_amplitudes(a: &Request, length_m: f64) -> Result<(), PlanError> {
    let largest = limits::MAX_SIM_AMPLITUDE_PER_LENGTH * length_m;
    for (flag, x) in a
        .amplitude_m
        .iter()
        .map(|x| ("--amplitude-m", *x))
        .chain(a.amplitudes_m.iter().map(|x| ("--amplitudes-m", *x)))
    {
        if x > largest {
            return Err(PlanError::Input(format!(
                "{flag}: {x:?} m is more than {} of the {length_m:?} m span ({} m): the cable model is linear in its displacement, far outside it there",
                limits::MAX_SIM_AMPLITUDE_PER_LENGTH,
                sig(largest, 4)
            )));
        }
    }
    Ok(())
}

/// The element, its currents and the cable's own damping, from the flags and the case.
pub struct Currents {
    /// The element (None: the design's dashpot).
    pub model: Option<MrModel>,
    /// The current of the passive law, A.
    pub passive: f64,
    /// The highest current of the case's levels (the switching laws' "on"), A.
    pub max: f64,
    /// The highest current any law or batch point commands, A.
    pub top: f64,
    /// Whether the element has a coil.
    pub coil: bool,
    /// ζ of the bare cable's first mode.
    pub cable_damping_ratio: f64,
}

fn currents(a: &Request, case: &Case) -> Result<Currents, PlanError> {
    let (model, levels) = element(a, case)?;
    // The cable's own damping: the case's intrinsic ratio when it gives one (the same
    // mass-proportional damping the modal analysis uses), else the flag.
    let cable_damping_ratio = if case.file.intrinsic_damping_ratio > 0.0 {
        refuse(
            &[("cable-damping-ratio", a.cable_damping_ratio.is_some())],
            "the case's cable.intrinsic_damping_ratio sets the cable damping",
        )?;
        case.file.intrinsic_damping_ratio
    } else {
        a.cable_damping_ratio
            .unwrap_or(defaults::CABLE_DAMPING_RATIO)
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
struct Modes {
    pub mode: usize,
    pub omega0: f64,
    pub roots: Vec<(usize, crate::model::Complex<f64>)>,
    pub mode_hz: f64,
    /// The fastest target mode's frequency, Hz.
    pub top_hz: f64,
}

impl Modes {
    fn root(&self, m: usize) -> Option<crate::model::Complex<f64>> {
        self.roots.iter().find(|r| r.0 == m).map(|r| r.1)
    }
}

fn modes(
    a: &Request,
    case: &Case,
    design: &Design,
    list: Option<&ListDesign>,
    cable: &crate::model::CableProperties,
) -> Result<Modes, PlanError> {
    let target: Vec<usize> = case.file.objective.cable_modes().collect();
    let mode = a
        .mode
        .unwrap_or_else(|| target.iter().copied().min().unwrap_or(1));
    if mode > a.shapes {
        return Err(PlanError::Input(format!(
            "--mode {mode}: the Galerkin model of --shapes {} sines has no shape for it; give --shapes {} or more",
            a.shapes,
            2 * mode
        )));
    }
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let spectrum = crate::roots::solve_modes(
        &design.system(&scens[nominal], nominal),
        case.file.modes.max(mode),
    );
    let omega0 = scens[nominal]
        .omega0_rad_s
        .unwrap_or_else(|| cable.omega0_rad_s());
    let roots: Vec<(usize, crate::model::Complex<f64>)> = match list {
        Some(l) => l.roots.clone(),
        None => (1..=case.file.modes.max(mode))
            .filter_map(|m| spectrum.cable(m).and_then(|x| x.s).map(|s| (m, s)))
            .collect(),
    };
    let hz = |s: crate::model::Complex<f64>| s.im * omega0 / std::f64::consts::TAU;
    let root = |m: usize| roots.iter().find(|r| r.0 == m).map(|r| r.1);
    let mode_hz = root(mode).map(hz).ok_or_else(|| {
        PlanError::Input(format!("--mode: mode {mode} of the design was not found"))
    })?;
    let top_hz = target
        .iter()
        .filter_map(|&m| root(m))
        .map(hz)
        .fold(mode_hz, f64::max);
    Ok(Modes {
        mode,
        omega0,
        roots,
        mode_hz,
        top_hz,
    })
}

/// Where and how the cable is loaded, checked against the excitation.
struct Loading {
    /// The load point ξ, if given.
    pub at: Option<f64>,
    pub from_hz: f64,
    pub to_hz: f64,
    /// The release amplitude without a flag, m.
    pub design_amplitude: f64,
}

fn loading(
    a: &Request,
    case: &Case,
    design: &Design,
    modes: &Modes,
    cable: &crate::model::CableProperties,
    notes: &mut Vec<String>,
) -> Result<Loading, PlanError> {
    let xi = |m: f64| -> Result<f64, PlanError> {
        crate::case::rules::position(m / cable.length_m)
            .map_err(|e| PlanError::Input(format!("--load-position-m: {m} m: {e}")))
    };
    let at = a.load_position_m.map(xi).transpose()?;
    if let Some(x) = at {
        let apart = (x - design.position).abs();
        if apart > 0.0 && apart < crate::model::modal_cable::MERGE_APART {
            notes.push(format!(
                "--load-position-m {} m is {:.3e} m from the device: the load is applied at the device",
                a.load_position_m.unwrap_or_default(),
                apart * cable.length_m
            ));
        }
    }
    let force = ("force-n", a.force_n.is_some());
    let frequency = ("frequency-hz", a.frequency_hz.is_some());
    let released = [
        ("amplitude-m", a.amplitude_m.is_some()),
        ("mode", a.mode.is_some()),
        ("release", a.release.is_some()),
    ];
    match a.excitation {
        ExcitationKind::FreeDecay => refuse(
            &[
                force,
                frequency,
                ("load-position-m", a.load_position_m.is_some()),
            ],
            "a free decay has no load",
        )?,
        ExcitationKind::Harmonic => refuse(&released, "a harmonic load sets its own amplitude")?,
        ExcitationKind::WhiteNoise => refuse(&released, "white noise sets its own amplitude")?,
        ExcitationKind::SteppedSine => {
            refuse(&released, "a stepped sine sets its own amplitude")?;
            refuse(
                &[frequency],
                "a stepped sine runs from --from-hz to --to-hz",
            )?;
        }
    }
    if !matches!(a.excitation, ExcitationKind::SteppedSine) {
        refuse(
            &[
                ("from-hz", a.from_hz.is_some()),
                ("to-hz", a.to_hz.is_some()),
                ("steps", a.steps.is_some()),
            ],
            "only a stepped sine steps",
        )?;
    }
    let (from_hz, to_hz) = (
        a.from_hz.unwrap_or(0.8 * modes.mode_hz),
        a.to_hz.unwrap_or(1.2 * modes.mode_hz),
    );
    if matches!(a.excitation, ExcitationKind::SteppedSine) && from_hz >= to_hz {
        return Err(PlanError::Input(format!(
            "--from-hz {from_hz} must be below --to-hz {to_hz}"
        )));
    }
    check_amplitudes(a, cable.length_m)?;
    Ok(Loading {
        at,
        from_hz,
        to_hz,
        design_amplitude: case
            .file
            .spec
            .design_amplitude_m
            .unwrap_or(cable.diameter_m),
    })
}

impl Loading {
    /// The excitation of batch point `p`.
    fn excitation(&self, a: &Request, modes: &Modes, p: &BatchPoint) -> Excitation {
        match a.excitation {
            ExcitationKind::FreeDecay => Excitation::FreeDecay {
                mode: modes.mode,
                amplitude_m: p
                    .amplitude_m
                    .or(a.amplitude_m)
                    .unwrap_or(self.design_amplitude),
                from: a.release.unwrap_or_default(),
            },
            ExcitationKind::Harmonic => Excitation::Harmonic {
                force_n: p.force_n.unwrap_or(a.force_n()),
                freq_hz: a.frequency_hz.unwrap_or(modes.mode_hz),
                at: self.at,
            },
            ExcitationKind::SteppedSine => Excitation::SteppedSine {
                force_n: p.force_n.unwrap_or(a.force_n()),
                from_hz: self.from_hz,
                to_hz: self.to_hz,
                steps: a.steps(),
                at: self.at,
            },
            ExcitationKind::WhiteNoise => Excitation::WhiteNoise {
                force_n: p.force_n.unwrap_or(a.force_n()),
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
fn sampling(
    a: &Request,
    modes: &Modes,
    loading: &Loading,
    warnings: &mut Vec<String>,
) -> Result<f64, PlanError> {
    if let ExcitationKind::SteppedSine = a.excitation {
        let step_s = a.duration_s / a.steps() as f64;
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
        ExcitationKind::SteppedSine => modes.top_hz.max(loading.to_hz),
        _ => modes.top_hz,
    };
    let sample_hz = defaults::sample_rate(fastest);
    if a.duration_s * sample_hz < 1.0 {
        return Err(PlanError::Input(format!(
            "--duration-s: {:?} s is shorter than one output sample ({} s at {} samples/s)",
            a.duration_s,
            sig(1.0 / sample_hz, 4),
            sig(sample_hz, 4)
        )));
    }
    if a.duration_s * sample_hz > limits::MAX_SIM_SAMPLES {
        return Err(PlanError::Input(format!(
            "--duration-s: {} s at {sample_hz:.0} samples/s is more than {} samples",
            a.duration_s,
            limits::MAX_SIM_SAMPLES
        )));
    }
    Ok(sample_hz)
}

/// Everything the runs need, decided and checked before the first one starts.
pub struct Plan {
    /// The one-device case the runs simulate (for a list, its element device's).
    pub case: Case,
    /// Its design.
    pub design: Design,
    /// The list the element device is part of, if any.
    pub list: Option<ListDesign>,
    /// The element and its currents.
    pub currents: Currents,
    /// One entry per batch combination.
    pub batch: Vec<Combination>,
    /// The first combination's plant (the document's, and the LQG's).
    pub prep0: PreparedPlant,
    /// What the whole comparison's reader should know, beside each run's own warnings.
    pub warnings: Vec<String>,
    /// What the user may want to know while the runs start (not part of the results).
    pub notes: Vec<String>,
}

/// The adaptive law's current schedule, where `--control adaptive` asks for it: the bands
/// (up to the antinode amplitude m, the current A) of the input's amplitude study, one
/// device's or a device list's element among the others. The study lives with the
/// specification; the caller passes it in.
pub type Schedule<'a> = &'a dyn Fn() -> Result<Vec<(f64, f64)>, PlanError>;

/// Plans every run of `a` on the design `(case, design, list)`: each combination of a batch
/// with its laws, the plants prepared, the LQG built where a law needs it. `writes`: the runs
/// keep their time histories (a batch never does).
pub fn plan(
    a: &Request,
    (case, design, list): (Case, Design, Option<ListDesign>),
    writes: bool,
    schedule: Schedule,
) -> Result<Plan, PlanError> {
    let cable = *case.file.cable.physical().ok_or_else(|| {
        PlanError::Input(
            "simulate needs a physical cable (length_m, mass_per_m, tension_n, diameter_m)".into(),
        )
    })?;
    let currents = currents(a, &case)?;
    // The law names are checked before anything runs.
    laws(&a.control, currents.passive, currents.max)?;
    let points = batch_points(a, currents.passive)?;
    let modes = modes(a, &case, &design, list.as_ref(), &cable)?;
    let mut notes = Vec::new();
    let loading = loading(a, &case, &design, &modes, &cable, &mut notes)?;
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
    let needs = |law: LawKind| a.control.contains(&law);
    // The law reads the amplitude from the energy at the released mode's frequency (the
    // whole list's, for a list).
    let schedule = needs(LawKind::Adaptive)
        .then(|| {
            let bands = schedule()?;
            if bands.is_empty() {
                return Err(PlanError::Input(
                    "--control adaptive: the amplitude study found no current that slides at any amplitude"
                        .into(),
                ));
            }
            let omega = modes
                .root(modes.mode)
                .map_or(modes.omega0, |s| s.im * modes.omega0);
            Ok(Control::Adaptive { bands, omega })
        })
        .transpose()?;
    // The LQG is the same for every excitation of a batch (the load point is fixed): built
    // once on the first combination's model.
    let base = setup_of(&points[0]);
    let prep0 = prepare(&case, &design, &base).map_err(|e| PlanError::Input(e.to_string()))?;
    let lqg = needs(LawKind::ClippedLqg)
        .then(|| lqg_for(&prep0, &base))
        .transpose()
        .map_err(|e| PlanError::Failed(e.to_string()))?;
    let active = needs(LawKind::Active)
        .then(|| active_gain(&prep0, &base))
        .transpose()
        .map_err(|e| PlanError::Failed(e.to_string()))?;
    let mut batch = Vec::with_capacity(points.len());
    for p in &points {
        let setup = setup_of(p);
        let prep = prepare(&case, &design, &setup).map_err(|e| PlanError::Input(e.to_string()))?;
        let first_current = a.currents_a.first().is_none_or(|&c| c == p.current_a);
        let names: Vec<LawKind> = a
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
        batch.push(Combination {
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
        notes,
    };
    check_jobs(a, &plan, sample_hz, histories)?;
    Ok(plan)
}

/// Every (combination, law) pair of a plan.
pub fn jobs(plan: &Plan) -> Vec<(usize, usize)> {
    plan.batch
        .iter()
        .enumerate()
        .flat_map(|(i, b)| (0..b.controls.len()).map(move |k| (i, k)))
        .collect()
}

/// Refuses more runs than a batch may hold, or histories that would not fit.
fn check_jobs(a: &Request, plan: &Plan, sample_hz: f64, histories: bool) -> Result<(), PlanError> {
    let count = jobs(plan).len();
    if count > limits::MAX_SIM_BATCH_RUNS {
        return Err(PlanError::Input(format!(
            "--batch: {count} runs (combinations × laws), more than {}",
            limits::MAX_SIM_BATCH_RUNS
        )));
    }
    let samples = count as f64 * a.duration_s * sample_hz;
    if histories && samples > limits::MAX_SIM_HISTORY_SAMPLES {
        return Err(PlanError::Input(format!(
            "--control: {count} runs of {} samples keep {samples:.3e} samples of histories with --out, more than {:.0e}: fewer laws, a shorter --duration-s, or --batch (no histories)",
            (a.duration_s * sample_hz).round(),
            limits::MAX_SIM_HISTORY_SAMPLES
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests;

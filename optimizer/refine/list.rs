//! Several devices on one cable optimised together (docs/model.md §9): the free parameters of
//! every device are the coordinates of one design space, swept on a grid on the CPU, the best
//! grid points refined by the trust-region subproblems of the one-device stage (the same
//! max-min, weighted and min-mass forms, gradients by finite differences), and the chosen
//! design evaluated with the verified solver in every tension scenario.
//!
//! The sweep and the refinement score designs on [`screen`]: a device beside a plain dashpot
//! by the one-device sweep's point solver on the pair's closed form, anything else by
//! [`screen_modes`] (the verified solver's seeds, Newton iterations and labels of docs/model.md §9,
//! without its argument-principle counts);
//! the chosen design is re-solved with [`solve_modes`] and scanned for static instability in
//! every scenario, and that evaluation is what is reported.

use super::motion::Constraints;
use super::objective::Terms;
use super::problem::Scale;
use super::select;
use super::stage::refine_and_choose;
use super::trust_region::{Outcome, Problem};
use crate::case::VarName;
use crate::case::devices::ListCase;
use crate::case::system::{DeviceTemplate, ScenarioCable, system_at};
use crate::case::types::VarSpec;
use crate::model::ObjectiveKind;
use crate::model::forced::device_motions;
pub use crate::model::limits::MAX_LIST_EVALUATIONS as MAX_EVALUATIONS;
use crate::model::network::Network;
use crate::model::system::System;
use crate::model::{Closed, ClosedKind, Complex, Dashpot, Device, bare_modes};
use crate::roots::{Label, Modal, Mode, ModeStatus, Spectrum, screen_modes, solve_modes};
use crate::sweep::SweepObserver;
use crate::sweep::grid::{
    AXES, AxisSpec, Grid, SLOT_DAMPING, SLOT_FREQ_RATIO, SLOT_LAMBDA2, SLOT_MASS_RATIO,
    SLOT_POSITION,
};
use crate::sweep::point::{MAX_MODES, STATUS_OK, label_point, point_options, solve_point};
use crate::sweep::{Sampling, SweepJob, run_sweep};
use rayon::prelude::*;

mod pair;
pub use pair::{PairJobs, pair_jobs, sweep_pairs};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Grid points the automatic resolution aims at (each costs a verified solve per scenario).
pub const TARGET_POINTS: f64 = 3000.0;
/// Finite-difference step of the refinement's gradients, in unit coordinates.
const FD_STEP: f64 = 1e-6;
/// A limit counts as kept within this relative excess (the refinement lands on an active
/// limit to its tolerance).
pub const LIMIT_TOL: f64 = 1e-6;

/// The ranking key below which a design misses its limits (or min-mass's requirement), by
/// how far it misses them ([`ListProblem::rank`]).
const MISSED: f64 = -1e6;

/// One free parameter of one device: a coordinate of the design space.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The device (index in file order).
    pub device: usize,
    /// The parameter's index in the device's [`DeviceTemplate::params`].
    pub param: usize,
    /// `devices[1].viscous_coef`.
    pub name: String,
    /// Its map from u.
    pub scale: Scale,
}

/// One tension scenario of a several-device case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ListScenario {
    /// The cable at this tension as [`system_at`] takes it: the tension factor, λ², c̄
    /// (c fixed: c̄ ∝ 1/√f) and the bending.
    pub cable: ScenarioCable,
    /// ω0 at this tension, rad/s, if known.
    pub omega0_rad_s: Option<f64>,
}

/// A several-device case as an optimisation problem.
#[derive(Clone, Debug)]
pub struct ListProblem<'a> {
    /// The case.
    pub case: &'a ListCase,
    /// The coordinates.
    pub axes: Vec<Axis>,
    /// The scenarios.
    pub scenarios: Vec<ListScenario>,
    /// Whether a design must be scanned for static instability (a negative stiffness).
    check_stable: bool,
    /// Per scenario, the bare cable's frequencies (Im S) of modes 1..=N + 1, the point
    /// solver's seeds for a pair ([`screen`]).
    bare: Vec<Vec<f64>>,
}

/// One scenario of an evaluated design.
#[derive(Clone, Debug)]
pub struct ScenarioModes {
    /// The cable with its devices at this tension.
    pub system: System,
    /// Its verified spectrum.
    pub spectrum: Spectrum,
    /// ζ of the listed modes (None: not found).
    pub zeta: Vec<Option<f64>>,
}

/// A design evaluated in every scenario.
#[derive(Clone, Debug)]
pub struct ListEvaluation {
    /// Unit coordinates.
    pub u: Vec<f64>,
    /// Parameter values per device, nominal tension.
    pub values: Vec<Vec<f64>>,
    /// Per scenario.
    pub scenarios: Vec<ScenarioModes>,
    /// Every scenario's objective pieces, scenario by scenario.
    pub pieces: Vec<f64>,
    /// Σ μ of the TMDs.
    pub mass: f64,
    /// The stroke and force limits as g = 1 − value/limit ≥ 0, per scenario, limited mode,
    /// device and limit ([`ListProblem::motions`]); empty without limits.
    pub limits: Vec<f64>,
}

impl ListEvaluation {
    /// The objective as reported: the worst scenario's term (max-min, weighted) or the
    /// TMDs' total mass ratio (min-mass).
    pub fn objective(&self, kind: ObjectiveKind) -> f64 {
        match kind {
            ObjectiveKind::MinMass => self.mass,
            _ => self.worst(),
        }
    }
    /// The smallest piece (for min-mass: the smallest margin).
    pub fn worst(&self) -> f64 {
        self.pieces.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// Σ max(0, −piece): how far the pieces fall short of 0 (min-mass: of the requirement).
    pub fn violation(&self) -> f64 {
        self.pieces.iter().map(|p| (-p).max(0.0)).sum()
    }
    /// The smallest ζ − `zeta` over the listed modes and scenarios (−∞ where a mode is
    /// missing).
    pub fn margin(&self, zeta: f64) -> f64 {
        self.scenarios
            .iter()
            .flat_map(|s| {
                s.zeta
                    .iter()
                    .map(move |z| z.unwrap_or(f64::NEG_INFINITY) - zeta)
            })
            .fold(f64::INFINITY, f64::min)
    }
    /// Whether every scenario's spectrum is verified.
    pub fn verified(&self) -> bool {
        self.scenarios.iter().all(|s| s.spectrum.verified)
    }
    /// Σ max(0, −g) over the stroke and force limits: how far they are exceeded.
    pub fn limit_violation(&self) -> f64 {
        self.limits.iter().map(|g| (-g).max(0.0)).sum()
    }
}

/// One device's motion in one listed cable mode of one scenario, at the design amplitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ListMotion {
    /// Scenario index.
    pub scenario: usize,
    /// Cable mode number.
    pub mode: usize,
    /// The device (index as given).
    pub device: usize,
    /// Stroke amplitude, m: a mass-carrying device's mass against the cable, a grounded
    /// device's whole displacement.
    pub stroke_m: f64,
    /// The dashpot's force amplitude C·ω·stroke, N, for a TMD (tuned inerter) or a plain
    /// dashpot; for other networks the force on the cable |Z·v|. `None` on a
    /// nondimensional cable.
    pub force_n: Option<f64>,
}

/// ξ of the dashpot whose force the limit holds for, which moves with the device's stroke:
/// a plain dashpot, or a TMD (tuned inerter) network's.
fn dashpot_of(network: &Network) -> Option<f64> {
    match network {
        Network::Dashpot(xi) => Some(*xi),
        _ => network.tmd_elements().map(|(_, xi, _)| xi),
    }
}

/// Cable modes every evaluation solves: the case's, and at least the objective's highest.
fn solved_modes(case: &ListCase) -> usize {
    case.modes.max(case.objective.max_mode())
}

fn is_log(name: VarName, lo: f64, hi: f64) -> bool {
    name != VarName::Position && lo > 0.0 && hi / lo >= 10.0
}

impl<'a> ListProblem<'a> {
    /// The problem of a case.
    pub fn new(case: &'a ListCase) -> Self {
        let mut axes = Vec::new();
        for (d, t) in case.devices.iter().enumerate() {
            for (p, (name, spec)) in t.params.iter().enumerate() {
                if let VarSpec::Free { lo, hi } = *spec {
                    axes.push(Axis {
                        device: d,
                        param: p,
                        name: format!("{}.{name}", t.path),
                        scale: Scale {
                            lo,
                            hi,
                            log: is_log(*name, lo, hi),
                        },
                    });
                }
            }
        }
        let scenarios: Vec<ListScenario> = case
            .tension_factors
            .iter()
            .map(|&f| ListScenario {
                cable: ScenarioCable::at(
                    &case.cable,
                    case.intrinsic_damping_ratio,
                    case.bending.as_ref(),
                    f,
                ),
                omega0_rad_s: case.cable.omega0_at(f),
            })
            .collect();
        let count = solved_modes(case);
        let bare = scenarios
            .iter()
            .map(|sc| {
                bare_modes(&sc.cable.model(), count + 1)
                    .iter()
                    .map(|m| m.freq)
                    .collect()
            })
            .collect();
        Self {
            case,
            axes,
            scenarios,
            check_stable: case.devices.iter().any(DeviceTemplate::may_be_negative),
            bare,
        }
    }

    /// The parameter values at u, per device.
    pub fn values(&self, u: &[f64]) -> Vec<Vec<f64>> {
        let mut v: Vec<Vec<f64>> = self.case.devices.iter().map(|t| t.nominal()).collect();
        for (a, &x) in self.axes.iter().zip(u) {
            v[a.device][a.param] = a.scale.value(x.clamp(0.0, 1.0));
        }
        v
    }

    /// u of parameter values.
    pub fn unit(&self, values: &[Vec<f64>]) -> Vec<f64> {
        self.axes
            .iter()
            .map(|a| a.scale.unit(values[a.device][a.param]))
            .collect()
    }

    /// Σ μ of the TMDs at `values`, and its slope along each axis at u.
    fn mass(&self, values: &[Vec<f64>], u: &[f64]) -> (f64, Vec<f64>) {
        let total = self
            .case
            .devices
            .iter()
            .zip(values)
            .filter(|(t, _)| t.kind == crate::model::DeviceKind::Tmd)
            .filter_map(|(t, v)| t.value(v, VarName::MassRatio))
            .sum();
        let slope = self
            .axes
            .iter()
            .zip(u)
            .map(|(a, &x)| {
                if self.is_mass(a) {
                    a.scale.slope(x)
                } else {
                    0.0
                }
            })
            .collect();
        (total, slope)
    }

    /// Whether an axis is a TMD's mass ratio.
    fn is_mass(&self, a: &Axis) -> bool {
        self.case.devices[a.device].is_tmd_mass(a.param)
    }

    /// Grid points of the sweep.
    pub fn points(&self) -> u64 {
        (self.resolution() as u64).saturating_pow(self.axes.len() as u32)
    }

    /// The system of `values` in scenario `s`, checked (a problem names the device field).
    pub fn system(
        &self,
        values: &[Vec<f64>],
        s: usize,
        check_stable: bool,
    ) -> Result<System, String> {
        let sc = &self.scenarios[s];
        system_at(&self.case.devices, values, &sc.cable, check_stable)
            .map_err(|p| format!("{}: {}", p.path, p.message))
    }

    /// ζ of cable mode `mode` of the design `values` in scenario `s` by the verified solver
    /// (none where the system is refused or the mode not found).
    pub fn mode_zeta(&self, values: &[Vec<f64>], s: usize, mode: usize) -> Option<f64> {
        let system = self.system(values, s, true).ok()?;
        solve_modes(&system, solved_modes(self.case))
            .cable(mode)
            .and_then(|m| m.zeta())
    }

    /// The design at u in every scenario. With `verify`, the modes come from the verified
    /// solver and every system is scanned for static instability; without, from the sweep's
    /// screen ([`screen_modes`]), scanned only where a stiffness may be negative.
    pub fn evaluate(&self, u: &[f64], verify: bool) -> Result<ListEvaluation, String> {
        self.evaluated(u.to_vec(), self.values(u), verify)
    }

    /// The design of parameter `values` (per device, aligned with its
    /// [`DeviceTemplate::params`]) in every scenario, as [`Self::evaluate`] (`u` from the
    /// values): a result's design read back, or a fixed case's.
    pub fn evaluate_values(
        &self,
        values: Vec<Vec<f64>>,
        verify: bool,
    ) -> Result<ListEvaluation, String> {
        self.evaluated(self.unit(&values), values, verify)
    }

    fn evaluated(
        &self,
        u: Vec<f64>,
        values: Vec<Vec<f64>>,
        verify: bool,
    ) -> Result<ListEvaluation, String> {
        let objective = &self.case.objective;
        let count = solved_modes(self.case);
        let pieces_of = objective.pieces();
        let mut scenarios = Vec::with_capacity(self.scenarios.len());
        let mut pieces = Vec::new();
        for s in 0..self.scenarios.len() {
            let system = self.system(&values, s, verify || self.check_stable)?;
            let spectrum = if verify {
                solve_modes(&system, count)
            } else {
                screen(&system, &self.bare[s], count)
            };
            let zeta: Vec<Option<f64>> = objective
                .modes
                .iter()
                .map(|&n| spectrum.cable(n).and_then(|m| m.zeta()))
                .collect();
            let Some(z) = zeta.iter().copied().collect::<Option<Vec<f64>>>() else {
                return Err(format!(
                    "scenario {s}: a listed cable mode was not found by the solver"
                ));
            };
            pieces.extend(pieces_of.iter().map(|p| p.value(&z)));
            scenarios.push(ScenarioModes {
                system,
                spectrum,
                zeta,
            });
        }
        let mass = self.mass(&values, &u).0;
        let mut e = ListEvaluation {
            u,
            values,
            scenarios,
            pieces,
            mass,
            limits: Vec::new(),
        };
        if let Some(l) = &self.case.limits {
            let motions = self.motions(&e, l.amplitude_m)?;
            e.limits = motions
                .iter()
                .flat_map(|m| {
                    let stroke = l.max_stroke_m.map(|max| 1.0 - m.stroke_m / max);
                    let force = l.max_force_n.zip(m.force_n).map(|(max, f)| 1.0 - f / max);
                    stroke.into_iter().chain(force)
                })
                .collect();
        }
        Ok(e)
    }

    /// Every device's motion in the objective's cable modes in every scenario of `e`, with
    /// the cable's antinode at `amplitude_m` (the design amplitude), from the mode shapes of
    /// [`device_motions`]. The dashpot force of a TMD is C·ω·(its stroke), in nondimensional
    /// form |πS|·2πξ_c·stroke·T/L (ξ_c the network's dashpot; C·ω0² = 2π²ξ_c·T/L).
    pub fn motions(&self, e: &ListEvaluation, amplitude_m: f64) -> Result<Vec<ListMotion>, String> {
        let physical = self.case.cable.physical();
        let mut out = Vec::new();
        for (s, sc) in e.scenarios.iter().enumerate() {
            let t_over_l =
                physical.map(|p| p.tension_n * self.scenarios[s].cable.factor / p.length_m);
            for n in self.case.objective.cable_modes() {
                let Some(root) = sc.spectrum.cable(n).and_then(|m| m.s) else {
                    return Err(format!(
                        "scenario {s}: cable mode {n} was not found by the solver"
                    ));
                };
                for m in device_motions(&sc.system, root) {
                    let network = &sc
                        .system
                        .device(m.index)
                        .expect("a motion names a device of the system")
                        .network;
                    let ratio = match dashpot_of(network) {
                        Some(xi) => root.abs() * PI * 2.0 * PI * xi * m.stroke,
                        None => m.force,
                    };
                    out.push(ListMotion {
                        scenario: s,
                        mode: n,
                        device: m.index,
                        stroke_m: m.stroke * amplitude_m,
                        force_n: t_over_l.map(|t| ratio * amplitude_m * t),
                    });
                }
            }
        }
        Ok(out)
    }

    /// The sweep's ranking key, higher is better: the worst term (max-min, weighted), or for
    /// min-mass feasible designs by least mass before infeasible ones by least violation; a
    /// design beyond its limits (or min-mass's requirement) ranks below [`MISSED`].
    pub fn rank(&self, e: &ListEvaluation) -> f64 {
        let over = e.limit_violation();
        match self.case.objective.kind {
            ObjectiveKind::MinMass => {
                let violation = e.violation() + over;
                if violation == 0.0 {
                    -e.mass
                } else {
                    MISSED - violation
                }
            }
            // Within the stroke and force limits first, then by the worst term; beyond
            // them, by how far.
            _ if over > 0.0 => MISSED - over,
            _ => e.worst(),
        }
    }

    /// The objective a ranking key of [`Self::rank`] stands for: none for a design that
    /// misses its limits (or min-mass's requirement).
    pub fn objective_of_rank(&self, rank: f64) -> Option<f64> {
        (rank > MISSED).then_some(match self.case.objective.kind {
            ObjectiveKind::MinMass => -rank,
            _ => rank,
        })
    }

    /// The grid values per axis: the case's resolution, or about [`TARGET_POINTS`] in all.
    pub fn resolution(&self) -> usize {
        let d = self.axes.len().max(1) as f64;
        self.case
            .resolution
            .unwrap_or_else(|| (TARGET_POINTS.powf(1.0 / d).floor() as usize).clamp(3, 41))
    }

    /// The unit coordinate of grid index `i` along an axis ([`Self::resolution`] values).
    pub fn grid_unit(&self, i: usize) -> f64 {
        let r = self.resolution();
        if r == 1 {
            0.5
        } else {
            i as f64 / (r - 1) as f64
        }
    }

    /// Refuses a grid whose points × scenarios exceed [`MAX_EVALUATIONS`].
    fn check_size(&self) -> Result<(), ListRunError> {
        let (points, scenarios) = (self.points(), self.scenarios.len());
        if points.saturating_mul(scenarios as u64) > MAX_EVALUATIONS {
            return Err(ListRunError::TooLarge { points, scenarios });
        }
        Ok(())
    }
}

/// The sweep's screen of a system's modes up to cable mode `modes` (every mode unverified):
/// a device beside a dashpot ([`System::closed_form`]) by the one-device sweep's point solver on
/// the pair's closed form, seeded from `bare` (the bare cable's modes 1..=N + 1, Im S);
/// anything else, or a pair point the point solver cannot complete, by [`screen_modes`].
pub fn screen(system: &System, bare: &[f64], modes: usize) -> Spectrum {
    system
        .closed_form()
        .filter(|(c, _)| c.dashpot.is_some() && modes <= MAX_MODES && bare.len() > modes)
        .and_then(|(closed, device)| point_spectrum(&closed, device, bare, modes))
        .unwrap_or_else(|| screen_modes(system, modes))
}

/// The point solver's modes of a pair as an unverified spectrum, `None` where it failed.
fn point_spectrum(
    system: &Closed<f64>,
    device: usize,
    bare: &[f64],
    modes: usize,
) -> Option<Spectrum> {
    let roots = solve_point(system, bare, modes, None, &point_options());
    let point = label_point(system, &roots, modes);
    if point.status != STATUS_OK {
        return None;
    }
    // A root from its ζ and |S| (ζ = 1: over-damped, real).
    let root = |k: usize| {
        let (zeta, freq) = (point.zeta[k], point.freq[k]);
        Complex::new(-zeta * freq, freq * (1.0 - zeta * zeta).max(0.0).sqrt())
    };
    let mode = |label, number, s: Complex<f64>, device| Mode {
        label,
        number,
        s: Some(s),
        amplitude_ratio: Modal::amplitude_ratio(system, s, None),
        status: ModeStatus::Unverified,
        device,
    };
    let mut out = Vec::with_capacity(modes + 1);
    if point.freq[0].is_finite() {
        out.push(mode(Label::Damper, 0, root(0), Some(device)));
    }
    for n in 1..=modes {
        out.push(mode(Label::Cable, n, root(n), None));
    }
    if out.iter().any(|m| !m.s.is_some_and(|s| s.is_finite())) {
        return None;
    }
    let re_lo = out
        .iter()
        .filter_map(|m| m.s)
        .map(|s| s.re)
        .fold(0.0, f64::min);
    Some(Spectrum {
        modes: out,
        verified: false,
        bands: Vec::new(),
        re_lo,
        zero_multiplicity: system.zero_multiplicity(),
    })
}

/// The sweep stage of a several-device run.
#[derive(Clone, Debug)]
pub struct ListSweep {
    /// The backend that swept: `cpu`, or `gpu` for a device beside a dashpot
    /// ([`pair_jobs`]).
    pub backend: &'static str,
    /// Grid points.
    pub points: u64,
    /// Points that could not be evaluated (overlapping devices, instability, a mode not
    /// found).
    pub failed: u64,
    /// The best points' unit coordinates, best first, and their ranking keys.
    pub best: Vec<(Vec<f64>, f64)>,
    /// Seconds.
    pub seconds: f64,
}

/// One refined candidate.
#[derive(Clone, Debug)]
pub struct ListCandidate {
    /// Where it started (unit coordinates).
    pub start: Vec<f64>,
    /// The final design.
    pub evaluation: Option<ListEvaluation>,
    /// Trust-region iterations.
    pub iterations: usize,
    /// How it ended.
    pub outcome: Outcome,
}

/// The result of a several-device run.
#[derive(Clone, Debug)]
pub struct ListResult {
    /// The sweep.
    pub sweep: ListSweep,
    /// The refined candidates.
    pub candidates: Vec<ListCandidate>,
    /// Seconds of the refinement.
    pub refine_seconds: f64,
    /// The candidate the design is (none where the sweep's best grid point stood better).
    pub chosen: Option<usize>,
    /// The design, evaluated with the verified solver and the stability scan.
    pub evaluation: ListEvaluation,
    /// The objective (see [`ListEvaluation::objective`]).
    pub objective: f64,
    /// Whether every scenario's spectrum is verified.
    pub verified: bool,
    /// Smallest ζ − ζ_req over the listed modes and scenarios, if a requirement is given.
    pub margin: Option<f64>,
    /// Whether the requirement holds (true without one).
    pub requirement_met: bool,
    /// Whether every device keeps within the stroke and force limits (true without any).
    pub limits_met: bool,
}

/// Why a several-device run stopped.
#[derive(Debug, thiserror::Error)]
pub enum ListRunError {
    /// The grid is too large.
    #[error(
        "{points} grid points × {scenarios} scenario(s) exceed {MAX_EVALUATIONS} mode solves: lower sweep.resolution"
    )]
    TooLarge {
        /// Points.
        points: u64,
        /// Scenarios.
        scenarios: usize,
    },
    /// No grid point could be evaluated.
    #[error("no design in the ranges could be evaluated (first problem: {0})")]
    NothingEvaluated(String),
}

/// Sweeps the grid of the free parameters.
pub fn sweep(
    problem: &ListProblem,
    observer: &(dyn SweepObserver + Sync),
) -> Result<ListSweep, ListRunError> {
    let start = Instant::now();
    let d = problem.axes.len();
    let r = problem.resolution();
    let points = problem.points();
    problem.check_size()?;
    let done = AtomicU64::new(0);
    let results: Vec<Result<(Vec<f64>, f64), String>> = (0..points)
        .into_par_iter()
        .map(|flat| {
            let mut rest = flat as usize;
            let u: Vec<f64> = (0..d)
                .map(|_| {
                    let i = rest % r;
                    rest /= r;
                    problem.grid_unit(i)
                })
                .collect();
            let out = problem.evaluate(&u, false).map(|e| (u, problem.rank(&e)));
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if n.is_multiple_of(64) || n == points {
                observer.progress(n, points);
            }
            out
        })
        .collect();
    let mut first_error = None;
    let mut failed = 0;
    let mut ok = Vec::new();
    for r in results {
        match r {
            Ok(p) if p.1.is_finite() => ok.push(p),
            Ok(_) => failed += 1,
            Err(e) => {
                failed += 1;
                first_error.get_or_insert(e);
            }
        }
    }
    if ok.is_empty() {
        return Err(ListRunError::NothingEvaluated(
            first_error.unwrap_or_else(|| "every objective was infinite".into()),
        ));
    }
    Ok(best_of(problem, ok, "cpu", points, failed, start))
}

/// A sweep's outcome from its evaluated points (unit coordinates, rank): the case's number of
/// candidates, best first.
fn best_of(
    problem: &ListProblem,
    mut ok: Vec<(Vec<f64>, f64)>,
    backend: &'static str,
    points: u64,
    failed: u64,
    start: Instant,
) -> ListSweep {
    ok.sort_by(|a, b| b.1.total_cmp(&a.1));
    // The best grid points start the refinement, neighbours included: one device's
    // diverse starts ([`select::diverse`]) lose 2.5 % of cases/inerter-anchorage.toml's
    // optimum (ζ1 = 2.504 % against 2.567 %): the trust region collapses at the max-min kink
    // where cable mode 1 and the inerter's own mode coalesce, and a neighbour of the best
    // point refines closer to it than the best point does.
    ok.truncate(problem.case.candidates.max(1));
    let best = ok;
    ListSweep {
        backend,
        points,
        failed,
        best,
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// The objective's pieces and the stroke and force limits at u with their gradients by
/// one-sided differences (backward where the forward point leaves the cube or cannot be
/// evaluated).
fn terms(problem: &ListProblem, e: &ListEvaluation) -> (Terms, Constraints) {
    let n = e.u.len();
    let mut grads = vec![vec![0.0; n]; e.pieces.len()];
    let mut limit_grads = vec![vec![0.0; n]; e.limits.len()];
    for j in 0..n {
        let shifted = |h: f64| {
            let mut u = e.u.clone();
            u[j] += h;
            ((0.0..=1.0).contains(&u[j]))
                .then(|| problem.evaluate(&u, false).ok())
                .flatten()
        };
        let (h, other) = match shifted(FD_STEP) {
            Some(o) => (FD_STEP, Some(o)),
            None => (-FD_STEP, shifted(-FD_STEP)),
        };
        if let Some(o) = other {
            for (k, g) in grads.iter_mut().enumerate() {
                g[j] = (o.pieces[k] - e.pieces[k]) / h;
            }
            if o.limits.len() == e.limits.len() {
                for (k, g) in limit_grads.iter_mut().enumerate() {
                    g[j] = (o.limits[k] - e.limits[k]) / h;
                }
            }
        }
    }
    (
        Terms {
            values: e.pieces.clone(),
            grads,
        },
        Constraints {
            values: e.limits.clone(),
            grads: limit_grads,
        },
    )
}

impl Problem for ListProblem<'_> {
    type Eval = ListEvaluation;

    fn u<'e>(&self, e: &'e ListEvaluation) -> &'e [f64] {
        &e.u
    }

    fn start(&self, u0: &[f64]) -> Result<ListEvaluation, String> {
        self.evaluate(u0, false)
    }

    fn next(&self, _: &ListEvaluation, u: &[f64]) -> Result<ListEvaluation, String> {
        self.evaluate(u, false)
    }

    /// Finite differences: the list's function has no analytic gradient.
    fn linearise(&self, e: &ListEvaluation) -> (Terms, Constraints) {
        terms(self, e)
    }

    fn worst(&self, e: &ListEvaluation) -> f64 {
        e.worst()
    }

    fn mass(&self, e: &ListEvaluation) -> (f64, Vec<f64>) {
        ListProblem::mass(self, &e.values, &e.u)
    }

    fn mass_range(&self) -> f64 {
        self.axes
            .iter()
            .filter(|a| self.is_mass(a))
            .map(|a| a.scale.hi - a.scale.lo)
            .sum::<f64>()
            .max(1e-6)
    }

    /// The worst piece, or for min-mass −(Σμ + ρ·the margins' ℓ1 violation), less ρ_c times
    /// the stroke and force limits' ℓ1 violation.
    fn merit(&self, e: &ListEvaluation, rho: f64, rho_c: f64) -> f64 {
        let over = rho_c * e.limit_violation();
        match self.case.objective.kind {
            ObjectiveKind::MinMass => -(e.mass + rho * e.violation()) - over,
            _ => e.worst() - over,
        }
    }

    fn file(&self) -> &crate::case::CheckedFile {
        self.case
    }

    /// The worst stroke or force limit's excess, the worst term and the TMDs' mass.
    fn standing(&self, e: &ListEvaluation) -> select::Standing {
        select::Standing {
            excess: e
                .limits
                .iter()
                .map(|g| -g)
                .fold(f64::NEG_INFINITY, f64::max),
            worst: e.worst(),
            mass: e.mass,
        }
    }

    /// Re-evaluated with the stability scan.
    fn verify(&self, e: &ListEvaluation) -> Result<ListEvaluation, String> {
        self.evaluate(&e.u, true)
    }
}

/// Runs a several-device case: sweep, refine the best points, verify the best design.
pub fn run_list(
    case: &ListCase,
    gpu: Option<&mut dyn crate::sweep::SweepBackend>,
    observer: &dyn super::RunObserver,
) -> Result<ListResult, ListRunError> {
    let problem = ListProblem::new(case);
    observer.stage("sweep", problem.points());
    struct Forward<'a>(&'a dyn super::RunObserver);
    impl SweepObserver for Forward<'_> {
        fn progress(&self, done: u64, total: u64) {
            self.0.progress(done, total);
        }
    }
    // The observer is Sync (RefineObserver: Sync), so it may be called from the workers.
    let sweep_result = match gpu {
        Some(backend) => {
            problem.check_size()?;
            let jobs = pair_jobs(&problem).map_err(ListRunError::NothingEvaluated)?;
            sweep_pairs(&problem, &jobs, backend)?
        }
        None => sweep(&problem, &Forward(observer))?,
    };
    // The best refined candidate as one device's run chooses it, each re-evaluated with the
    // stability scan (a candidate that fails it gives way to the next), never worse than
    // the sweep's best grid point, verified the same way.
    let (grid_best, grid_error) = match problem.evaluate(&sweep_result.best[0].0, true) {
        Ok(b) => (Some(b), None),
        Err(e) => (None, Some(e)),
    };
    let starts: Vec<Vec<f64>> = sweep_result.best.iter().map(|(u, _)| u.clone()).collect();
    let stage = refine_and_choose(&problem, &starts, grid_best, observer);
    let candidates: Vec<ListCandidate> = stage
        .refined
        .into_iter()
        .zip(starts)
        .map(|(refined, start)| ListCandidate {
            start,
            evaluation: refined.evaluation,
            iterations: refined.iterations,
            outcome: refined.outcome,
        })
        .collect();
    let choice = stage.choice.map_err(|first| {
        ListRunError::NothingEvaluated(first.or(grid_error).unwrap_or_default())
    })?;
    let refine_seconds = stage.seconds;
    Ok(ListResult {
        sweep: sweep_result,
        candidates,
        refine_seconds,
        chosen: choice.candidate,
        ..ListResult::of_design(case, choice.design)
    })
}

impl ListResult {
    /// A design evaluated on its own, with the verified solver ([`ListProblem::evaluate`]
    /// with `verify`), against the case's requirement and limits: no sweep (0 points) and
    /// no refinement. `run` adds its stages to it; `spec` and `simulate` read a result's or
    /// a fixed case's design back through it.
    pub fn of_design(case: &ListCase, evaluation: ListEvaluation) -> Self {
        let margin = case.requirement.map(|q| evaluation.margin(q.zeta));
        ListResult {
            objective: evaluation.objective(case.objective.kind),
            requirement_met: margin.is_none_or(|m| m >= 0.0),
            limits_met: evaluation.limits.iter().all(|&g| g >= -LIMIT_TOL),
            margin,
            verified: evaluation.verified(),
            evaluation,
            sweep: ListSweep {
                backend: "none",
                points: 0,
                failed: 0,
                best: Vec::new(),
                seconds: 0.0,
            },
            candidates: Vec::new(),
            refine_seconds: 0.0,
            chosen: None,
        }
    }
}

//! `run`: sweep the case's design space in every tension scenario, pick diverse candidates,
//! refine each with the trust-region method, and verify the best with the root finder.

use super::evaluate::{Evaluation, evaluate_labelled};
use super::motion;
use super::objective::{requirement_met, value};
use super::problem::{Coordinates, Design, DeviceDesign, Scenario, scenarios};
use super::select;
use super::stage::refine_and_choose;
use super::trust_region::{OneDevice, Outcome, RefineObserver};
use crate::case::{Case, VarName, VarSpec};
pub use crate::model::limits::MAX_SWEEP_EVALUATIONS;
use crate::model::limits::MAX_SWEEP_POINTS;
use crate::model::{ClosedKind, Complex};
use crate::model::{Objective, ObjectiveKind};
use crate::roots::{Spectrum, solve_modes};
use crate::sweep::grid::{SLOT_DAMPING, SLOT_FREQ_RATIO, SLOT_MASS_RATIO, SLOT_POSITION};
use crate::sweep::{
    AxisSpec, BackendInfo, FieldPoint, Grid, Sampling, SweepBackend, SweepError, SweepJob,
    SweepObserver, SweepRunError, run_sweep,
};
use rayon::prelude::*;
use std::time::Instant;

/// Observes a whole run.
pub trait RunObserver: SweepObserver + RefineObserver {
    /// A stage starts: "sweep" (units: points × scenarios) or "refine" (units: iterations).
    fn stage(&self, _name: &str, _total: u64) {}
}

impl SweepObserver for super::trust_region::Quiet {}
impl RunObserver for super::trust_region::Quiet {}

/// Grid size the automatic resolution aims at (points × scenarios).
pub const TARGET_EVALUATIONS: f64 = 250_000.0;

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The sweep backend failed.
    #[error("sweep: {0}")]
    Sweep(#[from] SweepError),
    /// The design grid is too large.
    #[error(
        "sweep.resolution: the grid has {0} evaluations (points × tension scenarios), more than {MAX_SWEEP_EVALUATIONS}; lower sweep.resolution, or list fewer tension factors"
    )]
    GridTooLarge(u64),
    /// The cables of a bridge together make a sweep larger than one sweep may be.
    #[error(
        "the {cables} cables share one sweep of {points} points per scenario, more than {MAX_SWEEP_POINTS}; split the bridge into several cases or lower sweep.resolution"
    )]
    SharedSweepTooLarge {
        /// Cables.
        cables: usize,
        /// Points per scenario.
        points: u64,
    },
    /// No candidate could be evaluated.
    #[error("no design could be evaluated: {0}")]
    NoDesign(String),
}

/// A design of the sweep grid with its robust objective.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPoint {
    /// The design.
    pub design: Design,
    /// The robust objective on the grid (backend precision): the worst term, or for min-mass
    /// the worst margin ζ − ζ_req.
    pub score: f64,
}

/// What the sweep stage did.
#[derive(Clone, Debug)]
pub struct SweepStage {
    /// Backend.
    pub info: BackendInfo,
    /// Design points of the grid.
    pub points: u64,
    /// Points × scenarios evaluated.
    pub evaluations: u64,
    /// Failed evaluations.
    pub failed: u64,
    /// Values per free variable.
    pub resolution: usize,
    /// Wall time of the stage, s (of the whole shared sweep for a bridge).
    pub seconds: f64,
    /// Cables evaluated in the same sweep (1 for a single cable).
    pub shared_by: usize,
    /// The best grid point, re-evaluated with the verified solver.
    pub best: Option<Evaluation>,
    /// Its objective value (as reported).
    pub best_objective: Option<f64>,
}

/// One refined candidate.
#[derive(Clone, Debug)]
pub struct CandidateResult {
    /// The grid point it started from.
    pub start: GridPoint,
    /// The final design, if evaluated.
    pub evaluation: Option<Evaluation>,
    /// Its objective value.
    pub objective: Option<f64>,
    /// Trust-region iterations.
    pub iterations: usize,
    /// How it ended.
    pub outcome: Outcome,
}

/// What the refinement stage did.
#[derive(Clone, Debug)]
pub struct RefineStage {
    /// Wall time, s.
    pub seconds: f64,
    /// Every candidate, in sweep rank order.
    pub candidates: Vec<CandidateResult>,
    /// Index of the chosen candidate (None: the sweep's best point was kept).
    pub chosen: Option<usize>,
}

/// The outcome of `run`.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// The scenarios.
    pub scenarios: Vec<Scenario>,
    /// The final design, verified in every scenario (listed modes).
    pub evaluation: Evaluation,
    /// The objective value (max-min, weighted: worst term; min-mass: μ).
    pub objective: f64,
    /// All modes of the final design in every scenario.
    pub spectra: Vec<Spectrum>,
    /// Whether every listed mode meets the requirement in every scenario.
    pub requirement_met: bool,
    /// Smallest ζ − ζ_req over listed modes and scenarios, with a requirement.
    pub margin: Option<f64>,
    /// The damper's stroke and force in every scenario and limited mode at the design
    /// amplitude (empty without `max_stroke_m` or `max_force_n`).
    pub motion: Vec<motion::Motion>,
    /// Whether the design keeps within its stroke and force limits (true without any).
    pub limits_met: bool,
    /// The sweep stage.
    pub sweep: SweepStage,
    /// The refinement stage.
    pub refine: RefineStage,
}

fn axis_of(spec: VarSpec, resolution: usize, log: bool) -> AxisSpec {
    match spec {
        VarSpec::Fixed(v) => AxisSpec::Single(v),
        VarSpec::Free { lo, hi } if log => AxisSpec::Log {
            from: lo,
            to: hi,
            count: resolution,
        },
        VarSpec::Free { lo, hi } => AxisSpec::Linear {
            from: lo,
            to: hi,
            count: resolution,
        },
    }
}

fn scaled(axis: AxisSpec, k: f64) -> AxisSpec {
    match axis {
        AxisSpec::Single(v) => AxisSpec::Single(v * k),
        AxisSpec::Linear { from, to, count } => AxisSpec::Linear {
            from: from * k,
            to: to * k,
            count,
        },
        AxisSpec::Log { from, to, count } => AxisSpec::Log {
            from: from * k,
            to: to * k,
            count,
        },
    }
}

/// Grid values per free variable.
fn resolution(case: &Case, scenarios: usize) -> usize {
    let free = case.free().count().max(1);
    case.file.resolution.unwrap_or_else(|| {
        let r = (TARGET_EVALUATIONS / scenarios as f64)
            .powf(1.0 / free as f64)
            .floor() as usize;
        r.clamp(8, 101)
    })
}

/// The sweep grid of one scenario (slot order λ², r1, μ, ν, η or λ², r1, –, –, ξ_v).
fn grid_for(case: &Case, coords: &Coordinates, sc: &Scenario, res: usize) -> Grid {
    let log_of = |name: VarName| coords.coords.iter().any(|c| c.var == name && c.log);
    let axis = |name: VarName| {
        case.var(name).map_or(AxisSpec::Single(0.0), |v| {
            axis_of(v.spec, res, log_of(name))
        })
    };
    let axes = match case.device {
        ClosedKind::Tmd => [
            AxisSpec::Single(sc.lambda2),
            axis(VarName::Position),
            axis(VarName::MassRatio),
            scaled(axis(VarName::FreqRatio), sc.nu_scale),
            axis(VarName::DampingRatio),
        ],
        ClosedKind::Viscous => [
            AxisSpec::Single(sc.lambda2),
            axis(VarName::Position),
            AxisSpec::Single(0.0),
            AxisSpec::Single(0.0),
            scaled(axis(VarName::ViscousCoef), sc.nu_scale),
        ],
    };
    Grid::new(case.device, axes)
        .with_bending(vec![sc.bending])
        .with_intrinsic(vec![sc.intrinsic])
}

struct GridValues {
    /// Per scenario, per point: the scenario term (NaN: failed).
    terms: Vec<Vec<f64>>,
    /// Per scenario, per point: how far the worst stroke or force limit is exceeded,
    /// relative (≤ 0: met; NaN: failed); empty without limits.
    excess: Vec<Vec<f32>>,
    grid: Grid,
    failed: u64,
    info: BackendInfo,
}

/// What a case needs before its sweep.
struct SweepPlan<'a> {
    case: &'a Case,
    sc: Vec<Scenario>,
    coords: Coordinates,
    res: usize,
}

impl<'a> SweepPlan<'a> {
    fn new(case: &'a Case) -> Self {
        let sc = scenarios(case);
        let coords = Coordinates::new(case, sc.len());
        let res = resolution(case, sc.len());
        Self {
            case,
            sc,
            coords,
            res,
        }
    }

    fn grid(&self, s: usize) -> Grid {
        grid_for(self.case, &self.coords, &self.sc[s], self.res)
    }
}

/// Whether the cases can share one sweep per scenario: the same grids apart from λ², the same
/// modes, objective modes and tension scenarios.
fn shareable(plans: &[SweepPlan]) -> bool {
    let first = &plans[0];
    plans.iter().all(|p| {
        p.case.device == first.case.device
            && p.case.file.modes == first.case.file.modes
            && p.case.file.objective.modes == first.case.file.objective.modes
            && p.sc.len() == first.sc.len()
            && (0..p.sc.len()).all(|s| {
                let (a, b) = (p.grid(s), first.grid(s));
                (1..crate::sweep::AXES).all(|k| a.values(k) == b.values(k))
            })
    })
}

/// One sweep per scenario over every case at once (a single case is the simplest use), the
/// cases' λ² on the slowest axis (one dispatch sequence on the GPU for a whole bridge); split
/// back into each case's values.
fn sweep_shared(
    plans: &[SweepPlan],
    backend: &mut dyn SweepBackend,
    observer: &dyn RunObserver,
) -> Result<Vec<GridValues>, RunError> {
    let cases = plans.len() as u64;
    let points = plans[0].grid(0).points();
    for p in plans {
        let evaluations = points.saturating_mul(p.sc.len() as u64);
        if evaluations > MAX_SWEEP_EVALUATIONS {
            return Err(RunError::GridTooLarge(evaluations));
        }
    }
    let shared_points = cases.saturating_mul(points);
    if shared_points > MAX_SWEEP_POINTS {
        return Err(RunError::SharedSweepTooLarge {
            cables: plans.len(),
            points: shared_points,
        });
    }
    let scenarios = plans[0].sc.len();
    observer.stage("sweep", cases * points * scenarios as u64);
    let listed = plans[0].case.file.objective.modes.clone();
    let mut terms: Vec<Vec<Vec<f64>>> = vec![Vec::with_capacity(scenarios); plans.len()];
    let mut excess: Vec<Vec<Vec<f32>>> = vec![Vec::with_capacity(scenarios); plans.len()];
    let mut failed = vec![0u64; plans.len()];
    let mut info = None;
    struct Offset<'a> {
        base: u64,
        inner: &'a dyn RunObserver,
    }
    impl SweepObserver for Offset<'_> {
        fn progress(&self, done: u64, _total: u64) {
            self.inner.progress(self.base + done, 0);
        }
    }
    for s in 0..scenarios {
        let lambda2: Vec<f64> = plans.iter().map(|p| p.sc[s].lambda2).collect();
        let bending = plans.iter().map(|p| p.sc[s].bending).collect();
        let intrinsic = plans.iter().map(|p| p.sc[s].intrinsic).collect();
        let grid = plans[0]
            .grid(s)
            .with_slot_values(crate::sweep::grid::SLOT_LAMBDA2, lambda2)
            .with_bending(bending)
            .with_intrinsic(intrinsic);
        let job = SweepJob::new(
            grid,
            Sampling::Grid,
            cases * points,
            plans[0].case.file.modes,
            Objective::max_min(listed.clone()),
            1,
        );
        let mut values = vec![vec![f64::NAN; points as usize]; plans.len()];
        let mut over: Vec<Vec<f32>> = plans
            .iter()
            .map(|p| {
                if p.case.file.limits.is_some() {
                    vec![f32::NAN; points as usize]
                } else {
                    Vec::new()
                }
            })
            .collect();
        let grids: Vec<Grid> = plans.iter().map(|p| p.grid(s)).collect();
        let mut sink = |start: u64, rows: &[FieldPoint]| {
            let limited: Vec<(usize, f32)> = rows
                .par_iter()
                .enumerate()
                .filter_map(|(i, row)| {
                    let global = start + i as u64;
                    let (c, local) = ((global / points) as usize, global % points);
                    let p = &plans[c];
                    (row.status == 0 && p.case.file.limits.is_some())
                        .then(|| (i, grid_excess(p, &grids[c], s, local, row) as f32))
                })
                .collect();
            for (i, e) in limited {
                let global = start + i as u64;
                over[(global / points) as usize][(global % points) as usize] = e;
            }
            let mut z = vec![None; listed.len()];
            for (i, row) in rows.iter().enumerate() {
                let global = start + i as u64;
                let (c, local) = ((global / points) as usize, (global % points) as usize);
                if row.status != 0 {
                    failed[c] += 1;
                    continue;
                }
                // Ranked in f32 whatever the backend, so that both rank alike.
                for (k, &m) in listed.iter().enumerate() {
                    z[k] = Some(row.zeta[m] as f32 as f64);
                }
                values[c][local] = plans[c].case.file.objective.term(&z);
            }
            Ok(())
        };
        let progress = Offset {
            base: s as u64 * cases * points,
            inner: observer,
        };
        let report = run_sweep(&job, backend, Some(&mut sink), &progress).map_err(|e| match e {
            SweepRunError::Backend(b) => RunError::Sweep(b),
            SweepRunError::Field(io) => RunError::NoDesign(io.to_string()),
        })?;
        info = Some(report.info);
        for (t, v) in terms.iter_mut().zip(values) {
            t.push(v);
        }
        for (e, v) in excess.iter_mut().zip(over) {
            e.push(v);
        }
    }
    let info = info.expect("at least one scenario");
    Ok(plans
        .iter()
        .zip(terms)
        .zip(excess)
        .zip(failed)
        .map(|(((p, terms), excess), failed)| GridValues {
            terms,
            excess,
            grid: p.grid(0),
            failed,
            info: info.clone(),
        })
        .collect())
}

/// A grid point's rank entry.
struct Ranked {
    /// Index of the point (the first η of its run with adaptive damping).
    index: u64,
    /// The robust score: the worst scenario's term.
    score: f64,
    /// Per scenario, the η index chosen (adaptive damping), else zeros.
    etas: Vec<usize>,
    /// How far the worst stroke or force limit is exceeded, relative (≤ 0 or −∞: met).
    excess: f64,
}

/// Ranks grid points by the robust objective, best first: designs within the stroke and
/// force limits first (those beyond them by how far), then by the objective. With adaptive
/// damping each scenario takes its best η among those within the limits (the least
/// exceeding one if none is).
fn rank(case: &Case, values: &GridValues) -> Vec<Ranked> {
    let grid = &values.grid;
    let counts = grid.counts();
    let adaptive = case.file.adaptive_damping;
    let eta_count = if adaptive { counts[SLOT_DAMPING] } else { 1 };
    let n = grid.points() / eta_count as u64;
    let over = |s: usize, p: u64| {
        values.excess.get(s).map_or(f64::NEG_INFINITY, |e| {
            e.get(p as usize).map_or(f64::NEG_INFINITY, |&x| x as f64)
        })
    };
    // (within the limits, −excess, term): the larger the better.
    let key = |term: f64, excess: f64| (excess <= 0.0, -excess.max(0.0), term);
    let mut ranked: Vec<Ranked> = (0..n)
        .into_par_iter()
        .map(|i| {
            let base = i * eta_count as u64;
            let mut worst = f64::INFINITY;
            let mut most = f64::NEG_INFINITY;
            let mut etas = Vec::with_capacity(values.terms.len());
            for (s, t) in values.terms.iter().enumerate() {
                let best = (0..eta_count)
                    .map(|e| (e, t[(base + e as u64) as usize], over(s, base + e as u64)))
                    .filter(|(_, v, x)| !v.is_nan() && !x.is_nan())
                    .max_by(|a, b| {
                        key(a.1, a.2)
                            .partial_cmp(&key(b.1, b.2))
                            .expect("no NaN left")
                            .then(b.0.cmp(&a.0))
                    });
                let (e, term, x) = best.unwrap_or((0, f64::NEG_INFINITY, f64::NEG_INFINITY));
                worst = worst.min(term);
                most = most.max(x);
                etas.push(e);
            }
            Ranked {
                index: base,
                score: worst,
                etas,
                excess: most,
            }
        })
        .collect();
    let mass = |i: u64| grid.point(i)[SLOT_MASS_RATIO];
    let within = |r: &Ranked| r.excess <= 0.0;
    let limits_first = |a: &Ranked, b: &Ranked| {
        within(b)
            .cmp(&within(a))
            .then_with(|| a.excess.max(0.0).total_cmp(&b.excess.max(0.0)))
    };
    match case.file.objective.kind {
        ObjectiveKind::MinMass => ranked.sort_by(|a, b| {
            let (fa, fb) = (a.score >= 0.0, b.score >= 0.0);
            limits_first(a, b)
                .then(fb.cmp(&fa))
                .then_with(|| {
                    if fa {
                        mass(a.index).total_cmp(&mass(b.index))
                    } else {
                        std::cmp::Ordering::Equal
                    }
                })
                .then(b.score.total_cmp(&a.score))
                .then(a.index.cmp(&b.index))
        }),
        _ => ranked.sort_by(|a, b| {
            limits_first(a, b)
                .then(b.score.total_cmp(&a.score))
                .then(a.index.cmp(&b.index))
        }),
    }
    ranked
}

/// How far the design at grid point `local` of case `p`'s sweep (`grid`) in scenario `s` exceeds
/// its worst stroke or force limit, from the point's roots (the screen's antinode search).
fn grid_excess(p: &SweepPlan, grid: &Grid, s: usize, local: u64, row: &FieldPoint) -> f64 {
    let case = p.case;
    let limits = case
        .file
        .limits
        .as_ref()
        .expect("only limited cases are screened");
    let v = grid.point(local);
    let sc = &p.sc[s];
    let design = design_of(case, &v, vec![v[SLOT_DAMPING]], sc.nu_scale);
    let sys = design.system(sc, s);
    motion::limited_modes(case)
        .iter()
        .map(|&(_, mode)| {
            let (zeta, freq) = (row.zeta[mode], row.freq[mode]);
            let root = Complex::new(-zeta * freq, freq * (1.0 - zeta * zeta).max(0.0).sqrt());
            let at = motion::ModeAt {
                design: &design,
                scenario: sc,
                index: s,
                system: &sys,
                mode,
                root,
            };
            motion::screened_excess(case, limits, &at)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The design at a grid point (with the chosen η per scenario when adaptive).
fn design_at(
    case: &Case,
    values: &GridValues,
    index: u64,
    etas: &[usize],
    nominal_nu_scale: f64,
) -> Design {
    let v = values.grid.point(index);
    let eta_values = values.grid.values(SLOT_DAMPING);
    let damping = if case.file.adaptive_damping {
        etas.iter().map(|&e| eta_values[e]).collect()
    } else {
        vec![v[SLOT_DAMPING]]
    };
    design_of(case, &v, damping, nominal_nu_scale)
}

/// The design of grid values `v` (η per scenario, or one) on a grid whose ν axis is scaled
/// by `nu_scale`.
fn design_of(
    case: &Case,
    v: &[f64; crate::sweep::AXES],
    damping: Vec<f64>,
    nu_scale: f64,
) -> Design {
    let device = match case.device {
        ClosedKind::Tmd => DeviceDesign::Tmd {
            mass_ratio: v[SLOT_MASS_RATIO],
            // The grid holds ν of its scenario; the design carries the nominal one.
            freq_ratio: v[SLOT_FREQ_RATIO] / nu_scale,
            damping_ratio: damping,
        },
        ClosedKind::Viscous => DeviceDesign::Viscous {
            // ξ_v = C/(2mLω0) moves with ω0 like ν does.
            viscous_coef: v[SLOT_DAMPING] / nu_scale,
        },
    };
    Design {
        position: v[SLOT_POSITION],
        device,
    }
}

/// The evaluations (grid points × scenarios) the sweep stage of these cases will run.
pub fn sweep_evaluations(cases: &[&Case]) -> u64 {
    cases
        .iter()
        .map(|c| {
            let p = SweepPlan::new(c);
            p.grid(0).points().saturating_mul(p.sc.len() as u64)
        })
        .fold(0u64, u64::saturating_add)
}

/// Runs a case: sweep, refine, verify.
pub fn run_case(
    case: &Case,
    backend: &mut dyn SweepBackend,
    observer: &dyn RunObserver,
) -> Result<CaseResult, RunError> {
    let p = [SweepPlan::new(case)];
    let started = Instant::now();
    let values = sweep_shared(&p, backend, observer)?;
    let seconds = started.elapsed().as_secs_f64();
    let values = values
        .into_iter()
        .next()
        .expect("one case, one set of values");
    finish(&p[0], values, seconds, 1, observer)
}

/// Runs several cases (the cables of a bridge) with one sweep per tension scenario for all
/// of them when their grids agree apart from λ² (otherwise one sweep per case), then refines
/// each. Results in input order; the bool says whether the sweep was shared.
pub fn run_cases(
    cases: &[&Case],
    backend: &mut dyn SweepBackend,
    observer: &dyn RunObserver,
) -> Result<(Vec<CaseResult>, bool), RunError> {
    let plans: Vec<SweepPlan> = cases.iter().map(|c| SweepPlan::new(c)).collect();
    if plans.is_empty() {
        return Ok((Vec::new(), false));
    }
    if shareable(&plans) {
        let started = Instant::now();
        let values = sweep_shared(&plans, backend, observer)?;
        let seconds = started.elapsed().as_secs_f64();
        let results = plans
            .iter()
            .zip(values)
            .map(|(p, v)| finish(p, v, seconds, plans.len(), observer))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok((results, true));
    }
    let results = cases
        .iter()
        .map(|c| run_case(c, backend, observer))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((results, false))
}

/// Everything after the sweep: rank, pick candidates, refine, verify.
fn finish(
    p: &SweepPlan,
    values: GridValues,
    sweep_seconds: f64,
    shared_by: usize,
    observer: &dyn RunObserver,
) -> Result<CaseResult, RunError> {
    let (case, sc, coords, res) = (p.case, &p.sc, &p.coords, p.res);
    let ranked = rank(case, &values);
    // The sweep grids hold each scenario's ν; recover the nominal ν from scenario 0's.
    let nu_scale0 = sc[0].nu_scale;
    let picks = select::diverse(
        ranked.len(),
        case.file.candidates,
        |r| values.grid.digits(ranked[r].index),
        |r| ranked[r].score,
    );
    let mut starts: Vec<GridPoint> = picks
        .iter()
        .map(|&r| GridPoint {
            design: design_at(case, &values, ranked[r].index, &ranked[r].etas, nu_scale0),
            score: ranked[r].score,
        })
        .collect();
    let best_sweep = starts
        .first()
        .and_then(|p| evaluate_labelled(case, sc, coords, &coords.unit(&p.design)).ok());
    if starts.is_empty() {
        // No grid point gave a score: the fast point solver failed everywhere (an over-damped
        // root too close to S = 0 for it, say, as with η = 1000). The verified solver may
        // still solve the design: the refinement starts from the centre of the design box.
        starts.push(GridPoint {
            design: coords.design(&vec![0.5; coords.len()]),
            score: f64::NAN,
        });
    }
    let sweep = SweepStage {
        info: values.info.clone(),
        points: values.grid.points(),
        evaluations: values.grid.points() * sc.len() as u64,
        failed: values.failed,
        resolution: res,
        seconds: sweep_seconds,
        shared_by,
        best_objective: best_sweep.as_ref().map(|e| value(case, e)),
        best: best_sweep,
    };

    let units: Vec<Vec<f64>> = starts.iter().map(|s| coords.unit(&s.design)).collect();
    let problem = OneDevice {
        case,
        scenarios: sc,
        coords,
    };
    let stage = refine_and_choose(&problem, &units, sweep.best.clone(), observer);
    let candidates: Vec<CandidateResult> = stage
        .refined
        .into_iter()
        .zip(&starts)
        .map(|(refined, start)| CandidateResult {
            start: start.clone(),
            objective: refined.evaluation.as_ref().map(|e| value(case, e)),
            evaluation: refined.evaluation,
            iterations: refined.iterations,
            outcome: refined.outcome,
        })
        .collect();
    let choice = stage.choice.map_err(|_| {
        let why = candidates
            .first()
            .map_or("no candidate".to_string(), |c| format!("{:?}", c.outcome));
        RunError::NoDesign(why)
    })?;
    let (evaluation, chosen) = (choice.design, choice.candidate);
    let refine_stage = RefineStage {
        seconds: stage.seconds,
        candidates,
        chosen,
    };
    let spectra: Vec<Spectrum> = sc
        .iter()
        .enumerate()
        .map(|(i, s)| solve_modes(&evaluation.design.system(s, i), case.file.modes))
        .collect();
    let margin = case.file.requirement.map(|r| {
        evaluation
            .scenarios
            .iter()
            .flat_map(|s| s.zeta.iter().map(move |z| z - r.zeta))
            .fold(f64::INFINITY, f64::min)
    });
    Ok(CaseResult {
        limits_met: motion::excess(case, sc, &evaluation) <= motion::ACTIVE_TOL,
        motion: motion::motions(case, sc, &evaluation),
        objective: value(case, &evaluation),
        requirement_met: requirement_met(case, &evaluation),
        scenarios: sc.clone(),
        evaluation,
        spectra,
        margin,
        sweep,
        refine: refine_stage,
    })
}

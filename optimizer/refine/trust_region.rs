//! The trust-region method of the refinement, one candidate at a time: a sequential linear
//! programming (SLP) scheme whose subproblems clarabel solves as small QPs. At the current
//! design every objective piece is linearised; the subproblem is the epigraph form for
//! max-min and weighted objectives, or the ℓ1-penalised linearised constraints for min-mass,
//! within the variable bounds and a box trust region, plus a tiny quadratic term on the step
//! that makes it strictly convex. The step is accepted, and the region grown or shrunk, by the
//! ratio of actual to predicted improvement ([`TrustRegionSettings`]).

use super::evaluate::{Evaluation, evaluate_followed, evaluate_labelled};
use super::motion::{self, Constraints};
use super::objective::{Terms, terms, worst};
use super::problem::{Coordinates, Scenario};
use super::select::Standing;
use crate::case::{Case, VarName};
use crate::model::ObjectiveKind;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use rayon::prelude::*;

/// The constants of the trust-region iteration (the case file sets the iteration cap, the
/// tolerance and the initial radius: [`crate::case::SolverSettings`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrustRegionSettings {
    /// A step is accepted when the actual improvement is at least this share of the
    /// predicted one.
    pub accept_ratio: f64,
    /// Below this ratio the region shrinks …
    pub shrink_below: f64,
    /// … by this factor.
    pub shrink_factor: f64,
    /// Above this ratio, with the step at least [`Self::full_step`] of the radius, the region
    /// grows …
    pub grow_above: f64,
    /// … by this factor …
    pub grow_factor: f64,
    /// (see [`Self::grow_above`]).
    pub full_step: f64,
    /// Below this radius (in unit-cube coordinates) the region has collapsed.
    pub min_radius: f64,
    /// The radius grows no further than this.
    pub max_radius: f64,
    /// Min-mass penalty ρ = this × (μ range) / ζ_req: a unit violation of ζ costs more than
    /// the whole mass range.
    pub penalty_scale: f64,
    /// The quadratic term ½ε‖δ‖² that makes each subproblem strictly convex in the step.
    pub step_regularisation: f64,
}

impl TrustRegionSettings {
    /// The radius after a step `delta` whose actual-to-predicted ratio was `ratio`: grown
    /// after a good full step, shrunk after a poor one.
    pub fn next_radius(&self, radius: f64, ratio: f64, delta: &[f64]) -> f64 {
        let step_len = delta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if ratio > self.grow_above && step_len >= self.full_step * radius {
            (self.grow_factor * radius).min(self.max_radius)
        } else if ratio < self.shrink_below {
            radius * self.shrink_factor
        } else {
            radius
        }
    }

    /// Judges a step: `next`, the design after it (an error where it could not be
    /// evaluated), replaces `current` when its merit gain is at least
    /// [`Self::accept_ratio`] of the `predicted` one. The gain's ratio to the prediction
    /// (−1 for a failed evaluation).
    pub fn judge<E, X>(
        &self,
        current: &mut E,
        next: Result<E, X>,
        merit: impl Fn(&E) -> f64,
        predicted: f64,
    ) -> f64 {
        let Ok(next) = next else {
            return -1.0;
        };
        let ratio = (merit(&next) - merit(current)) / predicted;
        if ratio >= self.accept_ratio {
            *current = next;
        }
        ratio
    }

    /// The settings `run` uses.
    pub const DEFAULT: TrustRegionSettings = TrustRegionSettings {
        accept_ratio: 0.1,
        shrink_below: 0.25,
        shrink_factor: 0.25,
        grow_above: 0.75,
        grow_factor: 2.0,
        full_step: 0.9,
        min_radius: 1e-6,
        max_radius: 0.5,
        penalty_scale: 10.0,
        step_regularisation: 1e-8,
    };
}

/// How a candidate's refinement ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", tag = "status", content = "detail")]
pub enum Outcome {
    /// The predicted improvement fell below the tolerance.
    Converged,
    /// The trust region shrank below its minimum: no improving step at that resolution.
    TrustRegionCollapsed,
    /// The iteration cap was reached.
    MaxIterations,
    /// Clarabel reported a status other than solved (the candidate keeps its best design).
    SubproblemFailed(String),
    /// The start design could not be evaluated.
    EvaluationFailed(String),
    /// (The refinement stage as a whole.) No candidate improved on the sweep's best grid
    /// point, which is kept as the design.
    KeptSweepPoint,
}

/// Observes the refinement.
pub trait RefineObserver: Sync {
    /// One trust-region iteration of candidate `candidate` finished.
    fn iteration(&self, _candidate: usize, _iteration: usize) {}
}

/// Ignores the refinement.
pub struct Quiet;
impl RefineObserver for Quiet {}

/// The result of refining one candidate.
#[derive(Clone, Debug)]
pub struct Refined<E = Evaluation> {
    /// The final design (for one device, evaluated with the verified solver: labelled
    /// modes).
    pub evaluation: Option<E>,
    /// Trust-region iterations.
    pub iterations: usize,
    /// How it ended.
    pub outcome: Outcome,
}

/// What the one trust-region loop ([`refine_candidate`]) asks of a problem: its designs at
/// unit coordinates, their objective pieces and limits linearised (analytic gradients where
/// the problem has them, finite differences otherwise), the merit and the mass.
pub trait Problem {
    /// One evaluated design.
    type Eval;
    /// Its unit-cube coordinates.
    fn u<'e>(&self, e: &'e Self::Eval) -> &'e [f64];
    /// The design at `u0`, where the loop starts.
    fn start(&self, u0: &[f64]) -> Result<Self::Eval, String>;
    /// The design at `u`, a step from `from` (whose roots it may follow).
    fn next(&self, from: &Self::Eval, u: &[f64]) -> Result<Self::Eval, String>;
    /// The objective's pieces and the stroke and force limits, each with its gradient.
    fn linearise(&self, e: &Self::Eval) -> (Terms, Constraints);
    /// The worst objective piece.
    fn worst(&self, e: &Self::Eval) -> f64;
    /// Min-mass: the (total) mass ratio and its gradient.
    fn mass(&self, e: &Self::Eval) -> (f64, Vec<f64>);
    /// The free masses' range, the scale of min-mass's penalty.
    fn mass_range(&self) -> f64;
    /// The merit, higher is better, with the penalties ρ (min-mass's margins) and ρ_c (the
    /// limits).
    fn merit(&self, e: &Self::Eval, rho: f64, rho_c: f64) -> f64;
    /// The checked case file: its objective, requirement and refinement settings.
    fn file(&self) -> &crate::case::CheckedFile;
    /// The objective's kind.
    fn objective_kind(&self) -> ObjectiveKind {
        self.file().objective.kind
    }
    /// The required ζ, if any (min-mass's penalty scale).
    fn required_zeta(&self) -> Option<f64> {
        self.file().requirement.map(|r| r.zeta)
    }
    /// The case's refinement settings.
    fn solver(&self) -> crate::case::SolverSettings {
        self.file().solver
    }
    /// The design the loop reports (default: its last accepted one).
    fn finish(&self, e: Self::Eval) -> Self::Eval {
        e
    }
    /// Where a design stands against the case ([`super::select::better`] ranks by it).
    fn standing(&self, e: &Self::Eval) -> Standing;
    /// The design checked as the run reports it (a refused one gives way to the next
    /// candidate, [`super::select::choose`]).
    fn verify(&self, e: &Self::Eval) -> Result<Self::Eval, String>;
}

/// Refines one candidate of any [`Problem`] from unit-cube coordinates `u0`: the one loop.
pub fn refine_candidate<P: Problem>(
    p: &P,
    u0: &[f64],
    candidate: usize,
    observer: &dyn RefineObserver,
) -> Refined<P::Eval> {
    let mut eval = match p.start(u0) {
        Ok(e) => e,
        Err(e) => {
            return Refined {
                evaluation: None,
                iterations: 0,
                outcome: Outcome::EvaluationFailed(e),
            };
        }
    };
    let kind = p.objective_kind();
    let tr = TrustRegionSettings::DEFAULT;
    let mass_range = p.mass_range();
    let rho = tr.penalty_scale * mass_range / p.required_zeta().unwrap_or(1.0);
    // A limit exceeded by its own size costs ten times the objective's scale: the start's
    // worst term (at least 0.01 in ζ) for max-min and weighted, the mass range for min-mass.
    let rho_c = tr.penalty_scale
        * match kind {
            ObjectiveKind::MinMass => mass_range,
            _ => p.worst(&eval).max(0.01),
        };
    let settings = p.solver();
    let mut radius = settings.trust_radius;
    let mut outcome = Outcome::MaxIterations;
    let mut iterations = 0;
    for it in 0..settings.max_iterations {
        iterations = it + 1;
        observer.iteration(candidate, iterations);
        let (t, limits) = p.linearise(&eval);
        let u = p.u(&eval);
        let lb: Vec<f64> = u.iter().map(|&x| (-radius).max(-x)).collect();
        let ub: Vec<f64> = u.iter().map(|&x| radius.min(1.0 - x)).collect();
        let step = match kind {
            ObjectiveKind::MinMass => {
                let (mass, slope) = p.mass(&eval);
                min_mass_step(&t, &limits, &slope, mass, rho, rho_c, &lb, &ub)
            }
            _ => max_min_step(&t, &limits, rho_c, &lb, &ub),
        };
        let step = match step {
            Ok(s) => s,
            Err(status) => {
                outcome = Outcome::SubproblemFailed(status);
                break;
            }
        };
        if step.predicted <= settings.tolerance {
            outcome = Outcome::Converged;
            break;
        }
        let u_new: Vec<f64> = u
            .iter()
            .zip(&step.delta)
            .map(|(x, dx)| (x + dx).clamp(0.0, 1.0))
            .collect();
        let next = p.next(&eval, &u_new);
        let ratio = tr.judge(&mut eval, next, |e| p.merit(e, rho, rho_c), step.predicted);
        radius = tr.next_radius(radius, ratio, &step.delta);
        if radius < tr.min_radius {
            outcome = Outcome::TrustRegionCollapsed;
            break;
        }
    }
    Refined {
        evaluation: Some(p.finish(eval)),
        iterations,
        outcome,
    }
}

fn csc(rows: &[Vec<f64>], n: usize) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        for (i, r) in rows.iter().enumerate() {
            if r[j] != 0.0 {
                rowval.push(i);
                nzval.push(r[j]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), n, colptr, rowval, nzval)
}

/// Solves min ½ε‖δ‖² + qᵀz subject to rows·z ≤ b (z = (δ, extra variables)).
fn solve_lp(
    n_delta: usize,
    n: usize,
    q: &[f64],
    rows: &[Vec<f64>],
    b: &[f64],
) -> Result<Vec<f64>, String> {
    // A small quadratic term on δ makes the subproblem strictly convex in the step.
    let eps = TrustRegionSettings::DEFAULT.step_regularisation;
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        if j < n_delta {
            rowval.push(j);
            nzval.push(eps);
        }
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    let a = csc(rows, n);
    let cones = [NonnegativeConeT(rows.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .build()
        .map_err(|e| format!("{e:?}"))?;
    let mut solver =
        DefaultSolver::new(&p, q, &a, b, &cones, settings).map_err(|e| format!("{e:?}"))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(solver.solution.x.clone()),
        other => Err(format!("{other:?}")),
    }
}

/// The step subproblem and its predicted merit improvement.
pub(super) struct Step {
    /// The step in unit coordinates.
    pub delta: Vec<f64>,
    /// The merit improvement the linear model predicts.
    pub predicted: f64,
}

/// Max-min (and weighted, whose terms are per scenario): maximise t − ρ_c Σ v_c with
/// t ≤ g_i + ∇g_i·δ and the stroke and force limits ℓ1-penalised, h_c + ∇h_c·δ + v_c ≥ 0,
/// v ≥ 0 (always feasible, even from a start that exceeds a limit).
pub(super) fn max_min_step(
    t: &Terms,
    limits: &Constraints,
    rho_c: f64,
    lb: &[f64],
    ub: &[f64],
) -> Result<Step, String> {
    let d = lb.len();
    let m = limits.values.len();
    let n = d + 1 + m;
    let mut rows = Vec::new();
    let mut b = Vec::new();
    for (g, grad) in t.values.iter().zip(&t.grads) {
        let mut r: Vec<f64> = grad.iter().map(|x| -x).collect();
        r.push(1.0);
        r.resize(n, 0.0);
        rows.push(r);
        b.push(*g);
    }
    penalised_rows(&mut rows, &mut b, limits, d + 1, n);
    box_rows(&mut rows, &mut b, lb, ub, n);
    let mut q = vec![0.0; n];
    q[d] = -1.0;
    q[d + 1..].fill(rho_c);
    let z = solve_lp(d, n, &q, &rows, &b)?;
    let model = z[d] - rho_c * z[d + 1..].iter().sum::<f64>();
    Ok(Step {
        predicted: model - (worst(t) - rho_c * limits.violation()),
        delta: z[..d].to_vec(),
    })
}

/// Rows h_c + ∇h_c·δ + v_c ≥ 0 and v_c ≥ 0 for each constraint c, its slack v_c the
/// variable `first + c`.
fn penalised_rows(
    rows: &mut Vec<Vec<f64>>,
    b: &mut Vec<f64>,
    limits: &Constraints,
    first: usize,
    n: usize,
) {
    for (c, (h, grad)) in limits.values.iter().zip(&limits.grads).enumerate() {
        let mut r: Vec<f64> = grad.iter().map(|x| -x).collect();
        r.resize(n, 0.0);
        r[first + c] = -1.0;
        rows.push(r);
        b.push(*h);
        let mut nonneg = vec![0.0; n];
        nonneg[first + c] = -1.0;
        rows.push(nonneg);
        b.push(0.0);
    }
}

/// The trust region and the unit cube as rows δ_j ≤ ub_j, −δ_j ≤ −lb_j.
fn box_rows(rows: &mut Vec<Vec<f64>>, b: &mut Vec<f64>, lb: &[f64], ub: &[f64], n: usize) {
    for j in 0..lb.len() {
        let mut r = vec![0.0; n];
        r[j] = 1.0;
        rows.push(r.clone());
        b.push(ub[j]);
        r[j] = -1.0;
        rows.push(r);
        b.push(-lb[j]);
    }
}

/// The ℓ1 merit of min-mass: μ + ρ Σ max(0, −g_i).
fn mass_merit(mu: f64, t: &Terms, rho: f64) -> f64 {
    mu + rho * t.values.iter().map(|g| (-g).max(0.0)).sum::<f64>()
}

/// Min-mass: minimise μ + ρ Σ v_i + ρ_c Σ v_c with g_i + ∇g_i·δ + v_i ≥ 0 (the margins) and
/// h_c + ∇h_c·δ + v_c ≥ 0 (the stroke and force limits), v ≥ 0.
#[allow(clippy::too_many_arguments)]
pub(super) fn min_mass_step(
    t: &Terms,
    limits: &Constraints,
    mu_slope: &[f64],
    mu: f64,
    rho: f64,
    rho_c: f64,
    lb: &[f64],
    ub: &[f64],
) -> Result<Step, String> {
    let d = lb.len();
    let m = t.values.len();
    let mc = limits.values.len();
    let n = d + m + mc;
    let mut rows = Vec::new();
    let mut b = Vec::new();
    let margins = Constraints {
        values: t.values.clone(),
        grads: t.grads.clone(),
    };
    penalised_rows(&mut rows, &mut b, &margins, d, n);
    penalised_rows(&mut rows, &mut b, limits, d + m, n);
    box_rows(&mut rows, &mut b, lb, ub, n);
    let mut q = mu_slope.to_vec();
    q.extend(std::iter::repeat_n(rho, m));
    q.extend(std::iter::repeat_n(rho_c, mc));
    let z = solve_lp(d, n, &q, &rows, &b)?;
    let model = mu
        + (0..d).map(|j| mu_slope[j] * z[j]).sum::<f64>()
        + rho * z[d..d + m].iter().sum::<f64>()
        + rho_c * z[d + m..].iter().sum::<f64>();
    Ok(Step {
        predicted: mass_merit(mu, t, rho) + rho_c * limits.violation() - model,
        delta: z[..d].to_vec(),
    })
}

/// One device's problem: the case, its tension scenarios and its coordinates; analytic
/// gradients ([`terms`], [`motion::constraints`]).
pub struct OneDevice<'a> {
    /// The case.
    pub case: &'a Case,
    /// Its tension scenarios.
    pub scenarios: &'a [Scenario],
    /// Its free coordinates.
    pub coords: &'a Coordinates,
}

impl Problem for OneDevice<'_> {
    type Eval = Evaluation;

    fn u<'e>(&self, e: &'e Evaluation) -> &'e [f64] {
        &e.u
    }

    fn start(&self, u0: &[f64]) -> Result<Evaluation, String> {
        evaluate_labelled(self.case, self.scenarios, self.coords, u0).map_err(|e| e.to_string())
    }

    fn next(&self, from: &Evaluation, u: &[f64]) -> Result<Evaluation, String> {
        evaluate_followed(self.case, self.scenarios, self.coords, from, u)
            .map_err(|e| e.to_string())
    }

    fn linearise(&self, e: &Evaluation) -> (Terms, Constraints) {
        let limits = motion::constraints(self.case, self.scenarios, self.coords, e);
        (terms(self.case, e), limits)
    }

    fn worst(&self, e: &Evaluation) -> f64 {
        worst(&terms(self.case, e))
    }

    fn mass(&self, e: &Evaluation) -> (f64, Vec<f64>) {
        // μ's coordinate is linear (never log-scaled): its slope is the same everywhere.
        let slope = self
            .coords
            .coords
            .iter()
            .zip(&e.u)
            .map(|(c, &x)| {
                if c.var == VarName::MassRatio {
                    c.slope(x)
                } else {
                    0.0
                }
            })
            .collect();
        let mu = e.design.mass_ratio().expect("min-mass designs a TMD");
        (mu, slope)
    }

    fn mass_range(&self) -> f64 {
        self.coords
            .coords
            .iter()
            .find(|c| c.var == VarName::MassRatio)
            .map_or(1.0, |c| c.hi - c.lo)
    }

    /// The merit to maximise (max-min, weighted) or minimise (min-mass), as "higher is
    /// better", the stroke and force limits' ℓ1 violation weighted by ρ_c.
    fn merit(&self, e: &Evaluation, rho: f64, rho_c: f64) -> f64 {
        let t = terms(self.case, e);
        let over = rho_c * motion::violation(self.case, self.scenarios, e);
        match self.case.file.objective.kind {
            ObjectiveKind::MinMass => {
                -mass_merit(
                    e.design.mass_ratio().expect("min-mass designs a TMD"),
                    &t,
                    rho,
                ) - over
            }
            _ => worst(&t) - over,
        }
    }

    fn file(&self) -> &crate::case::CheckedFile {
        &self.case.file
    }

    /// The final design with the verified solver and the amplitude-ratio labels.
    fn finish(&self, e: Evaluation) -> Evaluation {
        evaluate_labelled(self.case, self.scenarios, self.coords, &e.u).unwrap_or(e)
    }

    fn standing(&self, e: &Evaluation) -> Standing {
        Standing {
            excess: motion::excess(self.case, self.scenarios, e),
            worst: worst(&terms(self.case, e)),
            mass: e.design.mass_ratio().unwrap_or(f64::NAN),
        }
    }

    /// The refinement's designs are the verified solver's already ([`Self::finish`]).
    fn verify(&self, e: &Evaluation) -> Result<Evaluation, String> {
        Ok(e.clone())
    }
}

/// Refines every start of any [`Problem`] in parallel, candidate `i` from the unit-cube
/// coordinates `starts[i]`: the refinement stage of every run, one device or a list.
pub fn refine_starts<P>(
    p: &P,
    starts: &[Vec<f64>],
    observer: &dyn RefineObserver,
) -> Vec<Refined<P::Eval>>
where
    P: Problem + Sync,
    P::Eval: Send,
{
    starts
        .par_iter()
        .enumerate()
        .map(|(i, u0)| refine_candidate(p, u0, i, observer))
        .collect()
}

/// Refines one candidate of a one-device case from unit-cube coordinates `u0`.
pub fn refine(
    case: &Case,
    scenarios: &[Scenario],
    coords: &Coordinates,
    u0: &[f64],
    candidate: usize,
    observer: &dyn RefineObserver,
) -> Refined {
    let problem = OneDevice {
        case,
        scenarios,
        coords,
    };
    refine_candidate(&problem, u0, candidate, observer)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clarabel_statuses_become_errors_not_panics() {
        // δ ≤ −1 and −δ ≤ −1 (δ ≥ 1): infeasible.
        let rows = vec![vec![1.0], vec![-1.0]];
        let err = solve_lp(1, 1, &[1.0], &rows, &[-1.0, -1.0]).unwrap_err();
        assert!(err.contains("Infeasible"), "{err}");
        // NaN data is refused (construction or solve), again as an error.
        assert!(solve_lp(1, 1, &[f64::NAN], &[vec![1.0]], &[1.0]).is_err());
    }

    #[test]
    fn the_max_min_subproblem_maximises_the_worst_linear_term() {
        // g1 = 0.1 + δ, g2 = 0.3 − δ, |δ| ≤ 0.5: the best worst term is 0.2 at δ = 0.1.
        let t = Terms {
            values: vec![0.1, 0.3],
            grads: vec![vec![1.0], vec![-1.0]],
        };
        let step = max_min_step(&t, &Constraints::default(), 1.0, &[-0.5], &[0.5]).unwrap();
        assert!((step.delta[0] - 0.1).abs() < 1e-6, "{:?}", step.delta);
        assert!((step.predicted - 0.1).abs() < 1e-6);
    }

    #[test]
    fn the_min_mass_subproblem_is_always_feasible() {
        // One constraint g = −0.5 + δ ≥ 0 that the trust region (|δ| ≤ 0.1) cannot satisfy:
        // the ℓ1 slack absorbs the rest and the step goes as far as it can.
        let t = Terms {
            values: vec![-0.5],
            grads: vec![vec![1.0]],
        };
        let none = Constraints::default();
        let step = min_mass_step(&t, &none, &[0.0], 0.02, 10.0, 1.0, &[-0.1], &[0.1]).unwrap();
        assert!((step.delta[0] - 0.1).abs() < 1e-6, "{:?}", step.delta);
        assert!(step.predicted > 0.0);
    }

    #[test]
    fn a_penalised_limit_holds_the_max_min_step_back() {
        // g = 0.1 + δ wants δ = 0.5; the limit h = 0.2 − δ ≥ 0 stops it at 0.2 when a unit of
        // violation costs more than a unit of g (ρ_c = 2), and not when it costs less.
        let t = Terms {
            values: vec![0.1],
            grads: vec![vec![1.0]],
        };
        let limit = Constraints {
            values: vec![0.2],
            grads: vec![vec![-1.0]],
        };
        let held = max_min_step(&t, &limit, 2.0, &[-0.5], &[0.5]).unwrap();
        assert!((held.delta[0] - 0.2).abs() < 1e-6, "{:?}", held.delta);
        assert!((held.predicted - 0.2).abs() < 1e-6);
        let cheap = max_min_step(&t, &limit, 0.5, &[-0.5], &[0.5]).unwrap();
        assert!((cheap.delta[0] - 0.5).abs() < 1e-6, "{:?}", cheap.delta);
        // From a start beyond the limit (h = −0.3) the step goes back inside it.
        let beyond = Constraints {
            values: vec![-0.3],
            grads: vec![vec![-1.0]],
        };
        let back = max_min_step(&t, &beyond, 2.0, &[-0.5], &[0.5]).unwrap();
        assert!((back.delta[0] + 0.3).abs() < 1e-6, "{:?}", back.delta);
    }
}

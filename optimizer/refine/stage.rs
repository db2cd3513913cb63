//! What every run does after its sweep, one device or a device list: the starts refined in
//! parallel by the one trust-region loop ([`refine_starts`]), then the design it reports
//! ([`select::choose`]). The sweep before it (the closed forms' kernels for one device, the
//! list's grid) and the documents after it are each kind of case's own.

use super::pipeline::RunObserver;
use super::select::{self, Choice};
use super::trust_region::{Problem, Refined, refine_starts};
use std::time::Instant;

/// The refinement stage's outcome.
pub struct Refinement<E> {
    /// Each start's refinement, in the starts' order.
    pub refined: Vec<Refined<E>>,
    /// The design the run reports and where it came from; where there is none, the first
    /// verification's refusal, if any.
    pub choice: Result<Choice<E>, Option<String>>,
    /// Wall time of the refinement (the choice not included).
    pub seconds: f64,
}

/// Refines every start (unit coordinates) of `problem` and chooses the run's design: the best
/// refined candidate its verification accepts, never worse than the sweep's best grid point
/// `grid_best` (verified by the caller).
pub fn refine_and_choose<P>(
    problem: &P,
    starts: &[Vec<f64>],
    grid_best: Option<P::Eval>,
    observer: &dyn RunObserver,
) -> Refinement<P::Eval>
where
    P: Problem + Sync,
    P::Eval: Send,
{
    observer.stage(
        "refine",
        (starts.len() * problem.solver().max_iterations) as u64,
    );
    let started = Instant::now();
    let refined = refine_starts(problem, starts, observer);
    let seconds = started.elapsed().as_secs_f64();
    let file = problem.file();
    let candidates: Vec<Option<&P::Eval>> = refined.iter().map(|r| r.evaluation.as_ref()).collect();
    let choice = select::choose(
        (file.objective.kind, file.limits.is_some()),
        &candidates,
        grid_best,
        |e| problem.standing(e),
        |e| problem.verify(e),
    );
    Refinement {
        refined,
        choice,
        seconds,
    }
}

//! The refinement stage: a case as an optimisation problem ([`problem`]), ζ and its analytic
//! gradients ([`evaluate`]), the objective ([`objective`]), stroke and force limits
//! ([`motion`]), the clarabel-based trust-region
//! method ([`trust_region`]), the whole `run` pipeline from the sweep to the verified optimum
//! ([`pipeline`]), what every run does after its sweep ([`stage`]), how every run chooses
//! among designs ([`select`]), and a finer local-grid check of an optimum ([`verify`]).

pub mod evaluate;
pub mod list;
pub mod motion;
pub mod objective;
pub mod pipeline;
pub mod problem;
pub mod select;
pub mod stage;
pub mod trust_region;
pub mod verify;

pub use evaluate::{
    EvalError, Evaluation, evaluate_followed, evaluate_labelled, listed_root, zeta_change, zeta_of,
};
pub use pipeline::{
    CandidateResult, CaseResult, GridPoint, RefineStage, RunError, RunObserver, SweepStage,
    run_case, run_cases, sweep_evaluations,
};
pub use problem::{
    Coord, Coordinates, Design, DeviceDesign, PhysicalDesign, Scenario, intrinsic_at_nominal,
    nominal_scenario, scenarios,
};
pub use trust_region::{Outcome, Quiet, RefineObserver, Refined, TrustRegionSettings, refine};
pub use verify::{LocalCheck, local_check};

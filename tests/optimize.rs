//! The optimiser on the shipped cases: the refined optimum is verified, at least as good as
//! the best sweep point, and no design of a 10× finer local grid beats it by more than 1e-4.

use cabledamp::case::{Case, load};
use cabledamp::model::ObjectiveKind;
use cabledamp::refine::{CaseResult, RunObserver, local_check, run_case};
use cabledamp::sweep::{CpuBackend, Precision, SweepObserver};

struct Silent;
impl SweepObserver for Silent {}
impl cabledamp::refine::RefineObserver for Silent {}
impl RunObserver for Silent {}

pub fn run(name: &str) -> (Case, CaseResult) {
    let case = load(std::path::Path::new(&format!(
        "{}/cases/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    )))
    .unwrap();
    let result = run_case(&case, &mut CpuBackend::new(Precision::F64), &Silent).unwrap();
    (case, result)
}

fn check(name: &str) {
    let (case, result) = run(name);
    assert!(
        result.spectra.iter().all(|s| s.verified),
        "{name}: unverified final spectrum"
    );
    let sweep_best = result.sweep.best_objective.unwrap();
    let local = local_check(&case, &result, 10);
    eprintln!(
        "{name}: sweep {sweep_best:.6} refined {:.6} local best {:.6} ({} evaluations)",
        result.objective, local.best, local.evaluations
    );
    match case.file.objective.kind {
        ObjectiveKind::MinMass => {
            assert!(
                result.requirement_met,
                "{name}: the lightest design must meet the requirement"
            );
            assert!(
                result.objective <= sweep_best + 1e-12,
                "{name}: {} heavier than the sweep's {sweep_best}",
                result.objective
            );
            assert!(
                local.best >= result.objective - 1e-4,
                "{name}: a lighter feasible design {} exists",
                local.best
            );
        }
        _ => {
            assert!(
                result.objective >= sweep_best - 1e-12,
                "{name}: {} below the sweep's {sweep_best}",
                result.objective
            );
            assert!(
                local.best <= result.objective + 1e-4,
                "{name}: a local design reaches {}",
                local.best
            );
        }
    }
}

#[test]
fn example_mid_span() {
    check("example-mid-span");
}

#[test]
fn example_quarter_span() {
    check("example-quarter-span");
}

#[test]
fn example_modes_1_3() {
    check("example-modes-1-3");
}

#[test]
fn lab_cable() {
    check("lab-cable");
}

#[test]
fn long_sagging_cable() {
    check("long-sagging-cable");
}

#[test]
fn viscous_2pct() {
    check("viscous-2pct");
}

#[test]
fn min_mass_robust() {
    check("min-mass-robust");
}

//! A check of an optimum: the objective over a local grid ten times finer than the sweep's,
//! one sweep step either side of the optimum in every free coordinate (with adaptive
//! damping, each scenario's η is searched on its own, as it is chosen per scenario).

use super::pipeline::CaseResult;
use super::problem::{Coordinates, Design};
use crate::case::Case;
use crate::model::ObjectiveKind;
use crate::model::bare_modes;
use crate::sweep::point::{STATUS_OK, label_point, point_options, solve_point};
use rayon::prelude::*;

/// The best neighbour found.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalCheck {
    /// The best objective on the local grid (max-min, weighted: higher is better; min-mass:
    /// the smallest feasible μ, ∞ if none).
    pub best: f64,
    /// Designs evaluated (shared-coordinate points × scenarios × η values).
    pub evaluations: usize,
}

/// One scenario's term of a design by the fast point solver (NaN where it fails).
fn scenario_term(case: &Case, result: &CaseResult, design: &Design, s: usize, bare: &[f64]) -> f64 {
    let sys = design.system(&result.scenarios[s], s);
    let roots = solve_point(&sys, bare, case.file.modes, None, &point_options());
    let modes = label_point(&sys, &roots, case.file.modes);
    if modes.status != STATUS_OK {
        return f64::NAN;
    }
    case.file.objective.term_by_mode(|m| Some(modes.zeta[m]))
}

/// Evaluates the local grid around `result`'s design, `refinement` times finer than the sweep
/// (21 values per coordinate for 10×).
pub fn local_check(case: &Case, result: &CaseResult, refinement: usize) -> LocalCheck {
    let scenarios = &result.scenarios;
    let coords = Coordinates::new(case, scenarios.len());
    let u0 = coords.unit(&result.evaluation.design);
    let step = 1.0 / (result.sweep.resolution.max(2) - 1) as f64 / refinement as f64;
    let offsets: Vec<f64> = (-(refinement as i64)..=refinement as i64)
        .map(|k| k as f64 * step)
        .collect();
    let bare: Vec<Vec<f64>> = scenarios
        .iter()
        .map(|s| {
            bare_modes(&s.model(), case.file.modes + 1)
                .iter()
                .map(|m| m.freq)
                .collect()
        })
        .collect();
    // Shared coordinates vary jointly; adaptive η coordinates per scenario.
    let shared: Vec<usize> = (0..coords.len())
        .filter(|&j| coords.coords[j].scenario.is_none())
        .collect();
    let per_scenario: Vec<Option<usize>> = (0..scenarios.len())
        .map(|s| (0..coords.len()).find(|&j| coords.coords[j].scenario == Some(s)))
        .collect();
    let n_shared = offsets.len().pow(shared.len() as u32);
    let results: Vec<(f64, usize)> = (0..n_shared)
        .into_par_iter()
        .map(|mut index| {
            let mut u = u0.clone();
            for &j in &shared {
                u[j] = (u0[j] + offsets[index % offsets.len()]).clamp(0.0, 1.0);
                index /= offsets.len();
            }
            let mut worst = f64::INFINITY;
            let mut evaluations = 0;
            for s in 0..scenarios.len() {
                let best = match per_scenario[s] {
                    None => {
                        evaluations += 1;
                        scenario_term(case, result, &coords.design(&u), s, &bare[s])
                    }
                    Some(j) => offsets
                        .iter()
                        .map(|&o| {
                            let mut v = u.clone();
                            v[j] = (u0[j] + o).clamp(0.0, 1.0);
                            evaluations += 1;
                            scenario_term(case, result, &coords.design(&v), s, &bare[s])
                        })
                        .filter(|x| !x.is_nan())
                        .fold(f64::NEG_INFINITY, f64::max),
                };
                worst = worst.min(if best.is_nan() {
                    f64::NEG_INFINITY
                } else {
                    best
                });
            }
            let objective = match case.file.objective.kind {
                ObjectiveKind::MinMass => {
                    if worst >= 0.0 {
                        coords
                            .design(&u)
                            .mass_ratio()
                            .expect("min-mass designs a TMD")
                    } else {
                        f64::INFINITY
                    }
                }
                _ => worst,
            };
            (objective, evaluations)
        })
        .collect();
    let evaluations = results.iter().map(|r| r.1).sum();
    let best = match case.file.objective.kind {
        ObjectiveKind::MinMass => results.iter().map(|r| r.0).fold(f64::INFINITY, f64::min),
        _ => results
            .iter()
            .map(|r| r.0)
            .fold(f64::NEG_INFINITY, f64::max),
    };
    LocalCheck { best, evaluations }
}

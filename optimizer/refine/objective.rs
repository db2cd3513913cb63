//! The objective of a case from the listed modes' ζ in every scenario: the terms the
//! trust-region subproblem linearises, and the value reported.

use super::evaluate::Evaluation;
use crate::case::{Case, ObjectiveKind};

/// Linearisable pieces of the objective at one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Terms {
    /// Max-min: each w_k·ζ_{s,k}; weighted: each scenario's Σ w_k ζ_{s,k}; min-mass: each
    /// ζ_{s,k} − ζ_req (constraints ≥ 0).
    pub values: Vec<f64>,
    /// ∂/∂u of each term.
    pub grads: Vec<Vec<f64>>,
}

/// The terms of an evaluation.
pub fn terms(case: &Case, eval: &Evaluation) -> Terms {
    let w = &case.objective.weights;
    let n = eval.u.len();
    let mut values = Vec::new();
    let mut grads = Vec::new();
    match case.objective.kind {
        ObjectiveKind::MaxMinDamping => {
            for sc in &eval.scenarios {
                for (k, (&z, g)) in sc.zeta.iter().zip(&sc.grad).enumerate() {
                    values.push(w[k] * z);
                    grads.push(g.iter().map(|x| w[k] * x).collect());
                }
            }
        }
        ObjectiveKind::WeightedDamping => {
            for sc in &eval.scenarios {
                let mut v = 0.0;
                let mut g = vec![0.0; n];
                for (k, (&z, gk)) in sc.zeta.iter().zip(&sc.grad).enumerate() {
                    v += w[k] * z;
                    for (a, b) in g.iter_mut().zip(gk) {
                        *a += w[k] * b;
                    }
                }
                values.push(v);
                grads.push(g);
            }
        }
        ObjectiveKind::MinMass => {
            let req = case.requirement.map_or(0.0, |r| r.zeta);
            for sc in &eval.scenarios {
                for (&z, g) in sc.zeta.iter().zip(&sc.grad) {
                    values.push(z - req);
                    grads.push(g.clone());
                }
            }
        }
    }
    Terms { values, grads }
}

/// The smallest term.
pub fn worst(terms: &Terms) -> f64 {
    terms.values.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The reported objective value: the worst term (max-min, weighted), or μ (min-mass).
pub fn value(case: &Case, eval: &Evaluation) -> f64 {
    match case.objective.kind {
        ObjectiveKind::MinMass => eval.design.mass_ratio,
        _ => worst(&terms(case, eval)),
    }
}

/// Whether every listed mode reaches the requirement in every scenario (true without one).
pub fn requirement_met(case: &Case, eval: &Evaluation) -> bool {
    let Some(req) = case.requirement else {
        return true;
    };
    eval.scenarios
        .iter()
        .all(|s| s.zeta.iter().all(|&z| z >= req.zeta))
}

//! The objective of a case from the listed modes' ζ in every scenario: the terms the
//! trust-region subproblem linearises, and the value reported.

use super::evaluate::Evaluation;
use crate::case::Case;
use crate::model::ObjectiveKind;

/// Linearisable pieces of the objective at one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Terms {
    /// Each scenario's pieces ([`crate::model::Objective::pieces`]), scenario by scenario:
    /// max-min w_k·ζ_{s,k}, weighted Σ_k w_k ζ_{s,k}, min-mass ζ_{s,k} − ζ_req (≥ 0 to hold).
    pub values: Vec<f64>,
    /// ∂/∂u of each term.
    pub grads: Vec<Vec<f64>>,
}

/// The terms of an evaluation.
pub fn terms(case: &Case, eval: &Evaluation) -> Terms {
    let n = eval.u.len();
    let pieces = case.file.objective.pieces();
    let mut values = Vec::new();
    let mut grads = Vec::new();
    for sc in &eval.scenarios {
        for piece in &pieces {
            values.push(piece.value(&sc.zeta));
            let mut g = vec![0.0; n];
            for &(k, c) in &piece.coefs {
                for (a, b) in g.iter_mut().zip(&sc.grad[k]) {
                    *a += c * b;
                }
            }
            grads.push(g);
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
    match case.file.objective.kind {
        ObjectiveKind::MinMass => eval.design.mass_ratio().expect("min-mass designs a TMD"),
        _ => worst(&terms(case, eval)),
    }
}

/// Whether every listed mode reaches the requirement in every scenario (true without one).
pub fn requirement_met(case: &Case, eval: &Evaluation) -> bool {
    let Some(req) = case.file.requirement else {
        return true;
    };
    eval.scenarios
        .iter()
        .all(|s| s.zeta.iter().all(|&z| z >= req.zeta))
}

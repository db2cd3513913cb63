//! ζ of the listed modes in every scenario, with ∂ζ/∂u by implicit differentiation
//! (dS/dp = −(∂F/∂p)/(∂F/∂S), docs/model.md §3), either from a verified, labelled solve or by
//! following each root from a previous evaluation (continuation keeps mode identity).

use super::problem::{Coordinates, Design, Scenario};
use crate::case::{Case, VarName};
use crate::model::{Closed, Complex, Param};
use crate::roots::{ContinuationOptions, Spectrum, follow_path, solve_modes};

/// Why a design could not be evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A listed mode has no root (the verified solver found too few).
    #[error("mode {mode} was not found in scenario {scenario}")]
    MissingMode {
        /// Scenario index.
        scenario: usize,
        /// Mode number.
        mode: usize,
    },
    /// A root could not be followed to the new design (roots collide on the way).
    #[error("mode {mode} of scenario {scenario} could not be followed: {why}")]
    Continuation {
        /// Scenario index.
        scenario: usize,
        /// Mode number.
        mode: usize,
        /// The continuation's reason.
        why: String,
    },
}

/// Values in one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioValues {
    /// The system.
    pub system: Closed<f64>,
    /// Root of each listed mode.
    pub roots: Vec<Complex<f64>>,
    /// ζ of each listed mode.
    pub zeta: Vec<f64>,
    /// ∂ζ/∂u of each listed mode, per coordinate.
    pub grad: Vec<Vec<f64>>,
    /// ∂S/∂u of each listed mode's root, per coordinate.
    pub root_grad: Vec<Vec<Complex<f64>>>,
}

impl ScenarioValues {
    fn new(system: Closed<f64>) -> Self {
        ScenarioValues {
            system,
            roots: Vec::new(),
            zeta: Vec::new(),
            grad: Vec::new(),
            root_grad: Vec::new(),
        }
    }

    /// Adds the root `s` of the next listed mode with its ζ and ∂ζ/∂u (scenario `index`).
    fn push(
        &mut self,
        coords: &Coordinates,
        u: &[f64],
        scenario: &Scenario,
        index: usize,
        s: Complex<f64>,
    ) {
        let ds = root_gradient(coords, u, &self.system, scenario, index, s);
        self.roots.push(s);
        self.zeta.push(zeta_of(s));
        self.grad
            .push(ds.iter().map(|&d| zeta_change(s, d)).collect());
        self.root_grad.push(ds);
    }
}

/// A design evaluated in every scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Unit-cube coordinates.
    pub u: Vec<f64>,
    /// The design.
    pub design: Design,
    /// Per scenario.
    pub scenarios: Vec<ScenarioValues>,
}

/// dζ for a change dS of the root S: ζ = −Re S/|S| gives dζ = Im S (Re S·dIm − Im S·dRe)/|S|³.
pub fn zeta_change(s: Complex<f64>, ds: Complex<f64>) -> f64 {
    let r2 = s.norm_sqr();
    s.im * (s.re * ds.im - s.im * ds.re) / (r2 * r2.sqrt())
}

/// ∂S/∂u_j of the root `s` of `sys` in scenario `index`.
fn root_gradient(
    coords: &Coordinates,
    u: &[f64],
    sys: &Closed<f64>,
    scenario: &Scenario,
    index: usize,
    s: Complex<f64>,
) -> Vec<Complex<f64>> {
    coords
        .coords
        .iter()
        .zip(u)
        .map(|(c, &x)| {
            if c.scenario.is_some_and(|own| own != index) {
                return Complex::zero();
            }
            let ds = sys.root_sensitivity(Param::Var(c.var), s);
            let chain = if matches!(c.var, VarName::FreqRatio | VarName::ViscousCoef) {
                scenario.nu_scale
            } else {
                1.0
            };
            ds.scale(c.slope(x) * chain)
        })
        .collect()
}

/// The root of listed mode `mode` (0 = the damper mode) in a spectrum.
pub fn listed_root(spectrum: &Spectrum, mode: usize) -> Option<Complex<f64>> {
    if mode == 0 {
        spectrum.damper()?.s
    } else {
        spectrum.cable(mode)?.s
    }
}

/// ζ = −Re S/|S| of a root.
pub fn zeta_of(s: Complex<f64>) -> f64 {
    -s.re / s.abs()
}

/// Evaluates at `u` with the verified solver, modes labelled by the amplitude-ratio rule.
pub fn evaluate_labelled(
    case: &Case,
    scenarios: &[Scenario],
    coords: &Coordinates,
    u: &[f64],
) -> Result<Evaluation, EvalError> {
    let design = coords.design(u);
    let mut out = Vec::with_capacity(scenarios.len());
    for (i, sc) in scenarios.iter().enumerate() {
        let sys = design.system(sc, i);
        let spectrum = solve_modes(&sys, case.file.modes);
        let mut values = ScenarioValues::new(sys);
        for &mode in &case.file.objective.modes {
            let s =
                listed_root(&spectrum, mode).ok_or(EvalError::MissingMode { scenario: i, mode })?;
            values.push(coords, u, sc, i, s);
        }
        out.push(values);
    }
    Ok(Evaluation {
        u: u.to_vec(),
        design,
        scenarios: out,
    })
}

/// Evaluates at `u` by following every listed root of `from` along the straight path of
/// designs (the modes keep their identity even where the labels would swap).
pub fn evaluate_followed(
    case: &Case,
    scenarios: &[Scenario],
    coords: &Coordinates,
    from: &Evaluation,
    u: &[f64],
) -> Result<Evaluation, EvalError> {
    let design = coords.design(u);
    let options = ContinuationOptions::default();
    let mut out = Vec::with_capacity(scenarios.len());
    for (i, (sc, old)) in scenarios.iter().zip(&from.scenarios).enumerate() {
        let sys = design.system(sc, i);
        let mut values = ScenarioValues::new(sys);
        for (k, &root) in old.roots.iter().enumerate() {
            let mode = case.file.objective.modes[k];
            let branch = follow_path(&old.system, &sys, root, &options).map_err(|e| {
                EvalError::Continuation {
                    scenario: i,
                    mode,
                    why: e.to_string(),
                }
            })?;
            let s = branch.end();
            let s = if s.im < 0.0 { s.conj() } else { s };
            values.push(coords, u, sc, i, s);
        }
        out.push(values);
    }
    Ok(Evaluation {
        u: u.to_vec(),
        design,
        scenarios: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::parse;
    use crate::refine::problem::scenarios;

    fn case(cable: &str, extra: &str) -> Case {
        let text = format!(
            "[cable]\n{cable}\n[device]\nkind = \"tmd\"\n[design]\nposition = [0.1, 0.5]\nmass_ratio = [0.01, 0.08]\n\
             freq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1, 2]\n{extra}"
        );
        parse(&text, "test.toml").unwrap()
    }

    /// ∂ζ/∂u from implicit differentiation against central differences of ζ itself.
    fn check(case: &Case) {
        let sc = scenarios(case);
        let coords = Coordinates::new(case, sc.len());
        let u = vec![0.43; coords.len()];
        let at = evaluate_labelled(case, &sc, &coords, &u).unwrap();
        let h = 1e-6;
        for j in 0..coords.len() {
            let mut up = u.clone();
            let mut dn = u.clone();
            up[j] += h;
            dn[j] -= h;
            let eu = evaluate_labelled(case, &sc, &coords, &up).unwrap();
            let ed = evaluate_labelled(case, &sc, &coords, &dn).unwrap();
            for s in 0..sc.len() {
                for k in 0..case.file.objective.modes.len() {
                    let fd = (eu.scenarios[s].zeta[k] - ed.scenarios[s].zeta[k]) / (2.0 * h);
                    let an = at.scenarios[s].grad[k][j];
                    assert!(
                        (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                        "coord {j} scenario {s} mode {k}: {fd} vs {an}"
                    );
                }
            }
        }
    }

    #[test]
    fn gradients_match_finite_differences_on_a_taut_cable() {
        check(&case(
            "lambda2 = 0.0",
            "[robust]\ntension_factors = [0.95, 1.05]",
        ));
    }

    #[test]
    fn gradients_match_finite_differences_on_a_sagging_cable_with_adaptive_damping() {
        check(&case(
            "lambda2 = 1.5",
            "[robust]\ntension_factors = [0.95, 1.0, 1.05]\nadaptive_damping = true",
        ));
    }

    #[test]
    fn gradients_match_finite_differences_for_a_physical_cable() {
        let cable = "length_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225";
        check(&case(cable, "[robust]\ntension_factors = [0.9, 1.1]"));
    }

    #[test]
    fn following_a_root_gives_the_root_a_fresh_solve_finds() {
        let case = case("lambda2 = 0.5", "");
        let sc = scenarios(&case);
        let coords = Coordinates::new(&case, sc.len());
        let a = evaluate_labelled(&case, &sc, &coords, &[0.5, 0.3, 0.5, 0.4]).unwrap();
        let b = evaluate_followed(&case, &sc, &coords, &a, &[0.55, 0.32, 0.52, 0.38]).unwrap();
        let fresh = evaluate_labelled(&case, &sc, &coords, &[0.55, 0.32, 0.52, 0.38]).unwrap();
        for (x, y) in b.scenarios[0].zeta.iter().zip(&fresh.scenarios[0].zeta) {
            assert!((x - y).abs() < 1e-10);
        }
    }
}

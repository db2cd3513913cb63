//! Stroke and force limits at the design amplitude (`[requirement] max_stroke_m`,
//! `max_force_n`, [`MotionLimits`]): in every tension scenario and target cable mode, the
//! damper's stroke from the mode shape (as the specification's loads take it) and its
//! dashpot force C·ω·stroke, as constraints g = 1 − value/limit ≥ 0 of the sweep ranking and
//! of the trust-region refinement.

use super::evaluate::Evaluation;
use super::problem::{Coordinates, Design, Scenario};
use crate::case::{Case, MotionLimits};
use crate::model::forced::{Antinode, device_stroke_by};
use crate::model::{Closed, Complex};

/// A constraint value g = 1 − value/limit within this of 0 is active (and one above −this
/// is met: the refinement converges onto the boundary from either side).
pub const ACTIVE_TOL: f64 = 1e-6;

/// Which limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Quantity {
    /// The stroke amplitude.
    Stroke,
    /// The dashpot force amplitude.
    Force,
}

impl Quantity {
    /// The name reports use.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Stroke => "stroke",
            Quantity::Force => "force",
        }
    }
}

/// The damper's motion in one mode of one scenario at the design amplitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Scenario index.
    pub scenario: usize,
    /// Cable mode number.
    pub mode: usize,
    /// Stroke amplitude, m.
    pub stroke_m: f64,
    /// Dashpot force amplitude C·ω·stroke, N (None on a nondimensional cable).
    pub force_n: Option<f64>,
}

impl Motion {
    /// The constraints g = 1 − value/limit of the limits given, in (stroke, force) order.
    pub fn constraints(&self, limits: &MotionLimits) -> Vec<(Quantity, f64)> {
        let mut out = Vec::with_capacity(2);
        if let Some(max) = limits.max_stroke_m {
            out.push((Quantity::Stroke, 1.0 - self.stroke_m / max));
        }
        if let (Some(max), Some(f)) = (limits.max_force_n, self.force_n) {
            out.push((Quantity::Force, 1.0 - f / max));
        }
        out
    }

    /// How far the worst limit is exceeded, relative (≤ 0: every limit is met).
    pub fn excess(&self, limits: &MotionLimits) -> f64 {
        self.constraints(limits)
            .iter()
            .map(|c| -c.1)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The cable modes the limits hold in: the objective's, in its order, with their index
/// among the listed modes (validation makes sure there is one).
pub fn limited_modes(case: &Case) -> Vec<(usize, usize)> {
    case.file
        .objective
        .modes
        .iter()
        .copied()
        .enumerate()
        .filter(|&(_, m)| m > 0)
        .collect()
}

/// One mode of a design in one tension scenario: what its motion is computed from.
#[derive(Clone, Copy, Debug)]
pub struct ModeAt<'a> {
    /// The design.
    pub design: &'a Design,
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Its index.
    pub index: usize,
    /// The design's system in it.
    pub system: &'a Closed<f64>,
    /// The cable mode.
    pub mode: usize,
    /// Its root S.
    pub root: Complex<f64>,
}

/// The motion of the damper in mode `at` at the case's design amplitude, the antinode
/// searched as `search` says.
pub fn motion(case: &Case, limits: &MotionLimits, at: &ModeAt, search: Antinode) -> Motion {
    let s = at.root;
    let stroke_m = limits.amplitude_m * device_stroke_by(at.system, s, search);
    let force_n = case.file.cable.physical().map(|cable| {
        let omega = s.im
            * at.scenario
                .omega0_rad_s
                .unwrap_or_else(|| cable.omega0_rad_s());
        at.design.physical(cable, at.index).damping_n_s_per_m * omega * stroke_m
    });
    Motion {
        scenario: at.index,
        mode: at.mode,
        stroke_m,
        force_n,
    }
}

/// The motion in every scenario and limited mode of an evaluation (exact antinodes).
pub fn motions(case: &Case, scenarios: &[Scenario], eval: &Evaluation) -> Vec<Motion> {
    let Some(limits) = &case.file.limits else {
        return Vec::new();
    };
    let modes = limited_modes(case);
    let mut out = Vec::new();
    for (i, (sc, values)) in scenarios.iter().zip(&eval.scenarios).enumerate() {
        for &(k, mode) in &modes {
            let at = ModeAt {
                design: &eval.design,
                scenario: sc,
                index: i,
                system: &values.system,
                mode,
                root: values.roots[k],
            };
            out.push(motion(case, limits, &at, Antinode::Exact));
        }
    }
    out
}

/// How far an evaluation exceeds its worst limit, relative (−∞ without limits; ≤ 0: met).
pub fn excess(case: &Case, scenarios: &[Scenario], eval: &Evaluation) -> f64 {
    let Some(limits) = &case.file.limits else {
        return f64::NEG_INFINITY;
    };
    motions(case, scenarios, eval)
        .iter()
        .map(|m| m.excess(limits))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// A grid point whose scanned excess is at least this is beyond its limits whatever the
/// refined antinode: the scan's antinode is within 3.5 % of the true one for a field that
/// varies like a sine of the mode's wavelength, and this leaves room for more.
pub const SCAN_DECIDES_ABOVE: f64 = 0.1;

/// How far the worst limit of one mode is exceeded at a grid point: from the antinode scan
/// alone when that decides (its stroke is an upper bound, so a scanned excess ≤ 0 is met;
/// one of at least [`SCAN_DECIDES_ABOVE`] is not), else with the refined screen.
pub fn screened_excess(case: &Case, limits: &MotionLimits, at: &ModeAt) -> f64 {
    let scanned = motion(case, limits, at, Antinode::Scan).excess(limits);
    if scanned <= 0.0 || scanned >= SCAN_DECIDES_ABOVE {
        scanned
    } else {
        motion(case, limits, at, Antinode::Screen).excess(limits)
    }
}

/// Σ max(0, −g) over every limit, mode and scenario of an evaluation: the ℓ1 violation the
/// refinement's merit penalises (0 without limits).
pub fn violation(case: &Case, scenarios: &[Scenario], eval: &Evaluation) -> f64 {
    let Some(limits) = &case.file.limits else {
        return 0.0;
    };
    motions(case, scenarios, eval)
        .iter()
        .flat_map(|m| m.constraints(limits))
        .map(|(_, g)| (-g).max(0.0))
        .sum()
}

/// The constraints of an evaluation, linearised: values g ≥ 0 and ∂g/∂u.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Constraints {
    /// g = 1 − value/limit per scenario, limited mode and limit.
    pub values: Vec<f64>,
    /// ∂g/∂u of each.
    pub grads: Vec<Vec<f64>>,
}

impl Constraints {
    /// Σ max(0, −g): the ℓ1 violation.
    pub fn violation(&self) -> f64 {
        self.values.iter().map(|g| (-g).max(0.0)).sum()
    }
}

/// Step of the one-sided differences in the unit cube.
const DIFF_STEP: f64 = 1e-6;

/// The constraints of an evaluation with their gradients: one-sided differences of the
/// motion along each coordinate, the root moved by its analytic sensitivity ∂S/∂u (no
/// re-solve), the design by the coordinate.
pub fn constraints(
    case: &Case,
    scenarios: &[Scenario],
    coords: &Coordinates,
    eval: &Evaluation,
) -> Constraints {
    let Some(limits) = &case.file.limits else {
        return Constraints::default();
    };
    let modes = limited_modes(case);
    let mut out = Constraints::default();
    for (i, (sc, values)) in scenarios.iter().zip(&eval.scenarios).enumerate() {
        for &(k, mode) in &modes {
            let s = values.roots[k];
            let here = ModeAt {
                design: &eval.design,
                scenario: sc,
                index: i,
                system: &values.system,
                mode,
                root: s,
            };
            let at = motion(case, limits, &here, Antinode::Exact).constraints(limits);
            let mut grads = vec![vec![0.0; eval.u.len()]; at.len()];
            for j in 0..eval.u.len() {
                let h = if eval.u[j] < 0.5 {
                    DIFF_STEP
                } else {
                    -DIFF_STEP
                };
                let mut u = eval.u.clone();
                u[j] += h;
                let design = coords.design(&u);
                let sys = design.system(sc, i);
                let moved = ModeAt {
                    design: &design,
                    system: &sys,
                    root: s + values.root_grad[k][j].scale(h),
                    ..here
                };
                let next = motion(case, limits, &moved, Antinode::Exact).constraints(limits);
                for (g, (a, b)) in grads.iter_mut().zip(at.iter().zip(&next)) {
                    g[j] = (b.1 - a.1) / h;
                }
            }
            for ((_, g), grad) in at.into_iter().zip(grads) {
                out.values.push(g);
                out.grads.push(grad);
            }
        }
    }
    out
}

/// The binding limit of a design: the (quantity, scenario, mode) whose constraint is
/// smallest, if it is active (within [`ACTIVE_TOL`] of its limit) or exceeded.
pub fn active(limits: &MotionLimits, motions: &[Motion]) -> Option<(Quantity, usize, usize, f64)> {
    motions
        .iter()
        .flat_map(|m| {
            m.constraints(limits)
                .into_iter()
                .map(move |(q, g)| (q, m.scenario, m.mode, g))
        })
        .min_by(|a, b| a.3.total_cmp(&b.3))
        .filter(|c| c.3 <= ACTIVE_TOL)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::parse;
    use crate::refine::evaluate_labelled;
    use crate::refine::problem::scenarios;

    fn case(extra: &str) -> Case {
        let text = format!(
            "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n\
             [device]\nkind = \"tmd\"\n[design]\nposition = [0.1, 0.5]\nmass_ratio = [0.01, 0.05]\n\
             freq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1, 2]\n\
             [requirement]\nscruton = 10\nmax_stroke_m = 0.3\nmax_force_n = 2e4\n{extra}"
        );
        parse(&text, "test.toml").unwrap()
    }

    #[test]
    fn constraint_gradients_match_fresh_solves() {
        // The gradient moves the root by its sensitivity; the check re-solves the root at
        // each displaced design and differences centrally.
        let case = case("[robust]\ntension_factors = [0.95, 1.05]");
        let sc = scenarios(&case);
        let coords = Coordinates::new(&case, sc.len());
        let u = vec![0.37, 0.41, 0.55, 0.3];
        let at = evaluate_labelled(&case, &sc, &coords, &u).unwrap();
        let c = constraints(&case, &sc, &coords, &at);
        // 2 scenarios × 2 cable modes × (stroke, force).
        assert_eq!(c.values.len(), 8);
        let h = 1e-5;
        for j in 0..u.len() {
            let (mut up, mut dn) = (u.clone(), u.clone());
            up[j] += h;
            dn[j] -= h;
            let eu = evaluate_labelled(&case, &sc, &coords, &up).unwrap();
            let ed = evaluate_labelled(&case, &sc, &coords, &dn).unwrap();
            let cu = constraints(&case, &sc, &coords, &eu);
            let cd = constraints(&case, &sc, &coords, &ed);
            for i in 0..c.values.len() {
                let fd = (cu.values[i] - cd.values[i]) / (2.0 * h);
                let an = c.grads[i][j];
                assert!(
                    (fd - an).abs() < 1e-4 * (1.0 + an.abs()),
                    "constraint {i} coordinate {j}: {fd} vs {an}"
                );
            }
        }
    }

    #[test]
    fn the_motion_is_the_mode_shapes_stroke_and_the_dashpot_force() {
        // The stroke of a TMD at mid-span in mode 1: the mass moves β times the cable at
        // the device, the stroke is |1 − β| times it, over the antinode amplitude, here read
        // off a finely sampled mode shape; the force C·ω·stroke with C = 2ηMω_d.
        let case = case("");
        let sc = scenarios(&case);
        let coords = Coordinates::new(&case, sc.len());
        let at = evaluate_labelled(&case, &sc, &coords, &[1.0, 0.5, 0.5, 0.5]).unwrap();
        let m = motions(&case, &sc, &at);
        let s = at.scenarios[0].roots[1];
        let sys = &at.scenarios[0].system;
        let shape = crate::model::forced::mode_shape(sys, s, 4000);
        let peak = shape.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let beta = sys.device.amplitude_ratio(s).unwrap();
        let stroke = 0.225 * shape[2000].abs() / peak * (Complex::one() - beta).abs();
        assert!(
            (m[0].stroke_m - stroke).abs() < 1e-6 * stroke,
            "{m:?} vs {stroke}"
        );
        let cable = case.file.cable.physical().unwrap();
        let c = at.design.physical(cable, 0).damping_n_s_per_m;
        let force = c * s.im * cable.omega0_rad_s() * m[0].stroke_m;
        assert!((m[0].force_n.unwrap() - force).abs() < 1e-9 * force);
        // Mode 2 has its node at the device: no stroke.
        assert!(m[1].stroke_m < 1e-9, "{m:?}");
    }
}

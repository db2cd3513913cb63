//! What a design is scored by: the damping ratios of the listed modes, combined into one term
//! per tension scenario (the objective of a case, a sweep and the refinement alike).
//!
//! A scenario's term is the smallest of a few linear pieces Σ c_k·ζ_k − offset over the listed
//! modes k ([`Objective::pieces`]):
//! - max-min damping: one piece w_k·ζ_k per listed mode (the weakest weighted mode);
//! - weighted damping: one piece Σ w_k·ζ_k;
//! - min-mass: one piece ζ_k − ζ_req per listed mode (the margins; the objective itself is μ,
//!   and a design is feasible when every margin is ≥ 0).
//!
//! The refinement linearises the pieces; everything else evaluates [`Objective::term`]. The
//! sweep kernels compute the same for max-min and weighted objectives from per-mode weights
//! (`sweep::point::objective_value`, mirrored in WGSL).

/// Which objective (serialised by its [`ObjectiveKind::key`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveKind {
    /// Maximise the smallest weighted ζ over the listed modes and scenarios.
    MaxMinDamping,
    /// Maximise the worst scenario's Σ w_k ζ_k.
    WeightedDamping,
    /// Minimise μ with every listed mode at the required ζ in every scenario.
    MinMass,
}

impl ObjectiveKind {
    /// Every kind, in the order messages list them.
    pub const ALL: [ObjectiveKind; 3] = [
        ObjectiveKind::MaxMinDamping,
        ObjectiveKind::WeightedDamping,
        ObjectiveKind::MinMass,
    ];

    /// The case-file (and result-document) name.
    pub fn key(self) -> &'static str {
        match self {
            ObjectiveKind::MaxMinDamping => "max-min-damping",
            ObjectiveKind::WeightedDamping => "weighted-damping",
            ObjectiveKind::MinMass => "min-mass",
        }
    }

    /// The kind a case-file name stands for.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.key() == key)
    }
}

impl std::fmt::Display for ObjectiveKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// One linear piece of a scenario's term: Σ c·ζ_k − offset over (listed index k, c).
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// (index into the listed modes, coefficient).
    pub coefs: Vec<(usize, f64)>,
    /// Subtracted constant (ζ_req of a min-mass margin, else 0).
    pub offset: f64,
}

impl Piece {
    /// The piece's value from the listed modes' ζ.
    pub fn value(&self, zeta: &[f64]) -> f64 {
        self.coefs.iter().map(|&(k, c)| c * zeta[k]).sum::<f64>() - self.offset
    }
}

/// The objective: its kind and the listed modes with their weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// Which objective.
    pub kind: ObjectiveKind,
    /// Listed mode numbers (0 = the damper mode), each once.
    pub modes: Vec<usize>,
    /// One weight per listed mode (1 where none are given; min-mass uses none).
    pub weights: Vec<f64>,
    /// ζ every listed mode must reach under min-mass (its pieces are the margins); 0 otherwise.
    pub required_zeta: f64,
}

/// The cable modes among listed `modes`: all but the damper mode (number 0).
pub fn cable_modes(modes: &[usize]) -> impl Iterator<Item = usize> + '_ {
    modes.iter().copied().filter(|&m| m > 0)
}

impl Objective {
    /// The cable modes it lists ([`cable_modes`]).
    pub fn cable_modes(&self) -> impl Iterator<Item = usize> + '_ {
        cable_modes(&self.modes)
    }

    /// Max-min damping over `modes`, unweighted.
    pub fn max_min(modes: Vec<usize>) -> Self {
        let weights = vec![1.0; modes.len()];
        Self {
            kind: ObjectiveKind::MaxMinDamping,
            modes,
            weights,
            required_zeta: 0.0,
        }
    }

    /// Weighted damping Σ w·ζ over (mode, weight) pairs.
    pub fn weighted(terms: &[(usize, f64)]) -> Self {
        Self {
            kind: ObjectiveKind::WeightedDamping,
            modes: terms.iter().map(|t| t.0).collect(),
            weights: terms.iter().map(|t| t.1).collect(),
            required_zeta: 0.0,
        }
    }

    /// The pieces whose minimum is one scenario's term.
    pub fn pieces(&self) -> Vec<Piece> {
        let listed = 0..self.modes.len();
        match self.kind {
            ObjectiveKind::MaxMinDamping => listed
                .map(|k| Piece {
                    coefs: vec![(k, self.weights[k])],
                    offset: 0.0,
                })
                .collect(),
            ObjectiveKind::WeightedDamping => vec![Piece {
                coefs: listed.map(|k| (k, self.weights[k])).collect(),
                offset: 0.0,
            }],
            ObjectiveKind::MinMass => listed
                .map(|k| Piece {
                    coefs: vec![(k, 1.0)],
                    offset: self.required_zeta,
                })
                .collect(),
        }
    }

    /// One scenario's term from the listed modes' ζ in list order; −∞ when one is missing or
    /// not finite (a failed evaluation).
    pub fn term(&self, zeta: &[Option<f64>]) -> f64 {
        let Some(zeta) = zeta
            .iter()
            .map(|z| z.filter(|z| z.is_finite()))
            .collect::<Option<Vec<f64>>>()
        else {
            return f64::NEG_INFINITY;
        };
        self.pieces()
            .iter()
            .map(|p| p.value(&zeta))
            .fold(f64::INFINITY, f64::min)
    }

    /// The term from ζ by mode number (0 = the damper mode).
    pub fn term_by_mode(&self, zeta: impl Fn(usize) -> Option<f64>) -> f64 {
        let listed: Vec<Option<f64>> = self.modes.iter().map(|&m| zeta(m)).collect();
        self.term(&listed)
    }

    /// Whether a scenario's term is a minimum over modes (max-min, min-mass), not a sum.
    pub fn is_min(&self) -> bool {
        self.kind != ObjectiveKind::WeightedDamping
    }

    /// The highest listed mode number.
    pub fn max_mode(&self) -> usize {
        self.modes.iter().copied().max().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_combines_the_listed_modes_as_documented() {
        let zeta = [Some(0.04), Some(0.03), Some(0.01)];
        let mut max_min = Objective::max_min(vec![0, 1, 2]);
        assert_eq!(max_min.term(&zeta), 0.01);
        max_min.weights = vec![1.0, 1.0, 4.0];
        assert_eq!(max_min.term(&zeta), 0.03);
        let weighted = Objective::weighted(&[(1, 2.0), (2, 1.0), (0, 0.5)]);
        assert!((weighted.term(&zeta) - (2.0 * 0.04 + 0.03 + 0.5 * 0.01)).abs() < 1e-15);
        let min_mass = Objective {
            kind: ObjectiveKind::MinMass,
            required_zeta: 0.02,
            ..Objective::max_min(vec![0, 1, 2])
        };
        assert!((min_mass.term(&zeta) - (0.01 - 0.02)).abs() < 1e-15);
    }

    #[test]
    fn a_missing_or_non_finite_mode_fails_the_term() {
        let o = Objective::max_min(vec![0, 1]);
        assert_eq!(o.term(&[Some(0.1), None]), f64::NEG_INFINITY);
        assert_eq!(o.term(&[Some(f64::NAN), Some(0.1)]), f64::NEG_INFINITY);
        assert_eq!(
            o.term_by_mode(|m| (m == 1).then_some(0.2).or(Some(0.3))),
            0.2
        );
    }

    #[test]
    fn names_round_trip() {
        for k in ObjectiveKind::ALL {
            assert_eq!(ObjectiveKind::from_key(k.key()), Some(k));
        }
    }
}

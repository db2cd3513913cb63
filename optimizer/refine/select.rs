//! How every run chooses among designs, one device or a device list: which grid points start
//! the refinement ([`diverse`]), where a design stands against its case ([`Standing`]),
//! which of two is the better one ([`better`]) and which design the run reports
//! ([`choose`]).

use super::motion::ACTIVE_TOL;
use crate::model::ObjectiveKind;

/// A design's standing against its case: what the choice between two designs reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Standing {
    /// How far the worst stroke or force limit is exceeded, relative (≤ [`ACTIVE_TOL`]:
    /// within them; −∞ without limits).
    pub excess: f64,
    /// The worst objective term: ζ of the weakest listed mode (max-min), the weighted term,
    /// or for min-mass the worst margin ζ − ζ_req.
    pub worst: f64,
    /// The mass ratio the design carries (μ of a TMD, Σμ of a list's; min-mass ranks by it).
    pub mass: f64,
}

/// A min-mass design meets its requirement when its worst margin is above this.
const FEASIBLE_MARGIN: f64 = -1e-12;

/// Whether `a` is a better final design than `b` for an objective of `kind`: within the
/// stroke and force limits before beyond them (the less beyond, the better; `limited` says
/// whether the case has limits), then for min-mass a design that meets the requirement
/// before one that does not (the lighter, or the closer to it), else the larger worst term.
pub fn better(kind: ObjectiveKind, limited: bool, a: &Standing, b: &Standing) -> bool {
    if limited {
        let (fa, fb) = (a.excess <= ACTIVE_TOL, b.excess <= ACTIVE_TOL);
        if fa != fb {
            return fa;
        }
        if !fa {
            return a.excess < b.excess;
        }
    }
    match kind {
        ObjectiveKind::MinMass => {
            let (fa, fb) = (a.worst >= FEASIBLE_MARGIN, b.worst >= FEASIBLE_MARGIN);
            match (fa, fb) {
                (true, false) => true,
                (false, true) => false,
                (true, true) => a.mass < b.mass,
                (false, false) => a.worst > b.worst,
            }
        }
        _ => a.worst > b.worst,
    }
}

/// The index of the best of `standings` by [`better`] (the first of equals; `None` entries,
/// designs that could not be evaluated, are skipped), if any.
pub fn best_of(
    kind: ObjectiveKind,
    limited: bool,
    standings: &[Option<Standing>],
) -> Option<usize> {
    let mut chosen: Option<(usize, &Standing)> = None;
    for (i, s) in standings.iter().enumerate() {
        let Some(s) = s else { continue };
        if chosen.is_none_or(|(_, c)| better(kind, limited, s, c)) {
            chosen = Some((i, s));
        }
    }
    chosen.map(|(i, _)| i)
}

/// The design a run reports and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice<E> {
    /// The design.
    pub design: E,
    /// The refined candidate it is; `None` where the sweep's best grid point stood better.
    pub candidate: Option<usize>,
}

/// The design a run reports, one device or a device list: the best refined candidate by
/// [`better`] (`None` entries could not be evaluated) that `verify` accepts — one it refuses
/// gives way to the next — and never worse than the sweep's best grid point `grid_best`
/// (verified by the caller). Where neither gives a design: the first refusal, if any.
pub fn choose<E>(
    (kind, limited): (ObjectiveKind, bool),
    candidates: &[Option<&E>],
    grid_best: Option<E>,
    standing: impl Fn(&E) -> Standing,
    verify: impl Fn(&E) -> Result<E, String>,
) -> Result<Choice<E>, Option<String>> {
    let mut standings: Vec<Option<Standing>> =
        candidates.iter().map(|c| c.map(&standing)).collect();
    let mut first_refusal = None;
    let mut chosen = None;
    while let Some(i) = best_of(kind, limited, &standings) {
        match verify(candidates[i].expect("a candidate with a standing")) {
            Ok(e) => {
                chosen = Some((i, e));
                break;
            }
            Err(why) => {
                first_refusal.get_or_insert(why);
                standings[i] = None;
            }
        }
    }
    match (chosen, grid_best) {
        (Some((_, c)), Some(b)) if better(kind, limited, &standing(&b), &standing(&c)) => {
            Ok(Choice {
                design: b,
                candidate: None,
            })
        }
        (Some((i, c)), _) => Ok(Choice {
            design: c,
            candidate: Some(i),
        }),
        (None, Some(b)) => Ok(Choice {
            design: b,
            candidate: None,
        }),
        (None, None) => Err(first_refusal),
    }
}

/// Picks up to `count` starts among `n` ranked grid points (best first), skipping a point
/// next to a better one already picked: within one grid step on every axis (`digits` gives a
/// point's index along each axis). Stops at the first point whose `score` is not finite.
pub fn diverse<D: AsRef<[usize]>>(
    n: usize,
    count: usize,
    digits: impl Fn(usize) -> D,
    score: impl Fn(usize) -> f64,
) -> Vec<usize> {
    let mut chosen: Vec<usize> = Vec::new();
    let mut chosen_digits: Vec<D> = Vec::new();
    for r in 0..n {
        if chosen.len() >= count || !score(r).is_finite() {
            break;
        }
        let d = digits(r);
        let near = chosen_digits
            .iter()
            .any(|e| (d.as_ref().iter().zip(e.as_ref())).all(|(a, b)| a.abs_diff(*b) <= 1));
        if !near {
            chosen.push(r);
            chosen_digits.push(d);
        }
    }
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(excess: f64, worst: f64, mass: f64) -> Standing {
        Standing {
            excess,
            worst,
            mass,
        }
    }

    #[test]
    fn limits_come_before_the_objective() {
        let (within, beyond) = (at(-0.1, 0.01, 0.0), at(0.2, 0.05, 0.0));
        let k = ObjectiveKind::MaxMinDamping;
        assert!(better(k, true, &within, &beyond));
        assert!(!better(k, true, &beyond, &within));
        // Without limits the excess is not read.
        assert!(better(k, false, &beyond, &within));
        // Beyond both: the less beyond.
        assert!(better(k, true, &at(0.1, 0.0, 0.0), &beyond));
    }

    #[test]
    fn min_mass_takes_the_lightest_feasible_design() {
        let k = ObjectiveKind::MinMass;
        let (light, heavy, short) = (
            at(0.0, 0.0, 0.01),
            at(0.0, 0.02, 0.03),
            at(0.0, -0.01, 0.001),
        );
        assert!(better(k, false, &light, &heavy));
        assert!(better(k, false, &heavy, &short));
        assert!(better(k, false, &at(0.0, -0.001, 0.5), &short));
        assert_eq!(
            best_of(k, false, &[Some(short), None, Some(heavy), Some(light)]),
            Some(3)
        );
        assert_eq!(best_of(k, false, &[None]), None);
        assert_eq!(best_of(k, false, &[]), None);
    }

    #[test]
    fn the_choice_skips_refused_candidates_and_keeps_the_grid_s_best() {
        let k = ObjectiveKind::MaxMinDamping;
        let (weak, strong, best) = (at(0.0, 0.01, 0.0), at(0.0, 0.03, 0.0), at(0.0, 0.05, 0.0));
        let standing = |s: &Standing| *s;
        let refuse_best = |s: &Standing| {
            if s.worst == 0.05 {
                Err("unstable".to_string())
            } else {
                Ok(*s)
            }
        };
        let cands = [Some(&weak), None, Some(&best), Some(&strong)];
        // The best candidate is refused: the next one stands.
        let c = choose((k, false), &cands, None, standing, refuse_best).unwrap();
        assert_eq!((c.design, c.candidate), (strong, Some(3)));
        // A better grid point wins over every candidate.
        let grid = at(0.0, 0.04, 0.0);
        let c = choose((k, false), &cands, Some(grid), standing, refuse_best).unwrap();
        assert_eq!((c.design, c.candidate), (grid, None));
        // Nothing: the first refusal is said.
        let c = choose((k, false), &[Some(&best)], None, standing, refuse_best);
        assert_eq!(c, Err(Some("unstable".to_string())));
        assert_eq!(
            choose((k, false), &[None], None, standing, |s: &Standing| Ok(*s)),
            Err(None)
        );
    }

    #[test]
    fn diverse_starts_skip_grid_neighbours() {
        // Points on a 2-D grid, best first: (5, 5), its neighbour (6, 5), then (9, 2), (5, 7).
        let points = [[5, 5], [6, 5], [9, 2], [5, 7], [0, 0]];
        let scores = [3.0, 2.9, 2.0, 1.0, f64::NAN];
        let picked = diverse(5, 3, |r| points[r], |r| scores[r]);
        assert_eq!(picked, vec![0, 2, 3]);
        // Stops at a score that is not finite, and at the count.
        assert_eq!(diverse(5, 9, |r| points[r], |r| scores[r]), vec![0, 2, 3]);
        assert_eq!(diverse(5, 1, |r| points[r], |r| scores[r]), vec![0]);
    }
}

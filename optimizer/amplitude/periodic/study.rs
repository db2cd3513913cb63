//! The nonlinear study along one curve of the amplitude study: every amplitude's orbit,
//! continued from its neighbour, locked below the exact lock-up amplitude, and how a point
//! was found ([`Method`]).

use super::{
    Law, Linear, Orbit, guess_from, lock_up_amplitude, orbit_at_amplitude, orbit_near, stuck,
};

/// How a point of the nonlinear study was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The damped nonlinear mode by harmonic balance.
    HarmonicBalance,
    /// Below the exact lock-up amplitude: the element is stuck and adds nothing (ζ = 0).
    Locked,
    /// The harmonic balance found no orbit (commensurate cable modes, whose interaction
    /// makes the motion quasi-periodic): the first harmonic's figure, labelled as such.
    FirstHarmonic,
}

impl Method {
    /// Its name in spec.json.
    pub fn key(&self) -> &'static str {
        match self {
            Method::HarmonicBalance => "harmonic-balance",
            Method::Locked => "locked",
            Method::FirstHarmonic => "first-harmonic",
        }
    }
}

/// One amplitude of the nonlinear study: the first harmonic's point with ζ, the stroke and
/// the frequency replaced where the nonlinear model gives them.
#[derive(Clone, Copy, Debug)]
pub struct StudyPoint {
    /// The point (ζ the nonlinear mode's; where locked 0, or beside other devices the stuck
    /// system's).
    pub point: crate::amplitude::AmplitudePoint,
    /// How it was found.
    pub method: Method,
    /// The first harmonic's ζ at the same amplitude, the fast estimate.
    pub first_harmonic_zeta: Option<f64>,
    /// The orbit's mean mechanical energy, J (harmonic-balance points only).
    pub energy_j: Option<f64>,
    /// The largest element force over the orbit's cycle, N (harmonic-balance points only).
    pub peak_force_n: Option<f64>,
    /// The ζ per cycle a free decay through the orbit's energy reads: the orbit's, corrected
    /// to first order for the decay's lag behind the mode ([`super::decay_ratio`],
    /// docs/model.md §11.4). Harmonic-balance points with two neighbours on their branch.
    pub decay_zeta: Option<f64>,
}

impl StudyPoint {
    /// The first harmonic's point as it stands (ζ only where its fixed point converged or
    /// locked).
    pub fn first_harmonic(p: &crate::amplitude::AmplitudePoint) -> Self {
        use crate::amplitude::FixedPointStatus;
        Self {
            point: *p,
            method: Method::FirstHarmonic,
            first_harmonic_zeta: p.zeta.filter(|_| {
                matches!(
                    p.status,
                    FixedPointStatus::Converged | FixedPointStatus::Locked
                )
            }),
            energy_j: None,
            peak_force_n: None,
            decay_zeta: None,
        }
    }
}

/// ζ at energy `e` (J) from (energy, ζ) pairs sorted by energy, linear in ln E between the two
/// that bracket it; None outside them.
pub fn zeta_at_energy(orbits: &[(f64, f64)], e: f64) -> Option<f64> {
    let i = orbits.windows(2).position(|w| w[0].0 <= e && e <= w[1].0)?;
    let ((ea, za), (eb, zb)) = (orbits[i], orbits[i + 1]);
    let t = (e / ea).ln() / (eb / ea).ln();
    Some(za + t * (zb - za))
}

/// How much larger an orbit's stroke per antinode amplitude may be than that of the orbit
/// above it on the same curve. Towards the lock-up an element sticks more and its stroke per
/// amplitude falls to the stuck mode's; an orbit whose stroke grows several-fold is another
/// mode's (beside a TMD, the mass swinging on its own mode while the cable barely moves:
/// 12× against 1.1× in `min-mass-robust`'s mode 2 at 0.5 A), not this curve's.
const SAME_MODE: f64 = 3.0;

/// Whether `lower`, an orbit at a smaller amplitude than `upper`, can be the same mode's:
/// its stroke per antinode amplitude at most [`SAME_MODE`] times `upper`'s.
fn same_mode(lower: &Orbit, upper: &Orbit) -> bool {
    lower.stroke_m / lower.amplitude_m <= SAME_MODE * upper.stroke_m / upper.amplitude_m
}

/// How far an orbit's ln(stroke per amplitude) or ln ζ may lie from the line (in ln A)
/// through the two orbits above it on its curve and still count as their branch's: along a
/// branch they move by a tenth or two per step of the study's grids; where the orbit
/// followed from above ends, the next one down is the nearly stuck element's, at a half to a
/// fortieth of the ζ and stroke (every friction curve of the shipped cases, between 1.2 and
/// 2 times the lock-up).
const ON_BRANCH: f64 = 0.5;

/// Whether `o` lies on the branch of `upper` and `top` above it ([`ON_BRANCH`]).
fn on_branch(top: &Orbit, upper: &Orbit, o: &Orbit) -> bool {
    let t = (o.amplitude_m / upper.amplitude_m).ln() / (upper.amplitude_m / top.amplitude_m).ln();
    let near = |f: &dyn Fn(&Orbit) -> f64| {
        let (e, m, x) = (f(top), f(upper), f(o));
        if !(e > 0.0 && m > 0.0 && x > 0.0) {
            return true;
        }
        let (e, m) = (e.ln(), m.ln());
        (x.ln() - (m + t * (m - e))).abs() <= ON_BRANCH
    };
    near(&|o| o.stroke_m / o.amplitude_m) && near(&|o| o.zeta)
}

/// The orbits found among `orbits[range]`, each with its index.
fn found(orbits: &[Option<Orbit>], range: std::ops::Range<usize>) -> Vec<(usize, &Orbit)> {
    range
        .filter_map(|i| orbits[i].as_ref().map(|o| (i, o)))
        .collect()
}

/// The index of the lowest of the orbits followed down from the top of `orbits` (amplitude
/// increasing; None where none was found, skipped) without leaving their branch
/// ([`on_branch`]), where the next orbit below leaves it; None where none does.
fn branch_end(orbits: &[Option<Orbit>]) -> Option<usize> {
    found(orbits, 0..orbits.len())
        .windows(3)
        .rev()
        .find_map(|w| (!on_branch(w[2].1, w[1].1, w[0].1)).then_some(w[1].0))
}

/// The orbit at antinode amplitude `a` (m) continued from the orbit `from`: in one step (by
/// the homotopy where Newton fails), else in three equal steps of ln A, each from the last.
/// None where both fail.
fn continued(linear: &Linear, law: &Law, from: &Orbit, a: f64) -> Option<Orbit> {
    [1, 3].into_iter().find_map(|steps| {
        let ratio = (a / from.amplitude_m).powf(1.0 / steps as f64);
        (1..=steps).try_fold(from.clone(), |o, k| {
            let target = if k == steps {
                a
            } else {
                from.amplitude_m * ratio.powi(k)
            };
            let stroke = o.stroke_m * target / o.amplitude_m;
            orbit_near(linear, law, (target, stroke), &o.next, steps == 1)
        })
    })
}

/// How far apart in ln A the three orbits a decay's lag is differentiated from may lie.
const LAG_SPAN: f64 = 0.6;

/// Each orbit's decay ratio ([`super::decay_ratio`]) from it and its nearest found
/// neighbours on its branch (both sides of [`branch_end`]'s index `end` are branches of
/// their own): the one below and the one above, or at an end of the branch the two beside
/// it, within [`LAG_SPAN`]. None where an orbit has no two such neighbours.
fn decay_ratios(linear: &Linear, orbits: &[Option<Orbit>], end: Option<usize>) -> Vec<Option<f64>> {
    let mut ratios = vec![None; orbits.len()];
    let split = end.unwrap_or(0);
    for branch in [0..split, split..orbits.len()] {
        let found = found(orbits, branch);
        for (at, &(i, _)) in found.iter().enumerate() {
            let Some(last) = found.len().checked_sub(3) else {
                break;
            };
            let first = at.saturating_sub(1).min(last);
            let triple = [found[first].1, found[first + 1].1, found[first + 2].1];
            let span = (triple[2].amplitude_m / triple[0].amplitude_m).ln();
            if span <= LAG_SPAN {
                ratios[i] = super::decay_ratio(linear, triple, at - first);
            }
        }
    }
    ratios
}

/// The nonlinear study along one curve ([`along`]).
#[derive(Clone, Debug)]
pub struct Along {
    /// The points, amplitude increasing.
    pub points: Vec<StudyPoint>,
    /// The exact lock-up amplitude, m (None: the element does not lock).
    pub lock_up_m: Option<f64>,
    /// The index in `points` of the lowest orbit followed down from the top, where the orbits
    /// below it are another branch's ([`branch_end`]): a nearly stuck element's, at a
    /// fraction of the ζ, down to the lock-up. A decay from above does not follow them: it
    /// goes on sliding at about the ζ of the branch it came down on (docs/model.md §11.4).
    /// None where the curve has one branch.
    pub branch_end: Option<usize>,
}

impl Along {
    /// The first harmonic's points as they stand, where the nonlinear model does not apply.
    pub fn first_harmonic(first: &[crate::amplitude::AmplitudePoint]) -> Self {
        Self {
            points: first.iter().map(StudyPoint::first_harmonic).collect(),
            lock_up_m: None,
            branch_end: None,
        }
    }

    /// The amplitude of [`Along::branch_end`], m.
    pub fn branch_end_m(&self) -> Option<f64> {
        self.branch_end.map(|i| self.points[i].point.amplitude_m)
    }
}

/// The nonlinear study along one curve: `first` are the first harmonic's points, amplitude
/// increasing; every amplitude at or above the exact lock-up amplitude is solved by harmonic
/// balance from the top down, each orbit continued from the one above it (from the first
/// harmonic's point where none is), then upwards where an amplitude was left without one and
/// the one below has it; an orbit that is not the same mode's as its neighbour above
/// ([`same_mode`]) is not taken.
pub fn along(linear: &Linear, law: &Law, first: &[crate::amplitude::AmplitudePoint]) -> Along {
    use crate::amplitude::FixedPointStatus;
    let stuck_omega = first
        .iter()
        .find(|p| p.omega_rad_s.is_finite() && p.omega_rad_s > 0.0)
        .map(|p| (p.omega_rad_s, p.zeta.unwrap_or(0.0)));
    let stuck_mode = stuck_omega.and_then(|(w, z)| stuck(linear, law, w, z));
    let lock = stuck_omega.and_then(|(w, z)| lock_up_amplitude(linear, law, w, z));
    let mut out = Along::first_harmonic(first).points;
    let locked = |a: f64| lock.is_some_and(|l| a < l);
    let mut orbits: Vec<Option<Orbit>> = vec![None; out.len()];
    let mut previous: Option<Orbit> = None;
    for (i, sp) in out.iter().enumerate().rev() {
        let a = sp.point.amplitude_m;
        if locked(a) {
            previous = None;
            continue;
        }
        let from_first = || {
            (sp.point.omega_rad_s > 0.0 && sp.point.stroke_m > 0.0)
                .then(|| {
                    let g = guess_from(sp.point.omega_rad_s, sp.point.zeta.unwrap_or(0.0));
                    orbit_at_amplitude(linear, law, a, sp.point.stroke_m, &g)
                })
                .flatten()
        };
        orbits[i] = previous
            .as_ref()
            .and_then(|o| continued(linear, law, o, a))
            .or_else(from_first)
            .filter(|o| previous.as_ref().is_none_or(|p| same_mode(o, p)));
        previous.clone_from(&orbits[i]);
    }
    for i in 1..out.len() {
        let a = out[i].point.amplitude_m;
        if orbits[i].is_none() && !locked(a) {
            orbits[i] = orbits[i - 1]
                .as_ref()
                .and_then(|below| continued(linear, law, below, a).filter(|o| same_mode(below, o)));
        }
    }
    // Where the element locks: the second branch is the one born at the lock-up.
    let end = branch_end(&orbits).filter(|_| lock.is_some());
    let ratios = decay_ratios(linear, &orbits, end);
    for ((sp, orbit), ratio) in out.iter_mut().zip(orbits).zip(ratios) {
        if locked(sp.point.amplitude_m) {
            sp.method = Method::Locked;
            sp.point.status = FixedPointStatus::Locked;
            // A stuck element adds nothing: alone on the cable the mode is undamped by it;
            // beside other devices it has the stuck system's damping, theirs.
            sp.point.zeta = Some(if linear.has_beside() {
                stuck_mode.map_or(sp.point.zeta.unwrap_or(0.0), |s| s.zeta)
            } else {
                0.0
            });
            sp.point.stroke_m = 0.0;
            if let Some(s) = stuck_mode {
                sp.point.omega_rad_s = s.omega_rad_s;
            }
        } else if let Some(o) = orbit {
            sp.method = Method::HarmonicBalance;
            sp.point.status = FixedPointStatus::Converged;
            sp.point.zeta = Some(o.zeta);
            sp.point.stroke_m = o.peak_stroke_m;
            sp.point.omega_rad_s = o.omega_rad_s;
            sp.energy_j = Some(o.energy_j);
            sp.peak_force_n = Some(o.peak_force_n);
            sp.decay_zeta = ratio.map(|r| r * o.zeta);
        }
    }
    Along {
        points: out,
        lock_up_m: lock,
        branch_end: end,
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Release, guess_from};
    use super::*;

    /// An orbit at amplitude `a` with damping `zeta` and stroke `x_per_a`·a.
    fn orbit(a: f64, zeta: f64, x_per_a: f64) -> Orbit {
        Orbit {
            stroke_m: x_per_a * a,
            omega_rad_s: 7.0,
            sigma: 7.0 * zeta,
            zeta,
            amplitude_m: a,
            antinode_index: 0,
            energy_j: a * a,
            peak_stroke_m: x_per_a * a,
            peak_force_n: 1.0,
            slip: 1.0,
            release: Release {
                eta: Vec::new(),
                rate: Vec::new(),
                mass: None,
                element: Vec::new(),
                beside: Vec::new(),
            },
            next: guess_from(7.0, zeta),
        }
    }

    /// A log grid of amplitudes from 0.1 m up by 7 % per step.
    fn grid(n: usize) -> Vec<f64> {
        (0..n).map(|i| 0.1 * 1.07f64.powi(i as i32)).collect()
    }

    #[test]
    fn a_smooth_curve_has_one_branch() {
        // Friction far above its lock-up (ζ ∝ 1/A, a constant stroke per amplitude), and a
        // steep approach to the lock-up (ζ and the stroke halving every step) alike.
        let far: Vec<Option<Orbit>> = grid(12)
            .into_iter()
            .map(|a| Some(orbit(a, 0.002 / a, 0.06)))
            .collect();
        assert_eq!(branch_end(&far), None);
        let steep: Vec<Option<Orbit>> = grid(12)
            .into_iter()
            .enumerate()
            .map(|(i, a)| Some(orbit(a, 0.01 * 2f64.powi(i as i32 - 11), 0.06)))
            .collect();
        assert_eq!(branch_end(&steep), None);
    }

    #[test]
    fn the_branch_from_above_ends_where_the_next_orbit_drops_off_its_line() {
        // viscous-2pct at 2 A: ζ 0.0155 and a stroke 0.062 A on the branch from above, then
        // 0.0049 and 0.017 A on the nearly stuck element's (the study at 0.38 and 0.36 m).
        let amps = grid(12);
        let orbits: Vec<Option<Orbit>> = amps
            .iter()
            .enumerate()
            .map(|(i, &a)| {
                Some(if i < 5 {
                    orbit(a, 0.0049 * (a / amps[4]).powi(3), 0.017)
                } else {
                    orbit(a, 0.0155 * (amps[5] / a), 0.062)
                })
            })
            .collect();
        assert_eq!(branch_end(&orbits), Some(5));
        // Only the ζ drops (a third): still off the line.
        let zeta_only: Vec<Option<Orbit>> = amps
            .iter()
            .enumerate()
            .map(|(i, &a)| Some(orbit(a, if i < 5 { 0.004 } else { 0.012 }, 0.06)))
            .collect();
        assert_eq!(branch_end(&zeta_only), Some(5));
        // An amplitude without an orbit between them: compared across it.
        let mut gapped = orbits.clone();
        gapped[5] = None;
        assert_eq!(branch_end(&gapped), Some(6));
    }
}

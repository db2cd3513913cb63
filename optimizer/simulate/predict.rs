//! What a run's decay should be: the prediction beside `simulate`'s measured decay (the
//! damped nonlinear mode of the element, docs/model.md §11.4, or the first harmonic where
//! the element is linear), and the orbit a `--release nonlinear-mode` decay starts on.

use super::plant::{Mount, Plant};
use super::{Control, Law, PreparedPlant, SimError};
use crate::case::Case;
use crate::design::physical;
use crate::design::{Design, ListDesign, nominal_scenario, scenarios};
use crate::model::mr::MrModel;

/// The run's modal cable and element as the damped nonlinear mode sees them (docs/model.md
/// §11.4): the cable's damping rate and a TMD's mass and spring; a Bingham element with
/// friction as the run's slider (its F_ref and δ), Spencer's element as it is. None for a
/// linear element.
fn orbit_model(
    plant: &Plant,
    element: &crate::model::mr::MrElement,
) -> Option<(
    crate::amplitude::periodic::Linear,
    crate::amplitude::periodic::Law,
)> {
    use crate::amplitude::periodic::{Law, Linear};
    use crate::model::mr::MrElement;
    let fref = plant.element.reference_yield_n;
    let law = match *element {
        MrElement::Bingham { c0, yield_force } if yield_force > 0.0 && fref > 0.0 => Law::Slider {
            c0,
            reference_yield_n: fref,
            ratio: yield_force / fref,
            pre_yield_m: plant.element.pre_yield_m,
        },
        MrElement::BoucWen { params, command_v } => Law::BoucWen { params, command_v },
        _ => return None,
    };
    let tmd = match plant.mount {
        Mount::Tmd {
            mass_kg,
            stiffness_n_per_m,
        } => Some((mass_kg, stiffness_n_per_m)),
        Mount::Grounded => None,
    };
    let linear = Linear::new(&plant.cable, plant.position, plant.damping_rate, tmd);
    if plant.passive.is_empty() {
        return Some((linear, law));
    }
    let beside: Vec<_> = plant.passive.iter().map(|p| (p.position, p.kind)).collect();
    Some((linear.with_beside(&plant.cable, &beside), law))
}

/// The state a decay released from the element's damped nonlinear mode at antinode amplitude
/// `amplitude_m` starts from (the orbit's at t = 0, the element at `law`'s first current) and
/// the orbit's period, s: found from the released linear mode's frequency and stroke.
pub(super) fn nonlinear_release(
    prep: &PreparedPlant,
    law: &Law,
    mode: usize,
    amplitude_m: f64,
) -> Result<(crate::amplitude::periodic::Release, f64), SimError> {
    use crate::amplitude::periodic::{guess_from, orbit_at_amplitude};
    let plant = &prep.plant;
    let refuse = |why: &str| Err(SimError::NoNonlinearMode(why.to_string()));
    if mode != 1 {
        return refuse("the nonlinear mode is solved for mode 1 only");
    }
    if !matches!(law.control, Control::Passive { .. }) {
        return refuse(
            "a semi-active law has no steady element to start on (use --control passive)",
        );
    }
    let Some((linear, orbit_law)) =
        orbit_model(plant, &plant.element.model.at(law.initial_current()))
    else {
        return refuse("the element is linear (its nonlinear mode is the linear one)");
    };
    // The guess: the released linear mode's frequency and its stroke at this amplitude
    // (|u| from u and u̇/ω of the real initial state).
    let (period, a0) = prep.released.ok_or(SimError::NoMode(mode))?;
    let omega = std::f64::consts::TAU / period;
    let states = plant.state_index(0);
    let mut y = vec![0.0; states.len()];
    y[..prep.initial.len()].copy_from_slice(&prep.initial);
    let k = plant.kinematics(&states, &y);
    let stroke = (k.u.hypot(k.du / omega) * amplitude_m / a0).max(1e-6 * amplitude_m);
    // Else the bare cable's mode 1, its stroke the sine's at the device over its antinode's.
    let bare = plant.cable.omega[0];
    let bare_stroke = amplitude_m * (std::f64::consts::PI * plant.position).sin();
    let orbit = [(stroke, guess_from(omega, 0.01)), (bare_stroke, guess_from(bare, 1e-3))]
        .iter()
        .find_map(|(x, g)| orbit_at_amplitude(&linear, &orbit_law, amplitude_m, *x, g))
        .ok_or_else(|| {
            SimError::NoNonlinearMode(format!(
                "no orbit of the damped nonlinear mode at {amplitude_m} m (the element may be stuck there, or the cable's modes commensurate)"
            ))
        })?;
    Ok((orbit.release, std::f64::consts::TAU / orbit.omega_rad_s))
}

/// The prediction of a free decay's ζ per cycle at each of `amplitudes` (m, the decay list's:
/// the released amplitude A_0 scaled by √(E/E_0); `start` the run's (A_0 m, E_0 J), by
/// default the prepared linear mode's: a release from the nonlinear mode holds another
/// energy at the same amplitude) for mode `mode` with `element` at `current_a`,
/// the cable's own mass-proportional damping included; a device list's (`list`) other
/// devices beside the element. A Bingham element with friction or a Bouc–Wen element: the
/// damped nonlinear mode (docs/model.md §11.4) on the run's own modal cable and element (the
/// others condensed onto its point), read at the decay's energy E = E_0·(A/A_0)² (the
/// definition its decay list uses); where a friction element is stuck the cable's own ζ, or
/// beside others the stuck mode's. Otherwise, and at energies no orbit covers: the equivalent
/// linearisation (docs/model.md §11, [`crate::amplitude`]); a Bouc–Wen element's first
/// harmonic tabulated over the strokes and frequencies the fixed points visit. None where
/// both fail.
pub fn predicted(
    (case, design, list): (&Case, &Design, Option<&ListDesign>),
    prep: &PreparedPlant,
    element: &MrModel,
    current_a: f64,
    mode: usize,
    (amplitudes, start): (&[f64], Option<(f64, f64)>),
) -> Predicted {
    let Some((family, curve)) = first_harmonic_curve(case, design, prep, (mode, list)) else {
        return Predicted {
            zeta: vec![None; amplitudes.len()],
            first_harmonic: vec![None; amplitudes.len()],
            lock_up_m: None,
            branch_end_m: None,
            start_energy_ratio: None,
        };
    };
    let e = element.at(current_a);
    let own = |omega: f64| prep.plant.damping_rate / (2.0 * omega);
    let first = |grid: &[f64]| -> Vec<crate::amplitude::AmplitudePoint> {
        let law = crate::amplitude::harmonic_law(&e, &[(family.as_ref(), &curve)], grid);
        grid.iter()
            .map(|&a| crate::amplitude::fixed_point(family.as_ref(), &curve, law.as_ref(), a))
            .collect()
    };
    let by_first = |p: &crate::amplitude::AmplitudePoint| match p.status {
        crate::amplitude::FixedPointStatus::Converged
        | crate::amplitude::FixedPointStatus::Locked => p.zeta.map(|z| z + own(p.omega_rad_s)),
        _ => None,
    };
    let fallback: Vec<Option<f64>> = first(amplitudes).iter().map(by_first).collect();
    match nonlinear_decay(prep, &e, (amplitudes, start), first) {
        Some(nonlinear) => Predicted {
            zeta: nonlinear
                .zeta
                .into_iter()
                .zip(&fallback)
                .map(|(n, f)| n.or(*f))
                .collect(),
            first_harmonic: fallback,
            ..nonlinear
        },
        None => Predicted {
            zeta: fallback.clone(),
            first_harmonic: fallback,
            lock_up_m: None,
            branch_end_m: None,
            start_energy_ratio: None,
        },
    }
}

/// [`predicted`]'s figures per decay amplitude.
#[derive(Clone, Debug, PartialEq)]
pub struct Predicted {
    /// The prediction: the nonlinear mode's where it applies, else the first harmonic's.
    pub zeta: Vec<Option<f64>>,
    /// The first harmonic's alone (equivalent linearisation), the fast estimate.
    pub first_harmonic: Vec<Option<f64>>,
    /// A friction element's exact lock-up amplitude in the run's own model, m (the stuck
    /// mode's, docs/model.md §11.4; None where the nonlinear mode does not apply).
    pub lock_up_m: Option<f64>,
    /// The decay amplitude (m, at the same energy) where the orbit followed down from above
    /// ends ([`crate::amplitude::periodic::Along::branch_end_m`]): below it, down to the
    /// lock-up, the prediction is the nearly stuck element's orbit, which the decay does not
    /// follow. None where the curve has one branch.
    pub branch_end_m: Option<f64>,
    /// The decay's initial energy E_0 over the predicted mode's orbit's at its release
    /// amplitude A_0 (interpolated in log–log between the orbits beside A_0): about 1 for a
    /// decay released on that orbit, far from it where the release found another mode's
    /// orbit (close modes, two TMDs on one mode). None where no orbits bracket A_0.
    pub start_energy_ratio: Option<f64>,
}

/// The first harmonic's linear family and curve of mode `mode` for the design (among a
/// device list's others where `list` is given).
fn first_harmonic_curve(
    case: &Case,
    design: &Design,
    prep: &PreparedPlant,
    (mode, list): (usize, Option<&ListDesign>),
) -> Option<(
    Box<dyn crate::amplitude::LinearFamily>,
    crate::amplitude::LinearCurve,
)> {
    let cable = case.file.cable.physical()?;
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let built = physical(case, design, nominal)?;
    let family = crate::amplitude::PhysicalFamily {
        model: scens[nominal].model(),
        position: design.position,
        mass_per_m: cable.mass_per_m,
        length_m: cable.length_m,
        tension_n: cable.tension_n * scens[nominal].factor,
        omega0: prep.omega0,
        tmd: built.mass_kg.zip(built.stiffness_n_per_m),
        modes: case.file.modes.max(mode),
    };
    let family: Box<dyn crate::amplitude::LinearFamily> = match list {
        None => Box::new(family),
        Some(l) => Box::new(crate::amplitude::ListFamily {
            element: family,
            system: l.system.clone(),
            index: l.element,
        }),
    };
    let c = prep.design_coef.max(1e-6);
    let curve = crate::amplitude::linear_curve(family.as_ref(), mode, c * 1e-3, c * 1e4);
    Some((family, curve))
}

/// The nonlinear mode's ζ at the energies of the decay amplitudes `amplitudes` (None per
/// amplitude where no orbit covers it), a friction element's exact lock-up amplitude and the
/// decay amplitude at the energy where the orbit followed from above ends
/// ([`crate::amplitude::periodic::Along::branch_end_m`]), its first harmonic left empty; or None where it does not
/// apply: the element is linear or the run is not a free decay.
fn nonlinear_decay(
    prep: &PreparedPlant,
    element: &crate::model::mr::MrElement,
    (amplitudes, start): (&[f64], Option<(f64, f64)>),
    first: impl Fn(&[f64]) -> Vec<crate::amplitude::AmplitudePoint>,
) -> Option<Predicted> {
    use crate::amplitude::periodic::{Along, Method, along, zeta_at_energy};
    let plant = &prep.plant;
    let (linear, law) = orbit_model(plant, element)?;
    let (a0, e0) = match start {
        Some(s) => s,
        None => {
            let (_, a0) = prep.released?;
            let states = plant.state_index(0);
            let mut y0 = vec![0.0; states.len()];
            y0[..prep.initial.len()].copy_from_slice(&prep.initial);
            (a0, plant.energy(&states, &y0))
        }
    };
    let (lo, hi) = amplitudes
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &a| (l.min(a), h.max(a)));
    if !(e0 > 0.0 && lo > 0.0 && lo <= hi) {
        return None;
    }
    // Orbits on a log grid of antinode amplitudes around the decay's, read at its energies.
    let count = 40;
    let grid: Vec<f64> = (0..count)
        .map(|i| 0.6 * lo * (2.5 * hi / (0.6 * lo)).powf(i as f64 / (count - 1) as f64))
        .collect();
    let Along {
        points,
        lock_up_m: lock,
        branch_end,
    } = along(&linear, &law, &first(&grid));
    // The decay's ζ: the orbit's corrected for the lag behind it, where it can be formed.
    let mut orbits: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.energy_j.zip(p.decay_zeta.or(p.point.zeta)))
        .collect();
    orbits.sort_by(|a, b| a.0.total_cmp(&b.0));
    let stuck_below = points
        .iter()
        .filter(|p| p.method == Method::Locked)
        .map(|p| p.point.amplitude_m)
        .fold(0.0f64, f64::max);
    // Stuck alone on the cable: the cable's own ζ; beside other devices the stuck mode's
    // (theirs and the cable's).
    let stuck_zeta = points
        .iter()
        .find(|p| p.method == Method::Locked)
        .and_then(|p| {
            if linear.has_beside() {
                p.point.zeta
            } else {
                Some(plant.damping_rate / (2.0 * p.point.omega_rad_s))
            }
        });
    let zeta = amplitudes
        .iter()
        .map(|&a| {
            let e = e0 * (a / a0).powi(2);
            match zeta_at_energy(&orbits, e) {
                Some(z) => Some(z),
                // Below every orbit and below the lock-up: stuck.
                None if lock.is_some()
                    && orbits.first().is_none_or(|o| e < o.0)
                    && a <= stuck_below =>
                {
                    stuck_zeta
                }
                None => None,
            }
        })
        .collect();
    let branch_end = branch_end
        .and_then(|i| points[i].energy_j)
        .map(|e| a0 * (e / e0).sqrt());
    // The curve's orbit energy at the release amplitude, log–log between its neighbours.
    let curve: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.method == Method::HarmonicBalance)
        .filter_map(|p| p.energy_j.map(|e| (p.point.amplitude_m, e)))
        .filter(|&(a, e)| a > 0.0 && e > 0.0)
        .collect();
    let start_energy_ratio = curve.windows(2).find_map(|w| {
        let ((a1, e1), (a2, e2)) = (w[0], w[1]);
        (a1 <= a0 && a0 <= a2 && a2 > a1).then(|| {
            let t = (a0 / a1).ln() / (a2 / a1).ln();
            e0 / (e1.ln() + t * (e2 / e1).ln()).exp()
        })
    });
    Some(Predicted {
        zeta,
        first_harmonic: Vec::new(),
        lock_up_m: lock,
        branch_end_m: branch_end,
        start_energy_ratio,
    })
}

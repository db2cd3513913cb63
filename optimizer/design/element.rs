//! A device list's design as the one-device machinery takes it: the device that carries the
//! MR element (the first TMD or tuned inerter, else the first plain viscous damper) as a
//! one-device case and design, and every other device linear beside it, in physical units
//! ([`PassiveKind`]). The time domain simulates it so, and the amplitude study condenses the
//! others onto the element's point (docs/model.md §11.4).

use super::Design;
use crate::case::devices::ListCase;
use crate::case::{Case, VarName};
use crate::model::DeviceKind;
use crate::model::complex::Complex;
use crate::model::network::Poly;
use crate::model::system::System;
use crate::roots::Spectrum;

/// The linear devices the time domain takes, in physical units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PassiveKind {
    /// A mass (or a grounded inerter's inertance: the same equations) on a spring and a
    /// dashpot in parallel to the cable; states y, ẏ.
    Tuned {
        /// M (or b), kg.
        mass_kg: f64,
        /// K, N/m.
        stiffness_n_per_m: f64,
        /// C, N·s/m.
        damping_n_s_per_m: f64,
    },
    /// A dashpot C with a spring K_p in parallel, in series with a support spring K_s to
    /// ground; state w, the displacement of the node between them (none without a support).
    Dashpot {
        /// C, N·s/m.
        damping_n_s_per_m: f64,
        /// K_p, N/m (0: none).
        parallel_n_per_m: f64,
        /// K_s, N/m (None: rigid).
        support_n_per_m: Option<f64>,
    },
    /// A spring to ground.
    Spring {
        /// K, N/m.
        stiffness_n_per_m: f64,
    },
}

impl PassiveKind {
    /// Its point impedance z(s) = N(s)/D(s): its force on the cable (N) per metre of the
    /// cable's displacement at it, s in rad/s. A tuned mass: M·s²·(K + C·s)/(M·s² + C·s + K);
    /// a dashpot: K_p + C·s, on a support K_s·(K_p + C·s)/(K_p + K_s + C·s); a spring: K.
    pub fn impedance(&self) -> (Poly, Poly) {
        match *self {
            PassiveKind::Tuned {
                mass_kg: m,
                stiffness_n_per_m: k,
                damping_n_s_per_m: c,
            } => (Poly(vec![0.0, 0.0, m * k, m * c]), Poly(vec![k, c, m])),
            PassiveKind::Dashpot {
                damping_n_s_per_m: c,
                parallel_n_per_m: kp,
                support_n_per_m: None,
            } => (Poly(vec![kp, c]), Poly::constant(1.0)),
            PassiveKind::Dashpot {
                damping_n_s_per_m: c,
                parallel_n_per_m: kp,
                support_n_per_m: Some(ks),
            } => (Poly(vec![ks * kp, ks * c]), Poly(vec![kp + ks, c])),
            PassiveKind::Spring { stiffness_n_per_m } => {
                (Poly::constant(stiffness_n_per_m), Poly::constant(1.0))
            }
        }
    }

    /// Its internal states in the time domain: a tuned mass's y and ẏ, a supported
    /// dashpot's node w.
    pub fn states(&self) -> usize {
        match self {
            PassiveKind::Tuned { .. } => 2,
            PassiveKind::Dashpot {
                support_n_per_m: Some(_),
                ..
            } => 1,
            _ => 0,
        }
    }

    /// Its internal states (the time domain's, in its order) per metre of the cable's
    /// displacement v·e^{st} at it: a tuned mass y = H·v and ẏ = s·H·v with
    /// H = (K + C·s)/(M·s² + C·s + K); a dashpot on a support its node w = (K_p + C·s)/(K_p +
    /// K_s + C·s)·v; none otherwise.
    pub fn states_per_displacement(&self, s: Complex<f64>) -> Vec<Complex<f64>> {
        match *self {
            PassiveKind::Tuned {
                mass_kg: m,
                stiffness_n_per_m: k,
                damping_n_s_per_m: c,
            } => {
                let h = (s.scale(c) + k) / ((s * s).scale(m) + s.scale(c) + k);
                vec![h, s * h]
            }
            PassiveKind::Dashpot {
                damping_n_s_per_m: c,
                parallel_n_per_m: kp,
                support_n_per_m: Some(ks),
            } => vec![(s.scale(c) + kp) / (s.scale(c) + kp + ks)],
            PassiveKind::Dashpot { .. } | PassiveKind::Spring { .. } => Vec::new(),
        }
    }

    /// The energy it stores, J, averaged over a cycle of the harmonic v·e^{st} of the
    /// cable's displacement at it (¼ of stiffness × |extension|², ¼·M·|s·y|²).
    pub fn mean_energy(&self, s: Complex<f64>, v: Complex<f64>) -> f64 {
        let states = self.states_per_displacement(s);
        match *self {
            PassiveKind::Tuned {
                mass_kg: m,
                stiffness_n_per_m: k,
                ..
            } => {
                let (y, dy) = (states[0] * v, states[1] * v);
                0.25 * (m * dy.norm_sqr() + k * (v - y).norm_sqr())
            }
            PassiveKind::Dashpot {
                parallel_n_per_m: kp,
                support_n_per_m: Some(ks),
                ..
            } => {
                let w = states[0] * v;
                0.25 * (ks * w.norm_sqr() + kp * (v - w).norm_sqr())
            }
            PassiveKind::Dashpot {
                parallel_n_per_m: kp,
                support_n_per_m: None,
                ..
            } => 0.25 * kp * v.norm_sqr(),
            PassiveKind::Spring { stiffness_n_per_m } => 0.25 * stiffness_n_per_m * v.norm_sqr(),
        }
    }
}

/// A device list's design as a simulation takes it: the device that carries the element (as
/// a one-device case and design beside the plan), and the others beside it.
#[derive(Clone, Debug)]
pub struct ListDesign {
    /// The element's device (index in file order).
    pub element: usize,
    /// The others, linear as designed: (position r = x/L, the device).
    pub beside: Vec<(f64, PassiveKind)>,
    /// The list's cable modes at the nominal tension: (number, S).
    pub roots: Vec<(usize, crate::model::Complex<f64>)>,
    /// The list's system at the nominal tension.
    pub system: System,
}

/// A device list as simulate takes it: the element goes in the first TMD (or tuned inerter,
/// whose inertance the same equations take as the mass), else the first plain viscous
/// damper; that device becomes a one-device case and design ([`element_case`]), every other
/// device is linear beside it.
pub fn list_element(
    case: &ListCase,
    values: &[Vec<f64>],
    (nominal, nominal_system): (&Spectrum, &System),
    file: &str,
) -> Result<(Case, Design, ListDesign), String> {
    let cable = *case.cable.physical().ok_or_else(|| {
        "simulate needs a physical cable (length_m, mass_per_m, tension_n, diameter_m)".to_string()
    })?;
    let plain = |i: usize| {
        let t = &case.devices[i];
        t.kind == DeviceKind::Viscous
            && t.value(&values[i], VarName::SupportStiffness).is_none()
            && t.value(&values[i], VarName::ParallelStiffness)
                .is_none_or(|k| k == 0.0)
    };
    let n = case.devices.len();
    let element = (0..n)
        .find(|&i| case.devices[i].kind.is_tuned())
        .or_else(|| (0..n).find(|&i| plain(i)))
        .ok_or_else(|| {
            format!(
                "{file}: no device can carry the element: it goes in a TMD, a tuned inerter or a viscous damper without springs"
            )
        })?;
    let one = element_case(case, values, element, file)?;
    let design = Design::nominal(&one, crate::design::scenarios(&one).len());
    let t_over_l = cable.tension_n / cable.length_m;
    let mut beside = Vec::new();
    for (i, t) in case
        .devices
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != element)
    {
        let v = |name: VarName| t.value(&values[i], name);
        let position = v(VarName::Position).expect("every device has a position");
        let kind = match t.kind {
            DeviceKind::Tmd | DeviceKind::Inerter => {
                let tuned = crate::model::PhysicalTmd::from_ratios(
                    &cable,
                    v(VarName::MassRatio)
                        .or(v(VarName::InertanceRatio))
                        .unwrap_or(0.0),
                    v(VarName::FreqRatio).unwrap_or(0.0),
                    v(VarName::DampingRatio).unwrap_or(0.0),
                );
                PassiveKind::Tuned {
                    mass_kg: tuned.mass_kg,
                    stiffness_n_per_m: tuned.stiffness_n_per_m,
                    damping_n_s_per_m: tuned.damping_n_s_per_m,
                }
            }
            DeviceKind::Viscous => PassiveKind::Dashpot {
                damping_n_s_per_m: crate::model::viscous_coefficient_n_s_per_m(
                    &cable,
                    v(VarName::ViscousCoef).unwrap_or(0.0),
                ),
                parallel_n_per_m: v(VarName::ParallelStiffness).unwrap_or(0.0) * t_over_l,
                support_n_per_m: v(VarName::SupportStiffness).map(|k| k * t_over_l),
            },
            DeviceKind::Spring => PassiveKind::Spring {
                stiffness_n_per_m: v(VarName::Stiffness).unwrap_or(0.0) * t_over_l,
            },
            other => {
                return Err(format!(
                    "{file}: {}: a `{other}` device has no physical model yet (simulate and the amplitude study take tmd, inerter, viscous and spring devices)",
                    t.path
                ));
            }
        };
        if matches!(kind, PassiveKind::Dashpot { damping_n_s_per_m, support_n_per_m: Some(_), .. } if damping_n_s_per_m <= 0.0)
        {
            return Err(format!(
                "{file}: {}: a supported dashpot of coefficient 0 is a spring in series; simulate needs its coefficient above 0",
                t.path
            ));
        }
        beside.push((position, kind));
    }
    let roots = (1..=nominal.modes.len())
        .filter_map(|m| nominal.cable(m).and_then(|x| x.s).map(|s| (m, s)))
        .collect();
    Ok((
        one,
        design,
        ListDesign {
            element,
            beside,
            roots,
            system: nominal_system.clone(),
        },
    ))
}

/// The one-device case of a list's element device: the list's checked case's cable and
/// sections, the objective the weakest of the list's cable modes, and the device's values
/// fixed (a tuned inerter's inertance ratio as a TMD's mass ratio: the same equations).
fn element_case(
    case: &ListCase,
    values: &[Vec<f64>],
    element: usize,
    file: &str,
) -> Result<Case, String> {
    use crate::case::{DesignVar, VarSpec};
    use crate::model::{ClosedKind, Objective, ObjectiveKind};
    let t = &case.devices[element];
    let source = format!("{file} ({})", t.path);
    let values = &values[element];
    let get = |name: VarName| t.value(values, name);
    let (kind, vars) = if t.kind == DeviceKind::Viscous {
        let vars = [VarName::Position, VarName::ViscousCoef].map(|n| (n, get(n)));
        (ClosedKind::Viscous, vars.to_vec())
    } else {
        let mass = get(VarName::MassRatio).or(get(VarName::InertanceRatio));
        let vars = vec![
            (VarName::Position, get(VarName::Position)),
            (VarName::MassRatio, mass),
            (VarName::FreqRatio, get(VarName::FreqRatio)),
            (VarName::DampingRatio, get(VarName::DampingRatio)),
        ];
        (ClosedKind::Tmd, vars)
    };
    let vars = vars
        .into_iter()
        .map(|(name, v)| {
            v.map(|v| DesignVar {
                name,
                spec: VarSpec::Fixed(v),
            })
            .ok_or_else(|| format!("{source}: {name} has no value"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    // The list's case is the checked file already (ListCase): no second reading.
    let mut one = case.clone().into_one_device(kind, vars);
    let modes = case.objective.modes.clone();
    one.file.objective = Objective {
        kind: ObjectiveKind::MaxMinDamping,
        weights: vec![1.0; modes.len()],
        modes,
        required_zeta: 0.0,
    };
    Ok(one)
}

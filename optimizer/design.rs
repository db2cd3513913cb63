//! The design a case describes: its tension scenarios and the device's parameters,
//! nondimensional ([`Design`]) and physical ([`PhysicalDesign`]). Below the sweep and the
//! refinement, which choose it, and the time domain and the documents, which take it.
//!
//! Under a tension factor f the physical damper (M, K, C, position) stays fixed while the
//! cable changes: ω0 ∝ √f, so ν becomes ν/√f and a dashpot's ξ_v = C/(2mLω0) becomes ξ_v/√f;
//! μ and η (= C/(2Mω_d), ω_d fixed) do not move;
//! λ² follows the cable (docs/model.md §4). With `adaptive_damping` each scenario has its own η.

mod element;
pub use element::{ListDesign, PassiveKind, list_element};

use crate::case::system::ScenarioCable;
use crate::case::{Case, VarName};
use crate::model::{ClosedKind, Ends};

use crate::model::{CableModel, CableProperties, Closed, Device};
use crate::model::{PhysicalTmd, viscous_coefficient_n_s_per_m};

/// One tension scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// Tension over the nominal tension.
    pub factor: f64,
    /// λ² of the model at this tension: 0 for a bending cable, modelled taut (its own λ²,
    /// at most [`crate::model::limits::MAX_LAMBDA2_WITH_BENDING`], is neglected).
    pub lambda2: f64,
    /// ξ = L√(T/EI) at this tension and the ends, if the cable bends.
    pub bending: Option<(f64, Ends)>,
    /// ν multiplier 1/√f.
    pub nu_scale: f64,
    /// ω0 at this tension, rad/s (if the cable is physical or ω0 was given).
    pub omega0_rad_s: Option<f64>,
    /// Intrinsic cable damping c̄ = c/(mω0) at this tension (c fixed, so c̄ ∝ 1/√f).
    pub intrinsic: f64,
}

/// The scenarios of a case: the cable at each tension as the several-device cases build it
/// ([`ScenarioCable::at`]: λ² 0 with bending, ξ ∝ √f, c̄ ∝ 1/√f), with ν's scale and ω0.
pub fn scenarios(case: &Case) -> Vec<Scenario> {
    case.file
        .tension_factors
        .iter()
        .map(|&f| {
            let cable = cable_at(case, f);
            Scenario {
                factor: f,
                lambda2: cable.lambda2,
                bending: cable.bending,
                nu_scale: 1.0 / f.sqrt(),
                omega0_rad_s: case.file.cable.omega0_at(f),
                intrinsic: cable.intrinsic,
            }
        })
        .collect()
}

fn cable_at(case: &Case, f: f64) -> ScenarioCable {
    ScenarioCable::at(
        &case.file.cable,
        case.file.intrinsic_damping_ratio,
        case.file.bending.as_ref(),
        f,
    )
}

/// c̄ at the nominal tension from the case's bare mode-1 ζ: the bare root S² + c̄S + ω1² = 0
/// has ζ = c̄/(2ω1) (ω1 the beam's with bending).
pub fn intrinsic_at_nominal(case: &Case) -> f64 {
    cable_at(case, 1.0).intrinsic
}

impl Scenario {
    /// The cable model at this tension.
    pub fn model(&self) -> CableModel<f64> {
        CableModel::with_bending(self.lambda2, self.bending)
            .expect("a bending scenario is taut (λ² = 0)")
    }
}

/// Index of the scenario nearest the nominal tension.
pub fn nominal_scenario(scenarios: &[Scenario]) -> usize {
    nearest_nominal(scenarios.iter().map(|s| s.factor))
}

/// Index of the tension factor nearest 1.
pub fn nearest_nominal(factors: impl Iterator<Item = f64>) -> usize {
    factors
        .enumerate()
        .min_by(|a, b| (a.1 - 1.0).abs().total_cmp(&(b.1 - 1.0).abs()))
        .map_or(0, |(i, _)| i)
}

/// A concrete design, nondimensional at the nominal tension: the position and the device's
/// own parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// r1 = x/L.
    pub position: f64,
    /// The device.
    pub device: DeviceDesign,
}

/// The parameters of a designed device, one variant per kind.
#[derive(Clone, Debug, PartialEq)]
pub enum DeviceDesign {
    /// A TMD-MR.
    Tmd {
        /// μ = M/(mL).
        mass_ratio: f64,
        /// ν at the nominal tension.
        freq_ratio: f64,
        /// η: one value, or one per scenario with adaptive damping.
        damping_ratio: Vec<f64>,
    },
    /// A viscous dashpot to ground.
    Viscous {
        /// ξ_v at the nominal tension.
        viscous_coef: f64,
    },
}

impl Design {
    /// The design at the case's nominal values (a fixed variable's value, a free one's
    /// nominal), with `etas` damping ratios of a TMD (one, or one per scenario).
    pub fn nominal(case: &Case, etas: usize) -> Design {
        let nominal = |name: VarName| case.var(name).map_or(0.0, |v| v.spec.nominal());
        Design {
            position: nominal(VarName::Position),
            device: match case.device {
                ClosedKind::Tmd => DeviceDesign::Tmd {
                    mass_ratio: nominal(VarName::MassRatio),
                    freq_ratio: nominal(VarName::FreqRatio),
                    damping_ratio: vec![nominal(VarName::DampingRatio); etas],
                },
                ClosedKind::Viscous => DeviceDesign::Viscous {
                    viscous_coef: nominal(VarName::ViscousCoef),
                },
            },
        }
    }

    /// The device kind.
    pub fn kind(&self) -> ClosedKind {
        match self.device {
            DeviceDesign::Tmd { .. } => ClosedKind::Tmd,
            DeviceDesign::Viscous { .. } => ClosedKind::Viscous,
        }
    }

    /// μ of a TMD.
    pub fn mass_ratio(&self) -> Option<f64> {
        match self.device {
            DeviceDesign::Tmd { mass_ratio, .. } => Some(mass_ratio),
            DeviceDesign::Viscous { .. } => None,
        }
    }

    /// ν of a TMD at the nominal tension.
    pub fn freq_ratio(&self) -> Option<f64> {
        match self.device {
            DeviceDesign::Tmd { freq_ratio, .. } => Some(freq_ratio),
            DeviceDesign::Viscous { .. } => None,
        }
    }

    /// η of a TMD in scenario `s`.
    pub fn eta(&self, s: usize) -> Option<f64> {
        match &self.device {
            DeviceDesign::Tmd { damping_ratio, .. } => Some(if damping_ratio.len() == 1 {
                damping_ratio[0]
            } else {
                damping_ratio[s]
            }),
            DeviceDesign::Viscous { .. } => None,
        }
    }

    /// The damping ratio of scenario `s` whatever the kind: η of a TMD, ξ_v of a dashpot (the
    /// ratio the damping coefficient C is proportional to).
    pub fn damping_ratio(&self, s: usize) -> f64 {
        match self.device {
            DeviceDesign::Tmd { .. } => self.eta(s).expect("a TMD has η"),
            DeviceDesign::Viscous { viscous_coef } => viscous_coef,
        }
    }

    /// The value of a design variable (`scenario`: the one of an adaptive η), if the device
    /// has it.
    pub fn var(&self, var: VarName, scenario: Option<usize>) -> Option<f64> {
        match (var, &self.device) {
            (VarName::Position, _) => Some(self.position),
            (VarName::MassRatio, DeviceDesign::Tmd { mass_ratio, .. }) => Some(*mass_ratio),
            (VarName::FreqRatio, DeviceDesign::Tmd { freq_ratio, .. }) => Some(*freq_ratio),
            (VarName::DampingRatio, DeviceDesign::Tmd { .. }) => self.eta(scenario.unwrap_or(0)),
            (VarName::ViscousCoef, DeviceDesign::Viscous { viscous_coef }) => Some(*viscous_coef),
            _ => None,
        }
    }

    /// Sets a design variable (every scenario's η when `scenario` is `None`); variables the
    /// device does not have are ignored.
    pub fn set_var(&mut self, var: VarName, scenario: Option<usize>, value: f64) {
        match (var, &mut self.device) {
            (VarName::Position, _) => self.position = value,
            (VarName::MassRatio, DeviceDesign::Tmd { mass_ratio, .. }) => *mass_ratio = value,
            (VarName::FreqRatio, DeviceDesign::Tmd { freq_ratio, .. }) => *freq_ratio = value,
            (VarName::DampingRatio, DeviceDesign::Tmd { damping_ratio, .. }) => match scenario {
                None => damping_ratio.iter_mut().for_each(|e| *e = value),
                Some(s) => damping_ratio[s] = value,
            },
            (VarName::ViscousCoef, DeviceDesign::Viscous { viscous_coef }) => *viscous_coef = value,
            _ => {}
        }
    }

    /// The same design with every scenario's damping coefficient times `k` (η or ξ_v × k).
    pub fn damping_scaled(&self, k: f64) -> Design {
        let mut out = self.clone();
        match &mut out.device {
            DeviceDesign::Tmd { damping_ratio, .. } => {
                damping_ratio.iter_mut().for_each(|e| *e *= k)
            }
            DeviceDesign::Viscous { viscous_coef } => *viscous_coef *= k,
        }
        out
    }

    /// A TMD with a spring k² times stiffer (ν·k) and M, C unchanged (η/k); a dashpot as is.
    pub fn detuned(&self, k: f64) -> Design {
        let mut out = self.clone();
        if let DeviceDesign::Tmd {
            freq_ratio,
            damping_ratio,
            ..
        } = &mut out.device
        {
            *freq_ratio *= k;
            damping_ratio.iter_mut().for_each(|e| *e /= k);
        }
        out
    }

    /// The same design at another position.
    pub fn at_position(&self, position: f64) -> Design {
        Design {
            position,
            device: self.device.clone(),
        }
    }
}

/// A design in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicalDesign {
    /// Distance from the lower anchorage, m.
    pub position_m: f64,
    /// TMD mass, kg.
    pub mass_kg: Option<f64>,
    /// TMD spring rate, N/m.
    pub stiffness_n_per_m: Option<f64>,
    /// Dashpot coefficient (TMD or viscous), N·s/m.
    pub damping_n_s_per_m: f64,
    /// TMD natural frequency, Hz.
    pub frequency_hz: Option<f64>,
}

impl Design {
    /// The physical values of the design in scenario `s` on `cable` (its nominal tension:
    /// the damper as built).
    pub fn physical(&self, cable: &CableProperties, s: usize) -> PhysicalDesign {
        let position_m = self.position * cable.length_m;
        match &self.device {
            DeviceDesign::Tmd {
                mass_ratio,
                freq_ratio,
                ..
            } => {
                let tmd = PhysicalTmd::from_ratios(
                    cable,
                    *mass_ratio,
                    *freq_ratio,
                    self.damping_ratio(s),
                );
                PhysicalDesign {
                    position_m,
                    mass_kg: Some(tmd.mass_kg),
                    stiffness_n_per_m: Some(tmd.stiffness_n_per_m),
                    damping_n_s_per_m: tmd.damping_n_s_per_m,
                    frequency_hz: Some(
                        tmd.natural_frequency_rad_s() / (2.0 * std::f64::consts::PI),
                    ),
                }
            }
            DeviceDesign::Viscous { viscous_coef } => PhysicalDesign {
                position_m,
                mass_kg: None,
                stiffness_n_per_m: None,
                damping_n_s_per_m: viscous_coefficient_n_s_per_m(cable, *viscous_coef),
                frequency_hz: None,
            },
        }
    }

    /// The system of the design in scenario `s`: the physical damper as built, on the cable
    /// at that tension (ν and ξ_v follow ω0).
    pub fn system(&self, scenario: &Scenario, s: usize) -> Closed<f64> {
        let design = self;
        let device = match &design.device {
            DeviceDesign::Tmd {
                mass_ratio,
                freq_ratio,
                ..
            } => Device::Tmd {
                mass_ratio: *mass_ratio,
                freq_ratio: freq_ratio * scenario.nu_scale,
                damping_ratio: design.eta(s).expect("a TMD has η"),
            },
            DeviceDesign::Viscous { viscous_coef } => Device::Viscous {
                coef: viscous_coef * scenario.nu_scale,
            },
        };
        Closed::new(scenario.model(), device, design.position).with_intrinsic(scenario.intrinsic)
    }
}

/// The physical values of a design in scenario `s` (None for a nondimensional cable).
pub fn physical(case: &Case, design: &Design, s: usize) -> Option<PhysicalDesign> {
    case.file
        .cable
        .physical()
        .map(|cable| design.physical(cable, s))
}

//! A case as an optimisation problem: tension scenarios, the design in nondimensional
//! parameters, and the free coordinates scaled to the unit cube.
//!
//! Under a tension factor f the physical damper (M, K, C, position) stays fixed while the
//! cable changes: ω0 ∝ √f, so ν becomes ν/√f and a dashpot's ξ_v = C/(2mLω0) becomes ξ_v/√f;
//! μ and η (= C/(2Mω_d), ω_d fixed) do not move;
//! λ² follows the cable (MODEL.md §4). With `adaptive_damping` each scenario has its own η.

use crate::case::{Case, VarName, VarSpec};
use crate::model::DeviceKind;
use crate::model::{CableModel, Device, System};

/// One tension scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// Tension over the nominal tension.
    pub factor: f64,
    /// λ² at this tension.
    pub lambda2: f64,
    /// ν multiplier 1/√f.
    pub nu_scale: f64,
    /// ω0 at this tension, rad/s (if the cable is physical or ω0 was given).
    pub omega0_rad_s: Option<f64>,
}

/// The scenarios of a case.
pub fn scenarios(case: &Case) -> Vec<Scenario> {
    case.tension_factors
        .iter()
        .map(|&f| Scenario {
            factor: f,
            lambda2: case.cable.lambda2_at(f),
            nu_scale: 1.0 / f.sqrt(),
            omega0_rad_s: case.cable.omega0_at(f),
        })
        .collect()
}

/// Index of the scenario nearest the nominal tension.
pub fn nominal_scenario(scenarios: &[Scenario]) -> usize {
    scenarios
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1.factor - 1.0)
                .abs()
                .total_cmp(&(b.1.factor - 1.0).abs())
        })
        .map_or(0, |(i, _)| i)
}

/// A concrete design, nondimensional at the nominal tension.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// r1.
    pub position: f64,
    /// μ (TMD).
    pub mass_ratio: f64,
    /// ν at the nominal tension (TMD).
    pub freq_ratio: f64,
    /// η: one value, or one per scenario with adaptive damping (TMD).
    pub damping_ratio: Vec<f64>,
    /// ξ_v (viscous).
    pub viscous_coef: f64,
}

impl Design {
    /// η in scenario `s`.
    pub fn eta(&self, s: usize) -> f64 {
        if self.damping_ratio.len() == 1 {
            self.damping_ratio[0]
        } else {
            self.damping_ratio[s]
        }
    }
}

/// The system of a design in one scenario.
pub fn system(case: &Case, scenario: &Scenario, design: &Design, s: usize) -> System<f64> {
    let device = match case.device {
        DeviceKind::Tmd => Device::Tmd {
            mass_ratio: design.mass_ratio,
            freq_ratio: design.freq_ratio * scenario.nu_scale,
            damping_ratio: design.eta(s),
        },
        DeviceKind::Viscous => Device::Viscous {
            coef: design.viscous_coef * scenario.nu_scale,
        },
    };
    System::new(
        CableModel::from_lambda2(scenario.lambda2),
        device,
        design.position,
    )
}

/// One free coordinate u ∈ [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coord {
    /// The variable.
    pub var: VarName,
    /// The scenario it belongs to (adaptive η), or `None` if shared.
    pub scenario: Option<usize>,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Logarithmic scaling (wide positive ranges of η or ξ_v).
    pub log: bool,
}

impl Coord {
    /// The parameter at u.
    pub fn value(&self, u: f64) -> f64 {
        if self.log {
            self.lo * (self.hi / self.lo).powf(u)
        } else {
            self.lo + (self.hi - self.lo) * u
        }
    }
    /// u of a parameter value.
    pub fn unit(&self, value: f64) -> f64 {
        let u = if self.log {
            (value / self.lo).ln() / (self.hi / self.lo).ln()
        } else {
            (value - self.lo) / (self.hi - self.lo)
        };
        u.clamp(0.0, 1.0)
    }
    /// dp/du at u.
    pub fn slope(&self, u: f64) -> f64 {
        if self.log {
            self.value(u) * (self.hi / self.lo).ln()
        } else {
            self.hi - self.lo
        }
    }
}

/// The free coordinates of a case.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinates {
    /// In order: shared variables in slot order, then one η per scenario if adaptive.
    pub coords: Vec<Coord>,
    fixed: Design,
    scenarios: usize,
}

fn is_log(var: VarName, lo: f64, hi: f64) -> bool {
    matches!(var, VarName::DampingRatio | VarName::ViscousCoef) && lo > 0.0 && hi / lo >= 10.0
}

impl Coordinates {
    /// The coordinates of a case with `scenarios` scenarios.
    pub fn new(case: &Case, scenarios: usize) -> Self {
        let nominal = |name: VarName| case.var(name).map_or(0.0, |v| v.spec.nominal());
        let adaptive = case.adaptive_damping;
        let etas = if adaptive { scenarios } else { 1 };
        let fixed = Design {
            position: nominal(VarName::Position),
            mass_ratio: nominal(VarName::MassRatio),
            freq_ratio: nominal(VarName::FreqRatio),
            damping_ratio: vec![nominal(VarName::DampingRatio); etas],
            viscous_coef: nominal(VarName::ViscousCoef),
        };
        let mut coords = Vec::new();
        for v in &case.vars {
            let VarSpec::Free { lo, hi } = v.spec else {
                continue;
            };
            if adaptive && v.name == VarName::DampingRatio {
                continue;
            }
            coords.push(Coord {
                var: v.name,
                scenario: None,
                lo,
                hi,
                log: is_log(v.name, lo, hi),
            });
        }
        if adaptive
            && let Some(VarSpec::Free { lo, hi }) = case.var(VarName::DampingRatio).map(|v| v.spec)
        {
            for s in 0..scenarios {
                coords.push(Coord {
                    var: VarName::DampingRatio,
                    scenario: Some(s),
                    lo,
                    hi,
                    log: is_log(VarName::DampingRatio, lo, hi),
                });
            }
        }
        Self {
            coords,
            fixed,
            scenarios,
        }
    }

    /// Number of coordinates.
    pub fn len(&self) -> usize {
        self.coords.len()
    }

    /// Whether there is nothing to optimise.
    pub fn is_empty(&self) -> bool {
        self.coords.is_empty()
    }

    /// The design at u.
    pub fn design(&self, u: &[f64]) -> Design {
        let mut d = self.fixed.clone();
        for (c, &x) in self.coords.iter().zip(u) {
            let v = c.value(x.clamp(0.0, 1.0));
            match (c.var, c.scenario) {
                (VarName::Position, _) => d.position = v,
                (VarName::MassRatio, _) => d.mass_ratio = v,
                (VarName::FreqRatio, _) => d.freq_ratio = v,
                (VarName::DampingRatio, None) => d.damping_ratio = vec![v; d.damping_ratio.len()],
                (VarName::DampingRatio, Some(s)) => d.damping_ratio[s] = v,
                (VarName::ViscousCoef, _) => d.viscous_coef = v,
            }
        }
        d
    }

    /// u of a design.
    pub fn unit(&self, design: &Design) -> Vec<f64> {
        self.coords
            .iter()
            .map(|c| {
                let v = match (c.var, c.scenario) {
                    (VarName::Position, _) => design.position,
                    (VarName::MassRatio, _) => design.mass_ratio,
                    (VarName::FreqRatio, _) => design.freq_ratio,
                    (VarName::DampingRatio, None) => design.damping_ratio[0],
                    (VarName::DampingRatio, Some(s)) => design.damping_ratio[s],
                    (VarName::ViscousCoef, _) => design.viscous_coef,
                };
                c.unit(v)
            })
            .collect()
    }

    /// Scenarios the coordinates were built for.
    pub fn scenarios(&self) -> usize {
        self.scenarios
    }
}

//! A case as an optimisation problem: the free coordinates of its design ([`crate::design`])
//! scaled to the unit cube.

use crate::case::{Case, VarName, VarSpec};
pub use crate::design::{
    Design, DeviceDesign, PhysicalDesign, Scenario, intrinsic_at_nominal, nearest_nominal,
    nominal_scenario, scenarios,
};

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
    /// Its map from the unit interval.
    pub fn scale(&self) -> Scale {
        Scale {
            lo: self.lo,
            hi: self.hi,
            log: self.log,
        }
    }
    /// The parameter at u.
    pub fn value(&self, u: f64) -> f64 {
        self.scale().value(u)
    }
    /// u of a parameter value.
    pub fn unit(&self, value: f64) -> f64 {
        self.scale().unit(value)
    }
    /// dp/du at u.
    pub fn slope(&self, u: f64) -> f64 {
        self.scale().slope(u)
    }
}

/// A free parameter's map from u ∈ [0, 1] to [lo, hi], linear or logarithmic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Logarithmic (a wide positive range).
    pub log: bool,
}

impl Scale {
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
        let adaptive = case.file.adaptive_damping;
        let etas = if adaptive { scenarios } else { 1 };
        let fixed = Design::nominal(case, etas);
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
            d.set_var(c.var, c.scenario, c.value(x.clamp(0.0, 1.0)));
        }
        d
    }

    /// u of a design.
    pub fn unit(&self, design: &Design) -> Vec<f64> {
        self.coords
            .iter()
            .map(|c| {
                let v = design
                    .var(c.var, c.scenario)
                    .expect("coordinates are variables of the case's device");
                c.unit(v)
            })
            .collect()
    }

    /// Scenarios the coordinates were built for.
    pub fn scenarios(&self) -> usize {
        self.scenarios
    }
}

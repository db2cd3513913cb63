//! The design-space grid: five axes, each a single value, a linear range or a log range, and
//! the flat point index that both backends decode on their own (the points are never
//! uploaded one by one).
//!
//! Axis slots, slowest-varying first: λ², position, then three device axes. A TMD uses them
//! for (μ, ν, η); a viscous damper leaves the first two at one value and puts ξ_v last, so the
//! fastest-varying axis always carries a device parameter (warm starts follow it). Each value
//! of the first slot is one cable: its λ² and, for a tensioned beam, its bending (ξ and the
//! end conditions; λ² is then 0).

use crate::model::limits::MAX_AXIS_VALUES;
use crate::model::{CableModel, ClosedKind, Dashpot, Ends};
use std::fmt;

/// How one axis is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AxisSpec {
    /// One value.
    Single(f64),
    /// `a:b:n`, n ≥ 1 points from a to b inclusive.
    Linear {
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Number of points.
        count: usize,
    },
    /// `log:a:b:n`, n ≥ 1 points geometrically spaced from a to b (a, b > 0).
    Log {
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Number of points.
        count: usize,
    },
}

/// Why an axis could not be parsed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct AxisError(pub String);

impl AxisSpec {
    /// Parses `v`, `a:b:n` or `log:a:b:n`.
    pub fn parse(text: &str) -> Result<Self, AxisError> {
        let err = |why: &str| AxisError(format!("`{text}`: {why}"));
        let number = |s: &str| -> Result<f64, AxisError> {
            let v: f64 = s
                .trim()
                .parse()
                .map_err(|_| err(&format!("`{s}` is not a number")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(err(&format!("{s} is not finite")))
            }
        };
        let count = |s: &str| -> Result<usize, AxisError> {
            let n: usize = s
                .trim()
                .parse()
                .map_err(|_| err(&format!("`{s}` is not a point count")))?;
            if n == 0 {
                Err(err("the point count n must be at least 1"))
            } else if n > MAX_AXIS_VALUES {
                Err(err(&format!(
                    "{n} values on one axis: at most {MAX_AXIS_VALUES} (spread the points over more axes, or sweep in parts)"
                )))
            } else {
                Ok(n)
            }
        };
        let parts: Vec<&str> = text.split(':').collect();
        match parts.as_slice() {
            [v] => Ok(AxisSpec::Single(number(v)?)),
            [a, b, n] => Ok(AxisSpec::Linear {
                from: number(a)?,
                to: number(b)?,
                count: count(n)?,
            }),
            [tag, a, b, n] if tag.trim().eq_ignore_ascii_case("log") => {
                let (from, to) = (number(a)?, number(b)?);
                if from <= 0.0 || to <= 0.0 {
                    return Err(err("a log range needs a > 0 and b > 0"));
                }
                Ok(AxisSpec::Log {
                    from,
                    to,
                    count: count(n)?,
                })
            }
            _ => Err(err("expected a value, `a:b:n` or `log:a:b:n`")),
        }
    }

    /// Number of points.
    pub fn count(&self) -> usize {
        match *self {
            AxisSpec::Single(_) => 1,
            AxisSpec::Linear { count, .. } | AxisSpec::Log { count, .. } => count,
        }
    }

    /// The values, in order.
    pub fn values(&self) -> Vec<f64> {
        match *self {
            AxisSpec::Single(v) => vec![v],
            AxisSpec::Linear { from, to, count } => (0..count)
                .map(|i| {
                    if count == 1 {
                        from
                    } else {
                        from + (to - from) * i as f64 / (count - 1) as f64
                    }
                })
                .collect(),
            AxisSpec::Log { from, to, count } => (0..count)
                .map(|i| {
                    if count == 1 {
                        from
                    } else {
                        from * (to / from).powf(i as f64 / (count - 1) as f64)
                    }
                })
                .collect(),
        }
    }

    /// The first and the last value (every value lies between them), without making them.
    pub fn ends(&self) -> (f64, f64) {
        match *self {
            AxisSpec::Single(v) => (v, v),
            AxisSpec::Linear { from, to, count } | AxisSpec::Log { from, to, count } => {
                (from, if count == 1 { from } else { to })
            }
        }
    }
}

impl fmt::Display for AxisSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            AxisSpec::Single(v) => write!(f, "{v}"),
            AxisSpec::Linear { from, to, count } => write!(f, "{from}:{to}:{count}"),
            AxisSpec::Log { from, to, count } => write!(f, "log:{from}:{to}:{count}"),
        }
    }
}

/// Number of axis slots.
pub const AXES: usize = 5;
/// Slot of λ² (slowest).
pub const SLOT_LAMBDA2: usize = 0;
/// Slot of the position.
pub const SLOT_POSITION: usize = 1;
/// Slot of a TMD's μ.
pub const SLOT_MASS_RATIO: usize = 2;
/// Slot of a TMD's ν.
pub const SLOT_FREQ_RATIO: usize = 3;
/// Slot of the damping ratio: a TMD's η or a dashpot's ξ_v (the fastest axis).
pub const SLOT_DAMPING: usize = 4;

/// The named design axis in each slot, for a device.
pub fn axis_names(device: ClosedKind) -> [&'static str; AXES] {
    match device {
        ClosedKind::Tmd => [
            "lambda2",
            "position",
            "mass_ratio",
            "freq_ratio",
            "damping_ratio",
        ],
        ClosedKind::Viscous => [
            "lambda2",
            "position",
            "unused_a",
            "unused_b",
            "viscous_coef",
        ],
    }
}

/// Slots that carry a design axis for a device (a viscous damper leaves two unused).
pub fn used_slots(device: ClosedKind) -> &'static [usize] {
    match device {
        ClosedKind::Tmd => &[
            SLOT_LAMBDA2,
            SLOT_POSITION,
            SLOT_MASS_RATIO,
            SLOT_FREQ_RATIO,
            SLOT_DAMPING,
        ],
        ClosedKind::Viscous => &[SLOT_LAMBDA2, SLOT_POSITION, SLOT_DAMPING],
    }
}

/// A grid over the five slots.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// The device.
    pub device: ClosedKind,
    values: [Vec<f64>; AXES],
    /// Bending (ξ, ends) of each first-slot cable; empty: no cable bends.
    bending: Vec<Option<(f64, Ends)>>,
    /// Intrinsic damping c̄ of each first-slot cable; empty: none has any.
    intrinsic: Vec<f64>,
    /// A second device on each first-slot cable, a grounded dashpot (docs/model.md §9's pair
    /// "TMD anywhere + viscous near the anchorage"); empty: none has one.
    dashpots: Vec<Option<Dashpot<f64>>>,
    /// A viscous damper's support stiffness k̄_s = k·L/T in series on each first-slot cable
    /// (`Device::SupportedViscous`); empty: every support is rigid.
    supports: Vec<Option<f64>>,
}

impl Grid {
    /// A grid from per-slot axis specs.
    pub fn new(device: ClosedKind, axes: [AxisSpec; AXES]) -> Self {
        Self {
            device,
            values: axes.map(|a| a.values()),
            bending: Vec::new(),
            intrinsic: Vec::new(),
            dashpots: Vec::new(),
            supports: Vec::new(),
        }
    }

    /// The same grid with explicit values in one slot (the λ² of every cable of a bridge).
    /// New λ² values drop any bending set before.
    pub fn with_slot_values(mut self, slot: usize, values: Vec<f64>) -> Self {
        assert!(!values.is_empty(), "a slot needs at least one value");
        self.values[slot] = values;
        if slot == SLOT_LAMBDA2 {
            self.bending.clear();
            self.intrinsic.clear();
            self.dashpots.clear();
            self.supports.clear();
        }
        self
    }

    /// The same grid with intrinsic cable damping c̄ for each first-slot cable (string or
    /// sagging cable; the GPU kernels do not model it, [`Grid::has_intrinsic`]).
    pub fn with_intrinsic(mut self, intrinsic: Vec<f64>) -> Self {
        self.intrinsic = self.per_cable(intrinsic, |&c| c != 0.0);
        self
    }

    /// One entry per first-slot cable, kept only where some cable has one (`set`); empty
    /// otherwise, so that the kernels and the reports see no such cable at all.
    fn per_cable<T>(&self, entries: Vec<T>, set: impl Fn(&T) -> bool) -> Vec<T> {
        assert_eq!(
            entries.len(),
            self.values[SLOT_LAMBDA2].len(),
            "one entry per cable"
        );
        if entries.iter().any(set) {
            entries
        } else {
            Vec::new()
        }
    }

    /// Intrinsic damping c̄ of first-slot cable `i`.
    pub fn intrinsic(&self, i: usize) -> f64 {
        self.intrinsic.get(i).copied().unwrap_or(0.0)
    }

    /// Whether any cable has intrinsic damping.
    pub fn has_intrinsic(&self) -> bool {
        !self.intrinsic.is_empty()
    }

    /// The same grid with a grounded dashpot beside the device on each first-slot cable
    /// (`None`: none on that cable). String and sagging cable without intrinsic damping, each
    /// dashpot [`Dashpot::is_valid`] ([`crate::model::Closed::with_dashpot`]).
    pub fn with_dashpots(mut self, dashpots: Vec<Option<Dashpot<f64>>>) -> Self {
        let dashpots = self.per_cable(dashpots, Option::is_some);
        for (i, d) in dashpots.iter().enumerate() {
            if let Some(d) = d {
                assert!(
                    self.bending(i).is_none() && self.intrinsic(i) == 0.0,
                    "a dashpot pair is modelled on the string and the sagging cable"
                );
                assert!(d.is_valid(), "dashpot {d:?} out of range");
            }
        }
        self.dashpots = dashpots;
        self
    }

    /// The dashpot beside the device on first-slot cable `i`, if any.
    pub fn dashpot(&self, i: usize) -> Option<Dashpot<f64>> {
        self.dashpots.get(i).copied().flatten()
    }

    /// Whether any cable has a second dashpot.
    pub fn has_dashpots(&self) -> bool {
        !self.dashpots.is_empty()
    }

    /// The same viscous grid with the damper on a support of stiffness k̄_s > 0 (finite) in
    /// series on each first-slot cable (`None`: a rigid support).
    pub fn with_supports(mut self, supports: Vec<Option<f64>>) -> Self {
        assert_eq!(
            self.device,
            ClosedKind::Viscous,
            "a support carries a viscous damper"
        );
        assert!(
            supports.iter().flatten().all(|&k| k > 0.0 && k.is_finite()),
            "support stiffnesses positive and finite: {supports:?}"
        );
        self.supports = self.per_cable(supports, Option::is_some);
        self
    }

    /// Whether any cable's viscous damper sits on a flexible support.
    pub fn has_supports(&self) -> bool {
        !self.supports.is_empty()
    }

    /// The viscous damper's support stiffness on first-slot cable `i` (`None`: rigid).
    pub fn support(&self, i: usize) -> Option<f64> {
        self.supports.get(i).copied().flatten()
    }

    /// The same grid with bending for each first-slot cable (whose λ² must be 0: the beam is
    /// modelled taut).
    pub fn with_bending(mut self, bending: Vec<Option<(f64, Ends)>>) -> Self {
        let bending = self.per_cable(bending, Option::is_some);
        for (b, &l) in bending.iter().zip(&self.values[SLOT_LAMBDA2]) {
            assert!(b.is_none() || l == 0.0, "a bending cable is taut (λ² = 0)");
        }
        self.bending = bending;
        self
    }

    /// Bending of first-slot cable `i`.
    pub fn bending(&self, i: usize) -> Option<(f64, Ends)> {
        self.bending.get(i).copied().flatten()
    }

    /// The ends every bending cable shares, if any cable bends and all have the same.
    pub fn common_ends(&self) -> Option<Ends> {
        let mut ends = self.bending.iter().flatten().map(|&(_, e)| e);
        let first = ends.next()?;
        ends.all(|e| e == first).then_some(first)
    }

    /// Whether any cable bends.
    pub fn has_bending(&self) -> bool {
        !self.bending.is_empty()
    }

    /// The model of first-slot cable `i`.
    pub fn cable_model(&self, i: usize) -> CableModel<f64> {
        let lambda2 = self.values[SLOT_LAMBDA2][i];
        CableModel::with_bending(lambda2, self.bending(i)).expect("checked by with_bending")
    }

    /// Total number of points (saturating at `u64::MAX`; see [`Grid::checked_points`]).
    pub fn points(&self) -> u64 {
        self.checked_points().unwrap_or(u64::MAX)
    }

    /// Total number of points, `None` if it overflows 64 bits.
    pub fn checked_points(&self) -> Option<u64> {
        self.values
            .iter()
            .try_fold(1u64, |acc, v| acc.checked_mul(v.len() as u64))
    }

    /// Values of one slot.
    pub fn values(&self, slot: usize) -> &[f64] {
        &self.values[slot]
    }

    /// Number of values of each slot.
    pub fn counts(&self) -> [usize; AXES] {
        std::array::from_fn(|k| self.values[k].len())
    }

    /// Per-slot indices of a flat point index (mixed radix, last slot fastest).
    pub fn digits(&self, mut index: u64) -> [usize; AXES] {
        let counts = self.counts();
        let mut digits = [0; AXES];
        for k in (0..AXES).rev() {
            let n = counts[k] as u64;
            digits[k] = (index % n) as usize;
            index /= n;
        }
        digits
    }

    /// The flat index of per-slot indices.
    pub fn index_of(&self, digits: &[usize; AXES]) -> u64 {
        let counts = self.counts();
        digits
            .iter()
            .zip(counts)
            .fold(0u64, |acc, (&d, n)| acc * n as u64 + d as u64)
    }

    /// Slot values at a flat index.
    pub fn point(&self, index: u64) -> [f64; AXES] {
        let d = self.digits(index);
        std::array::from_fn(|k| self.values[k][d[k]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_ends_are_those_every_bending_cable_shares() {
        let grid = |bending: Vec<Option<(f64, Ends)>>| {
            let axes = [0.0, 0.3, 0.02, 1.0, 0.1].map(AxisSpec::Single);
            Grid::new(ClosedKind::Tmd, axes)
                .with_slot_values(SLOT_LAMBDA2, vec![0.0; bending.len()])
                .with_bending(bending)
        };
        let (c, h) = (Some((20.0, Ends::Clamped)), Some((300.0, Ends::Hinged)));
        assert_eq!(grid(vec![c, None, c]).common_ends(), Some(Ends::Clamped));
        assert_eq!(grid(vec![None, h]).common_ends(), Some(Ends::Hinged));
        assert_eq!(grid(vec![c, h]).common_ends(), None);
        assert_eq!(grid(vec![None, None]).common_ends(), None);
    }

    #[test]
    fn parses_the_three_forms() {
        assert_eq!(AxisSpec::parse("0.5"), Ok(AxisSpec::Single(0.5)));
        assert_eq!(AxisSpec::parse("0.8:1.2:41").unwrap().count(), 41);
        let log = AxisSpec::parse("log:0.01:1:3").unwrap();
        let v = log.values();
        assert!((v[1] - 0.1).abs() < 1e-15 && (v[2] - 1.0).abs() < 1e-15);
        assert!(
            AxisSpec::parse("0:1:0")
                .unwrap_err()
                .0
                .contains("at least 1")
        );
        assert!(AxisSpec::parse("log:0:1:5").is_err());
        assert!(AxisSpec::parse("a:b").is_err());
        assert!(AxisSpec::parse("nan").is_err());
    }

    #[test]
    fn flat_index_round_trips() {
        let g = Grid::new(
            ClosedKind::Tmd,
            [
                AxisSpec::Single(0.0),
                AxisSpec::parse("0.1:0.5:3").unwrap(),
                AxisSpec::parse("0.01:0.05:5").unwrap(),
                AxisSpec::parse("0.9:1.1:7").unwrap(),
                AxisSpec::parse("log:0.01:1:11").unwrap(),
            ],
        );
        assert_eq!(g.points(), 3 * 5 * 7 * 11);
        for i in [0, 1, 10, 11, 384, g.points() - 1] {
            assert_eq!(g.index_of(&g.digits(i)), i);
        }
        // The last slot varies fastest.
        assert_eq!(g.digits(1), [0, 0, 0, 0, 1]);
        assert_eq!(g.digits(11), [0, 0, 0, 1, 0]);
    }
}

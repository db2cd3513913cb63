//! One sweep as both backends see it: the tables of slot values, how flat indices become
//! points (a grid, or seeded random picks for benchmarks), the number of modes, the objective,
//! and the bare-cable roots per cable of the first slot (computed once on the host).

use super::grid::{
    AXES, Grid, SLOT_DAMPING, SLOT_FREQ_RATIO, SLOT_LAMBDA2, SLOT_MASS_RATIO, SLOT_POSITION,
};
use super::point::MAX_MODES;
use crate::model::{Closed, ClosedKind, Device, Objective, ObjectiveKind, Real, bare_modes};

/// How a flat index becomes a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// Mixed radix over the slot tables, last slot fastest.
    Grid,
    /// Each slot's table index drawn by a counter-based hash of (index, slot, seed): the same
    /// points on every backend, bit for bit.
    Random {
        /// The seed.
        seed: u32,
    },
}

/// The PCG generator's multiplier (O'Neill 2014, 32-bit LCG).
pub const PCG_MULTIPLIER: u32 = 747_796_405;
/// The PCG generator's increment.
pub const PCG_INCREMENT: u32 = 2_891_336_453;
/// The RXS-M-XS output permutation: state bits that select the shift …
pub const PCG_SELECT_SHIFT: u32 = 28;
/// … added to this base shift …
pub const PCG_BASE_SHIFT: u32 = 4;
/// … its multiplier …
pub const PCG_OUTPUT_MULTIPLIER: u32 = 277_803_737;
/// … and its final shift.
pub const PCG_OUTPUT_SHIFT: u32 = 22;
/// Bits of a hash [`scale_to`] keeps (tables of up to 2^16 values).
pub const SCALE_BITS: u32 = 16;

/// A 32-bit integer hash (PCG output permutation), mirrored in WGSL as `hash32`.
#[inline(always)]
pub fn hash32(x: u32) -> u32 {
    let state = x.wrapping_mul(PCG_MULTIPLIER).wrapping_add(PCG_INCREMENT);
    let word = ((state >> ((state >> PCG_SELECT_SHIFT) + PCG_BASE_SHIFT)) ^ state)
        .wrapping_mul(PCG_OUTPUT_MULTIPLIER);
    (word >> PCG_OUTPUT_SHIFT) ^ word
}

/// Maps a 32-bit hash to 0..n by its top [`SCALE_BITS`] bits (a multiply and a shift: no
/// integer division, which SIMD hardware lacks). Tables up to 65 536 values.
#[inline(always)]
pub fn scale_to(hash: u32, n: u32) -> u32 {
    ((hash >> SCALE_BITS) * n) >> SCALE_BITS
}

/// Everything that defines a sweep's points and what is computed at each.
#[derive(Clone, Debug)]
pub struct SweepJob {
    /// Slot tables (the grid's axes, or fine tables to draw random points from).
    pub grid: Grid,
    /// Grid or random points.
    pub sampling: Sampling,
    /// Number of points.
    pub points: u64,
    /// Cable modes N per point.
    pub modes: usize,
    /// What is maximised.
    pub objective: Objective,
    /// How many best points to keep.
    pub top_k: usize,
    /// Bare-cable frequencies (N + 1 of them) for each cable of the first slot.
    pub bare: Vec<Vec<f64>>,
}

impl SweepJob {
    /// A job; computes the bare-cable roots for every cable.
    pub fn new(
        grid: Grid,
        sampling: Sampling,
        points: u64,
        modes: usize,
        objective: Objective,
        top_k: usize,
    ) -> Self {
        assert!((1..=MAX_MODES).contains(&modes));
        assert!(
            objective.kind != ObjectiveKind::MinMass,
            "a sweep ranks by max-min or weighted damping"
        );
        let bare = (0..grid.values(SLOT_LAMBDA2).len())
            .map(|i| {
                bare_modes(&grid.cable_model(i), modes + 1)
                    .iter()
                    .map(|m| m.freq)
                    .collect()
            })
            .collect();
        Self {
            grid,
            sampling,
            points,
            modes,
            objective,
            top_k,
            bare,
        }
    }

    /// The slot table indices of a flat point index.
    #[inline]
    pub fn digits(&self, index: u64) -> [usize; AXES] {
        match self.sampling {
            Sampling::Grid => self.grid.digits(index),
            Sampling::Random { seed } => {
                let counts = self.grid.counts();
                std::array::from_fn(|slot| {
                    let salt = hash32(seed.wrapping_add(slot as u32));
                    scale_to(hash32(index as u32 ^ salt), counts[slot] as u32) as usize
                })
            }
        }
    }

    /// Whether point `index` follows its predecessor along the fastest slot (warm start).
    #[inline]
    pub fn follows_previous(&self, digits: &[usize; AXES]) -> bool {
        self.sampling == Sampling::Grid && digits[AXES - 1] > 0
    }

    /// The slot values of a point.
    pub fn values(&self, digits: &[usize; AXES]) -> [f64; AXES] {
        std::array::from_fn(|s| self.grid.values(s)[digits[s]])
    }

    /// The system at a point, in float type `F`.
    #[inline]
    pub fn system<F: Real>(&self, digits: &[usize; AXES]) -> Closed<F> {
        let v = |s: usize| F::from_f64(self.grid.values(s)[digits[s]]);
        let device = match self.grid.device {
            ClosedKind::Tmd => Device::Tmd {
                mass_ratio: v(SLOT_MASS_RATIO),
                freq_ratio: v(SLOT_FREQ_RATIO),
                damping_ratio: v(SLOT_DAMPING),
            },
            ClosedKind::Viscous => match self.grid.support(digits[SLOT_LAMBDA2]) {
                None => Device::Viscous {
                    coef: v(SLOT_DAMPING),
                },
                Some(k) => Device::SupportedViscous {
                    coef: v(SLOT_DAMPING),
                    support: F::from_f64(k),
                },
            },
        };
        let cable = digits[SLOT_LAMBDA2];
        let system = Closed::new(
            self.grid.cable_model(cable).cast(),
            device,
            v(SLOT_POSITION),
        )
        .with_intrinsic(F::from_f64(self.grid.intrinsic(cable)));
        match self.grid.dashpot(cable) {
            Some(d) => system
                .with_dashpot(d.cast())
                .expect("Grid::with_dashpots checked the dashpot"),
            None => system,
        }
    }
}

//! Reductions of a sweep: the best k points, the maximum of the objective along each axis,
//! and failure counts. Chunk results merge associatively, so memory stays bounded however
//! many points a sweep has.

use super::grid::AXES;
use super::point::{MAX_ROOTS, STATUS_FAILED, STATUS_OK};

/// The best `k` (objective, index) pairs: higher objective first, lower index on ties.
#[derive(Clone, Debug, PartialEq)]
pub struct TopK {
    k: usize,
    entries: Vec<(f64, u64)>,
}

fn better(a: (f64, u64), b: (f64, u64)) -> bool {
    a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
}

impl TopK {
    /// An empty list keeping `k` entries.
    pub fn new(k: usize) -> Self {
        Self {
            k,
            entries: Vec::with_capacity(k + 1),
        }
    }

    /// Offers one point; non-finite objectives are ignored.
    #[inline]
    pub fn offer(&mut self, objective: f64, index: u64) {
        if !objective.is_finite() || self.k == 0 {
            return;
        }
        let item = (objective, index);
        if self.entries.len() == self.k && !better(item, *self.entries.last().unwrap()) {
            return;
        }
        let pos = self.entries.partition_point(|&e| better(e, item));
        self.entries.insert(pos, item);
        self.entries.truncate(self.k);
    }

    /// Merges another list into this one.
    pub fn merge(&mut self, other: &TopK) {
        for &(o, i) in &other.entries {
            self.offer(o, i);
        }
    }

    /// The entries, best first.
    pub fn entries(&self) -> &[(f64, u64)] {
        &self.entries
    }

    /// The worst objective kept, once the list is full.
    pub fn threshold(&self) -> Option<f64> {
        (self.entries.len() == self.k).then(|| self.entries.last().unwrap().0)
    }
}

/// Everything a chunk of points reduces to.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// Best points.
    pub top: TopK,
    /// Per slot, the largest objective over all points with each value of that slot
    /// (−∞ where every such point failed).
    pub axis_max: [Vec<f64>; AXES],
    /// Points whose solve failed.
    pub failed: u64,
    /// Failures by status code (index = status − STATUS_FAILED).
    pub failed_by_status: Vec<u64>,
    /// Points evaluated.
    pub points: u64,
}

impl Reduction {
    /// An empty reduction for a grid with these slot counts.
    pub fn new(k: usize, counts: &[usize; AXES]) -> Self {
        Self {
            top: TopK::new(k),
            axis_max: std::array::from_fn(|s| vec![f64::NEG_INFINITY; counts[s]]),
            failed: 0,
            failed_by_status: vec![0; MAX_ROOTS + 1],
            points: 0,
        }
    }

    /// Records one point.
    #[inline]
    pub fn record(&mut self, index: u64, digits: &[usize; AXES], objective: f64, status: u32) {
        self.points += 1;
        if status != STATUS_OK {
            self.failed += 1;
            let slot = (status - STATUS_FAILED) as usize;
            if let Some(c) = self.failed_by_status.get_mut(slot) {
                *c += 1;
            }
            return;
        }
        self.top.offer(objective, index);
        for (axis, &d) in self.axis_max.iter_mut().zip(digits) {
            if objective > axis[d] {
                axis[d] = objective;
            }
        }
    }

    /// Merges another reduction of the same grid.
    pub fn merge(&mut self, other: &Reduction) {
        self.top.merge(&other.top);
        for s in 0..AXES {
            for (a, &b) in self.axis_max[s].iter_mut().zip(&other.axis_max[s]) {
                if b > *a {
                    *a = b;
                }
            }
        }
        self.failed += other.failed;
        for (a, b) in self
            .failed_by_status
            .iter_mut()
            .zip(&other.failed_by_status)
        {
            *a += b;
        }
        self.points += other.points;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn top_k_keeps_the_best_and_breaks_ties_by_index() {
        let mut t = TopK::new(3);
        for (o, i) in [
            (0.1, 5),
            (0.3, 2),
            (0.2, 9),
            (0.3, 1),
            (f64::NAN, 0),
            (0.05, 3),
            (0.2, 4),
        ] {
            t.offer(o, i);
        }
        assert_eq!(t.entries(), &[(0.3, 1), (0.3, 2), (0.2, 4)]);
        let mut u = TopK::new(3);
        u.offer(0.25, 7);
        t.merge(&u);
        assert_eq!(t.entries(), &[(0.3, 1), (0.3, 2), (0.25, 7)]);
    }

    #[test]
    fn reductions_merge_like_one_pass() {
        let counts = [1, 2, 1, 1, 3];
        let points: Vec<(u64, [usize; AXES], f64, u32)> = (0..6)
            .map(|i| {
                (
                    i,
                    [0, (i / 3) as usize, 0, 0, (i % 3) as usize],
                    (i as f64 * 0.37).sin(),
                    (i == 4) as u32 * 3,
                )
            })
            .collect();
        let mut whole = Reduction::new(2, &counts);
        points
            .iter()
            .for_each(|p| whole.record(p.0, &p.1, p.2, p.3));
        let mut a = Reduction::new(2, &counts);
        let mut b = Reduction::new(2, &counts);
        points[..2]
            .iter()
            .for_each(|p| a.record(p.0, &p.1, p.2, p.3));
        points[2..]
            .iter()
            .for_each(|p| b.record(p.0, &p.1, p.2, p.3));
        a.merge(&b);
        assert_eq!(a, whole);
        assert_eq!(whole.failed, 1);
        assert_eq!(whole.failed_by_status[2], 1);
    }
}

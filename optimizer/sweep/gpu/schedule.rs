//! The pure arithmetic of a GPU chunk: how many points each invocation takes, where a chunk
//! splits by cable model, how many top-k lists and deferred windows it needs, the merge
//! passes, and the dispatch shape. No wgpu here: unit-tested on the CPU.

use super::super::job::{Sampling, SweepJob};
use super::prelude::{MERGE_GROUP, WORKGROUP_SIZE};

/// Points per invocation of the two passes: consecutive points of the first pass (warm
/// starts run along them) and deferred points of the second.
///
/// A driver may cap the loop iterations of one invocation: llvmpipe (lavapipe) stops every loop
/// of an invocation after 65 535 iterations in all, silently. The kernels detect a cut (a probe
/// loop at the end of each invocation) and the chunk is rerun with half as many points per
/// invocation in the pass that was cut, down to one; what was learnt holds for later chunks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// Consecutive points per invocation of the first pass.
    pub first: u32,
    /// Deferred points per invocation of the deferred pass.
    pub deferred: u32,
}

impl Schedule {
    /// Where a run starts. A software adapter (lavapipe) runs longer first-pass runs faster;
    /// a deferred point (heavy damping, a retry) runs many times the loops of a first-pass
    /// point, hence few of them per invocation there (docs/tuning-notes.md).
    pub fn initial(software: bool) -> Self {
        Schedule {
            first: if software { 128 } else { 64 },
            deferred: if software { 8 } else { 64 },
        }
    }
}

/// Most merge passes (16⁸ lists is beyond any chunk).
pub(super) const MAX_MERGE_PASSES: usize = 8;

/// Iterations of the loop-limit probe each invocation ends with (a runtime value, so that no
/// compiler unrolls the loop; see `Schedule`).
pub(super) const PROBE_ITERATIONS: u32 = 2;

/// `MODEL` override: every point taut, every point sagging, per point, or every point a
/// tensioned beam.
pub(super) const MODEL_TAUT: u32 = 0;
pub(super) const MODEL_SAG: u32 = 1;
pub(super) const MODEL_MIXED: u32 = 2;
pub(super) const MODEL_BEAM: u32 = 3;

/// Which pass of a chunk had an invocation's loops cut short by the driver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Cut {
    /// The first pass was cut.
    pub first: bool,
    /// The deferred pass was cut.
    pub deferred: bool,
}

impl Cut {
    /// Either pass.
    pub fn any(self) -> bool {
        self.first || self.deferred
    }
}

/// (workgroups x, workgroups y, invocations per row) for a number of invocations.
pub(super) fn dispatch_shape(threads: u64, max_per_dim: u32) -> (u32, u32, u32) {
    let groups = threads.div_ceil(WORKGROUP_SIZE as u64).max(1);
    let x = groups.min(max_per_dim as u64) as u32;
    let y = groups.div_ceil(x as u64) as u32;
    (x, y, x * WORKGROUP_SIZE)
}

/// Top-k lists a chunk needs: two per first-pass invocation (its own and the deferred pass's).
pub(super) fn lists_needed(segments: &[Segment], schedule: Schedule) -> u64 {
    2 * segments
        .iter()
        .map(|g| g.count.div_ceil(schedule.first as u64))
        .sum::<u64>()
}

/// Deferred-pass windows a segment needs to reach every point it may defer (all of them).
pub(super) fn deferred_windows(points: u64, schedule: Schedule) -> u64 {
    let threads = points.div_ceil(schedule.first as u64).max(1);
    points.div_ceil(threads * schedule.deferred as u64).max(1)
}

/// Merge passes (lists in, lists out): lists → ⌈lists/16⌉ → … until at most
/// [`MERGE_GROUP`] lists remain.
pub(super) fn merge_passes(lists: u64) -> Vec<(u64, u64)> {
    let mut passes = Vec::new();
    let mut lists = lists;
    while lists > MERGE_GROUP as u64 && passes.len() < MAX_MERGE_PASSES {
        let out = lists.div_ceil(MERGE_GROUP as u64);
        passes.push((lists, out));
        lists = out;
    }
    passes
}

/// A contiguous run of points sharing one cable model (the sweep pipeline's `MODEL`).
pub(super) struct Segment {
    /// First point.
    pub start: u64,
    /// Points.
    pub count: u64,
    /// The `MODEL` override of its pipeline.
    pub model: u32,
}

/// Splits a chunk where the cable model changes between taut (λ² = 0) and sagging, so each
/// dispatch runs a pipeline specialised to one of them. Random sampling draws λ² per point:
/// one segment, per-point model unless the λ² table is uniform.
pub(super) fn segments(job: &SweepJob, start: u64, count: u64) -> Vec<Segment> {
    let lambda2 = job.grid.values(0);
    let model_of = |i: usize| match (job.grid.bending(i), lambda2[i]) {
        (Some(_), _) => MODEL_BEAM,
        (None, 0.0) => MODEL_TAUT,
        (None, _) => MODEL_SAG,
    };
    match job.sampling {
        Sampling::Random { .. } => {
            let first = model_of(0);
            let model = if (0..lambda2.len()).all(|i| model_of(i) == first) {
                first
            } else {
                MODEL_MIXED
            };
            vec![Segment {
                start,
                count,
                model,
            }]
        }
        Sampling::Grid => {
            // λ² is the slowest slot: it is constant over blocks of `block` points.
            let block = job.grid.points() / lambda2.len() as u64;
            let mut out: Vec<Segment> = Vec::new();
            let mut a = start;
            while a < start + count {
                let b = ((a / block + 1) * block).min(start + count);
                let model = model_of((a / block) as usize);
                match out.last_mut() {
                    Some(last) if last.model == model => last.count += b - a,
                    _ => out.push(Segment {
                        start: a,
                        count: b - a,
                        model,
                    }),
                }
                a = b;
            }
            out
        }
    }
}

/// What one try at a chunk dispatches.
pub(super) struct ChunkPlan {
    /// The chunk's segments.
    pub segments: Vec<Segment>,
    /// Deferred windows per segment.
    pub windows: Vec<u64>,
    /// Top-k lists of the first and deferred passes together.
    pub lists: u64,
    /// Parameter blocks: one per (segment, deferred window).
    pub blocks: usize,
}

impl ChunkPlan {
    /// The plan of points `start .. start + count` with a schedule.
    pub fn new(job: &SweepJob, start: u64, count: u64, schedule: Schedule) -> Self {
        let segments = segments(job, start, count);
        // Two lists per invocation slot: the first pass's and the deferred pass's.
        let lists = lists_needed(&segments, schedule);
        let windows: Vec<u64> = segments
            .iter()
            .map(|g| deferred_windows(g.count, schedule))
            .collect();
        let blocks = windows.iter().sum::<u64>() as usize;
        Self {
            segments,
            windows,
            lists,
            blocks,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ClosedKind, Objective};
    use crate::sweep::{AxisSpec, Grid};

    fn job(lambda2: &str, sampling: Sampling) -> SweepJob {
        let grid = Grid::new(
            ClosedKind::Tmd,
            [
                AxisSpec::parse(lambda2).unwrap(),
                AxisSpec::parse("0.1:0.5:3").unwrap(),
                AxisSpec::Single(0.02),
                AxisSpec::parse("0.9:1.1:5").unwrap(),
                AxisSpec::parse("log:0.05:0.5:7").unwrap(),
            ],
        );
        let points = grid.points();
        SweepJob::new(grid, sampling, points, 3, Objective::max_min(vec![1]), 4)
    }

    #[test]
    fn segments_split_where_the_cable_model_changes() {
        let j = job("0:2:3", Sampling::Grid); // λ² = 0, 1, 2: blocks of 105 points
        let all = segments(&j, 0, j.points);
        let shape: Vec<(u64, u64, u32)> = all.iter().map(|s| (s.start, s.count, s.model)).collect();
        assert_eq!(shape, vec![(0, 105, MODEL_TAUT), (105, 210, MODEL_SAG)]);
        // A chunk inside one block, and one across the boundary.
        let part = segments(&j, 100, 10);
        let shape: Vec<(u64, u64, u32)> =
            part.iter().map(|s| (s.start, s.count, s.model)).collect();
        assert_eq!(shape, vec![(100, 5, MODEL_TAUT), (105, 5, MODEL_SAG)]);
        assert_eq!(part.iter().map(|s| s.count).sum::<u64>(), 10);
        // Random points draw λ² per point: one segment, mixed.
        let r = job("0:2:3", Sampling::Random { seed: 1 });
        let one = segments(&r, 7, 50);
        assert_eq!(
            (one.len(), one[0].model, one[0].count),
            (1, MODEL_MIXED, 50)
        );
    }

    #[test]
    fn deferred_windows_reach_every_point() {
        for first in [1u32, 7, 64, 128] {
            for deferred in [1u32, 3, 8, 64] {
                let schedule = Schedule { first, deferred };
                for points in [1u64, 2, 63, 64, 65, 1000, 4097] {
                    let threads = points.div_ceil(first as u64);
                    let windows = deferred_windows(points, schedule);
                    // Every window covers threads × deferred points; together all of them.
                    assert!(windows * threads * deferred as u64 >= points);
                    assert!((windows - 1) * threads * (deferred as u64) < points);
                }
            }
        }
    }

    #[test]
    fn the_dispatch_shape_covers_the_invocations_within_the_limit() {
        for threads in [1u64, 63, 64, 65, 65_535 * 64, 65_535 * 64 + 1, 10_000_000] {
            let (x, y, per_row) = dispatch_shape(threads, 65_535);
            assert!(x <= 65_535 && y <= 65_535);
            assert_eq!(per_row, x * WORKGROUP_SIZE);
            assert!(x as u64 * y as u64 * WORKGROUP_SIZE as u64 >= threads);
            // No row more than needed.
            assert!((y as u64 - 1) * (per_row as u64) < threads.max(1));
        }
    }

    #[test]
    fn merge_passes_end_at_one_group() {
        assert!(merge_passes(16).is_empty());
        assert_eq!(merge_passes(17), vec![(17, 2)]);
        assert_eq!(merge_passes(4096), vec![(4096, 256), (256, 16)]);
        let p = merge_passes(1 << 20);
        assert!(p.last().unwrap().1 <= MERGE_GROUP as u64);
    }
}

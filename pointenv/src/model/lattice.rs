//! The lattice of a cloud that is already a regular grid (voxel centres, an OctoMap
//! export, a cloud subsampled to a grid), so that Q's voxels can be laid around its points
//! rather than through them.
//!
//! A grid of points with pitch equal to the voxel size, downsampled with voxel boundaries
//! on the points themselves, falls apart: rounding sends each point to one side or the
//! other at random, so some voxels get two points and their neighbours none, and the
//! surfaces come out full of holes (issue 13: the synthetic office as 5 cm voxel centres
//! kept 0.79 M of its 1.45 M points, lost its stair, and bridging took 3.5× as long).
//! Along an axis where the points' coordinates share one phase modulo the voxel size, the
//! grid is shifted so that the phase falls in the middle of a voxel.

use glam::DVec3;

/// Most points sampled for the phase: enough that the resultant of a cloud with no
/// lattice (uniform phases) is about 1/√n ≤ 0.005, far below [`LATTICE_RESULTANT`].
const SAMPLES: usize = 100_000;

/// Least length of the mean phase vector (1 when every point has the same phase) for an
/// axis to count as a lattice. A raw scan's floor, at one height with 3 mm range noise,
/// gives at most exp(−2π²σ²/s²) ≈ 0.93 on z at 5 cm voxels even if it were the whole
/// cloud; exact voxel centres give 1 up to rounding. 0.95 keeps raw scans on the default
/// origin and takes grid exports.
const LATTICE_RESULTANT: f64 = 0.95;

/// The points the phase is measured on: every `stride`-th point from the first, `stride`
/// the least power of two that leaves at most [`SAMPLES`]. Gathered in one pass without
/// knowing the count (a streamed cloud): when the sample outgrows [`SAMPLES`] every other
/// point is let go and the stride doubles, which leaves exactly what a cloud in memory
/// samples, so both give one grid.
#[derive(Debug, Clone)]
pub(crate) struct PhaseSample {
    points: Vec<DVec3>,
    stride: u64,
    /// Points offered so far, and the index of the next to sample (a comparison per
    /// point, not a division).
    seen: u64,
    next: u64,
}

impl PhaseSample {
    pub(crate) fn new() -> Self {
        Self { points: Vec::new(), stride: 1, seen: 0, next: 0 }
    }

    /// Offers the next point of the cloud.
    #[inline]
    pub(crate) fn offer(&mut self, p: DVec3) {
        if self.seen == self.next {
            self.points.push(p);
            self.next += self.stride;
            if self.points.len() > SAMPLES {
                // The points at even positions are the multiples of the doubled stride.
                let mut k = 0;
                self.points.retain(|_| {
                    k += 1;
                    k % 2 == 1
                });
                self.stride *= 2;
                self.next = (self.seen / self.stride + 1) * self.stride;
            }
        }
        self.seen += 1;
    }

    /// The sample of a cloud in memory: its points offered in turn (a comparison each), so
    /// that a cloud in memory and the same cloud streamed sample alike by construction.
    pub(crate) fn of(points: &[DVec3]) -> Self {
        let mut sample = Self::new();
        points.iter().for_each(|p| sample.offer(*p));
        sample
    }

    /// Per axis, the phase `φ ∈ [0, 1)` (in voxels) shared by the sampled coordinates
    /// modulo `size`, or `None` where they share none. The points must be finite.
    pub(crate) fn phase(&self, size: f64) -> [Option<f64>; 3] {
        if self.points.is_empty() {
            return [None; 3];
        }
        let mut sum = [(0.0f64, 0.0f64); 3];
        for p in &self.points {
            for (axis, s) in sum.iter_mut().enumerate() {
                let turns = (p[axis] / size).rem_euclid(1.0);
                let (sin, cos) = (turns * std::f64::consts::TAU).sin_cos();
                s.0 += cos;
                s.1 += sin;
            }
        }
        let n = self.points.len() as f64;
        sum.map(|(c, s)| {
            let (c, s) = (c / n, s / n);
            ((c * c + s * s).sqrt() >= LATTICE_RESULTANT)
                .then(|| (s.atan2(c) / std::f64::consts::TAU).rem_euclid(1.0))
        })
    }
}

/// The lattice phase of a cloud in memory (see [`PhaseSample::phase`]).
pub(crate) fn phase(points: &[DVec3], size: f64) -> [Option<f64>; 3] {
    PhaseSample::of(points).phase(size)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voxel_centres_have_a_phase_and_a_raw_cloud_none() {
        let size = 0.05;
        let grid: Vec<DVec3> = (0..2000)
            .map(|i| DVec3::new((i % 40) as f64 + 0.5, (i / 40) as f64 + 0.3, 7.0) * size)
            .collect();
        let [x, y, z] = phase(&grid, size);
        assert!((x.unwrap() - 0.5).abs() < 1e-9 && (y.unwrap() - 0.3).abs() < 1e-9);
        assert!(z.unwrap().min(1.0 - z.unwrap()) < 1e-9, "z on the lattice's phase 0");
        // An irrational pitch spreads the phases: no lattice.
        let raw: Vec<DVec3> = (0..5000)
            .map(|i| DVec3::splat(i as f64 * 0.0123456789 * std::f64::consts::E))
            .collect();
        assert_eq!(phase(&raw, size), [None; 3]);
        assert_eq!(phase(&[], size), [None; 3]);
    }

    #[test]
    fn the_sample_is_every_stride_th_point_with_the_least_power_of_two_stride() {
        for n in [0usize, 1, 7, SAMPLES, SAMPLES + 1, 2 * SAMPLES + 3, 5 * SAMPLES - 1] {
            let pts: Vec<DVec3> = (0..n).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
            let mut stride = 1usize;
            while n.div_ceil(stride) > SAMPLES {
                stride *= 2;
            }
            let expected: Vec<DVec3> = pts.iter().step_by(stride).copied().collect();
            let sample = PhaseSample::of(&pts);
            assert_eq!(sample.points, expected, "n = {n}");
            assert_eq!(sample.stride, stride as u64, "n = {n}");
            let k = sample.points.len();
            assert!(k <= SAMPLES && (k == n || k > SAMPLES / 2), "n = {n}: {k} sampled");
        }
    }
}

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

/// Points sampled for the phase: enough that the resultant of a cloud with no lattice
/// (uniform phases) is about 1/√n ≈ 0.003, far below [`LATTICE_RESULTANT`].
const SAMPLES: usize = 100_000;

/// Least length of the mean phase vector (1 when every point has the same phase) for an
/// axis to count as a lattice. A raw scan's floor, at one height with 3 mm range noise,
/// gives at most exp(−2π²σ²/s²) ≈ 0.93 on z at 5 cm voxels even if it were the whole
/// cloud; exact voxel centres give 1 up to rounding. 0.95 keeps raw scans on the default
/// origin and takes grid exports.
const LATTICE_RESULTANT: f64 = 0.95;

/// Per axis, the phase `φ ∈ [0, 1)` (in voxels) shared by the coordinates of `points`
/// modulo `size`, or `None` where they share none. `points` must be finite.
pub(crate) fn phase(points: &[DVec3], size: f64) -> [Option<f64>; 3] {
    if points.is_empty() {
        return [None; 3];
    }
    let stride = points.len().div_ceil(SAMPLES);
    let mut sum = [(0.0f64, 0.0f64); 3];
    let mut n = 0usize;
    for p in points.iter().step_by(stride) {
        for (axis, s) in sum.iter_mut().enumerate() {
            let turns = (p[axis] / size).rem_euclid(1.0);
            let (sin, cos) = (turns * std::f64::consts::TAU).sin_cos();
            s.0 += cos;
            s.1 += sin;
        }
        n += 1;
    }
    sum.map(|(c, s)| {
        let (c, s) = (c / n as f64, s / n as f64);
        ((c * c + s * s).sqrt() >= LATTICE_RESULTANT)
            .then(|| (s.atan2(c) / std::f64::consts::TAU).rem_euclid(1.0))
    })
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
}

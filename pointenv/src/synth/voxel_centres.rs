//! A cloud as someone else's voxel grid delivers it: one point at the centre of every
//! occupied voxel (an OctoMap export, a cloud "subsampled" to a grid in CloudCompare).
//!
//! Such clouds are regular grids, with every coordinate on a lattice; the environment
//! model must do as well on them as on the raw scan they came from (issue 13), so the
//! benches and tests make them from the synthetic buildings with [`voxel_centres`].

use glam::DVec3;
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::PointCloud;

/// Largest voxel index magnitude along an axis: coordinates over 2^52 voxels from the
/// origin would lose the voxel's integer part in an f64 (52-bit mantissa).
const MAX_INDEX: f64 = (1u64 << 52) as f64;

/// The centres of the voxels of side `size` (m) that hold at least one point of `cloud`,
/// on the grid anchored at the origin (voxel `k` along an axis spans `k·size..(k+1)·size`,
/// as OctoMap and most exporters have it), sorted by voxel. Non-finite points are left
/// out; attributes are dropped.
///
/// # Errors
///
/// [`Error::InvalidSpec`] when `size` is not finite and positive, or when a coordinate is
/// too far from the origin for voxels of that size.
///
/// # Example
///
/// ```
/// use glam::DVec3;
/// use pointenv::PointCloud;
/// let cloud = PointCloud::from_positions(vec![
///     DVec3::new(0.01, 0.02, 0.0), DVec3::new(0.03, 0.04, 0.01), DVec3::new(0.07, 0.0, 0.0),
/// ]);
/// let grid = pointenv::synth::voxel_centres(&cloud, 0.05)?;
/// let want = [DVec3::splat(0.025), DVec3::new(0.075, 0.025, 0.025)];
/// assert_eq!(grid.len(), want.len());
/// assert!(grid.positions.iter().zip(want).all(|(p, w)| (*p - w).length() < 1e-12));
/// # Ok::<(), pointenv::Error>(())
/// ```
pub fn voxel_centres(cloud: &PointCloud, size: f64) -> Result<PointCloud> {
    if !(size.is_finite() && size > 0.0) {
        return Err(Error::InvalidSpec {
            field: "voxel_centres_m".into(),
            value: size.to_string(),
            reason: "must be finite and > 0".into(),
        });
    }
    let index = |p: &DVec3| -> Option<[i64; 3]> {
        let f = (*p / size).floor();
        (f.abs().max_element() < MAX_INDEX).then_some([f.x as i64, f.y as i64, f.z as i64])
    };
    let finite = cloud.positions.par_iter().filter(|p| p.is_finite());
    let keys: Option<Vec<[i64; 3]>> = finite.map(index).collect();
    let Some(mut keys) = keys else {
        return Err(Error::InvalidSpec {
            field: "voxel_centres_m".into(),
            value: size.to_string(),
            reason: format!("a coordinate is more than 2^52 voxels of {size} m from the origin"),
        });
    };
    keys.par_sort_unstable();
    keys.dedup();
    let positions = keys
        .into_par_iter()
        .map(|[x, y, z]| (DVec3::new(x as f64, y as f64, z as f64) + 0.5) * size)
        .collect();
    Ok(PointCloud::from_positions(positions))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_coordinates_floor_to_their_voxel() {
        let cloud = PointCloud::from_positions(vec![DVec3::new(-0.01, -0.06, 0.0)]);
        let grid = voxel_centres(&cloud, 0.05).unwrap();
        let expected = DVec3::new(-0.025, -0.075, 0.025);
        assert!((grid.positions[0] - expected).length() < 1e-12);
    }

    #[test]
    fn bad_size_and_far_points_are_errors() {
        let cloud = PointCloud::from_positions(vec![DVec3::ZERO]);
        for size in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(voxel_centres(&cloud, size), Err(Error::InvalidSpec { .. })));
        }
        let far = PointCloud::from_positions(vec![DVec3::new(1e300, 0.0, 0.0)]);
        assert!(matches!(voxel_centres(&far, 0.05), Err(Error::InvalidSpec { .. })));
    }

    #[test]
    fn non_finite_points_are_left_out() {
        let cloud = PointCloud::from_positions(vec![DVec3::splat(f64::NAN), DVec3::splat(0.01)]);
        assert_eq!(voxel_centres(&cloud, 0.05).unwrap().len(), 1);
    }
}

//! Unit normals of Q by principal component analysis of each point's neighbourhood.
//!
//! Neighbours are gathered column by column from the key-sorted cloud (see
//! [`super::voxel::Columns`]): the neighbour columns are looked up once per column, and
//! inside each the height window is found by binary search. A neighbourhood that is too
//! small or nearly a line (sparse scan rings) is retried with a wider radius.

use glam::DVec3;
use rayon::prelude::*;

use super::voxel::{unpack_column, Columns};

/// Half height of the slab of the horizontal-patch test (m): half the default 3 cm step
/// tolerance, so the slab holds one tread (or floor) and not the next, and of a riser
/// only its top edge.
const SLAB_HALF: f64 = 0.015;
/// Fewest points in the slab for a patch: as for a PCA neighbourhood (`fit`), the fewest
/// that fix a plane with some redundancy.
const SLAB_MIN_POINTS: u32 = 5;
/// Smallest ratio of the slab's two horizontal variances for a patch. A riser's top edge
/// or a wall's scan line is a line (ratio near 0: only the scanner noise across it); the
/// tread strip in front of a riser, even only two voxel rows of it, is about 0.3 (3 × 2
/// voxels); a half disc 0.28. Not tuned: the sweep passes with it as it is.
const SLAB_MIN_SPREAD: f64 = 0.12;
/// Least normal `z` of a point tested for a patch, and of the slab points counted: the
/// treads' points tilt to 0.7–0.9 (their neighbourhoods take in some riser), while riser
/// and wall points stay near 0 (the risers of a stair with its side walls, or a room's
/// corner, would otherwise make an L of two lines in the slab, which passes the spread
/// test).
const SLAB_MIN_NZ: f64 = 0.3;
/// Farthest the point may lie from the mean height of its slab's points (m). A tread's
/// voxel centroids lie within about 2 mm of it (3 mm range noise, averaged); a riser point
/// a centimetre above or below a tread has the tread's points all on one side.
const SLAB_MAX_OFFSET: f64 = 0.004;
/// Fewest slab points whose own normal is level (within the slope limit): the patch must
/// continue a surface that is a candidate anyway (a tread's middle, away from the risers),
/// not be made of tilted points alone (the edge of a floor slab at a stairwell, where four
/// tilted points at a riser's foot joined a tread and made it too deep for one).
const SLAB_MIN_LEVEL: u32 = 2;

/// Normals of each point of a key-sorted cloud, and which points lie in a horizontal
/// patch although their normal is tilted.
pub(crate) struct NormalField {
    pub normals: Vec<DVec3>,
    /// The point's normal is steeper than the slope limit, but its neighbours within a
    /// thin horizontal slab (±[`SLAB_HALF`]) spread over a patch, not a line: a sparse
    /// tread whose neighbourhood takes in the dense riser under or over it.
    pub flat: Vec<bool>,
}

/// Estimate normals for the key-sorted cloud `q` (voxel `size`), with neighbourhoods of
/// `radius` metres first, doubled up to `max_radius` for sparse spots.
/// Normals point up (`z ≥ 0`); a vertical normal's sign is made deterministic (`x ≥ 0`,
/// then `y ≥ 0`). A point whose normal has `z < cos_max` is tested for a horizontal patch
/// in its slab (see [`NormalField::flat`]), at the same radii.
pub(crate) fn estimate(
    q: &[DVec3],
    cols: &Columns,
    size: f64,
    radius: f64,
    max_radius: f64,
    cos_max: f64,
) -> NormalField {
    let normals: Vec<DVec3> = cols
        .ranges
        .par_iter()
        .flat_map_iter(|&(ck, s, e)| {
            let (ix, iy) = unpack_column(ck);
            // Neighbourhoods by radius, gathered once per column and only when needed.
            let mut near: Vec<Neighbourhood> = Vec::new();
            (s as usize..e as usize).map(move |i| {
                let p = q[i];
                let mut r = radius;
                let mut k = 0;
                while r <= max_radius * 1.000001 {
                    if near.len() <= k {
                        let reach = (r / size - 0.5).ceil().max(1.0) as u64;
                        near.push(Neighbourhood::gather(cols, ix, iy, reach));
                    }
                    if let Some(n) = near[k].fit(q, p, r) {
                        return n;
                    }
                    r *= 2.0;
                    k += 1;
                }
                // An isolated point: no surface to speak of. Up is the least harmful guess,
                // and such a point has too few neighbours to join a walk region anyway.
                DVec3::Z
            })
        })
        .collect();
    // Second pass, over the tilted but not steep points only (few): the slab test needs
    // the neighbours' normals.
    let flat = cols
        .ranges
        .par_iter()
        .flat_map_iter(|&(ck, s, e)| {
            let (ix, iy) = unpack_column(ck);
            let mut near: Vec<Neighbourhood> = Vec::new();
            let normals = &normals;
            (s as usize..e as usize).map(move |i| {
                let nz = normals[i].z;
                if nz >= cos_max || nz < SLAB_MIN_NZ {
                    return false;
                }
                let mut r = radius;
                let mut k = 0;
                while r <= max_radius * 1.000001 {
                    if near.len() <= k {
                        let reach = (r / size - 0.5).ceil().max(1.0) as u64;
                        near.push(Neighbourhood::gather(cols, ix, iy, reach));
                    }
                    if near[k].slab_patch(q, normals, q[i], r, SLAB_HALF, cos_max) {
                        return true;
                    }
                    r *= 2.0;
                    k += 1;
                }
                false
            })
        })
        .collect();
    NormalField { normals, flat }
}

/// The runs of the columns around one column, each with a cursor at the lowest point that
/// can still be a neighbour. The points of a column are visited bottom up, so the cursors
/// only move up: no search per point.
struct Neighbourhood {
    runs: Vec<(usize, usize)>,
}

impl Neighbourhood {
    fn gather(cols: &Columns, ix: u64, iy: u64, r: u64) -> Self {
        let mut runs = Vec::with_capacity(((2 * r + 1) * (2 * r + 1)) as usize);
        for x in ix.saturating_sub(r)..=ix + r {
            for y in iy.saturating_sub(r)..=iy + r {
                let run = cols.run(x, y);
                if !run.is_empty() {
                    runs.push((run.start, run.end));
                }
            }
        }
        Self { runs }
    }

    /// PCA normal of the points within `r` of `p`, or `None` when they are too few or lie
    /// nearly on a line. Calls must come in ascending `p.z`.
    fn fit(&mut self, q: &[DVec3], p: DVec3, r: f64) -> Option<DVec3> {
        let r2 = r * r;
        let mut n = 0u32;
        let mut sum = DVec3::ZERO;
        let mut sxx = 0.0;
        let mut sxy = 0.0;
        let mut sxz = 0.0;
        let mut syy = 0.0;
        let mut syz = 0.0;
        let mut szz = 0.0;
        for (lo, end) in &mut self.runs {
            while *lo < *end && q[*lo].z < p.z - r {
                *lo += 1;
            }
            for c in &q[*lo..*end] {
                if c.z > p.z + r {
                    break;
                }
                let d = *c - p;
                if d.length_squared() <= r2 {
                    n += 1;
                    sum += d;
                    sxx += d.x * d.x;
                    sxy += d.x * d.y;
                    sxz += d.x * d.z;
                    syy += d.y * d.y;
                    syz += d.y * d.z;
                    szz += d.z * d.z;
                }
            }
        }
        if n < 5 {
            return None;
        }
        let k = f64::from(n);
        let m = sum / k;
        let cov = [
            sxx / k - m.x * m.x,
            sxy / k - m.x * m.y,
            sxz / k - m.x * m.z,
            syy / k - m.y * m.y,
            syz / k - m.y * m.z,
            szz / k - m.z * m.z,
        ];
        let (normal, [_, mid, hi]) = smallest_eigenvector(cov);
        // A neighbourhood spread along a line (one scan ring) fixes no plane.
        if mid < 0.05 * hi || !(hi > 0.0) {
            return None;
        }
        Some(orient(normal))
    }

    /// Whether the points within `r` of `p` horizontally and within `half` of its height
    /// form a patch: at least [`SLAB_MIN_POINTS`], spread in two directions (the smaller
    /// horizontal variance at least [`SLAB_MIN_SPREAD`] of the larger). Such a slab is
    /// within `atan(2 half / r)` of horizontal by construction. Only points whose normal
    /// has `z ≥` [`SLAB_MIN_NZ`] count (not riser or wall points). Ignores the cursors.
    fn slab_patch(
        &self,
        q: &[DVec3],
        normals: &[DVec3],
        p: DVec3,
        r: f64,
        half: f64,
        cos_max: f64,
    ) -> bool {
        let r2 = r * r;
        let (mut n, mut level) = (0u32, 0u32);
        let (mut sx, mut sy, mut sz, mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for &(lo, end) in &self.runs {
            let run = &q[lo..end];
            let first = lo + run.partition_point(|c| c.z < p.z - half);
            for (c, m) in q[first..end].iter().zip(&normals[first..end]) {
                if c.z > p.z + half {
                    break;
                }
                if m.z < SLAB_MIN_NZ {
                    continue;
                }
                let (dx, dy) = (c.x - p.x, c.y - p.y);
                if dx * dx + dy * dy <= r2 {
                    n += 1;
                    level += u32::from(m.z >= cos_max);
                    sx += dx;
                    sy += dy;
                    sz += c.z - p.z;
                    sxx += dx * dx;
                    sxy += dx * dy;
                    syy += dy * dy;
                }
            }
        }
        if n < SLAB_MIN_POINTS || level < SLAB_MIN_LEVEL {
            return false;
        }
        let k = f64::from(n);
        let (mx, my) = (sx / k, sy / k);
        // The point lies in the patch, not at its edge on a riser above or below it.
        if (sz / k).abs() > SLAB_MAX_OFFSET {
            return false;
        }
        let (a, b, c) = (sxx / k - mx * mx, sxy / k - mx * my, syy / k - my * my);
        // Eigenvalues of [[a, b], [b, c]].
        let mean = (a + c) / 2.0;
        let dev = (((a - c) / 2.0).powi(2) + b * b).sqrt();
        let (hi, lo) = (mean + dev, mean - dev);
        hi > 0.0 && lo >= SLAB_MIN_SPREAD * hi
    }
}

/// Up for floors; a deterministic sign for walls.
fn orient(n: DVec3) -> DVec3 {
    let flip = if n.z.abs() > 1e-9 {
        n.z < 0.0
    } else if n.x.abs() > 1e-9 {
        n.x < 0.0
    } else {
        n.y < 0.0
    };
    if flip {
        -n
    } else {
        n
    }
}

/// Eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix given as
/// `[xx, xy, xz, yy, yz, zz]`, and the eigenvalues in ascending order.
///
/// Closed form (trigonometric eigenvalues, then a cross product of two rows of `A − λI`):
/// about ten times faster than an iterative solver, which matters for millions of points.
pub(crate) fn smallest_eigenvector(a: [f64; 6]) -> (DVec3, [f64; 3]) {
    let [a00, a01, a02, a11, a12, a22] = a;
    let p1 = a01 * a01 + a02 * a02 + a12 * a12;
    let q = (a00 + a11 + a22) / 3.0;
    let p2 = (a00 - q).powi(2) + (a11 - q).powi(2) + (a22 - q).powi(2) + 2.0 * p1;
    if p2 <= 1e-30 * (q * q).max(1e-300) {
        return (DVec3::Z, [q, q, q]);
    }
    let p = (p2 / 6.0).sqrt();
    let b00 = (a00 - q) / p;
    let b11 = (a11 - q) / p;
    let b22 = (a22 - q) / p;
    let b01 = a01 / p;
    let b02 = a02 / p;
    let b12 = a12 / p;
    let det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02)
        + b02 * (b01 * b12 - b11 * b02);
    let r = (det / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let hi = q + 2.0 * p * phi.cos();
    let lo = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    let mid = 3.0 * q - hi - lo;

    let r0 = DVec3::new(a00 - lo, a01, a02);
    let r1 = DVec3::new(a01, a11 - lo, a12);
    let r2 = DVec3::new(a02, a12, a22 - lo);
    let c = [r0.cross(r1), r0.cross(r2), r1.cross(r2)];
    let best = c.iter().copied().max_by(|u, v| u.length_squared().total_cmp(&v.length_squared()));
    let v = best.unwrap_or(DVec3::Z);
    let len = v.length();
    let v = if len > 0.0 && len.is_finite() { v / len } else { DVec3::Z };
    (v, [lo, mid, hi])
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn mat(a: [f64; 6]) -> nalgebra::Matrix3<f64> {
        nalgebra::Matrix3::new(a[0], a[1], a[2], a[1], a[3], a[4], a[2], a[4], a[5])
    }

    proptest! {
        #[test]
        fn closed_form_matches_nalgebra(
            a in proptest::array::uniform6(-1.0f64..1.0),
        ) {
            // Make it a covariance-like (positive semi-definite) matrix.
            let m = mat(a);
            let c = m * m.transpose();
            let packed = [c[(0, 0)], c[(0, 1)], c[(0, 2)], c[(1, 1)], c[(1, 2)], c[(2, 2)]];
            let (v, [lo, _, hi]) = smallest_eigenvector(packed);
            let eig = nalgebra::SymmetricEigen::new(c);
            let min = eig.eigenvalues.min();
            prop_assert!((lo - min).abs() < 1e-6 * (1.0 + hi.abs()));
            // A v = lo v, when the smallest eigenvalue is well separated.
            let mut sorted: Vec<f64> = eig.eigenvalues.iter().copied().collect();
            sorted.sort_by(f64::total_cmp);
            if sorted[1] - sorted[0] > 1e-3 * (1.0 + sorted[2]) {
                let av = c * nalgebra::Vector3::new(v.x, v.y, v.z);
                let res = (av - nalgebra::Vector3::new(v.x, v.y, v.z) * lo).norm();
                prop_assert!(res < 1e-5 * (1.0 + sorted[2]), "residual {res}");
            }
        }
    }

    #[test]
    fn plane_normal_is_up() {
        let (v, _) = smallest_eigenvector([1.0, 0.0, 0.0, 1.0, 0.0, 1e-6]);
        assert!((orient(v) - DVec3::Z).length() < 1e-9);
    }
}

//! Obstacles and the horizontal grid that answers clearance queries.
//!
//! An obstacle is a point of Q that stands between foot height and head height above the
//! highest walk surface beneath it (in its own column or the ones around). Points lower
//! than foot height over their own surface are relief a foot steps over (a threshold, the
//! riser of a step): the route graph deals with those as level changes, so a stair's own
//! risers do not narrow the stair.

use glam::{DVec2, DVec3};
use rayon::prelude::*;
use rustc_hash::FxHashMap;

use super::surface::{ColumnSurface, SurfaceIndex};
use super::voxel::{unpack_column, Columns};

/// Find the obstacle points of `q`: those between `foot` and `head` above the highest walk
/// surface under them that is not their own region.
/// How far (in columns) to look for the surface under a point when the columns around it
/// have none.
const WIDE_REACH: u64 = 5;

pub(crate) fn classify(
    q: &[DVec3],
    region: &[u32],
    columns: &Columns,
    surface: &SurfaceIndex,
    foot: f64,
    head: f64,
) -> Vec<u32> {
    // Q is sorted by column: gather the surfaces around a column once for all its points.
    columns
        .ranges
        .par_iter()
        .flat_map_iter(|&(ck, s, e)| {
            let (ix, iy) = unpack_column(ck);
            // The columns around first; where a sparse scan left the floor by a wall
            // unseen, look a little further for the surface the wall stands on.
            let mut around: Vec<ColumnSurface> = Vec::new();
            for reach in [1, WIDE_REACH] {
                for x in ix.saturating_sub(reach)..=ix + reach {
                    for y in iy.saturating_sub(reach)..=iy + reach {
                        around.extend_from_slice(surface.at_column(x, y));
                    }
                }
                if !around.is_empty() {
                    break;
                }
            }
            (s..e).filter(move |&i| {
                let p = q[i as usize];
                let own = region[i as usize];
                let best = around
                    .iter()
                    .filter(|s| s.region != own && f64::from(s.z) < p.z)
                    .map(|s| f64::from(s.z))
                    .fold(None, |b: Option<f64>, z| Some(b.map_or(z, |b| b.max(z))));
                best.is_some_and(|z| {
                    let h = p.z - z;
                    h >= foot && h <= head
                })
            })
        })
        .collect()
}

/// A horizontal hash grid of obstacle points for nearest-point and clearance queries.
#[derive(Debug, Clone, Default)]
pub struct ObstacleGrid {
    cell: f64,
    cells: FxHashMap<(i64, i64), Vec<DVec3>>,
}

impl ObstacleGrid {
    /// Index `points` in square cells of `cell` metres.
    pub(crate) fn new(points: impl Iterator<Item = DVec3>, cell: f64) -> Self {
        let mut cells: FxHashMap<(i64, i64), Vec<DVec3>> = FxHashMap::default();
        for p in points {
            cells.entry(Self::key_of(cell, p.x, p.y)).or_default().push(p);
        }
        for v in cells.values_mut() {
            v.sort_by(|a, b| a.z.total_cmp(&b.z));
        }
        Self { cell, cells }
    }

    #[inline]
    fn key_of(cell: f64, x: f64, y: f64) -> (i64, i64) {
        ((x / cell).floor() as i64, (y / cell).floor() as i64)
    }

    /// Number of indexed points.
    pub fn len(&self) -> usize {
        self.cells.values().map(Vec::len).sum()
    }

    /// True when no point is indexed.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Search outward ring by ring for the smallest `metric` over points with height in
    /// `z_lo..=z_hi`. `metric` must be at least the horizontal distance from `centre` minus
    /// `slack`. Returns the best value, capped at `max_radius`.
    fn search(
        &self,
        centre: DVec2,
        z_lo: f64,
        z_hi: f64,
        max_radius: f64,
        slack: f64,
        metric: impl Fn(DVec3) -> f64,
    ) -> f64 {
        if !(max_radius > 0.0) || !centre.is_finite() || self.cells.is_empty() {
            return max_radius.max(0.0);
        }
        let (cx, cy) = Self::key_of(self.cell, centre.x, centre.y);
        let max_ring = ((max_radius + slack) / self.cell).ceil() as i64 + 1;
        let mut best = max_radius;
        for r in 0..=max_ring {
            // Everything in ring r is at least (r - 1) cells away horizontally.
            if (r - 1) as f64 * self.cell - slack > best {
                break;
            }
            for dx in -r..=r {
                let dys: &[i64] = if dx.abs() == r { &[] } else { &[-r, r] };
                let mut visit = |dy: i64| {
                    if let Some(pts) = self.cells.get(&(cx + dx, cy + dy)) {
                        let first = pts.partition_point(|p| p.z < z_lo);
                        for p in &pts[first..] {
                            if p.z > z_hi {
                                break;
                            }
                            best = best.min(metric(*p));
                        }
                    }
                };
                if dx.abs() == r {
                    (-r..=r).for_each(&mut visit);
                } else {
                    dys.iter().for_each(|&dy| visit(dy));
                }
            }
        }
        best
    }

    /// Horizontal distance from `centre` to the nearest point with height in `z_lo..=z_hi`,
    /// capped at `max_radius`.
    pub fn horizontal_clearance(
        &self,
        centre: DVec2,
        z_lo: f64,
        z_hi: f64,
        max_radius: f64,
    ) -> f64 {
        self.search(centre, z_lo, z_hi, max_radius, 0.0, |p| p.truncate().distance(centre))
    }

    /// 3D distance from the segment `a`–`b` to the nearest point, capped at `max_radius`.
    pub fn segment_clearance(&self, a: DVec3, b: DVec3, max_radius: f64) -> f64 {
        if !(a.is_finite() && b.is_finite()) {
            return 0.0;
        }
        // Around the midpoint, a point's distance to the segment is at least its horizontal
        // distance to the midpoint less the segment's horizontal half-length.
        let mid = (a + b) * 0.5;
        let half = a.truncate().distance(b.truncate()) * 0.5;
        let lo = a.z.min(b.z) - max_radius;
        let hi = a.z.max(b.z) + max_radius;
        self.search(mid.truncate(), lo, hi, max_radius, half, |p| point_segment_distance(p, a, b))
    }
}

/// Distance from `p` to the segment `a`–`b`.
pub fn point_segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 { ((p - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    p.distance(a + ab * t)
}

//! Tread edges at the nosing line, not at the voxel column.
//!
//! The surface index knows a tread only to its voxel columns (5 cm by default). A column a
//! riser passes through holds points of both treads, or only the riser's face, and gives
//! the whole column to one of them; a column beside it that the scan left empty is bridged
//! from whichever tread reaches it first. A 0.20 m going then reads anywhere from 0.10 m
//! to 0.20 m across the flight, and a foot that fits the real tread finds no room on the
//! model's; a scan's hole in a tread is bridged from the landing above as readily as from
//! the tread around it. The stair detector places each riser from its face points to a
//! fraction of a voxel (its goings come out within a few millimetres), so on a detected
//! stair the walk surface is answered by the nosing lines: a point between two nosings is
//! on the tread between them, as the nearer line says (the tread above beyond it, the
//! tread below before it); at the stair's foot and head, within [`BAND_VOXELS`] of its
//! first and last nosing.
//!
//! Only surfaces at the two treads' heights are answered this way, and only in columns
//! that hold one of them (a scan's hole with no surface at all stays one); every other
//! surface over those columns (a floor under an open riser, a landing above) is kept.

use glam::DVec2;
use rustc_hash::FxHashMap;

use super::surface::{by_column, ColumnSurface, SurfaceIndex};
use super::voxel::{pack_column, VoxelGrid};
use super::Stair;
use crate::query::RegionId;

/// Points within this many voxels of a nosing line are answered by its side on a floor at
/// a stair's end: the column the line passes through, and the one beside it, which a
/// scan's shadow at the riser leaves empty for bridging to fill from the wrong side.
const BAND_VOXELS: f64 = 1.5;

/// One riser's nosing on the plan, with the treads on either side.
#[derive(Debug, Clone, Copy)]
struct Edge {
    /// One end of the nosing on the plan (m).
    a: DVec2,
    /// Unit vector along the nosing from `a`.
    along: DVec2,
    /// The nosing's length (m).
    length_m: f64,
    /// Unit normal toward the tread above (the stair's way up at this riser).
    up: DVec2,
    /// The surface below the riser and its height.
    lower: (RegionId, f64),
    /// The surface above the riser and its height.
    upper: (RegionId, f64),
    /// How far from the line (m) it answers for the surface below and above: across the
    /// tread to the next nosing, or only its band at a floor.
    reach_m: (f64, f64),
}

impl Edge {
    /// How near a tread's height a column's surface lies to be that tread's (m).
    fn tolerance_m(&self) -> f64 {
        (TREAD_HEIGHT_SHARE * (self.upper.1 - self.lower.1)).min(TREAD_HEIGHT_MAX_M)
    }

    /// `s` lies at the height of one of the two treads.
    fn holds(&self, s: &ColumnSurface) -> bool {
        at_either(s, (self.lower.1, self.upper.1), self.tolerance_m())
    }

    /// Signed distance of `xy` from the nosing line (positive on the upper side), when its
    /// foot lies on the nosing.
    fn offset(&self, xy: DVec2) -> Option<f64> {
        let d = xy - self.a;
        let t = d.dot(self.along);
        (0.0..=self.length_m).contains(&t).then(|| d.dot(self.up))
    }
}

/// The tread a point near a nosing lies on, and the heights it answers for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Side {
    /// The tread's surface at the point (its region and its plane's height; bridged unless
    /// the column holds the tread's own points).
    pub surface: ColumnSurface,
    /// The two treads' heights (m): the column's surfaces within [`Side::tolerance_m`] of
    /// either are theirs, and replaced by `surface`.
    pub heights: (f64, f64),
    /// See `heights`.
    pub tolerance_m: f64,
}

impl Side {
    /// `s` is one of the column's surfaces this side replaces: one of the two treads' (a
    /// surface between them, a tread the detector's riser passed over, is kept).
    #[inline]
    pub fn replaces(&self, s: &ColumnSurface) -> bool {
        at_either(s, self.heights, self.tolerance_m)
    }
}

/// `s` lies within `tolerance` of either of `heights`.
#[inline]
fn at_either(s: &ColumnSurface, heights: (f64, f64), tolerance: f64) -> bool {
    let z = f64::from(s.z);
    (z - heights.0).abs() <= tolerance || (z - heights.1).abs() <= tolerance
}

/// The nosing lines of a model's stairs, indexed by the columns near them.
#[derive(Debug, Clone, Default)]
pub(crate) struct NosingIndex {
    edges: Vec<Edge>,
    /// Column → range into `by_column` of the edges near it.
    map: FxHashMap<u64, (u32, u32)>,
    by_column: Vec<u32>,
}

impl NosingIndex {
    /// The index of every riser of `stairs` whose nosing separates the stair detector's
    /// surfaces below and above it, at the riser's measured heights (see [`separates`]).
    pub fn build(grid: &VoxelGrid, surface: &SurfaceIndex, stairs: &[Stair]) -> NosingIndex {
        let edge_band = BAND_VOXELS * grid.size;
        let mut edges = Vec::new();
        for s in stairs {
            let surfaces: Vec<RegionId> =
                std::iter::once(s.bottom).chain(s.treads.iter().copied()).chain([s.top]).collect();
            let mut stair_edges: Vec<Option<Edge>> = Vec::new();
            for (k, nosing) in s.nosings.iter().enumerate() {
                let (a, b) = (nosing.a.truncate(), nosing.b.truncate());
                let (Some(along), Some(&rise)) =
                    ((b - a).try_normalize(), s.riser_heights_m.get(k))
                else {
                    stair_edges.push(None);
                    continue;
                };
                if !(rise > 0.0) || k + 1 >= surfaces.len() {
                    stair_edges.push(None);
                    continue;
                }
                let way = s.directions.get(k).copied().unwrap_or(s.direction);
                let up = if along.perp().dot(way) >= 0.0 { along.perp() } else { -along.perp() };
                let upper = (surfaces[k + 1], nosing.a.z);
                let lower = (surfaces[k], nosing.a.z - rise);
                let length_m = (b - a).length();
                let edge =
                    Edge { a, along, length_m, up, lower, upper, reach_m: (edge_band, edge_band) };
                stair_edges.push(separates(grid, surface, &edge).then_some(edge));
            }
            // A tread between two nosings is answered by the nearer of those that know one
            // of the column's surfaces: each reaches across the tread to the other (the
            // tapered tread's far end included), so that a column holding only a surface
            // bridged from two treads away is still answered; the floors at the stair's
            // ends only within its band.
            let far = |e: &Edge, o: &Edge| {
                let ends = [o.a, o.a + o.length_m * o.along];
                ends.iter().map(|&p| (p - e.a).dot(e.up).abs()).fold(0.0, f64::max)
            };
            for k in 0..stair_edges.len() {
                let Some(mut e) = stair_edges[k] else { continue };
                if let Some(Some(prev)) = k.checked_sub(1).map(|j| stair_edges[j]) {
                    e.reach_m.0 = e.reach_m.0.max(far(&e, &prev) + 0.5 * grid.size);
                }
                if let Some(Some(next)) = stair_edges.get(k + 1) {
                    e.reach_m.1 = e.reach_m.1.max(far(&e, next) + 0.5 * grid.size);
                }
                edges.push(e);
            }
        }
        let mut pairs: Vec<(u64, u32)> = Vec::new();
        for (i, e) in edges.iter().enumerate() {
            let b = e.a + e.length_m * e.along;
            let reach = e.reach_m.0.max(e.reach_m.1) + grid.size;
            let lo = e.a.min(b) - DVec2::splat(reach);
            let hi = e.a.max(b) + DVec2::splat(reach);
            let (Some((x0, y0)), Some((x1, y1))) =
                (grid.column_of(lo.x, lo.y), grid.column_of(hi.x, hi.y))
            else {
                continue;
            };
            // every column a point within reach of the nosing may lie in
            let half_diagonal = std::f64::consts::FRAC_1_SQRT_2 * grid.size;
            for x in x0..=x1 {
                for y in y0..=y1 {
                    let c = grid.column_centre(x, y) - e.a;
                    let (t, off) = (c.dot(e.along), c.dot(e.up));
                    let near =
                        off >= -e.reach_m.0 - half_diagonal && off <= e.reach_m.1 + half_diagonal;
                    let beside = t >= -half_diagonal && t <= e.length_m + half_diagonal;
                    if near && beside {
                        pairs.push((pack_column(x, y), i as u32));
                    }
                }
            }
        }
        pairs.sort_unstable(); // each column's edges in index order
        let (map, by_column) = by_column(pairs);
        NosingIndex { edges, map, by_column }
    }

    /// The tread `xy` (in column `key`, whose own surfaces are `own`) lies on by the nearest
    /// nosing within reach whose treads the column holds; `plane_z` gives a region's height
    /// at `xy`.
    #[inline]
    pub fn side(
        &self,
        key: u64,
        xy: DVec2,
        own: &[ColumnSurface],
        plane_z: impl Fn(RegionId) -> f64,
    ) -> Option<Side> {
        if self.map.is_empty() {
            return None;
        }
        let &(s, e) = self.map.get(&key)?;
        let (edge, off) = self.by_column[s as usize..e as usize]
            .iter()
            .filter_map(|&i| {
                let edge = &self.edges[i as usize];
                let off = edge.offset(xy)?;
                let within = off >= -edge.reach_m.0 && off <= edge.reach_m.1;
                let held = own.iter().any(|s| edge.holds(s));
                (within && held).then_some((edge, off))
            })
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        let (region, _) = if off >= 0.0 { edge.upper } else { edge.lower };
        // scanned where the column has the tread's own points, else bridged
        let bridged = !own.iter().any(|s| s.region == region && !s.bridged);
        Some(Side {
            surface: ColumnSurface { region, z: plane_z(region) as f32, bridged },
            heights: (edge.lower.1, edge.upper.1),
            tolerance_m: edge.tolerance_m(),
        })
    }
}

/// The nosing line of `edge` separates its two treads: beside its band, at a quarter, half
/// and three quarters of its length, the column before it holds the lower tread's height
/// and the column beyond it the upper's, at two of the three places at least. A riser the
/// detector drew across a tread it missed (two risers taken for one) has that tread, not
/// the lower one, before it, and is left to the columns.
fn separates(grid: &VoxelGrid, surface: &SurfaceIndex, edge: &Edge) -> bool {
    let reach = (BAND_VOXELS + 0.5) * grid.size;
    let tol = edge.tolerance_m();
    let has = |xy: DVec2, z: f64| {
        grid.column_of(xy.x, xy.y).is_some_and(|(x, y)| {
            surface.at_column(x, y).iter().any(|s| (f64::from(s.z) - z).abs() <= tol)
        })
    };
    let seen = [0.25, 0.5, 0.75]
        .iter()
        .filter(|&&f| {
            let on = edge.a + f * edge.length_m * edge.along;
            has(on - reach * edge.up, edge.lower.1) && has(on + reach * edge.up, edge.upper.1)
        })
        .count();
    seen >= 2
}

/// A column's surface belongs to a tread beside a nosing when it lies within this share of
/// the riser of the tread's height, and within [`TREAD_HEIGHT_MAX_M`]: bridged surfaces and
/// a tread's fitted plane lie within a centimetre or two of it, while a tread between two
/// risers that the detector took for one lies half a riser away.
const TREAD_HEIGHT_SHARE: f64 = 0.25;
/// See [`TREAD_HEIGHT_SHARE`] (m).
const TREAD_HEIGHT_MAX_M: f64 = 0.04;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{ScanOptions, StairShape, StairSpec, SyntheticBuilding, Walls};
    use crate::{EnvironmentBuilder, WalkSurface};

    /// Across every riser of scanned stairs, the surface steps up within a centimetre of
    /// the true riser line, on every line across the flight: the going is the stair's, not
    /// the voxel column's.
    #[test]
    fn treads_end_at_the_true_riser_across_the_flight() {
        for (riser, going, width, seed) in
            [(0.23, 0.20, 0.7, 1), (0.19, 0.26, 1.0, 2), (0.15, 0.30, 1.1, 3)]
        {
            let spec = StairSpec {
                shape: StairShape::Straight,
                riser_m: riser,
                risers: Some(12),
                going_m: going,
                width_m: width,
                walls: Walls::Both,
                ..StairSpec::default()
            };
            let building = SyntheticBuilding::stair_case(spec).expect("stair");
            let opts = ScanOptions { target_points: 1_000_000, seed, ..ScanOptions::default() };
            let cloud = building.scan(&opts).expect("scan");
            let model = EnvironmentBuilder::default().build(&cloud).expect("model");
            assert_eq!(model.stairs().len(), 1, "{riser}/{going}: the stair");
            let truth = &building.truth().stair;
            let dir = DVec2::from_array(truth.direction);
            let treads = &truth.treads;
            for k in 1..treads.len() {
                let (below, above) = (&treads[k - 1], &treads[k]);
                // the riser between them, on the plan along the way up
                let edge = DVec2::from_array(above.min)
                    .dot(dir)
                    .min(DVec2::from_array(above.max).dot(dir));
                let centre = 0.5 * (DVec2::from_array(above.min) + DVec2::from_array(above.max));
                for across in [-0.3, -0.15, 0.0, 0.15, 0.3] {
                    let lateral = centre.dot(dir.perp()) + across * (width - 0.1);
                    let at = |d: f64| dir * d + dir.perp() * lateral;
                    let on = |d: f64, z: f64| model.support(at(d), z, 0.015).is_some();
                    let near = edge - 0.012;
                    let far = edge + 0.012;
                    assert!(on(near, below.z), "{riser}/{going} riser {k} at {across}: before");
                    assert!(on(far, above.z), "{riser}/{going} riser {k} at {across}: after");
                    assert!(!on(far, below.z) && !on(near, above.z), "riser {k} at {across}");
                }
            }
        }
    }
}

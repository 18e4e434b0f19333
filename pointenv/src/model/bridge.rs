//! Gap bridging: joining the pieces of one surface, and filling its small holes.
//!
//! Real scans leave holes in floors: the blind spot under the scanner, occlusion shadows
//! behind furniture, the gaps between the rings of a rotating lidar. A floor broken into
//! islands would stop every route, so each region is dilated (on a raster of voxel
//! columns) through *free* columns only, up to the bridging radius:
//!
//! * another region reached at the same height (within the step tolerance) is the same
//!   surface: the two are merged;
//! * the holes are then filled by a morphological closing (dilate, erode back from free
//!   space that the dilation did not reach), so outer edges stay where they were.
//!
//! A column is free for a surface at height z when no point stands between foot and head
//! height above z (no wall, no furniture) and when the first point below z is not another
//! walk surface (no drop: a stairwell opening is never bridged).

use glam::DVec3;

use super::buckets::Buckets;
use super::grow::{column, column_has_points_in, GrowParams, Grown};
use super::layers::Layers;
use super::plane::HeightPlane;
use super::voxel::{Columns, VoxelGrid};

/// Chamfer costs of a raster step: 5 straight, 7 diagonal (≈ 5·√2).
const STRAIGHT: u32 = 5;
const DIAGONAL: u32 = 7;

/// The shared inputs of bridging.
pub(crate) struct Ctx<'a> {
    pub q: &'a [DVec3],
    pub cols: &'a Columns,
    pub grid: &'a VoxelGrid,
    pub layers: &'a Layers,
    /// Region of each layer after growing.
    pub owner: &'a [u32],
    /// The grown regions.
    pub grown: &'a [Grown],
    /// Whether a grown region is a walk surface (not a ceiling).
    pub walkable: &'a [bool],
    /// Region of each Q point (through its layer), or NONE.
    pub point_region: &'a [u32],
    pub params: GrowParams,
    /// Bridging radius in columns.
    pub radius: i64,
}

/// A region's footprint after bridging: columns `(ix, iy)` with their surface height.
#[derive(Debug, Clone, Default)]
pub(crate) struct Footprint {
    /// Columns holding the region's own points, with the layer height.
    pub own: Vec<(u64, u64, f64)>,
    /// Columns filled by bridging, with the plane height.
    pub filled: Vec<(u64, u64, f64)>,
    /// Chamfer distance of each filled column from the region's own columns (raster
    /// steps of 5 per column).
    pub filled_reach: Vec<u32>,
}

struct Raster {
    x0: i64,
    y0: i64,
    w: i64,
    h: i64,
}

impl Raster {
    fn around(ctx: &Ctx, region: &Grown) -> Self {
        let (mut x0, mut y0, mut x1, mut y1) = (i64::MAX, i64::MAX, i64::MIN, i64::MIN);
        for &l in &region.layers {
            let (x, y) = ctx.layers.column_xy(ctx.cols, l as usize);
            let (x, y) = (x as i64, y as i64);
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
        let m = ctx.radius + 1;
        Self { x0: x0 - m, y0: y0 - m, w: x1 - x0 + 1 + 2 * m, h: y1 - y0 + 1 + 2 * m }
    }

    #[inline]
    fn idx(&self, x: i64, y: i64) -> usize {
        ((y - self.y0) * self.w + (x - self.x0)) as usize
    }

    #[inline]
    fn xy(&self, i: usize) -> (i64, i64) {
        let i = i as i64;
        (self.x0 + i % self.w, self.y0 + i / self.w)
    }

    fn len(&self) -> usize {
        (self.w * self.h) as usize
    }
}

/// The dilation of one region through free columns.
struct Dilation {
    raster: Raster,
    plane: HeightPlane,
    own: Vec<bool>,
    /// Chamfer distance from the region (u32::MAX: not reached).
    dist: Vec<u32>,
    /// 0 unknown, 1 free, 2 blocked.
    free: Vec<u8>,
}

impl Ctx<'_> {
    fn is_free(&self, x: i64, y: i64, z: f64) -> bool {
        let p = &self.params;
        if column_has_points_in(self.q, self.cols, x, y, z + p.foot_height, z + p.head_height) {
            return false;
        }
        // The first point below the surface must not be another walk surface (a drop).
        let Some(j) = column(self.cols, x, y) else { return true };
        let (_, s, e) = self.cols.ranges[j];
        let col = &self.q[s as usize..e as usize];
        let below = col.partition_point(|pt| pt.z < z - p.step_tolerance);
        if below == 0 {
            return true;
        }
        let i = s as usize + below - 1;
        let r = self.point_region[i];
        !(r != super::grow::NONE && self.walkable[r as usize])
    }

    fn dilate(&self, region: &Grown) -> Dilation {
        let raster = Raster::around(self, region);
        let plane = bridge_plane(region);
        let n = raster.len();
        let mut own = vec![false; n];
        let mut dist = vec![u32::MAX; n];
        let mut free = vec![0u8; n];
        let limit = STRAIGHT * self.radius as u32;
        let mut heap = Buckets::new(limit);
        for &l in &region.layers {
            let (x, y) = self.layers.column_xy(self.cols, l as usize);
            let i = raster.idx(x as i64, y as i64);
            own[i] = true;
            dist[i] = 0;
        }
        // Only the region's edge seeds the dilation: inside it there is nothing to reach.
        for &l in &region.layers {
            let (x, y) = self.layers.column_xy(self.cols, l as usize);
            let (x, y) = (x as i64, y as i64);
            let edge = NEIGHBOURS.iter().any(|&(dx, dy)| !own[raster.idx(x + dx, y + dy)]);
            if edge {
                heap.push(0, raster.idx(x, y) as u32);
            }
        }
        while let Some((d, i)) = heap.pop() {
            let i = i as usize;
            if d > dist[i] {
                continue;
            }
            let (x, y) = raster.xy(i);
            for (dx, dy) in NEIGHBOURS {
                let (nx, ny) = (x + dx, y + dy);
                if nx < raster.x0
                    || ny < raster.y0
                    || nx >= raster.x0 + raster.w
                    || ny >= raster.y0 + raster.h
                {
                    continue;
                }
                let step = if dx != 0 && dy != 0 { DIAGONAL } else { STRAIGHT };
                let nd = d + step;
                let ni = raster.idx(nx, ny);
                if nd > limit || nd >= dist[ni] {
                    continue;
                }
                if free[ni] == 0 {
                    let c = self.grid.column_centre(nx as u64, ny as u64);
                    free[ni] = if self.is_free(nx, ny, plane.z_at(c.x, c.y)) { 1 } else { 2 };
                }
                if free[ni] == 1 {
                    dist[ni] = nd;
                    heap.push(nd, ni as u32);
                }
            }
        }
        Dilation { raster, plane, own, dist, free }
    }

    /// Other walk regions that the dilation of `region` reaches at the same height.
    pub fn touching(&self, region: &Grown, id: u32) -> Vec<u32> {
        let d = self.dilate(region);
        let mut hits = Vec::new();
        for (i, &dist) in d.dist.iter().enumerate() {
            if dist == u32::MAX || d.own[i] {
                continue;
            }
            let (x, y) = d.raster.xy(i);
            let Some(j) = column(self.cols, x, y) else { continue };
            let c = self.grid.column_centre(x as u64, y as u64);
            let z = d.plane.z_at(c.x, c.y);
            for m in self.layers.of_column(j) {
                let other = self.owner[m];
                if other != id
                    && other != super::grow::NONE
                    && (self.layers.layers[m].z - z).abs() <= self.params.step_tolerance
                    && self.same_tilt(region, &self.grown[other as usize])
                {
                    hits.push(other);
                }
            }
        }
        hits.sort_unstable();
        hits.dedup();
        hits
    }

    /// True unless both planes are well determined and differ in tilt (a ramp meeting a
    /// floor is two surfaces, not one).
    fn same_tilt(&self, a: &Grown, b: &Grown) -> bool {
        const MAX_GRADIENT_DIFFERENCE: f64 = 0.02; // about 1.1°
        (bridge_plane(a).gradient - bridge_plane(b).gradient).length() <= MAX_GRADIENT_DIFFERENCE
    }

    /// The region's footprint: its own columns plus the holes a closing fills.
    pub fn footprint(&self, region: &Grown) -> Footprint {
        let d = self.dilate(region);
        let r = &d.raster;
        let n = r.len();
        // Erode: distance from free columns the dilation did not reach ("outside"),
        // measured through columns that are not blocked, so that the floor of the next
        // room, behind a wall, does not erode this one.
        let mut free = d.free;
        let is_free = |i: usize, free: &mut Vec<u8>| {
            if free[i] == 0 {
                let (x, y) = r.xy(i);
                let c = self.grid.column_centre(x as u64, y as u64);
                free[i] = if self.is_free(x, y, d.plane.z_at(c.x, c.y)) { 1 } else { 2 };
            }
            free[i] == 1
        };
        let mut ext = vec![u32::MAX; n];
        let limit = STRAIGHT * self.radius as u32;
        let mut heap = Buckets::new(limit);
        // Only the free columns just outside the dilation matter: any other outside column
        // is farther from every filled one.
        for i in 0..n {
            if d.dist[i] != u32::MAX {
                continue;
            }
            let (x, y) = r.xy(i);
            let touches = NEIGHBOURS.iter().any(|&(dx, dy)| {
                let (nx, ny) = (x + dx, y + dy);
                nx >= r.x0
                    && ny >= r.y0
                    && nx < r.x0 + r.w
                    && ny < r.y0 + r.h
                    && d.dist[r.idx(nx, ny)] != u32::MAX
            });
            if touches && is_free(i, &mut free) {
                ext[i] = 0;
                heap.push(0, i as u32);
            }
        }
        while let Some((e, i)) = heap.pop() {
            let i = i as usize;
            if e > ext[i] {
                continue;
            }
            let (x, y) = r.xy(i);
            for (dx, dy) in NEIGHBOURS {
                let (nx, ny) = (x + dx, y + dy);
                if nx < r.x0 || ny < r.y0 || nx >= r.x0 + r.w || ny >= r.y0 + r.h {
                    continue;
                }
                let ne = e + if dx != 0 && dy != 0 { DIAGONAL } else { STRAIGHT };
                let ni = r.idx(nx, ny);
                if ne <= limit && ne < ext[ni] && (d.own[ni] || is_free(ni, &mut free)) {
                    ext[ni] = ne;
                    heap.push(ne, ni as u32);
                }
            }
        }
        let mut fp = Footprint::default();
        for &l in &region.layers {
            let (x, y) = self.layers.column_xy(self.cols, l as usize);
            fp.own.push((x, y, self.layers.layers[l as usize].z));
        }
        for i in 0..n {
            if d.own[i] || d.dist[i] == u32::MAX || ext[i] != u32::MAX {
                continue;
            }
            let (x, y) = r.xy(i);
            let c = self.grid.column_centre(x as u64, y as u64);
            fp.filled.push((x as u64, y as u64, d.plane.z_at(c.x, c.y)));
            fp.filled_reach.push(d.dist[i]);
        }
        fp
    }
}

/// Settles the columns that two surfaces a step apart both bridged, or that one bridged
/// over the other's scanned part: each goes to the surface scanned there, else to the one
/// whose scanned part is nearest. Without this a stair tread, bridged over the columns of
/// the treads next to it (the riser up is below foot height, so it does not block; the
/// tread below may be too sparse to show as a drop), would spread over the whole flight.
///
/// Surfaces at the same height (within `step_tolerance`) or more than `foot_height` apart
/// (a table over a floor) do not compete.
pub(crate) fn settle_overlaps<G: Send>(
    fps: &mut [(G, Footprint)],
    step_tolerance: f64,
    foot_height: f64,
) {
    use rayon::prelude::*;
    // (column, reach (0 for scanned), footprint, index in `filled` or OWN, height)
    const OWN: u32 = u32::MAX;
    let mut entries: Vec<(u64, u32, u32, u32, f32)> = Vec::new();
    for (f, (_, fp)) in fps.iter().enumerate() {
        let f = f as u32;
        for &(x, y, z) in &fp.own {
            entries.push((super::voxel::pack_column(x, y), 0, f, OWN, z as f32));
        }
        for (k, (&(x, y, z), &r)) in fp.filled.iter().zip(&fp.filled_reach).enumerate() {
            entries.push((super::voxel::pack_column(x, y), r.max(1), f, k as u32, z as f32));
        }
    }
    if entries.iter().all(|e| e.3 == OWN) {
        return;
    }
    entries.par_sort_unstable_by_key(|e| e.0);
    let mut drop: Vec<(u32, u32)> = Vec::new();
    for group in entries.chunk_by(|a, b| a.0 == b.0) {
        if group.len() < 2 {
            continue;
        }
        for e in group.iter().filter(|e| e.3 != OWN) {
            let beaten = group.iter().any(|o| {
                let dz = f64::from((o.4 - e.4).abs());
                o.2 != e.2 && dz > step_tolerance && dz <= foot_height && (o.1, o.2) < (e.1, e.2)
            });
            if beaten {
                drop.push((e.2, e.3));
            }
        }
    }
    drop.sort_unstable();
    for group in drop.chunk_by(|a, b| a.0 == b.0) {
        let fp = &mut fps[group[0].0 as usize].1;
        let mut keep = vec![true; fp.filled.len()];
        for &(_, k) in group {
            keep[k as usize] = false;
        }
        let mut k = 0;
        fp.filled.retain(|_| {
            k += 1;
            keep[k - 1]
        });
        let mut k = 0;
        fp.filled_reach.retain(|_| {
            k += 1;
            keep[k - 1]
        });
    }
}

const NEIGHBOURS: [(i64, i64); 8] =
    [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)];

/// The plane a region is continued with over a gap: its fit when it has enough points to
/// fix a tilt, else level at its mean height (a few points' tilt, extrapolated a metre,
/// could reach any other surface).
fn bridge_plane(g: &Grown) -> HeightPlane {
    const WELL_FITTED: f64 = 50.0;
    if g.fit.count() >= WELL_FITTED {
        g.fit.plane()
    } else {
        HeightPlane::level(g.fit.mean())
    }
}

/// A union-find over region ids.
pub(crate) struct Union {
    parent: Vec<u32>,
}

impl Union {
    pub fn new(n: usize) -> Self {
        Self { parent: (0..n as u32).collect() }
    }

    pub fn find(&mut self, mut a: u32) -> u32 {
        while self.parent[a as usize] != a {
            let p = self.parent[a as usize];
            self.parent[a as usize] = self.parent[p as usize];
            a = p;
        }
        a
    }

    pub fn join(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.parent[hi as usize] = lo;
        }
    }
}

//! Region growing over surface layers: each connected, near-planar patch one region.
//!
//! A layer joins a region from a neighbouring column when its height is within
//! `step_tolerance` of the neighbour's and within `plane_tolerance` of the region's fitted
//! plane. The first keeps stair treads apart (a riser is a jump in height); the second
//! splits a ramp from the floor at its foot (the slope changes). Where the scan is sparse
//! (a layer with almost no neighbours, as on the far rings of a rotating lidar) the search
//! reaches further, but only across free floor: never through a wall.

use std::collections::VecDeque;

use glam::DVec3;

use super::layers::Layers;
use super::plane::{HeightPlane, PlaneFit};
use super::voxel::{Columns, VoxelGrid};

/// Marks a layer or point that belongs to no region.
pub(crate) const NONE: u32 = u32::MAX;

/// Tolerances of region growing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GrowParams {
    pub step_tolerance: f64,
    pub plane_tolerance: f64,
    /// Largest reach, in columns, of the sparse-scan search.
    pub sparse_reach: i64,
    pub foot_height: f64,
    pub head_height: f64,
}

/// A grown region: its layers and plane sums.
#[derive(Debug, Clone)]
pub(crate) struct Grown {
    pub layers: Vec<u32>,
    pub fit: PlaneFit,
}

/// True when the column `(ix, iy)` holds a point with height in `lo..=hi`.
pub(crate) fn column_has_points_in(
    q: &[DVec3],
    cols: &Columns,
    ix: i64,
    iy: i64,
    lo: f64,
    hi: f64,
) -> bool {
    if ix < 0 || iy < 0 {
        return false;
    }
    let run = cols.run(ix as u64, iy as u64);
    let col = &q[run];
    let first = col.partition_point(|p| p.z < lo);
    col.get(first).is_some_and(|p| p.z <= hi)
}

/// True when the straight way from column `a` to column `b` at height `z` crosses no point
/// between foot and head height: free floor, not a wall.
pub(crate) fn free_path(
    q: &[DVec3],
    cols: &Columns,
    a: (i64, i64),
    b: (i64, i64),
    z: f64,
    p: &GrowParams,
) -> bool {
    let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs());
    (1..steps).all(|s| {
        let t = s as f64 / steps as f64;
        let x = a.0 + ((b.0 - a.0) as f64 * t).round() as i64;
        let y = a.1 + ((b.1 - a.1) as f64 * t).round() as i64;
        !column_has_points_in(q, cols, x, y, z + p.foot_height, z + p.head_height)
    })
}

/// Grow all layers into regions. Returns the regions and each layer's region.
pub(crate) fn grow(
    q: &[DVec3],
    cols: &Columns,
    grid: &VoxelGrid,
    layers: &Layers,
    p: &GrowParams,
) -> (Vec<Grown>, Vec<u32>) {
    let n = layers.layers.len();
    let mut owner = vec![NONE; n];
    let mut regions: Vec<Grown> = Vec::new();
    let mut queue = VecDeque::new();
    let mut found: Vec<usize> = Vec::with_capacity(16);

    for seed in 0..n {
        if owner[seed] != NONE {
            continue;
        }
        let id = regions.len() as u32;
        let seed_point = layer_point(cols, grid, layers, seed);
        let mut fit = PlaneFit::new(seed_point);
        let mut plane = fit.plane();
        let mut next_refit = 16.0;
        let mut members = vec![seed as u32];
        owner[seed] = id;
        add_layer(&mut fit, q, layers, seed);
        queue.push_back(seed);

        while let Some(l) = queue.pop_front() {
            if fit.count() >= next_refit {
                plane = fit.plane();
                next_refit = fit.count() * 1.5;
            }
            let z = layers.layers[l].z;
            let (ix, iy) = layers.column_xy(cols, l);
            let (ix, iy) = (ix as i64, iy as i64);
            let accepts = |m: usize, x: i64, y: i64| {
                let zm = layers.layers[m].z;
                let c = grid.column_centre(x as u64, y as u64);
                (zm - z).abs() <= p.step_tolerance
                    && (zm - plane.z_at(c.x, c.y)).abs() <= p.plane_tolerance
            };
            found.clear();
            let mut occupied = 0;
            for (dx, dy) in RING1 {
                let (x, y) = (ix + dx, iy + dy);
                if let Some(j) = column(cols, x, y) {
                    found.extend(layers.of_column(j).filter(|&m| accepts(m, x, y)));
                    let (_, s, e) = cols.ranges[j];
                    let col = &q[s as usize..e as usize];
                    let k = col.partition_point(|pt| pt.z < z - p.step_tolerance);
                    occupied +=
                        usize::from(col.get(k).is_some_and(|pt| pt.z <= z + p.step_tolerance));
                }
            }
            // A sparse spot (the columns around hold nothing at this height, as between the
            // rings of a rotating lidar) may reach further; a dense edge (a wall, a drop) not.
            if found.len() < 3 && occupied < 3 && p.sparse_reach > 1 {
                // A sparse spot: look further, across free floor only.
                'reach: for r in 2..=p.sparse_reach {
                    let before = found.len();
                    for (x, y) in ring(ix, iy, r) {
                        let Some(j) = column(cols, x, y) else { continue };
                        for m in layers.of_column(j) {
                            if accepts(m, x, y) && free_path(q, cols, (ix, iy), (x, y), z, p) {
                                found.push(m);
                            }
                        }
                    }
                    if found.len() > before {
                        break 'reach;
                    }
                }
            }
            for &m in &found {
                if owner[m] == NONE {
                    owner[m] = id;
                    members.push(m as u32);
                    add_layer(&mut fit, q, layers, m);
                    queue.push_back(m);
                }
            }
        }
        regions.push(Grown { layers: members, fit });
    }
    (regions, owner)
}

const RING1: [(i64, i64); 8] =
    [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)];

/// The columns at Chebyshev distance exactly `r` from `(x, y)`.
/// (No allocation: the sparse search runs at many points.)
fn ring(x: i64, y: i64, r: i64) -> impl Iterator<Item = (i64, i64)> {
    (-r..=r).flat_map(move |dx| {
        // An edge column takes every dy; the others only the two ends, -r and r.
        let step = if dx.abs() == r { 1 } else { 2 * r as usize };
        (-r..=r).step_by(step.max(1)).map(move |dy| (x + dx, y + dy))
    })
}

#[inline]
pub(crate) fn column(cols: &Columns, x: i64, y: i64) -> Option<usize> {
    if x < 0 || y < 0 {
        return None;
    }
    cols.index_of(x as u64, y as u64)
}

fn add_layer(fit: &mut PlaneFit, q: &[DVec3], layers: &Layers, l: usize) {
    for &i in layers.points_of(l) {
        fit.add(q[i as usize]);
    }
}

/// The centre of a layer: its column's centre at its height.
fn layer_point(cols: &Columns, grid: &VoxelGrid, layers: &Layers, l: usize) -> DVec3 {
    let (ix, iy) = layers.column_xy(cols, l);
    let c = grid.column_centre(ix, iy);
    DVec3::new(c.x, c.y, layers.layers[l].z)
}

/// The surface heights found in each coarse cell of the plan, to ask "is there anything to
/// stand on far below?" or "is there a floor just above?" where the scan is too sparse to
/// have the answer in the same column.
pub(crate) struct CoarseHeights {
    factor: u64,
    /// Distinct heights (to 2 cm) per cell, ascending.
    heights: rustc_hash::FxHashMap<(u64, u64), Vec<f32>>,
}

impl CoarseHeights {
    /// Cells of `factor × factor` columns.
    pub fn build(cols: &Columns, layers: &Layers, factor: u64) -> Self {
        let factor = factor.max(1);
        let mut heights: rustc_hash::FxHashMap<(u64, u64), Vec<f32>> = Default::default();
        for l in 0..layers.layers.len() {
            let (ix, iy) = layers.column_xy(cols, l);
            heights.entry((ix / factor, iy / factor)).or_default().push(layers.layers[l].z as f32);
        }
        for v in heights.values_mut() {
            v.sort_by(f32::total_cmp);
            v.dedup_by(|a, b| (*a - *b).abs() < 0.02);
        }
        Self { factor, heights }
    }

    fn cell(&self, ix: u64, iy: u64) -> &[f32] {
        self.heights.get(&(ix / self.factor, iy / self.factor)).map_or(&[], Vec::as_slice)
    }

    fn lowest(&self, ix: u64, iy: u64) -> Option<f64> {
        self.cell(ix, iy).first().map(|&z| f64::from(z))
    }

    /// True when the cell has a surface between `lo` and `hi`.
    fn any_between(&self, ix: u64, iy: u64, lo: f64, hi: f64) -> bool {
        self.cell(ix, iy).iter().any(|&z| f64::from(z) > lo && f64::from(z) < hi)
    }
}

/// Surface heights over the plan at two scales: coarse (half a metre) to find a floor far
/// below a sparse scan's ceiling, fine (two columns) to find the floor a slab's thickness
/// above a ceiling without mistaking the floor beside a stair's top tread for one.
pub(crate) struct SurfaceHeights {
    pub coarse: CoarseHeights,
    pub fine: CoarseHeights,
}

/// The cheap part of telling a ceiling.
pub(crate) enum SlabTest {
    /// Nothing to stand on far below most of it: not a ceiling.
    NothingBelow,
    /// Above a floor and under another a slab's thickness above, over most of it.
    SlabUnderside,
    /// Above a floor, but no slab over it: its edges must tell.
    Undecided,
}

/// A ceiling has something to stand on far below it; the underside of a floor slab also has
/// another surface a slab's thickness above, over most of it (walls run through storeys, so
/// its edges alone cannot tell).
pub(crate) fn slab_test(
    cols: &Columns,
    layers: &Layers,
    region: &Grown,
    heights: &SurfaceHeights,
    min_headroom: f64,
) -> SlabTest {
    let (floors, near) = (&heights.coarse, &heights.fine);
    let n = region.layers.len();
    let (mut over_floor, mut under_slab) = (0usize, 0usize);
    for &l in &region.layers {
        let (ix, iy) = layers.column_xy(cols, l as usize);
        let z = layers.layers[l as usize].z;
        if floors.lowest(ix, iy).is_some_and(|low| low < z - min_headroom) {
            over_floor += 1;
            if near.any_between(ix, iy, z + SLAB_MIN, z + SLAB_MAX) {
                under_slab += 1;
            }
        }
    }
    if over_floor * 10 < n * 3 {
        SlabTest::NothingBelow
    } else if under_slab * 2 >= n {
        SlabTest::SlabUnderside
    } else {
        SlabTest::Undecided
    }
}

/// Thinnest and thickest floor slab (m) between a ceiling and the floor above it.
const SLAB_MIN: f64 = 0.08;
const SLAB_MAX: f64 = 0.6;

/// Whether a grown region is a ceiling rather than a walk surface.
///
/// A floor has walls and furniture rising from its edges; a ceiling has walls hanging down
/// from them, and a walk surface well below it. Both must hold: a landing or a platform
/// whose edges drop away, but with nothing under it to stand on, stays a walk surface.
pub(crate) fn is_ceiling(
    q: &[DVec3],
    cols: &Columns,
    layers: &Layers,
    candidate: &[bool],
    region: &Grown,
    heights: &SurfaceHeights,
    min_headroom: f64,
) -> bool {
    const NEAR: f64 = 0.05;
    const FAR: f64 = 0.4;
    // Hanging walls count only below the deepest riser, so that the riser under a stair's
    // top tread does not make it a ceiling.
    const DEEP: f64 = 0.25;
    match slab_test(cols, layers, region, heights, min_headroom) {
        SlabTest::NothingBelow => return false,
        SlabTest::SlabUnderside => return true,
        SlabTest::Undecided => {}
    }
    // ... or has walls hanging down from its edges rather than rising from them.
    let mut seen = rustc_hash::FxHashSet::default();
    let (mut above, mut below) = (0u32, 0u32);
    for &l in &region.layers {
        let l = l as usize;
        let z = layers.layers[l].z;
        let (ix, iy) = layers.column_xy(cols, l);
        // Inside the surface (a surface at this height all around) there is no edge.
        let inside = RING1.iter().all(|&(dx, dy)| {
            column(cols, ix as i64 + dx, iy as i64 + dy).is_some_and(|j| {
                layers.of_column(j).any(|m| (layers.layers[m].z - z).abs() <= NEAR)
            })
        });
        if inside {
            continue;
        }
        for (dx, dy) in RING1.iter().chain(&[(0, 0)]) {
            let (x, y) = (ix as i64 + dx, iy as i64 + dy);
            let Some(j) = column(cols, x, y) else { continue };
            if !seen.insert(j) {
                continue;
            }
            let (_, s, e) = cols.ranges[j];
            let col = &q[s as usize..e as usize];
            let first = col.partition_point(|p| p.z < z - FAR);
            for (k, p) in col[first..].iter().enumerate() {
                if p.z > z + FAR {
                    break;
                }
                if candidate[s as usize + first + k] {
                    continue;
                }
                if p.z > z + NEAR {
                    above += 1;
                } else if p.z < z - DEEP {
                    below += 1;
                }
            }
        }
    }
    below >= 8 && below > 2 * above
}

/// A region whose plane is fitted to at least this many points has a plane worth judging
/// its layers by (fewer: a small patch whose plane follows its own noise).
const WELL_FITTED: f64 = 50.0;

/// Height of layer `l` off `plane` at its column's centre (m).
fn layer_residual(
    cols: &Columns,
    grid: &VoxelGrid,
    layers: &Layers,
    l: usize,
    plane: &HeightPlane,
) -> f64 {
    let (ix, iy) = layers.column_xy(cols, l);
    let c = grid.column_centre(ix, iy);
    (layers.layers[l].z - plane.z_at(c.x, c.y)).abs()
}

/// Hand the edge layers that a region took from a neighbouring surface back to it.
///
/// Growing from a floor takes the foot of a ramp until the ramp leaves the floor's plane
/// tolerance. Once every plane is fitted, layers farther than `tolerance` from their
/// region's plane are released, and released layers join the neighbouring region whose
/// plane fits them best (within `tolerance`), column by column. Layers that fit nothing are
/// left out of every region.
pub(crate) fn refine(
    cols: &Columns,
    grid: &VoxelGrid,
    layers: &Layers,
    regions: &mut [Grown],
    owner: &mut [u32],
    p: &GrowParams,
    q: &[DVec3],
) {
    const PASSES: usize = 24;
    let tolerance = p.plane_tolerance / 2.0;
    let planes: Vec<_> = regions.iter().map(|g| g.fit.plane()).collect();
    let residual = |l: usize, r: u32| layer_residual(cols, grid, layers, l, &planes[r as usize]);
    let mut loose: Vec<usize> = Vec::new();
    for (l, o) in owner.iter_mut().enumerate() {
        if *o != NONE
            && regions[*o as usize].fit.count() >= WELL_FITTED
            && residual(l, *o) > tolerance
        {
            *o = NONE;
            loose.push(l);
        }
    }
    if loose.is_empty() {
        return;
    }
    for _ in 0..PASSES {
        let mut joins = Vec::new();
        for &l in &loose {
            let (ix, iy) = layers.column_xy(cols, l);
            let z = layers.layers[l].z;
            let mut best: Option<(f64, u32)> = None;
            for (dx, dy) in RING1 {
                let Some(j) = column(cols, ix as i64 + dx, iy as i64 + dy) else { continue };
                for m in layers.of_column(j) {
                    let r = owner[m];
                    if r == NONE || (layers.layers[m].z - z).abs() > p.step_tolerance {
                        continue;
                    }
                    let e = residual(l, r);
                    if e <= tolerance && best.is_none_or(|b| e < b.0) {
                        best = Some((e, r));
                    }
                }
            }
            if let Some((_, r)) = best {
                joins.push((l, r));
            }
        }
        if joins.is_empty() {
            break;
        }
        for &(l, r) in &joins {
            owner[l] = r;
        }
        loose.retain(|&l| owner[l] == NONE);
    }
    rebuild(layers, regions, owner, q);
}

/// Rebuild each region's layers and plane sums from the layers' owners.
fn rebuild(layers: &Layers, regions: &mut [Grown], owner: &[u32], q: &[DVec3]) {
    for g in regions.iter_mut() {
        g.layers.clear();
        g.fit = PlaneFit::new(g.fit.mean());
    }
    for (l, &o) in owner.iter().enumerate() {
        if o != NONE {
            let g = &mut regions[o as usize];
            g.layers.push(l as u32);
            add_layer(&mut g.fit, q, layers, l);
        }
    }
}

/// Hand the layers at a seam between regions of different tilt to the one whose plane fits
/// them better, spreading from the seam for as long as the other region fits better.
///
/// Where a sloped run meets a level surface the two planes differ by less than the plane
/// tolerance for a few columns either side of the seam, and along the whole edge of the
/// level surface: a ramp grown before the platform at its top takes a strip of the
/// platform along its full edge, and [`refine`] keeps it, since the strip pulls the ramp's
/// plane toward itself. Regions of one tilt are left alone (bridging merges them).
pub(crate) fn settle_seams(
    cols: &Columns,
    grid: &VoxelGrid,
    layers: &Layers,
    regions: &mut [Grown],
    owner: &mut [u32],
    p: &GrowParams,
    q: &[DVec3],
) {
    use rayon::prelude::*;
    /// Planes whose gradients differ by less (about 1.1°) are one tilt.
    const SAME_TILT: f64 = 0.02;
    let tolerance = p.plane_tolerance / 2.0;
    let planes: Vec<_> = regions.iter().map(|g| g.fit.plane()).collect();
    let well: Vec<bool> = regions.iter().map(|g| g.fit.count() >= WELL_FITTED).collect();
    let residual = |l: usize, r: u32| layer_residual(cols, grid, layers, l, &planes[r as usize]);
    // The region among `l`'s neighbours that fits it better than its own, if any.
    let better = |l: usize, owner: &[u32]| -> Option<u32> {
        let a = owner[l];
        if a == NONE {
            return None;
        }
        let (ix, iy) = layers.column_xy(cols, l);
        let z = layers.layers[l].z;
        let own = residual(l, a);
        let mut best: Option<(f64, u32)> = None;
        for (dx, dy) in RING1 {
            let Some(j) = column(cols, ix as i64 + dx, iy as i64 + dy) else { continue };
            for m in layers.of_column(j) {
                let b = owner[m];
                if b == NONE
                    || b == a
                    || !well[b as usize]
                    || (layers.layers[m].z - z).abs() > p.step_tolerance
                    || (planes[a as usize].gradient - planes[b as usize].gradient).length()
                        <= SAME_TILT
                {
                    continue;
                }
                let e = residual(l, b);
                if e < own && e <= tolerance && best.is_none_or(|x| e < x.0) {
                    best = Some((e, b));
                }
            }
        }
        best.map(|b| b.1)
    };
    // Two planes of different tilt are not both near level: each seam has a tilted region
    // on one side, so only its layers and their neighbours are looked at (few, in a
    // building: floors are level).
    let tilted: Vec<usize> = regions
        .iter()
        .enumerate()
        .filter(|(_, g)| !g.layers.is_empty() && g.fit.count() >= 3.0)
        .filter(|(r, _)| planes[*r].gradient.length() > SAME_TILT / 2.0)
        .map(|(r, _)| r)
        .collect();
    let first: Vec<(usize, u32)> = {
        let o: &[u32] = owner;
        tilted
            .par_iter()
            .flat_map_iter(|&r| regions[r].layers.iter().map(|&l| l as usize))
            .flat_map_iter(|l| {
                let (ix, iy) = layers.column_xy(cols, l);
                let mut around = vec![l];
                for (dx, dy) in RING1 {
                    let Some(j) = column(cols, ix as i64 + dx, iy as i64 + dy) else { continue };
                    around.extend(layers.of_column(j).filter(|&m| o[m] != NONE && o[m] != o[l]));
                }
                around.into_iter().filter_map(|m| better(m, o).map(|b| (m, b)))
            })
            .collect()
    };
    if first.is_empty() {
        return;
    }
    let mut queue: VecDeque<usize> = VecDeque::new();
    for &(l, b) in &first {
        owner[l] = b;
        queue.push_back(l);
    }
    while let Some(l) = queue.pop_front() {
        let (ix, iy) = layers.column_xy(cols, l);
        for (dx, dy) in RING1 {
            let Some(j) = column(cols, ix as i64 + dx, iy as i64 + dy) else { continue };
            for m in layers.of_column(j) {
                if owner[m] != NONE && owner[m] != owner[l] {
                    if let Some(b) = better(m, owner) {
                        owner[m] = b;
                        queue.push_back(m);
                    }
                }
            }
        }
    }
    rebuild(layers, regions, owner, q);
}

#[cfg(test)]
mod ring_tests {
    #[test]
    fn ring_is_the_chebyshev_circle_in_order() {
        for r in 1..5i64 {
            let got: Vec<_> = super::ring(10, 20, r).collect();
            let want: Vec<_> = (-r..=r)
                .flat_map(|dx| (-r..=r).map(move |dy| (dx, dy)))
                .filter(|&(dx, dy)| dx.abs().max(dy.abs()) == r)
                .map(|(dx, dy)| (10 + dx, 20 + dy))
                .collect();
            assert_eq!(got, want);
        }
    }
}

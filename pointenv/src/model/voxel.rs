//! Voxel-grid downsampling: one point per occupied voxel, at the centroid of its points.
//!
//! Points are keyed by a packed `u64` voxel index and sorted; one linear pass then averages
//! each run of equal keys. The resulting Q is in key order (x-major, then y, then z), so
//! every vertical column of voxels is one contiguous run of Q: the [`Columns`] index and
//! all later neighbourhood work rely on that order.

use glam::DVec3;
use rayon::prelude::*;
use rustc_hash::FxHashMap;

use crate::error::{Error, Result};

/// Bits per axis in a packed voxel key.
const AXIS_BITS: u32 = 21;
const AXIS_MASK: u64 = (1 << AXIS_BITS) - 1;
/// Largest voxel index along one axis.
pub(crate) const AXIS_MAX: u64 = AXIS_MASK;

/// A regular grid of cubic voxels anchored at `origin`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct VoxelGrid {
    pub origin: DVec3,
    pub size: f64,
    /// The cloud's heights lie on a lattice of this pitch (voxel centres, a grid export):
    /// a level change of one voxel is then the lattice's rounding as much as a step.
    pub z_lattice: bool,
}

impl VoxelGrid {
    /// [`VoxelGrid::covering_aligned`] with no lattice.
    #[cfg(test)]
    pub fn covering(lo: DVec3, hi: DVec3, size: f64) -> Result<Self> {
        Self::covering_aligned(lo, hi, size, [None; 3])
    }

    /// A grid that covers `lo..=hi` with voxels of `size`, or an error when the extent needs
    /// more than 2^21 voxels along an axis (shift the origin or use coarser voxels). Along
    /// each axis with a lattice phase `φ` (in voxels, see [`super::lattice::phase`]) the
    /// grid is shifted so that coordinates of that phase fall in the middle of a voxel.
    pub fn covering_aligned(
        lo: DVec3,
        hi: DVec3,
        size: f64,
        phase: [Option<f64>; 3],
    ) -> Result<Self> {
        // One voxel of margin so that neighbour offsets of boundary points stay in range.
        let mut origin = lo - DVec3::splat(size);
        for (axis, phi) in phase.into_iter().enumerate() {
            if let Some(phi) = phi {
                // Boundaries at (φ + ½ + k)·size; the last one at or below the margin.
                let shift = (phi + 0.5) * size;
                origin[axis] = ((origin[axis] - shift) / size).floor() * size + shift;
            }
        }
        let cells = ((hi - origin) / size).ceil() + 1.0;
        let widest = cells.max_element();
        if !(widest < AXIS_MAX as f64) {
            return Err(Error::InvalidParameter {
                name: "voxel_size",
                value: size,
                reason: "the cloud's extent needs more than 2^21 voxels along one axis; \
                         use a larger voxel or crop the cloud",
            });
        }
        Ok(Self { origin, size, z_lattice: phase[2].is_some() })
    }

    /// Integer voxel coordinates of a point inside the grid.
    #[inline]
    pub fn index(&self, p: DVec3) -> [u64; 3] {
        // Inside the grid the offsets are positive, where truncation is floor (and much
        // cheaper than a call to `floor` on baseline x86-64).
        let r = (p - self.origin) / self.size;
        [r.x as u64, r.y as u64, r.z as u64]
    }

    /// Packed key of a point inside the grid.
    #[inline]
    pub fn key(&self, p: DVec3) -> u64 {
        let [x, y, z] = self.index(p);
        pack(x, y, z)
    }

    /// Centre of the column `(ix, iy)` in the xy plane.
    #[inline]
    pub fn column_centre(&self, ix: u64, iy: u64) -> glam::DVec2 {
        glam::DVec2::new(
            self.origin.x + (ix as f64 + 0.5) * self.size,
            self.origin.y + (iy as f64 + 0.5) * self.size,
        )
    }

    /// Column indices `(ix, iy)` of an xy position, or `None` outside the grid.
    #[inline]
    pub fn column_of(&self, x: f64, y: f64) -> Option<(u64, u64)> {
        let fx = ((x - self.origin.x) / self.size).floor();
        let fy = ((y - self.origin.y) / self.size).floor();
        let inside = |f: f64| f >= 0.0 && f < AXIS_MAX as f64;
        (inside(fx) && inside(fy)).then_some((fx as u64, fy as u64))
    }
}

#[inline]
pub(crate) fn pack(x: u64, y: u64, z: u64) -> u64 {
    (x << (2 * AXIS_BITS)) | (y << AXIS_BITS) | z
}

/// The column part `(ix, iy)` of a packed key, itself packed.
#[inline]
pub(crate) fn column_key(key: u64) -> u64 {
    key >> AXIS_BITS
}

#[inline]
pub(crate) fn pack_column(ix: u64, iy: u64) -> u64 {
    (ix << AXIS_BITS) | iy
}

#[inline]
pub(crate) fn unpack_column(c: u64) -> (u64, u64) {
    (c >> AXIS_BITS, c & AXIS_MASK)
}

/// Downsample `points` (all finite, all inside `grid`) to one centroid per voxel, in key
/// order. Returns the points, their keys and how many input points each averages (the
/// weights that make a column's height the mean of its raw points, see
/// [`EnvironmentModel::point_counts`](super::EnvironmentModel::point_counts)).
pub(crate) fn downsample(points: &[DVec3], grid: &VoxelGrid) -> (Vec<DVec3>, Vec<u64>, Vec<u32>) {
    let keyed = sorted_by_voxel(points, grid);

    // Split the sorted keys into chunks on run boundaries and average each chunk in parallel.
    let chunk_starts = run_aligned_chunks(&keyed, rayon::current_num_threads() * 8);
    let parts: Vec<(Vec<DVec3>, Vec<u64>, Vec<u32>)> = chunk_starts
        .par_windows(2)
        .map(|w| {
            let slice = &keyed[w[0]..w[1]];
            let mut out = Vec::new();
            let mut keys = Vec::new();
            let mut counts = Vec::new();
            let mut i = 0;
            while i < slice.len() {
                let key = slice[i].0;
                let mut sum = DVec3::ZERO;
                let mut n = 0u32;
                while i < slice.len() && slice[i].0 == key {
                    sum += points[slice[i].1 as usize];
                    n += 1;
                    i += 1;
                }
                out.push(sum / f64::from(n));
                keys.push(key);
                counts.push(n);
            }
            (out, keys, counts)
        })
        .collect();
    let total: usize = parts.iter().map(|p| p.0.len()).sum();
    let mut q = Vec::with_capacity(total);
    let mut keys = Vec::with_capacity(total);
    let mut counts = Vec::with_capacity(total);
    for (p, k, c) in parts {
        q.extend(p);
        keys.extend(k);
        counts.extend(c);
    }
    (q, keys, counts)
}

/// Voxel sums gathered point by point, for a cloud that is never held whole: what
/// [`downsample`] makes of the same points in the same order, exactly (each voxel's sum
/// is taken in input order from zero, as there). Memory follows the occupied voxels, not
/// the points.
///
/// A hash map of slots, measured against two alternatives on the 7 M and 200 M synthetic
/// offices (2026-12-17): sorting buffers of 4 M points and merging them into key-sorted
/// voxels was as fast at 7 M and 2.8× slower at 200 M (29.4 s against 10.3 s); a
/// direct-mapped cache of recent keys in front of the map was 10–30 % slower at 7 M.
#[derive(Debug, Default)]
pub(crate) struct VoxelSums {
    /// Voxel key → its slot.
    slot_of: FxHashMap<u64, u32>,
    /// Per slot, in first-seen order: key, sum and count.
    slots: Vec<(u64, DVec3, u32)>,
    /// The last point's key and slot: a scan's consecutive points mostly share a voxel,
    /// and then the hash look-up is skipped.
    last: Option<(u64, u32)>,
}

impl VoxelSums {
    /// Adds `points` (finite, inside `grid`).
    pub fn add(&mut self, points: &[DVec3], grid: &VoxelGrid) {
        for p in points {
            let key = grid.key(*p);
            let slot = match self.last {
                Some((k, s)) if k == key => s,
                _ => {
                    let next = self.slots.len() as u32;
                    let s = *self.slot_of.entry(key).or_insert(next);
                    if s == next {
                        self.slots.push((key, DVec3::ZERO, 0));
                    }
                    self.last = Some((key, s));
                    s
                }
            };
            let v = &mut self.slots[slot as usize];
            v.1 += *p;
            v.2 += 1;
        }
    }

    /// Points added so far.
    pub fn points(&self) -> u64 {
        self.slots.iter().map(|s| u64::from(s.2)).sum()
    }

    /// One centroid per voxel in key order, with keys and counts, as [`downsample`].
    pub fn finish(self) -> (Vec<DVec3>, Vec<u64>, Vec<u32>) {
        drop(self.slot_of);
        let mut slots = self.slots;
        slots.par_sort_unstable_by_key(|s| s.0);
        let q = slots.par_iter().map(|s| s.1 / f64::from(s.2)).collect();
        let keys = slots.par_iter().map(|s| s.0).collect();
        let counts = slots.par_iter().map(|s| s.2).collect();
        (q, keys, counts)
    }
}

/// `(voxel key, point index)` pairs sorted by key.
///
/// When the cloud's voxel extent and point count fit in 64 bits together (any building-sized
/// scan), each pair is packed into one `u64` (a dense voxel number above the index) and
/// sorted as plain integers: about twice as fast as sorting pairs.
fn sorted_by_voxel(points: &[DVec3], grid: &VoxelGrid) -> Vec<(u64, u32)> {
    let extent = points
        .par_iter()
        .map(|p| grid.index(*p))
        .reduce(|| [0u64; 3], |a, b| [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])]);
    let dims = extent.map(|e| e + 1);
    let bits = |v: u64| u64::BITS - v.leading_zeros();
    let index_bits = bits(points.len() as u64);
    let voxel_bits = bits(dims[0]) + bits(dims[1]) + bits(dims[2]);
    if voxel_bits + index_bits > 64 {
        let mut keyed: Vec<(u64, u32)> =
            points.par_iter().enumerate().map(|(i, p)| (grid.key(*p), i as u32)).collect();
        // By key, then index: each voxel's points summed in input order, as everywhere.
        keyed.par_sort_unstable();
        return keyed;
    }
    let dense = |p: &DVec3| {
        let [x, y, z] = grid.index(*p);
        (x * dims[1] + y) * dims[2] + z
    };
    let mut packed: Vec<u64> =
        points.par_iter().enumerate().map(|(i, p)| (dense(p) << index_bits) | i as u64).collect();
    packed.par_sort_unstable();
    let mask = (1u64 << index_bits) - 1;
    packed
        .par_iter()
        .map(|&v| {
            let d = v >> index_bits;
            let (xy, z) = (d / dims[2], d % dims[2]);
            (pack(xy / dims[1], xy % dims[1], z), (v & mask) as u32)
        })
        .collect()
}

/// Chunk boundaries (first index of each chunk, then `len`) that never split a run of equal
/// keys.
fn run_aligned_chunks(keyed: &[(u64, u32)], chunks: usize) -> Vec<usize> {
    let n = keyed.len();
    let step = (n / chunks.max(1)).max(1);
    let mut starts = vec![0];
    let mut next = step;
    while next < n {
        let mut b = next;
        while b < n && keyed[b].0 == keyed[b - 1].0 {
            b += 1;
        }
        if b < n && b > *starts.last().unwrap_or(&0) {
            starts.push(b);
        }
        next = b + step;
    }
    starts.push(n);
    starts
}

/// Index of the vertical voxel columns of a key-sorted cloud: each column is one contiguous
/// run of points, sorted by height.
///
/// Lookups go through a dense 2D array when the plan's bounding box is small enough (any
/// building: one memory read, neighbours close in memory), else through a hash map (a
/// georeferenced scan of a whole district).
#[derive(Debug, Clone, Default)]
pub(crate) struct Columns {
    lookup: Lookup,
    /// Per column: packed `(ix, iy)` and the `start..end` run in the cloud.
    pub ranges: Vec<(u64, u32, u32)>,
}

/// Largest dense plan index, in cells (4 bytes each).
const MAX_DENSE_CELLS: u64 = 64 << 20;

#[derive(Debug, Clone)]
enum Lookup {
    /// Row-major over `x0.., y0..`, `nx × ny` cells; `u32::MAX` for an empty column.
    Dense {
        x0: u64,
        y0: u64,
        nx: u64,
        ny: u64,
        cells: Vec<u32>,
    },
    Hashed(FxHashMap<u64, u32>),
}

impl Default for Lookup {
    fn default() -> Self {
        Lookup::Hashed(FxHashMap::default())
    }
}

impl Columns {
    /// Build from the keys of a key-sorted cloud.
    pub fn from_sorted_keys(keys: &[u64]) -> Self {
        let mut ranges: Vec<(u64, u32, u32)> = Vec::new();
        for (i, &k) in keys.iter().enumerate() {
            let c = column_key(k);
            match ranges.last_mut() {
                Some(last) if last.0 == c => last.2 = i as u32 + 1,
                _ => ranges.push((c, i as u32, i as u32 + 1)),
            }
        }
        let (mut x0, mut y0, mut x1, mut y1) = (u64::MAX, u64::MAX, 0, 0);
        for r in &ranges {
            let (x, y) = unpack_column(r.0);
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
        let (nx, ny) = (x1.saturating_sub(x0) + 1, y1.saturating_sub(y0) + 1);
        let lookup = if !ranges.is_empty() && nx.saturating_mul(ny) <= MAX_DENSE_CELLS {
            let mut cells = vec![u32::MAX; (nx * ny) as usize];
            for (j, r) in ranges.iter().enumerate() {
                let (x, y) = unpack_column(r.0);
                cells[((x - x0) * ny + (y - y0)) as usize] = j as u32;
            }
            Lookup::Dense { x0, y0, nx, ny, cells }
        } else {
            let mut map = FxHashMap::default();
            map.reserve(ranges.len());
            for (j, r) in ranges.iter().enumerate() {
                map.insert(r.0, j as u32);
            }
            Lookup::Hashed(map)
        };
        Self { lookup, ranges }
    }

    /// Index into `ranges` of column `(ix, iy)`.
    #[inline]
    pub fn index_of(&self, ix: u64, iy: u64) -> Option<usize> {
        match &self.lookup {
            Lookup::Dense { x0, y0, nx, ny, cells } => {
                let (x, y) = (ix.wrapping_sub(*x0), iy.wrapping_sub(*y0));
                if x >= *nx || y >= *ny {
                    return None;
                }
                let j = cells[(x * ny + y) as usize];
                (j != u32::MAX).then_some(j as usize)
            }
            Lookup::Hashed(map) => map.get(&pack_column(ix, iy)).map(|&j| j as usize),
        }
    }

    /// The run of points in column `(ix, iy)`, empty when the column holds none.
    #[inline]
    pub fn run(&self, ix: u64, iy: u64) -> std::ops::Range<usize> {
        match self.index_of(ix, iy) {
            Some(j) => {
                let (_, s, e) = self.ranges[j];
                s as usize..e as usize
            }
            None => 0..0,
        }
    }

    /// Number of non-empty columns.
    pub fn len(&self) -> usize {
        self.ranges.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_centroid_per_voxel_in_column_order() {
        let pts = vec![
            DVec3::new(0.01, 0.01, 0.01),
            DVec3::new(0.03, 0.03, 0.03),
            DVec3::new(0.51, 0.01, 0.01),
            DVec3::new(0.01, 0.01, 1.01),
        ];
        let grid = VoxelGrid::covering(DVec3::ZERO, DVec3::splat(1.1), 0.05).unwrap();
        let (q, keys, counts) = downsample(&pts, &grid);
        assert_eq!(q.len(), 3);
        assert_eq!(counts, vec![2, 1, 1]);
        assert!((q[0] - DVec3::splat(0.02)).length() < 1e-12);
        assert!(keys.windows(2).all(|w| w[0] < w[1]));
        let cols = Columns::from_sorted_keys(&keys);
        assert_eq!(cols.len(), 2);
        let [ix, iy, _] = grid.index(q[0]);
        assert_eq!(cols.run(ix, iy).len(), 2, "two voxels stacked in one column");
    }

    #[test]
    fn a_lattice_of_voxel_centres_keeps_one_point_per_voxel() {
        // Points on a 5 cm lattice anchored at the origin (voxel centres of another grid);
        // the plain grid has its boundaries on them and rounding splits them unevenly.
        let size = 0.05;
        let pts: Vec<DVec3> = (0..400)
            .map(|i| DVec3::new((i % 20) as f64 + 0.5, (i / 20) as f64 + 0.5, 0.5) * size)
            .collect();
        let (lo, hi) = (DVec3::splat(0.025), DVec3::new(0.975, 0.975, 0.025));
        let phase = super::super::lattice::phase(&pts, size);
        let grid = VoxelGrid::covering_aligned(lo, hi, size, phase).unwrap();
        assert!(grid.origin.cmple(lo - size).all(), "margin kept: {:?}", grid.origin);
        let (q, _, _) = downsample(&pts, &grid);
        assert_eq!(q.len(), pts.len());
        for p in &pts {
            let r = (*p - grid.origin) / size;
            assert!((r - r.floor() - DVec3::splat(0.5)).abs().max_element() < 1e-6);
        }
    }

    #[test]
    fn summed_point_by_point_is_downsampled_whole() {
        // A noisy cloud in an order that revisits voxels, in uneven chunks.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let pts: Vec<DVec3> = (0..20_000)
            .map(|i| {
                let t = f64::from(i % 700) * 0.013;
                DVec3::new(t + 0.01 * next(), 0.4 * next(), 0.002 * next() + (i % 3) as f64)
            })
            .collect();
        let grid = VoxelGrid::covering(DVec3::splat(-0.1), DVec3::splat(10.0), 0.05).unwrap();
        let mut sums = VoxelSums::default();
        for chunk in pts.chunks(999) {
            sums.add(chunk, &grid);
        }
        assert_eq!(sums.points(), pts.len() as u64);
        assert_eq!(sums.finish(), downsample(&pts, &grid), "bit for bit");
    }

    #[test]
    fn huge_extent_is_an_error() {
        let r = VoxelGrid::covering(DVec3::ZERO, DVec3::splat(1e6), 0.05);
        assert!(matches!(r, Err(Error::InvalidParameter { name: "voxel_size", .. })));
    }
}

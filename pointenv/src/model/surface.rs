//! The surface index: for each voxel column, the walk surfaces over it and their heights.

use rustc_hash::FxHashMap;

use super::voxel::pack_column;

/// One walk surface over a column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ColumnSurface {
    pub region: u32,
    pub z: f32,
    /// True when the column was filled by gap bridging (no own point there).
    pub bridged: bool,
}

/// Column → the walk surfaces over it.
#[derive(Debug, Clone, Default)]
pub(crate) struct SurfaceIndex {
    map: FxHashMap<u64, (u32, u32)>,
    entries: Vec<ColumnSurface>,
}

impl SurfaceIndex {
    /// Build from `(ix, iy, surface)` triples in any order.
    pub fn build(items: Vec<(u64, u64, ColumnSurface)>) -> Self {
        let (map, entries) =
            by_column(items.into_iter().map(|(x, y, s)| (pack_column(x, y), s)).collect());
        Self { map, entries }
    }

    /// The surfaces over column `(ix, iy)`.
    #[inline]
    pub fn at_column(&self, ix: u64, iy: u64) -> &[ColumnSurface] {
        match self.map.get(&pack_column(ix, iy)) {
            Some(&(s, e)) => &self.entries[s as usize..e as usize],
            None => &[],
        }
    }
}

impl SurfaceIndex {
    /// Every column with its surfaces, in no particular order.
    pub fn iter(&self) -> impl Iterator<Item = ((u64, u64), &[ColumnSurface])> + '_ {
        self.map.iter().map(|(&key, &(s, e))| {
            (super::voxel::unpack_column(key), &self.entries[s as usize..e as usize])
        })
    }
}

/// `(packed column, item)` pairs in any order grouped by column: each column's range into
/// the items.
pub(crate) fn by_column<T: Copy>(mut items: Vec<(u64, T)>) -> (FxHashMap<u64, (u32, u32)>, Vec<T>) {
    items.sort_unstable_by_key(|&(key, _)| key);
    let mut map = FxHashMap::default();
    let mut entries = Vec::with_capacity(items.len());
    for group in items.chunk_by(|a, b| a.0 == b.0) {
        let start = entries.len() as u32;
        entries.extend(group.iter().map(|&(_, t)| t));
        map.insert(group[0].0, (start, entries.len() as u32));
    }
    (map, entries)
}

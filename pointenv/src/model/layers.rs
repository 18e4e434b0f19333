//! Surface layers: the near-horizontal points of each voxel column, grouped by height.
//!
//! A column through a two-storey building holds a few layers (floor, table top, ceiling,
//! upper floor). Region growing and the surface index work on layers, not single points,
//! which makes them cheap: a layer is found by its column and height.

use glam::DVec3;

use super::voxel::{unpack_column, Columns};

/// One layer: the candidate points of one column within a small height band.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layer {
    /// Column index into [`Columns::ranges`].
    pub col: u32,
    /// Mean height of the layer's points.
    pub z: f64,
    /// First entry in [`Layers::points`].
    pub start: u32,
    /// Number of points.
    pub len: u32,
}

/// All layers of a cloud, grouped by column.
#[derive(Debug, Clone, Default)]
pub(crate) struct Layers {
    pub layers: Vec<Layer>,
    /// Q indices of the layers' points, layer by layer.
    pub points: Vec<u32>,
    /// Layers of column `j` are `col_start[j]..col_start[j + 1]`.
    pub col_start: Vec<u32>,
}

impl Layers {
    /// Group the candidate points of each column into layers: consecutive candidates (by
    /// height) closer than `gap` share a layer.
    pub fn build(q: &[DVec3], cols: &Columns, candidate: &[bool], gap: f64) -> Self {
        let mut out = Layers { col_start: Vec::with_capacity(cols.len() + 1), ..Self::default() };
        for (j, &(_, s, e)) in cols.ranges.iter().enumerate() {
            out.col_start.push(out.layers.len() as u32);
            let mut open: Option<(f64, f64)> = None; // (sum z, last z)
            for i in s..e {
                if !candidate[i as usize] {
                    continue;
                }
                let z = q[i as usize].z;
                match open {
                    Some((sum, last)) if z - last <= gap => {
                        open = Some((sum + z, z));
                        if let Some(l) = out.layers.last_mut() {
                            l.len += 1;
                            l.z = (sum + z) / f64::from(l.len);
                        }
                    }
                    _ => {
                        open = Some((z, z));
                        out.layers.push(Layer {
                            col: j as u32,
                            z,
                            start: out.points.len() as u32,
                            len: 1,
                        });
                    }
                }
                out.points.push(i);
            }
        }
        out.col_start.push(out.layers.len() as u32);
        out
    }

    /// Layers of column `j`.
    #[inline]
    pub fn of_column(&self, j: usize) -> std::ops::Range<usize> {
        self.col_start[j] as usize..self.col_start[j + 1] as usize
    }

    /// Q indices of layer `l`.
    #[inline]
    pub fn points_of(&self, l: usize) -> &[u32] {
        let layer = &self.layers[l];
        &self.points[layer.start as usize..(layer.start + layer.len) as usize]
    }

    /// Column `(ix, iy)` of layer `l`.
    #[inline]
    pub fn column_xy(&self, cols: &Columns, l: usize) -> (u64, u64) {
        unpack_column(cols.ranges[self.layers[l].col as usize].0)
    }
}

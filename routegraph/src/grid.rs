//! A dense horizontal bucket grid over the nodes: neighbour search without O(n²).

use std::ops::Range;

use glam::DVec2;

/// Most cells the grid may have; a wider extent gets coarser cells.
const MAX_CELLS: usize = 1 << 22;

/// Nodes bucketed by square cells; the nodes of one cell are a contiguous id range, because
/// the graph numbers its nodes in cell order.
#[derive(Debug, Clone, Default)]
pub(crate) struct NodeGrid {
    origin: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Nodes of cell `k` are `start[k]..start[k + 1]`.
    start: Vec<u32>,
}

impl NodeGrid {
    /// Buckets `xy` (all finite) in cells of about `cell` metres. Returns the grid and the
    /// order to number the points in: `order[new] = old`.
    pub fn build(xy: &[DVec2], cell: f64) -> (Self, Vec<u32>) {
        if xy.is_empty() {
            return (Self { cell, start: vec![0], ..Self::default() }, Vec::new());
        }
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in xy {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let mut cell = cell;
        let (mut nx, mut ny);
        loop {
            nx = (((hi.x - lo.x) / cell).floor() as usize).saturating_add(1);
            ny = (((hi.y - lo.y) / cell).floor() as usize).saturating_add(1);
            if nx.saturating_mul(ny) <= MAX_CELLS {
                break;
            }
            cell *= 2.0;
        }
        let mut grid = Self { origin: lo, cell, nx, ny, start: Vec::new() };
        let keys: Vec<usize> = xy.iter().map(|p| grid.key(*p)).collect();
        let mut count = vec![0u32; nx * ny + 1];
        for &k in &keys {
            count[k + 1] += 1;
        }
        for k in 0..nx * ny {
            count[k + 1] += count[k];
        }
        let mut fill = count.clone();
        let mut order = vec![0u32; xy.len()];
        for (i, &k) in keys.iter().enumerate() {
            order[fill[k] as usize] = i as u32;
            fill[k] += 1;
        }
        grid.start = count;
        (grid, order)
    }

    fn key(&self, p: DVec2) -> usize {
        let (cx, cy) = self.cell_of(p);
        let cx = cx.clamp(0, self.nx as i64 - 1) as usize;
        let cy = cy.clamp(0, self.ny as i64 - 1) as usize;
        cy * self.nx + cx
    }

    /// The cell coordinates of `p` (may be outside the grid).
    fn cell_of(&self, p: DVec2) -> (i64, i64) {
        let c = (p - self.origin) / self.cell;
        (c.x.floor() as i64, c.y.floor() as i64)
    }

    /// Node ids of the cells overlapping the square of half-side `r` around `p`: a superset
    /// of the nodes within `r` of `p`.
    pub fn near(&self, p: DVec2, r: f64) -> impl Iterator<Item = u32> + '_ {
        let ok = p.is_finite() && r.is_finite() && r >= 0.0 && self.nx > 0;
        let (x0, y0) = self.cell_of(p - DVec2::splat(r));
        let (x1, y1) = self.cell_of(p + DVec2::splat(r));
        let (x0, x1) = (x0.max(0), x1.min(self.nx as i64 - 1));
        let (y0, y1) = (y0.max(0), y1.min(self.ny as i64 - 1));
        let rows = if ok && x0 <= x1 { y0..y1 + 1 } else { 0..0 };
        rows.flat_map(move |y| {
            let a = self.start[y as usize * self.nx + x0 as usize];
            let b = self.start[y as usize * self.nx + x1 as usize + 1];
            a..b
        })
    }

    /// The node-id range of each cell, for a scan over all cells.
    #[allow(dead_code)]
    pub fn cell_range(&self, k: usize) -> Range<u32> {
        self.start[k]..self.start[k + 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_finds_every_point_within_the_radius() {
        let pts: Vec<DVec2> = (0..400)
            .map(|i| DVec2::new((i % 20) as f64 * 0.37, (i / 20) as f64 * 0.29 - 3.0))
            .collect();
        let (grid, order) = NodeGrid::build(&pts, 0.5);
        let sorted: Vec<DVec2> = order.iter().map(|&i| pts[i as usize]).collect();
        for q in [DVec2::new(1.0, -1.0), DVec2::new(-5.0, 0.0), DVec2::new(7.0, 2.5)] {
            let found: Vec<u32> =
                grid.near(q, 0.8).filter(|&i| sorted[i as usize].distance(q) <= 0.8).collect();
            let want = sorted.iter().filter(|p| p.distance(q) <= 0.8).count();
            assert_eq!(found.len(), want);
        }
        assert_eq!(grid.near(DVec2::NAN, 1.0).count(), 0);
    }

    #[test]
    fn huge_extents_get_coarser_cells() {
        let pts = vec![DVec2::ZERO, DVec2::new(1e7, 1e7)];
        let (grid, order) = NodeGrid::build(&pts, 0.5);
        assert!(grid.nx * grid.ny <= MAX_CELLS);
        assert_eq!(order.len(), 2);
        assert_eq!(grid.near(DVec2::ZERO, 0.1).count(), 1);
    }
}

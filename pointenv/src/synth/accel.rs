//! A uniform 2D grid over the solids' footprints, walked with a 2D DDA
//! (Amanatides–Woo) for ray casting.
//!
//! A building is wide and flat, so a grid over x–y is a good fit: a ray is tested only
//! against the solids whose footprint overlaps the cells under its path, nearest cell
//! first, and the walk stops as soon as a hit lies before the current cell's far side.
//! Solids that span many cells (slabs, long walls) are tested once per ray thanks to a
//! per-thread mailbox.

use super::geometry::{Hit, Ray, Solid};

/// Per-thread scratch that remembers which solids a ray was already tested against.
#[derive(Debug, Clone)]
pub(crate) struct Mailbox {
    stamps: Vec<u32>,
    current: u32,
}

impl Mailbox {
    /// A mailbox for `n` solids.
    pub(crate) fn new(n: usize) -> Self {
        Self { stamps: vec![0; n], current: 0 }
    }

    fn next_ray(&mut self) {
        if self.current == u32::MAX {
            self.stamps.iter_mut().for_each(|s| *s = 0);
            self.current = 0;
        }
        self.current += 1;
    }

    /// True the first time solid `i` is seen for the current ray.
    #[inline]
    fn first_visit(&mut self, i: usize) -> bool {
        match self.stamps.get_mut(i) {
            Some(s) if *s != self.current => {
                *s = self.current;
                true
            }
            _ => false,
        }
    }
}

/// The grid: cell lists in compressed-row form.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// `offsets[c]..offsets[c + 1]` index `items` for cell `c = iy * nx + ix`.
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    /// Builds a grid with square cells of about `cell` metres over all footprints.
    pub(crate) fn build(solids: &[Solid], cell: f64) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for s in solids {
            lo = [lo[0].min(s.min.x), lo[1].min(s.min.y)];
            hi = [hi[0].max(s.max.x), hi[1].max(s.max.y)];
        }
        if !(lo[0].is_finite() && hi[0].is_finite() && lo[1].is_finite() && hi[1].is_finite()) {
            lo = [0.0, 0.0];
            hi = [1.0, 1.0];
        }
        let pad = 1e-6;
        let (x0, y0) = (lo[0] - pad, lo[1] - pad);
        let nx = (((hi[0] + pad - x0) / cell).ceil() as usize).max(1);
        let ny = (((hi[1] + pad - y0) / cell).ceil() as usize).max(1);
        let range = |lo: f64, hi: f64, origin: f64, n: usize| {
            let a = ((lo - origin) / cell).floor().max(0.0) as usize;
            let b = ((hi - origin) / cell).floor().max(0.0) as usize;
            (a.min(n - 1), b.min(n - 1))
        };
        let mut counts = vec![0u32; nx * ny + 1];
        let mut spans = Vec::with_capacity(solids.len());
        for s in solids {
            let (ax, bx) = range(s.min.x, s.max.x, x0, nx);
            let (ay, by) = range(s.min.y, s.max.y, y0, ny);
            spans.push((ax, bx, ay, by));
            for iy in ay..=by {
                for ix in ax..=bx {
                    counts[iy * nx + ix + 1] += 1;
                }
            }
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let offsets = counts;
        let mut fill = offsets.clone();
        let mut items = vec![0u32; offsets[nx * ny] as usize];
        for (i, &(ax, bx, ay, by)) in spans.iter().enumerate() {
            for iy in ay..=by {
                for ix in ax..=bx {
                    let c = iy * nx + ix;
                    items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        Self { x0, y0, cell, nx, ny, offsets, items }
    }

    /// The nearest entry of `ray` into any solid with `0 < t < t_max`.
    pub(crate) fn cast(
        &self,
        solids: &[Solid],
        ray: &Ray,
        t_max: f64,
        mailbox: &mut Mailbox,
    ) -> Option<Hit> {
        mailbox.next_ray();
        let (o, d) = (ray.origin, ray.dir);
        let x1 = self.x0 + self.nx as f64 * self.cell;
        let y1 = self.y0 + self.ny as f64 * self.cell;
        // Clip the ray to the grid's rectangle.
        let mut t_in = 0.0f64;
        let mut t_out = t_max;
        for (oa, da, lo, hi) in [(o.x, d.x, self.x0, x1), (o.y, d.y, self.y0, y1)] {
            if da.abs() < 1e-15 {
                if oa < lo || oa > hi {
                    return None;
                }
            } else {
                let (mut ta, mut tb) = ((lo - oa) / da, (hi - oa) / da);
                if ta > tb {
                    std::mem::swap(&mut ta, &mut tb);
                }
                t_in = t_in.max(ta);
                t_out = t_out.min(tb);
            }
        }
        if t_in > t_out {
            return None;
        }
        let p = ray.at(t_in);
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        let mut ix = clamp((p.x - self.x0) / self.cell, self.nx);
        let mut iy = clamp((p.y - self.y0) / self.cell, self.ny);
        let axis = |oa: f64, da: f64, i: usize, origin: f64| -> (isize, f64, f64) {
            if da > 1e-15 {
                (1, (origin + (i + 1) as f64 * self.cell - oa) / da, self.cell / da)
            } else if da < -1e-15 {
                (-1, (origin + i as f64 * self.cell - oa) / da, -self.cell / da)
            } else {
                (0, f64::INFINITY, f64::INFINITY)
            }
        };
        let (sx, mut tx, dtx) = axis(o.x, d.x, ix, self.x0);
        let (sy, mut ty, dty) = axis(o.y, d.y, iy, self.y0);
        let mut best: Option<Hit> = None;
        let mut best_t = t_max;
        loop {
            let c = iy * self.nx + ix;
            let (a, b) = (self.offsets[c] as usize, self.offsets[c + 1] as usize);
            for &item in &self.items[a..b] {
                let i = item as usize;
                if !mailbox.first_visit(i) {
                    continue;
                }
                if let Some((t, normal)) = solids[i].ray_entry(ray, 0.0, best_t) {
                    best_t = t;
                    best = Some(Hit { t, normal, solid: i });
                }
            }
            let cell_exit = tx.min(ty);
            if best_t <= cell_exit || cell_exit >= t_out {
                break;
            }
            if tx < ty {
                match ix.checked_add_signed(sx) {
                    Some(n) if n < self.nx => ix = n,
                    _ => break,
                }
                tx += dtx;
            } else {
                match iy.checked_add_signed(sy) {
                    Some(n) if n < self.ny => iy = n,
                    _ => break,
                }
                ty += dty;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::super::geometry::SolidKind;
    use super::*;
    use glam::DVec3;

    fn brute(solids: &[Solid], ray: &Ray, t_max: f64) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (i, s) in solids.iter().enumerate() {
            let lim = best.map_or(t_max, |b| b.1);
            if let Some((t, _)) = s.ray_entry(ray, 0.0, lim) {
                best = Some((i, t));
            }
        }
        best
    }

    #[test]
    fn grid_matches_brute_force() {
        let mut g = super::super::prng::SplitMix64::new(3);
        let mut solids = Vec::new();
        for _ in 0..60 {
            let a = DVec3::new(g.next_f64() * 20.0, g.next_f64() * 10.0, g.next_f64() * 3.0);
            let e = DVec3::new(g.next_f64() * 3.0, g.next_f64() * 3.0, g.next_f64());
            solids.push(Solid::cuboid(SolidKind::Wall, a, a + e));
        }
        // An enclosing floor and ceiling.
        solids.push(Solid::cuboid(
            SolidKind::Floor,
            DVec3::new(-1.0, -1.0, -0.5),
            DVec3::new(21.0, 11.0, 0.0),
        ));
        solids.push(Solid::cuboid(
            SolidKind::Roof,
            DVec3::new(-1.0, -1.0, 4.0),
            DVec3::new(21.0, 11.0, 4.5),
        ));
        for cell in [0.37, 1.0, 5.0, 100.0] {
            let grid = Grid::build(&solids, cell);
            let mut mb = Mailbox::new(solids.len());
            for _ in 0..3000 {
                let o = DVec3::new(g.next_f64() * 22.0 - 1.0, g.next_f64() * 12.0 - 1.0, 1.5);
                let dir = DVec3::new(g.next_f64() - 0.5, g.next_f64() - 0.5, g.next_f64() - 0.5);
                let ray = Ray::new(o, dir);
                let a = grid.cast(&solids, &ray, 50.0, &mut mb).map(|h| (h.solid, h.t));
                let b = brute(&solids, &ray, 50.0);
                match (a, b) {
                    (None, None) => {}
                    (Some(x), Some(y)) => assert!((x.1 - y.1).abs() < 1e-9, "{x:?} vs {y:?}"),
                    _ => panic!("grid {a:?} vs brute {b:?} for {ray:?}"),
                }
            }
        }
    }

    #[test]
    fn vertical_and_axis_rays() {
        let solids = vec![
            Solid::cuboid(
                SolidKind::Floor,
                DVec3::new(0.0, 0.0, -0.2),
                DVec3::new(10.0, 10.0, 0.0),
            ),
            Solid::cuboid(SolidKind::Wall, DVec3::new(9.0, 0.0, 0.0), DVec3::new(9.2, 10.0, 3.0)),
        ];
        let grid = Grid::build(&solids, 0.5);
        let mut mb = Mailbox::new(solids.len());
        let down = Ray::new(DVec3::new(3.3, 4.4, 1.5), -DVec3::Z);
        let h = grid.cast(&solids, &down, 10.0, &mut mb).expect("floor");
        assert_eq!(h.solid, 0);
        assert!((h.t - 1.5).abs() < 1e-12);
        let east = Ray::new(DVec3::new(3.3, 4.4, 1.5), DVec3::X);
        let h = grid.cast(&solids, &east, 10.0, &mut mb).expect("wall");
        assert_eq!(h.solid, 1);
        assert!((h.t - 5.7).abs() < 1e-12);
        assert!(grid.cast(&solids, &east, 5.0, &mut mb).is_none());
        let up = Ray::new(DVec3::new(3.3, 4.4, 1.5), DVec3::Z);
        assert!(grid.cast(&solids, &up, 10.0, &mut mb).is_none());
        // Starting outside the grid and pointing in.
        let west = Ray::new(DVec3::new(-5.0, 4.4, 1.5), DVec3::X);
        let h = grid.cast(&solids, &west, 50.0, &mut mb).expect("wall from outside");
        assert!((h.t - 14.0).abs() < 1e-12);
    }
}

//! An exact map for tests: axis-aligned floors (flat or sloped) and box obstacles, behind
//! the same traits as a scanned environment model. Geometry known to the millimetre.
#![allow(dead_code)]

use glam::{DVec2, DVec3};
use pointenv::{
    BuildingFeatures, Cylinder, ObstacleQuery, RegionHit, RegionId, Support, SurfaceSample,
    WalkSurface,
};

/// A walkable rectangle, `z = z0 + grad · (xy - min)`.
#[derive(Debug, Clone, Copy)]
pub struct Floor {
    pub min: DVec2,
    pub max: DVec2,
    pub z0: f64,
    pub grad: DVec2,
}

impl Floor {
    pub fn flat(min: (f64, f64), max: (f64, f64), z: f64) -> Self {
        Self { min: min.into(), max: max.into(), z0: z, grad: DVec2::ZERO }
    }

    pub fn sloped(min: (f64, f64), max: (f64, f64), z0: f64, grad: (f64, f64)) -> Self {
        Self { min: min.into(), max: max.into(), z0, grad: grad.into() }
    }

    pub fn z(&self, xy: DVec2) -> f64 {
        self.z0 + self.grad.dot(xy - self.min)
    }

    pub fn contains(&self, xy: DVec2) -> bool {
        xy.cmpge(self.min).all() && xy.cmple(self.max).all()
    }
}

/// A solid box: an obstacle wherever it stands between foot and head height.
#[derive(Debug, Clone, Copy)]
pub struct Block {
    pub min: DVec3,
    pub max: DVec3,
}

impl Block {
    pub fn new(min: (f64, f64, f64), max: (f64, f64, f64)) -> Self {
        Self { min: min.into(), max: max.into() }
    }

    /// Horizontal distance from `p` to the box's footprint (0 inside).
    pub fn distance_xy(&self, p: DVec2) -> f64 {
        let d = (self.min.truncate() - p).max(p - self.max.truncate()).max(DVec2::ZERO);
        d.length()
    }

    pub fn distance(&self, p: DVec3) -> f64 {
        (self.min - p).max(p - self.max).max(DVec3::ZERO).length()
    }
}

#[derive(Debug, Clone, Default)]
pub struct BoxWorld {
    pub floors: Vec<Floor>,
    pub blocks: Vec<Block>,
}

impl BoxWorld {
    /// Walls of `thickness` around the rectangle `min`–`max`, `height` tall, from `z`.
    pub fn walls_around(&mut self, min: (f64, f64), max: (f64, f64), z: f64, t: f64, h: f64) {
        let (x0, y0, x1, y1) = (min.0, min.1, max.0, max.1);
        self.blocks.push(Block::new((x0 - t, y0 - t, z), (x1 + t, y0, z + h)));
        self.blocks.push(Block::new((x0 - t, y1, z), (x1 + t, y1 + t, z + h)));
        self.blocks.push(Block::new((x0 - t, y0, z), (x0, y1, z + h)));
        self.blocks.push(Block::new((x1, y0, z), (x1 + t, y1, z + h)));
    }
}

/// No stairs or ramps: boxes only, exact.
impl BuildingFeatures for BoxWorld {
    fn resolution_m(&self) -> f64 {
        0.0
    }
}

impl WalkSurface for BoxWorld {
    fn regions_in_cylinder(&self, cyl: &Cylinder) -> Vec<RegionHit> {
        self.floors
            .iter()
            .enumerate()
            .filter_map(|(i, f)| {
                let c = cyl.centre.clamp(f.min, f.max);
                let z = f.z(c);
                (c.distance(cyl.centre) <= cyl.radius_m && z >= cyl.z_min && z <= cyl.z_max)
                    .then(|| RegionHit { region: i as RegionId, count: 1, centroid: c.extend(z) })
            })
            .collect()
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        self.floors
            .iter()
            .enumerate()
            .filter(|(_, f)| f.contains(xy))
            .map(|(i, f)| (i, f.z(xy)))
            .filter(|&(_, z)| (z - near_z).abs() <= max_dz)
            .min_by(|a, b| (a.1 - near_z).abs().total_cmp(&(b.1 - near_z).abs()))
            .map(|(i, z)| Support { z, region: i as RegionId, bridged: false })
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        self.floors
            .iter()
            .enumerate()
            .filter(|(_, f)| f.contains(p.truncate()))
            .map(|(i, f)| (i, f.z(p.truncate())))
            .filter(|&(_, z)| z <= p.z + tolerance)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, z)| Support { z, region: i as RegionId, bridged: false })
    }

    fn region_count(&self) -> usize {
        self.floors.len()
    }

    fn surface_samples(&self, spacing: f64) -> Vec<SurfaceSample> {
        let mut out = Vec::new();
        for (i, f) in self.floors.iter().enumerate() {
            let before = out.len();
            let (k0, k1) = ((f.min / spacing - 0.5).ceil(), (f.max / spacing - 0.5).floor());
            let mut ky = k0.y;
            while ky <= k1.y {
                let mut kx = k0.x;
                while kx <= k1.x {
                    let xy = (DVec2::new(kx, ky) + 0.5) * spacing;
                    out.push(SurfaceSample { position: xy.extend(f.z(xy)), region: i as RegionId });
                    kx += 1.0;
                }
                ky += 1.0;
            }
            if out.len() == before {
                let c = (f.min + f.max) * 0.5;
                out.push(SurfaceSample { position: c.extend(f.z(c)), region: i as RegionId });
            }
        }
        out
    }
}

impl ObstacleQuery for BoxWorld {
    fn clearance(&self, at: DVec3, foot: f64, head: f64, max_radius: f64) -> f64 {
        let (lo, hi) = (at.z + foot, at.z + head);
        self.blocks
            .iter()
            .filter(|b| b.max.z >= lo && b.min.z <= hi)
            .map(|b| b.distance_xy(at.truncate()))
            .fold(max_radius, f64::min)
            .max(0.0)
    }

    fn segment_clearance(&self, a: DVec3, b: DVec3, max_radius: f64) -> f64 {
        (0..=32)
            .map(|k| a.lerp(b, k as f64 / 32.0))
            .flat_map(|p| self.blocks.iter().map(move |b| b.distance(p)))
            .fold(max_radius, f64::min)
    }
}

/// A straight corridor along x, `width` wide, `length` long, walled, on z = 0.
pub fn corridor(length: f64, width: f64) -> BoxWorld {
    let mut w =
        BoxWorld { floors: vec![Floor::flat((0.0, 0.0), (length, width), 0.0)], blocks: vec![] };
    w.walls_around((0.0, 0.0), (length, width), 0.0, 0.2, 2.5);
    w
}

/// An L-shaped corridor `width` wide: along x from x = 0 to `a`, then along y up to `b`.
/// The inner corner is at `(a - width, width)`.
pub fn l_corridor(a: f64, b: f64, width: f64) -> BoxWorld {
    let mut w = BoxWorld {
        floors: vec![
            Floor::flat((0.0, 0.0), (a, width), 0.0),
            Floor::flat((a - width, width), (a, b), 0.0),
        ],
        blocks: vec![],
    };
    let (t, h) = (0.2, 2.5);
    w.blocks.push(Block::new((-t, -t, 0.0), (a + t, 0.0, h))); // south
    w.blocks.push(Block::new((a, 0.0, 0.0), (a + t, b + t, h))); // east
    w.blocks.push(Block::new((-t, 0.0, 0.0), (0.0, width + t, h))); // west end
    w.blocks.push(Block::new((a - width - t, b, 0.0), (a, b + t, h))); // north end
    w.blocks.push(Block::new((-t, width, 0.0), (a - width, width + t, h))); // inner, along x
    w.blocks.push(Block::new((a - width - t, width, 0.0), (a - width, b, h))); // inner, along y
    w
}

/// Two rooms 4 m × 3 m side by side, joined by a door of `door` width in the middle of
/// the 0.15 m wall between them.
pub fn two_rooms(door: f64) -> BoxWorld {
    let mut w =
        BoxWorld { floors: vec![Floor::flat((0.0, 0.0), (8.15, 3.0), 0.0)], blocks: vec![] };
    w.walls_around((0.0, 0.0), (8.15, 3.0), 0.0, 0.2, 2.5);
    let (y0, y1) = (1.5 - door / 2.0, 1.5 + door / 2.0);
    w.blocks.push(Block::new((4.0, 0.0, 0.0), (4.15, y0, 2.5)));
    w.blocks.push(Block::new((4.0, y1, 0.0), (4.15, 3.0, 2.5)));
    w.blocks.push(Block::new((4.0, y0, 2.1), (4.15, y1, 2.5))); // the lintel, above head height
    w
}

/// A hall 16 m × 6 m: ground floor z = 0 in the west, a landing `risers × riser` high in
/// the east (from x = `stair_top_x`), joined by a straight stair along y 0–1.2 (goings
/// 0.28 m, first riser at x = 10, a parapet on its north side), and, with `ramp = Some(n)`,
/// by a 1:n ramp along y 4.5–5.7 between parapets. The landing's front is a wall where
/// neither arrives. Obstacles are only what a scan would call one: walls and parapets.
pub fn stair_hall(risers: usize, riser: f64, ramp: Option<f64>) -> BoxWorld {
    let (going, xs) = (0.28, 10.0);
    let x_top = stair_top_x(risers);
    let top = risers as f64 * riser;
    let mut w = BoxWorld::default();
    w.floors.push(Floor::flat((0.0, 0.0), (x_top, 6.0), 0.0));
    for k in 1..risers {
        let x = xs + (k - 1) as f64 * going;
        w.floors.push(Floor::flat((x, 0.0), (x + going, 1.2), k as f64 * riser));
    }
    w.floors.push(Floor::flat((x_top, 0.0), (16.0, 6.0), top));
    w.walls_around((0.0, 0.0), (16.0, 6.0), 0.0, 0.2, top + 2.5);
    w.blocks.push(Block::new((xs, 1.2, 0.0), (x_top, 1.3, top + 1.0)));
    let front = |w: &mut BoxWorld, y0: f64, y1: f64| {
        w.blocks.push(Block::new((x_top - 0.05, y0, 0.0), (x_top, y1, top)));
    };
    match ramp {
        Some(n) => {
            let xr0 = x_top - top * n;
            assert!(xr0 > 0.5, "ramp too long for the hall");
            w.floors.push(Floor::sloped((xr0, 4.5), (x_top, 5.7), 0.0, (1.0 / n, 0.0)));
            w.blocks.push(Block::new((xr0, 4.4, 0.0), (x_top, 4.5, top + 1.0)));
            w.blocks.push(Block::new((xr0, 5.7, 0.0), (x_top, 5.8, top + 1.0)));
            front(&mut w, 1.3, 4.4);
            front(&mut w, 5.8, 6.0);
        }
        None => front(&mut w, 1.3, 6.0),
    }
    w
}

/// Where the stair of [`stair_hall`] arrives on the landing.
pub fn stair_top_x(risers: usize) -> f64 {
    10.0 + (risers - 1) as f64 * 0.28
}

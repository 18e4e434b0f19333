//! Exact analytic walk surfaces for tests, benches and examples: a level floor with holes
//! ([`GridFloor`]), a floor, a straight stair and a ramp running along +X, described by
//! their height profile z(x) ([`ProfileSurface`]), and stairs in plan, straight, L, U and
//! winder ([`PlanSurface`]), sampled as a scanner would see them (points on a 2 cm lattice),
//! implementing [`pointenv::WalkSurface`] exactly.
//!
//! ```
//! use gait::testing::ProfileSurface;
//! use pointenv::WalkSurface;
//! use glam::DVec2;
//! // 5 risers of 0.17 m, goings of 0.28 m, the first riser at x = 0
//! let stair = ProfileSurface::stair(0.17, 0.28, 5);
//! assert_eq!(stair.support(DVec2::new(0.3, 0.0), 0.3, 0.1).unwrap().z, 0.34);
//! assert_eq!(stair.nosings().len(), 5);
//! ```

mod grid;
mod plan;

pub use grid::GridFloor;
pub use plan::{PlanSurface, StairShape, Tread, Turn};

use glam::{DVec2, DVec3};
use pointenv::{Cylinder, RegionHit, RegionId, Support, SurfaceSample, WalkSurface};

/// One piece of a profile: z linear in x over [x0, x1), its own walk-surface region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Start, m.
    pub x0: f64,
    /// End (exclusive), m.
    pub x1: f64,
    /// Height at `x0`, m.
    pub z0: f64,
    /// Height at `x1`, m.
    pub z1: f64,
}

impl Piece {
    /// Height at `x` (clamped to the piece).
    pub fn z_at(&self, x: f64) -> f64 {
        let t = ((x - self.x0) / (self.x1 - self.x0)).clamp(0.0, 1.0);
        self.z0 + (self.z1 - self.z0) * t
    }
}

/// A walk surface whose height depends on x only (pieces in order along +X), `half_width_m`
/// either side of y = 0, sampled on a lattice of `spacing_m` metres.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileSurface {
    /// The pieces, sorted along +X, touching.
    pub pieces: Vec<Piece>,
    /// Half the width in y, m.
    pub half_width_m: f64,
    /// Lattice spacing of the sample points, m (2 cm: the scans' voxel size).
    pub spacing_m: f64,
}

/// Floor before the first riser and landing after the last, m: room for a few steps.
const RUN_OUT: f64 = 4.0;

impl ProfileSurface {
    /// A level floor at z = 0 from x = −4 to 8 m.
    pub fn flat() -> ProfileSurface {
        ProfileSurface::from_pieces(vec![Piece {
            x0: -RUN_OUT,
            x1: 2.0 * RUN_OUT,
            z0: 0.0,
            z1: 0.0,
        }])
    }

    /// A straight stair up along +X: floor at 0 for x < 0, then `risers` risers of `riser`
    /// m, the first at x = 0, one every `going` m, then the upper landing (4 m deep). Each
    /// tread is its own region.
    pub fn stair(riser: f64, going: f64, risers: usize) -> ProfileSurface {
        let mut pieces = vec![Piece { x0: -RUN_OUT, x1: 0.0, z0: 0.0, z1: 0.0 }];
        for k in 1..=risers {
            let x0 = (k - 1) as f64 * going;
            let x1 = if k == risers { x0 + RUN_OUT } else { x0 + going };
            let z = k as f64 * riser;
            pieces.push(Piece { x0, x1, z0: z, z1: z });
        }
        ProfileSurface::from_pieces(pieces)
    }

    /// A ramp up along +X of `slope` (rise/run) and `rise` m, starting at x = 0, with level
    /// floor before and a landing after.
    pub fn ramp(slope: f64, rise: f64) -> ProfileSurface {
        let run = rise / slope;
        ProfileSurface::from_pieces(vec![
            Piece { x0: -RUN_OUT, x1: 0.0, z0: 0.0, z1: 0.0 },
            Piece { x0: 0.0, x1: run, z0: 0.0, z1: rise },
            Piece { x0: run, x1: run + RUN_OUT, z0: rise, z1: rise },
        ])
    }

    /// The surface of `pieces`, 3 m wide, on a 2 cm lattice.
    pub fn from_pieces(pieces: Vec<Piece>) -> ProfileSurface {
        ProfileSurface { pieces, half_width_m: 1.5, spacing_m: 0.02 }
    }

    /// The piece under `x`, if any.
    pub fn piece_at(&self, x: f64) -> Option<(usize, &Piece)> {
        self.pieces.iter().enumerate().find(|(_, p)| x >= p.x0 && x < p.x1)
    }

    /// Height of the surface at `x` (None off the ends).
    pub fn height(&self, x: f64) -> Option<f64> {
        self.piece_at(x).map(|(_, p)| p.z_at(x))
    }

    /// The nosings: (x, height of the upper tread, riser height) where the surface steps by
    /// more than 1 cm.
    pub fn nosings(&self) -> Vec<(f64, f64, f64)> {
        self.pieces
            .windows(2)
            .filter(|w| (w[1].z0 - w[0].z1).abs() > 0.01)
            .map(|w| (w[1].x0, w[1].z0.max(w[0].z1), (w[1].z0 - w[0].z1).abs()))
            .collect()
    }

    /// The x of the top's start (the last piece) and its height.
    pub fn top(&self) -> (f64, f64) {
        let last =
            self.pieces.last().copied().unwrap_or(Piece { x0: 0.0, x1: 0.0, z0: 0.0, z1: 0.0 });
        (last.x0, last.z0)
    }

    fn inside(&self, xy: DVec2) -> bool {
        xy.y.abs() <= self.half_width_m
    }
}

/// The lattice indices (points `k × spacing`) a disc of `radius` about `centre` can cover
/// along one axis: every lattice surface here samples its points the same way.
fn lattice_span(centre: f64, radius: f64, spacing: f64) -> std::ops::RangeInclusive<i64> {
    ((centre - radius) / spacing).floor() as i64..=((centre + radius) / spacing).ceil() as i64
}

/// Region hits from per-region (count, sum of points), the region's index its id: the
/// regions with points, most points first (as `WalkSurface::regions_in_cylinder` orders).
fn region_hits(acc: Vec<(usize, DVec3)>) -> Vec<RegionHit> {
    let mut hits: Vec<RegionHit> = acc
        .into_iter()
        .enumerate()
        .filter(|(_, (n, _))| *n > 0)
        .map(|(k, (n, sum))| RegionHit {
            region: k as RegionId,
            count: n,
            centroid: sum / n as f64,
        })
        .collect();
    hits.sort_by(|a, b| b.count.cmp(&a.count).then(a.region.cmp(&b.region)));
    hits
}

impl WalkSurface for ProfileSurface {
    fn regions_in_cylinder(&self, c: &Cylinder) -> Vec<RegionHit> {
        if !(c.centre.is_finite() && c.radius_m.is_finite()) {
            return vec![];
        }
        let s = self.spacing_m;
        let mut acc: Vec<(usize, DVec3)> = vec![(0, DVec3::ZERO); self.pieces.len()];
        for i in lattice_span(c.centre.x, c.radius_m, s) {
            let x = i as f64 * s;
            let Some((k, piece)) = self.piece_at(x) else { continue };
            let z = piece.z_at(x);
            if z < c.z_min || z > c.z_max {
                continue;
            }
            for j in lattice_span(c.centre.y, c.radius_m, s) {
                let p = DVec2::new(x, j as f64 * s);
                if p.distance_squared(c.centre) <= c.radius_m * c.radius_m && self.inside(p) {
                    acc[k].0 += 1;
                    acc[k].1 += p.extend(z);
                }
            }
        }
        region_hits(acc)
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        if !self.inside(xy) {
            return None;
        }
        let (k, p) = self.piece_at(xy.x)?;
        let z = p.z_at(xy.x);
        ((z - near_z).abs() <= max_dz).then_some(Support {
            z,
            region: k as RegionId,
            bridged: false,
        })
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        if !self.inside(p.truncate()) {
            return None;
        }
        let (k, piece) = self.piece_at(p.x)?;
        let z = piece.z_at(p.x);
        (z <= p.z + tolerance).then_some(Support { z, region: k as RegionId, bridged: false })
    }

    fn region_count(&self) -> usize {
        self.pieces.len()
    }

    fn surface_samples(&self, spacing: f64) -> Vec<SurfaceSample> {
        self.pieces
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let x = 0.5 * (p.x0 + p.x1);
                let _ = spacing;
                SurfaceSample { position: DVec3::new(x, 0.0, p.z_at(x)), region: k as RegionId }
            })
            .collect()
    }
}

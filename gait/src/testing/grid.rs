//! A level floor of points on a lattice, with optional holes: the stand-in for a scanned
//! floor in gait's tests and benches.

use glam::{DVec2, DVec3};
use pointenv::{Cylinder, RegionHit, Support, SurfaceSample, WalkSurface};

use super::lattice_span;

/// A level floor at `z_m` sampled every `spacing_m` metres inside `bounds`, minus `holes`
/// (axis-aligned rectangles, min and max corners).
#[derive(Debug, Clone, PartialEq)]
pub struct GridFloor {
    /// Height, m.
    pub z_m: f64,
    /// Lattice spacing, m (2 cm: the scans' voxel size).
    pub spacing_m: f64,
    /// Min and max corners of the sampled area, m.
    pub bounds: (DVec2, DVec2),
    /// Rectangles without points (min and max corners, open), m.
    pub holes: Vec<(DVec2, DVec2)>,
}

impl GridFloor {
    /// A floor at `z` without holes, 20 km across (endless for a walk), on a 2 cm lattice.
    pub fn open(z: f64) -> GridFloor {
        GridFloor {
            z_m: z,
            spacing_m: 0.02,
            bounds: (DVec2::splat(-1e4), DVec2::splat(1e4)),
            holes: Vec::new(),
        }
    }

    /// Whether the floor has a point at (or, between lattice points, under) `p`.
    pub fn has_point(&self, p: DVec2) -> bool {
        let (lo, hi) = self.bounds;
        p.x >= lo.x
            && p.y >= lo.y
            && p.x <= hi.x
            && p.y <= hi.y
            && !self.holes.iter().any(|(a, b)| p.x > a.x && p.x < b.x && p.y > a.y && p.y < b.y)
    }
}

impl WalkSurface for GridFloor {
    fn regions_in_cylinder(&self, c: &Cylinder) -> Vec<RegionHit> {
        if !(c.z_min <= self.z_m && c.z_max >= self.z_m && c.centre.is_finite()) {
            return vec![];
        }
        let s = self.spacing_m;
        let mut n = 0usize;
        let mut sum = DVec2::ZERO;
        for i in lattice_span(c.centre.x, c.radius_m, s) {
            for j in lattice_span(c.centre.y, c.radius_m, s) {
                let p = DVec2::new(i as f64 * s, j as f64 * s);
                if p.distance_squared(c.centre) <= c.radius_m * c.radius_m && self.has_point(p) {
                    n += 1;
                    sum += p;
                }
            }
        }
        if n == 0 {
            return vec![];
        }
        vec![RegionHit { region: 0, count: n, centroid: (sum / n as f64).extend(self.z_m) }]
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        ((self.z_m - near_z).abs() <= max_dz && self.has_point(xy)).then_some(Support {
            z: self.z_m,
            region: 0,
            bridged: false,
        })
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        (self.z_m <= p.z + tolerance && self.has_point(p.truncate())).then_some(Support {
            z: self.z_m,
            region: 0,
            bridged: false,
        })
    }

    fn region_count(&self) -> usize {
        1
    }

    fn surface_samples(&self, _spacing: f64) -> Vec<SurfaceSample> {
        vec![]
    }
}

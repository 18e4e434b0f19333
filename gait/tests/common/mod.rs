//! Test surfaces: a floor of points on a 2 cm grid, with optional holes, implementing
//! `pointenv::WalkSurface` exactly.
#![allow(dead_code)]

use glam::{DVec2, DVec3};
use pointenv::{Cylinder, RegionHit, Support, SurfaceSample, WalkSurface};

/// A level floor at `z` sampled every `spacing` metres inside `bounds`, minus `holes`
/// (axis-aligned rectangles, min and max corners).
#[derive(Debug, Clone)]
pub struct GridFloor {
    pub z: f64,
    pub spacing: f64,
    pub bounds: (DVec2, DVec2),
    pub holes: Vec<(DVec2, DVec2)>,
}

impl GridFloor {
    pub fn open(z: f64) -> GridFloor {
        GridFloor {
            z,
            spacing: 0.02,
            bounds: (DVec2::splat(-1e4), DVec2::splat(1e4)),
            holes: Vec::new(),
        }
    }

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
        if !(c.z_min <= self.z && c.z_max >= self.z && c.centre.is_finite()) {
            return vec![];
        }
        let s = self.spacing;
        let (i0, i1) = (
            ((c.centre.x - c.radius) / s).floor() as i64,
            ((c.centre.x + c.radius) / s).ceil() as i64,
        );
        let (j0, j1) = (
            ((c.centre.y - c.radius) / s).floor() as i64,
            ((c.centre.y + c.radius) / s).ceil() as i64,
        );
        let mut n = 0usize;
        let mut sum = DVec2::ZERO;
        for i in i0..=i1 {
            for j in j0..=j1 {
                let p = DVec2::new(i as f64 * s, j as f64 * s);
                if p.distance_squared(c.centre) <= c.radius * c.radius && self.has_point(p) {
                    n += 1;
                    sum += p;
                }
            }
        }
        if n == 0 {
            return vec![];
        }
        vec![RegionHit { region: 0, count: n, centroid: (sum / n as f64).extend(self.z) }]
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        ((self.z - near_z).abs() <= max_dz && self.has_point(xy)).then_some(Support {
            z: self.z,
            region: 0,
            bridged: false,
        })
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        (self.z <= p.z + tolerance && self.has_point(p.truncate())).then_some(Support {
            z: self.z,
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

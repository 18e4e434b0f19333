//! Solid primitives of a synthetic building and ray casting against them.
//!
//! Every solid is an axis-aligned box, optionally cut by a sloped top plane and/or a
//! sloped bottom plane (`z = c + gx·x + gy·y`), and optionally by the vertical sides of a
//! convex polygon footprint (a *prism*, [`Solid::prism`]). Boxes model slabs, walls,
//! treads, landings, furniture and rails; a box with a sloped top models a ramp run or a
//! parapet that follows a stair's pitch line; a prism models a tapered winder tread, or
//! a wall or tread turned away from the axes. All solids are convex, so a ray enters each
//! at most once.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

/// What a solid is, which decides whether its top is a walk surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolidKind {
    /// A floor slab (the ground slab or the upper floor slab; its top is walkable).
    Floor,
    /// The roof slab (its underside is the upper storey's ceiling; its top is not walkable).
    Roof,
    /// A wall or a lintel over a doorway.
    Wall,
    /// A stair tread block (solid from the ground floor up to the tread).
    Stair,
    /// A sloped ramp run.
    Ramp,
    /// A ramp landing (or the block at the top of a ramp).
    Landing,
    /// A raised platform on a floor.
    Platform,
    /// A door threshold (a low strip across a doorway; walkable).
    Threshold,
    /// A parapet, balustrade rail or post.
    Guard,
    /// Furniture: a desk, cabinet or table.
    Furniture,
}

impl SolidKind {
    /// True when a person may stand on the top of a solid of this kind.
    pub fn is_walkable(self) -> bool {
        matches!(
            self,
            SolidKind::Floor
                | SolidKind::Stair
                | SolidKind::Ramp
                | SolidKind::Landing
                | SolidKind::Platform
                | SolidKind::Threshold
        )
    }
}

/// A non-vertical plane `z = c + gx·x + gy·y` (all in metres; `gx`, `gy` are slopes, m/m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// Height at x = y = 0 (m).
    pub c: f64,
    /// Slope along x (dz/dx).
    pub gx: f64,
    /// Slope along y (dz/dy).
    pub gy: f64,
}

impl Plane {
    /// The horizontal plane at height `z` (m).
    pub fn horizontal(z: f64) -> Self {
        Self { c: z, gx: 0.0, gy: 0.0 }
    }

    /// The plane through `(x0, y0, z0)` with slopes `gx`, `gy`.
    pub fn through(x0: f64, y0: f64, z0: f64, gx: f64, gy: f64) -> Self {
        Self { c: z0 - gx * x0 - gy * y0, gx, gy }
    }

    /// Height of the plane at `(x, y)` (m).
    #[inline]
    pub fn z_at(&self, x: f64, y: f64) -> f64 {
        self.c + self.gx * x + self.gy * y
    }

    /// The same plane shifted up by `dz` (m).
    pub fn raised(&self, dz: f64) -> Self {
        Self { c: self.c + dz, ..*self }
    }

    /// Upward normal (not normalised): `(-gx, -gy, 1)`.
    #[inline]
    fn up_normal(&self) -> DVec3 {
        DVec3::new(-self.gx, -self.gy, 1.0)
    }
}

/// One convex solid: the box `min ≤ p ≤ max`, below `top` and above `bottom` when given,
/// and inside the convex polygon `footprint` on the plan when it is not empty.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solid {
    /// What the solid is.
    pub kind: SolidKind,
    /// Lower corner of the bounding box (m).
    pub min: DVec3,
    /// Upper corner of the bounding box (m).
    pub max: DVec3,
    /// Sloped upper bound: points satisfy `z ≤ top.z_at(x, y)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top: Option<Plane>,
    /// Sloped lower bound: points satisfy `z ≥ bottom.z_at(x, y)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bottom: Option<Plane>,
    /// Convex footprint `[x, y]` (m), counter-clockwise, within the box's `min`–`max` on
    /// the plan; empty for a plain box (the footprint is then the box's rectangle).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub footprint: Vec<[f64; 2]>,
}

/// A ray with a unit direction and its precomputed reciprocal.
#[derive(Debug, Clone, Copy)]
pub struct Ray {
    /// Start point (m).
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
    inv: DVec3,
}

impl Ray {
    /// A ray from `origin` along `dir` (normalised here; a zero or non-finite `dir` gives a
    /// ray that hits nothing).
    pub fn new(origin: DVec3, dir: DVec3) -> Self {
        let dir = dir.normalize_or_zero();
        Self { origin, dir, inv: dir.recip() }
    }

    /// The point at distance `t` (m) along the ray.
    #[inline]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
}

/// Where a ray enters a solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance along the ray (m).
    pub t: f64,
    /// Outward unit normal of the face entered.
    pub normal: DVec3,
    /// Index of the solid hit in the building's solid list.
    pub solid: usize,
}

const PARALLEL_EPS: f64 = 1e-12;
/// Corners of a prism closer than this (m) are one; also the tolerance of its convexity
/// and containment tests (far below the scanner's millimetre noise).
const PRISM_EPS: f64 = 1e-9;

impl Solid {
    /// An axis-aligned box (corners are sorted, so their order does not matter).
    pub fn cuboid(kind: SolidKind, a: DVec3, b: DVec3) -> Self {
        Self { kind, min: a.min(b), max: a.max(b), top: None, bottom: None, footprint: Vec::new() }
    }

    /// A box cut by the sloped top `top`. `max.z` should be the top plane's highest value
    /// over the footprint (it bounds the solid).
    pub fn wedge(kind: SolidKind, a: DVec3, b: DVec3, top: Plane) -> Self {
        Self {
            kind,
            min: a.min(b),
            max: a.max(b),
            top: Some(top),
            bottom: None,
            footprint: Vec::new(),
        }
    }

    /// The convex polygon `footprint` (m, either orientation) extruded from `z0` to `z1`.
    ///
    /// `None` when the polygon is not convex, has fewer than three distinct corners, no
    /// area, or a non-finite coordinate, or when `z0`, `z1` do not span a positive height.
    pub fn prism(kind: SolidKind, footprint: &[DVec2], z0: f64, z1: f64) -> Option<Self> {
        let mut pts: Vec<DVec2> = Vec::with_capacity(footprint.len());
        for &p in footprint {
            if !p.is_finite() {
                return None;
            }
            if pts.last().is_none_or(|q: &DVec2| q.distance(p) > PRISM_EPS) {
                pts.push(p);
            }
        }
        while pts.len() > 1 && pts[0].distance(pts[pts.len() - 1]) <= PRISM_EPS {
            pts.pop();
        }
        let n = pts.len();
        if n < 3 || !(z0.is_finite() && z1.is_finite() && z1 - z0 > PRISM_EPS) {
            return None;
        }
        let area2: f64 = (0..n).map(|i| pts[i].perp_dot(pts[(i + 1) % n])).sum();
        if area2.abs() <= PRISM_EPS * PRISM_EPS {
            return None;
        }
        if area2 < 0.0 {
            pts.reverse();
        }
        // Convex: every corner turns left (collinear corners are allowed).
        let convex = (0..n).all(|i| {
            let (a, b, c) = (pts[i], pts[(i + 1) % n], pts[(i + 2) % n]);
            (b - a).perp_dot(c - b) >= -PRISM_EPS * (b - a).length() * (c - b).length()
        });
        if !convex {
            return None;
        }
        let lo = pts.iter().fold(DVec2::INFINITY, |m, p| m.min(*p));
        let hi = pts.iter().fold(DVec2::NEG_INFINITY, |m, p| m.max(*p));
        Some(Self {
            kind,
            min: lo.extend(z0),
            max: hi.extend(z1),
            top: None,
            bottom: None,
            footprint: pts.iter().map(|p| p.to_array()).collect(),
        })
    }

    /// The footprint's sides as half-planes `n·p ≤ k` on the plan (`n` outward, not
    /// normalised); none for a plain box.
    fn sides(&self) -> impl Iterator<Item = (DVec2, f64)> + '_ {
        let n = self.footprint.len();
        (0..n).map(move |i| {
            let a = DVec2::from(self.footprint[i]);
            let b = DVec2::from(self.footprint[(i + 1) % n]);
            // Counter-clockwise: the inside is on the left, so outward is the right.
            let out = DVec2::new(b.y - a.y, a.x - b.x);
            (out, out.dot(a))
        })
    }

    /// True when the vertical line at `(x, y)` crosses the footprint (inclusive).
    #[inline]
    pub fn contains_xy(&self, x: f64, y: f64) -> bool {
        x >= self.min.x
            && x <= self.max.x
            && y >= self.min.y
            && y <= self.max.y
            && self.sides().all(|(n, k)| n.dot(DVec2::new(x, y)) <= k + PRISM_EPS * n.length())
    }

    /// Height of the solid's top at `(x, y)` (m); meaningful inside the footprint.
    pub fn top_z(&self, x: f64, y: f64) -> f64 {
        match self.top {
            Some(p) => p.z_at(x, y).min(self.max.z),
            None => self.max.z,
        }
    }

    /// Height of the solid's bottom at `(x, y)` (m); meaningful inside the footprint.
    pub fn bottom_z(&self, x: f64, y: f64) -> f64 {
        match self.bottom {
            Some(p) => p.z_at(x, y).max(self.min.z),
            None => self.min.z,
        }
    }

    /// True when `p` is inside the solid or on its boundary.
    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all()
            && p.cmple(self.max).all()
            && self.top.is_none_or(|pl| p.z <= pl.z_at(p.x, p.y))
            && self.bottom.is_none_or(|pl| p.z >= pl.z_at(p.x, p.y))
            && self.sides().all(|(n, k)| n.dot(p.truncate()) <= k + PRISM_EPS * n.length())
    }

    /// Where `ray` enters this solid with `t_min ≤ t < t_max`, as `(t, outward normal)`.
    ///
    /// A ray starting inside the solid does not hit it (the scanner never stands inside
    /// geometry, and a ray leaving a solid is of no interest here).
    pub fn ray_entry(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
        let mut t0 = t_min;
        let mut t1 = t_max;
        let mut normal = DVec3::ZERO;
        let mut entered = false;
        for a in 0..3 {
            let o = ray.origin[a];
            let d = ray.dir[a];
            if d.abs() < PARALLEL_EPS {
                if o < self.min[a] || o > self.max[a] {
                    return None;
                }
                continue;
            }
            let inv = ray.inv[a];
            let mut ta = (self.min[a] - o) * inv;
            let mut tb = (self.max[a] - o) * inv;
            let mut sign = -1.0;
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
                sign = 1.0;
            }
            if ta > t0 {
                t0 = ta;
                normal = DVec3::ZERO;
                normal[a] = sign;
                entered = true;
            }
            if tb < t1 {
                t1 = tb;
            }
            if t0 > t1 {
                return None;
            }
        }
        // Half-spaces n·p ≤ k for the sloped faces.
        let planes =
            [self.top.map(|p| (p.up_normal(), p.c)), self.bottom.map(|p| (-p.up_normal(), -p.c))];
        // ... and the footprint's vertical sides.
        let sides = self.sides().map(|(n, k)| (n.extend(0.0), k));
        for (n, k) in planes.into_iter().flatten().chain(sides) {
            let denom = n.dot(ray.dir);
            let num = k - n.dot(ray.origin);
            if denom.abs() < PARALLEL_EPS {
                if num < 0.0 {
                    return None;
                }
                continue;
            }
            let t = num / denom;
            if denom > 0.0 {
                if t < t1 {
                    t1 = t;
                }
            } else if t > t0 {
                t0 = t;
                normal = n.normalize();
                entered = true;
            }
            if t0 > t1 {
                return None;
            }
        }
        if !entered || t0 >= t_max {
            return None;
        }
        Some((t0, normal))
    }

    /// Distance from `p` to the solid's boundary (m).
    ///
    /// Exact for points inside any solid and for points outside a plain box; for points
    /// outside a sloped solid or a prism it is a lower bound (the largest distance to one of its
    /// bounding planes), which is exact in front of a face and at most √3 too small near
    /// an edge or corner.
    pub fn boundary_distance(&self, p: DVec3) -> f64 {
        // Signed distances to each bounding half-space: positive outside.
        let mut out = [
            self.min.x - p.x,
            p.x - self.max.x,
            self.min.y - p.y,
            p.y - self.max.y,
            self.min.z - p.z,
            p.z - self.max.z,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        if let Some(pl) = self.top {
            let n = pl.up_normal();
            out[6] = (n.dot(p) - pl.c) / n.length();
        }
        if let Some(pl) = self.bottom {
            let n = pl.up_normal();
            out[7] = (pl.c - n.dot(p)) / n.length();
        }
        let sides = self.sides().map(|(n, k)| (n.dot(p.truncate()) - k) / n.length());
        let worst = out.iter().copied().chain(sides).fold(f64::NEG_INFINITY, f64::max);
        if worst <= 0.0 {
            // Inside: the nearest face.
            return -worst;
        }
        if self.top.is_none() && self.bottom.is_none() && self.footprint.is_empty() {
            let d = (self.min - p).max(p - self.max).max(DVec3::ZERO);
            return d.length();
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn unit_box() -> Solid {
        Solid::cuboid(SolidKind::Wall, DVec3::ZERO, DVec3::ONE)
    }

    #[test]
    fn ray_hits_box_face_with_normal() {
        let s = unit_box();
        let r = Ray::new(DVec3::new(-2.0, 0.5, 0.5), DVec3::X);
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 2.0);
        assert_eq!(n, -DVec3::X);
        let r = Ray::new(DVec3::new(0.5, 0.5, 3.0), -DVec3::Z);
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 2.0);
        assert_eq!(n, DVec3::Z);
    }

    #[test]
    fn ray_misses_box_and_respects_range() {
        let s = unit_box();
        // Parallel to a face, outside the slab.
        let r = Ray::new(DVec3::new(-1.0, 1.5, 0.5), DVec3::X);
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
        // Pointing away.
        let r = Ray::new(DVec3::new(-1.0, 0.5, 0.5), -DVec3::X);
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
        // Beyond t_max.
        let r = Ray::new(DVec3::new(-1.0, 0.5, 0.5), DVec3::X);
        assert!(s.ray_entry(&r, 0.0, 0.9).is_none());
        assert!(s.ray_entry(&r, 0.0, 1.1).is_some());
        // Starting inside: no entry.
        let r = Ray::new(DVec3::splat(0.5), DVec3::X);
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
        // Zero direction hits nothing.
        let r = Ray::new(DVec3::new(-1.0, 0.5, 0.5), DVec3::ZERO);
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
    }

    #[test]
    fn diagonal_ray_hits_box_edge_region() {
        let s = unit_box();
        let r = Ray::new(DVec3::new(-1.0, -1.0, 0.5), DVec3::new(1.0, 1.0, 0.0));
        let (t, _) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 2f64.sqrt(), epsilon = 1e-12);
    }

    #[test]
    fn ray_hits_sloped_top() {
        // Ramp rising 1:12 along +x from z = 0 at x = 0 to z = 1 at x = 12.
        let top = Plane::through(0.0, 0.0, 0.0, 1.0 / 12.0, 0.0);
        let s = Solid::wedge(
            SolidKind::Ramp,
            DVec3::new(0.0, 0.0, -0.1),
            DVec3::new(12.0, 1.0, 1.0),
            top,
        );
        let r = Ray::new(DVec3::new(6.0, 0.5, 2.0), -DVec3::Z);
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(r.at(t).z, 0.5, epsilon = 1e-12);
        assert!(n.z > 0.99 && n.x < 0.0);
        assert_relative_eq!(n.length(), 1.0, epsilon = 1e-12);
        // A horizontal ray at z = 0.5 from the low end travels over the ramp until x = 6.
        let r = Ray::new(DVec3::new(-1.0, 0.5, 0.5), DVec3::X);
        let (t, _) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 7.0, epsilon = 1e-9);
        // The same ray from the high end hits the vertical end face at x = 12.
        let r = Ray::new(DVec3::new(13.0, 0.5, 0.5), -DVec3::X);
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 1.0, epsilon = 1e-12);
        assert_eq!(n, DVec3::X);
        // Above the ramp near the low end: passes over until it meets the slope.
        let r = Ray::new(DVec3::new(-1.0, 0.5, 0.9), DVec3::X);
        let (t, _) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(r.at(t).x, 10.8, epsilon = 1e-9);
        // Parallel to the slope and above it: miss.
        let r = Ray::new(DVec3::new(-1.0, 0.5, 0.5), DVec3::new(12.0, 0.0, 1.0));
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
    }

    #[test]
    fn ray_hits_sloped_bottom() {
        let b = Plane::through(0.0, 0.0, 1.0, 0.5, 0.0);
        let s = Solid {
            kind: SolidKind::Guard,
            min: DVec3::new(0.0, 0.0, 0.0),
            max: DVec3::new(2.0, 1.0, 3.0),
            top: None,
            bottom: Some(b),
            footprint: Vec::new(),
        };
        let r = Ray::new(DVec3::new(1.0, 0.5, -1.0), DVec3::Z);
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(r.at(t).z, 1.5, epsilon = 1e-12);
        assert!(n.z < 0.0);
        assert!(!s.contains(DVec3::new(1.0, 0.5, 1.4)));
        assert!(s.contains(DVec3::new(1.0, 0.5, 1.6)));
    }

    #[test]
    fn containment_and_top_height() {
        let top = Plane::through(0.0, 0.0, 0.0, 0.125, 0.0);
        let s = Solid::wedge(SolidKind::Ramp, DVec3::ZERO, DVec3::new(2.4, 1.0, 0.3), top);
        assert!(s.contains(DVec3::new(1.2, 0.5, 0.1)));
        assert!(!s.contains(DVec3::new(1.2, 0.5, 0.2)));
        assert_relative_eq!(s.top_z(1.2, 0.5), 0.15);
        assert_relative_eq!(s.top_z(2.4, 0.5), 0.3);
        assert!(s.contains_xy(0.0, 1.0));
        assert!(!s.contains_xy(-0.01, 0.5));
    }

    #[test]
    fn boundary_distance_box_and_wedge() {
        let s = unit_box();
        assert_relative_eq!(s.boundary_distance(DVec3::new(0.5, 0.5, 0.9)), 0.1, epsilon = 1e-12);
        assert_relative_eq!(s.boundary_distance(DVec3::new(2.0, 0.5, 0.5)), 1.0);
        assert_relative_eq!(s.boundary_distance(DVec3::new(2.0, 2.0, 0.5)), 2f64.sqrt());
        let top = Plane::through(0.0, 0.0, 0.0, 1.0, 0.0);
        let w = Solid::wedge(SolidKind::Ramp, DVec3::ZERO, DVec3::new(1.0, 1.0, 1.0), top);
        // 0.1 above the 45° slope, measured perpendicular to it.
        let d = w.boundary_distance(DVec3::new(0.5, 0.5, 0.6));
        assert_relative_eq!(d, 0.1 / 2f64.sqrt(), epsilon = 1e-12);
    }

    /// A triangle (a winder tread's shape) with corners (0, 0), (2, 0), (0, 2), 0.5 m high.
    fn triangle() -> Solid {
        let pts = [DVec2::new(0.0, 0.0), DVec2::new(0.0, 2.0), DVec2::new(2.0, 0.0)];
        Solid::prism(SolidKind::Stair, &pts, 0.0, 0.5).expect("convex")
    }

    #[test]
    fn prism_is_counter_clockwise_with_its_bounding_box() {
        let s = triangle();
        assert_eq!(s.footprint, vec![[2.0, 0.0], [0.0, 2.0], [0.0, 0.0]]);
        assert_eq!(s.min, DVec3::ZERO);
        assert_eq!(s.max, DVec3::new(2.0, 2.0, 0.5));
        assert!(s.contains_xy(0.5, 0.5));
        assert!(s.contains_xy(1.0, 1.0));
        assert!(!s.contains_xy(1.1, 1.0));
        assert!(s.contains(DVec3::new(0.9, 0.9, 0.25)));
        assert!(!s.contains(DVec3::new(1.2, 1.2, 0.25)));
        assert_relative_eq!(s.top_z(0.5, 0.5), 0.5);
    }

    #[test]
    fn prism_rejects_bad_footprints() {
        let sq = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        assert!(Solid::prism(SolidKind::Wall, &sq, 0.0, 1.0).is_some());
        // A repeated closing corner is dropped.
        let closed = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y, DVec2::ZERO];
        assert_eq!(
            Solid::prism(SolidKind::Wall, &closed, 0.0, 1.0).map(|s| s.footprint.len()),
            Some(4)
        );
        // Not convex (an arrowhead), too few corners, no area, no height, NaN.
        let arrow = [DVec2::ZERO, DVec2::new(2.0, 1.0), DVec2::new(0.0, 2.0), DVec2::new(0.5, 1.0)];
        assert!(Solid::prism(SolidKind::Wall, &arrow, 0.0, 1.0).is_none());
        assert!(Solid::prism(SolidKind::Wall, &sq[..2], 0.0, 1.0).is_none());
        let flat = [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)];
        assert!(Solid::prism(SolidKind::Wall, &flat, 0.0, 1.0).is_none());
        assert!(Solid::prism(SolidKind::Wall, &sq, 1.0, 1.0).is_none());
        let nan = [DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)];
        assert!(Solid::prism(SolidKind::Wall, &nan, 0.0, 1.0).is_none());
    }

    #[test]
    fn ray_hits_prism_side_top_and_misses_outside_the_polygon() {
        let s = triangle();
        // Through the hypotenuse x + y = 2, from (2, 2) towards the origin at z = 0.25.
        let r = Ray::new(DVec3::new(2.0, 2.0, 0.25), DVec3::new(-1.0, -1.0, 0.0));
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 2f64.sqrt(), epsilon = 1e-12);
        assert!(n.distance(DVec3::new(1.0, 1.0, 0.0).normalize()) < 1e-12);
        // Down onto the top inside the triangle.
        let r = Ray::new(DVec3::new(0.5, 0.5, 2.0), -DVec3::Z);
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 1.5, epsilon = 1e-12);
        assert_eq!(n, DVec3::Z);
        // Down in the bounding box but outside the triangle: a miss, though the box is hit.
        let r = Ray::new(DVec3::new(1.5, 1.5, 2.0), -DVec3::Z);
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
        // Along x at y = 1: enters the side x = 0 and leaves by the hypotenuse at x = 1.
        let r = Ray::new(DVec3::new(-1.0, 1.0, 0.25), DVec3::X);
        let (t, n) = s.ray_entry(&r, 0.0, f64::INFINITY).expect("hit");
        assert_relative_eq!(t, 1.0, epsilon = 1e-12);
        assert_eq!(n, -DVec3::X);
        // Parallel to the hypotenuse, just outside it: a miss.
        let r = Ray::new(DVec3::new(2.1, 0.0, 0.25), DVec3::new(-1.0, 1.0, 0.0));
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
        // Starting inside: no entry.
        let r = Ray::new(DVec3::new(0.3, 0.3, 0.25), DVec3::X);
        assert!(s.ray_entry(&r, 0.0, f64::INFINITY).is_none());
    }

    #[test]
    fn prism_boundary_distance() {
        let s = triangle();
        // Inside, nearest the hypotenuse.
        let d = s.boundary_distance(DVec3::new(0.9, 0.9, 0.25));
        assert_relative_eq!(d, 0.2 / 2f64.sqrt(), epsilon = 1e-12);
        // Outside, in front of the hypotenuse.
        let d = s.boundary_distance(DVec3::new(1.5, 1.5, 0.25));
        assert_relative_eq!(d, 1.0 / 2f64.sqrt(), epsilon = 1e-12);
        // A rotated square prism agrees with the box it is.
        let sq = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let p = Solid::prism(SolidKind::Wall, &sq, 0.0, 1.0).expect("square");
        assert_relative_eq!(p.boundary_distance(DVec3::splat(0.4)), 0.4, epsilon = 1e-12);
    }

    #[test]
    fn walkable_kinds() {
        assert!(SolidKind::Floor.is_walkable());
        assert!(SolidKind::Threshold.is_walkable());
        assert!(!SolidKind::Furniture.is_walkable());
        assert!(!SolidKind::Roof.is_walkable());
        assert!(!SolidKind::Guard.is_walkable());
    }
}

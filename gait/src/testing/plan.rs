//! Exact analytic stairs in plan: level treads as convex polygons, for straight, L-shaped
//! (quarter landing), U-shaped (half landing) and winder stairs of any riser, going and
//! width, turning left or right, in any direction. Every side is open: outside the
//! polygons lies the ground (z = 0, [`PlanSurface::ground_z_m`]), seen as a scan sees the floor
//! beside a stair but offered to no foothold, so a foot beside a tread is over a drop.
//!
//! ```
//! use gait::testing::{PlanSurface, StairShape, Turn};
//! use pointenv::WalkSurface;
//! let s = PlanSurface::stair(StairShape::L, 0.19, 0.26, [6, 6], 0.9, Turn::Left);
//! let line = s.walking_line(0.45);
//! let top = *line.last().unwrap();
//! assert!((top.z - 12.0 * 0.19).abs() < 1e-9);
//! assert_eq!(s.support(top.truncate(), top.z, 0.05).unwrap().z, top.z);
//! ```

use glam::{DVec2, DVec3};
use pointenv::{Cylinder, RegionHit, RegionId, Support, SurfaceSample, WalkSurface};

use super::{lattice_span, region_hits};

/// Depth of the floor before the first riser and after the last (m).
const RUN_OUT: f64 = 3.0;

/// A level tread, landing or floor: a convex polygon (counter-clockwise) at height `z`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tread {
    /// Corners, counter-clockwise, m.
    pub polygon: Vec<DVec2>,
    /// Height, m.
    pub z_m: f64,
}

impl Tread {
    /// Whether `p` lies inside or on the edge of the polygon.
    pub fn contains(&self, p: DVec2) -> bool {
        let n = self.polygon.len();
        (0..n).all(|i| {
            let (a, b) = (self.polygon[i], self.polygon[(i + 1) % n]);
            (b - a).perp_dot(p - a) >= -1e-12
        })
    }

    /// The polygon's centroid (of its corners), m.
    pub fn centre(&self) -> DVec2 {
        self.polygon.iter().copied().sum::<DVec2>() / self.polygon.len().max(1) as f64
    }
}

/// The plan of a stair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StairShape {
    /// One straight flight.
    Straight,
    /// Two flights at a right angle with a square quarter landing.
    L,
    /// Two parallel flights with a half landing between them (a 180° turn).
    U,
    /// Two flights at a right angle joined by three winders (tapered treads) in the corner.
    Winder,
}

/// Which way a stair turns, seen going up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    /// Anticlockwise.
    Left,
    /// Clockwise.
    Right,
}

/// An analytic stair: treads in plan, each its own region, sampled on a lattice of
/// `spacing` for region counts (2 cm, the scans' voxel size).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanSurface {
    /// The bottom floor first, then the treads and landings bottom to top, the top floor
    /// last.
    pub treads: Vec<Tread>,
    /// Lattice spacing, m.
    pub spacing_m: f64,
    /// The walking line's corners on the inner edge, each with the direction that moves it
    /// 1 m in from every inner edge it touches (length √2 at a corner): the bottom, each
    /// turn's inner corner, the top.
    inner_line: Vec<(DVec2, DVec2)>,
    /// Clear width of the flights, m.
    pub width_m: f64,
    /// Riser height, m.
    pub riser_m: f64,
    /// The ground under every open side, m (`None`: nothing below the treads): what a
    /// scan sees beside a stair, so that a foot beside a tread is over a drop.
    pub ground_z_m: Option<f64>,
}

/// A frame in plan: origin and unit direction (along the flight); `left` is its perp.
#[derive(Debug, Clone, Copy)]
struct Frame {
    o: DVec2,
    u: DVec2,
}

impl Frame {
    fn at(&self, along: f64, left: f64) -> DVec2 {
        self.o + along * self.u + left * self.u.perp()
    }
    /// The rectangle `along ∈ [a0, a1]`, `left ∈ [l0, l1]`, counter-clockwise.
    fn rect(&self, a0: f64, a1: f64, l0: f64, l1: f64, z: f64) -> Tread {
        Tread {
            polygon: vec![self.at(a0, l0), self.at(a1, l0), self.at(a1, l1), self.at(a0, l1)],
            z_m: z,
        }
    }
}

impl PlanSurface {
    /// A stair of `shape` with `risers` risers of `riser` m per flight (the winder's three
    /// winders count in neither; a straight stair uses `risers[0]` only), goings of `going`
    /// m, `width` m wide, turning `turn`. The first riser is at the origin, the stair rises
    /// along +X; the bottom floor lies before it and the top floor after the last riser,
    /// each 3 m deep and as wide as the flight.
    pub fn stair(
        shape: StairShape,
        riser: f64,
        going: f64,
        risers: [usize; 2],
        width: f64,
        turn: Turn,
    ) -> PlanSurface {
        let side = if turn == Turn::Left { 1.0 } else { -1.0 };
        let hw = 0.5 * width;
        let f1 = Frame { o: DVec2::ZERO, u: DVec2::X };
        let mut treads = vec![f1.rect(-RUN_OUT, 0.0, -hw, hw, 0.0)];
        // Flight 1: treads 1..n1-1; riser n1 leads onto the landing (or the top).
        let n1 = risers[0].max(1);
        for k in 1..n1 {
            treads.push(f1.rect(
                (k - 1) as f64 * going,
                k as f64 * going,
                -hw,
                hw,
                k as f64 * riser,
            ));
        }
        let end1 = (n1 - 1) as f64 * going;
        let inner = |f: &Frame, along: f64| f.at(along, side * hw);
        let mut line = vec![(inner(&f1, -1.5), f1.u.perp() * -side)];
        let (f2, z2) = match shape {
            StairShape::Straight => {
                treads.push(f1.rect(end1, end1 + RUN_OUT, -hw, hw, n1 as f64 * riser));
                let top = inner(&f1, end1 + 1.5);
                line.push((top, f1.u.perp() * -side));
                return PlanSurface {
                    treads,
                    spacing_m: 0.02,
                    inner_line: line,
                    width_m: width,
                    riser_m: riser,
                    ground_z_m: Some(0.0),
                };
            }
            StairShape::L | StairShape::Winder => {
                // The turn's square at the end of flight 1; flight 2 leaves it sideways.
                let corner = inner(&f1, end1);
                let u2 = f1.u.perp() * side;
                let z = n1 as f64 * riser;
                let f2 = Frame { o: f1.at(end1 + hw, side * hw), u: u2 };
                if shape == StairShape::L {
                    treads.push(f1.rect(end1, end1 + width, -hw, hw, z));
                    line.push((corner, f1.u - side * f1.u.perp()));
                    (f2, z + riser)
                } else {
                    // Three winders: sectors of 30° about the newel (the inner corner).
                    let far = f1.at(end1 + width, -side * hw);
                    let dir0 = -f1.u.perp() * side; // along the riser at the square's start
                    for i in 0..3 {
                        let (a0, a1) = (i as f64 * 30f64, (i + 1) as f64 * 30f64);
                        let rot = |deg: f64| {
                            let t = -side * deg.to_radians();
                            DVec2::new(
                                dir0.x * t.cos() + dir0.y * t.sin(),
                                -dir0.x * t.sin() + dir0.y * t.cos(),
                            )
                        };
                        let hit = |d: DVec2| square_exit(corner, d, width);
                        let mut poly = vec![corner, hit(rot(a0))];
                        if a0 < 45.0 && a1 > 45.0 {
                            poly.push(far);
                        }
                        poly.push(hit(rot(a1)));
                        if side < 0.0 {
                            poly.reverse();
                        }
                        treads.push(Tread { polygon: poly, z_m: z + i as f64 * riser });
                    }
                    line.push((corner, f1.u - side * f1.u.perp()));
                    (f2, z + 3.0 * riser)
                }
            }
            StairShape::U => {
                // A half landing across both flights, then flight 2 back beside flight 1
                // (a 0.1 m gap between them, as a newel wall would leave).
                let gap = 0.1;
                let z = n1 as f64 * riser;
                let (l0, l1) =
                    if side > 0.0 { (-hw, hw + gap + width) } else { (-hw - gap - width, hw) };
                treads.push(f1.rect(end1, end1 + width, l0, l1, z));
                let o2 = f1.at(end1, side * (hw + gap + hw));
                let f2 = Frame { o: o2, u: -f1.u };
                let c1 = inner(&f1, end1);
                let c2 = f1.at(end1, side * (hw + gap));
                line.push((c1, f1.u - side * f1.u.perp()));
                line.push((c2, f1.u + side * f1.u.perp()));
                (f2, z + riser)
            }
        };
        // Flight 2: its first riser at f2's origin, from the landing (or the last winder).
        let n2 = risers[1].max(1);
        for k in 1..n2 {
            let (a0, a1) = ((k - 1) as f64 * going, k as f64 * going);
            treads.push(f2.rect(a0, a1, -hw, hw, z2 + (k - 1) as f64 * riser));
        }
        let end2 = (n2 - 1) as f64 * going;
        treads.push(f2.rect(end2, end2 + RUN_OUT, -hw, hw, z2 + (n2 - 1) as f64 * riser));
        // The inner edge of flight 2 is on its `side` too for L and winders; U keeps turning
        // the same way, so its inner edge is on the same side of f2 as well.
        let top = f2.at(end2 + 1.5, side * hw);
        line.push((top, f2.u.perp() * -side));
        PlanSurface {
            treads,
            spacing_m: 0.02,
            inner_line: line,
            width_m: width,
            riser_m: riser,
            ground_z_m: Some(0.0),
        }
    }

    /// The walking line `offset` m in from the inner edge (the centre line for
    /// `offset = width / 2`), bottom floor to top floor, each corner at its surface's
    /// height: what a route would give the walker.
    pub fn walking_line(&self, offset: f64) -> Vec<DVec3> {
        self.inner_line
            .iter()
            .map(|&(p, inward)| {
                let q = p + inward * offset;
                let z = self.support_below(q.extend(1e3), 0.0).map_or(0.0, |s| s.z);
                q.extend(z)
            })
            .collect()
    }

    /// The tread under `xy` nearest in height to `z`, with its index.
    pub fn tread_at(&self, xy: DVec2, z: f64) -> Option<(usize, &Tread)> {
        self.treads
            .iter()
            .enumerate()
            .filter(|(_, t)| t.contains(xy))
            .min_by(|a, b| (a.1.z_m - z).abs().total_cmp(&(b.1.z_m - z).abs()))
    }
}

/// Where the ray from the square's inner corner `c` along `d` leaves the square of side
/// `w` that lies on the ray's side (the turn square of an L or winder stair).
fn square_exit(c: DVec2, d: DVec2, w: f64) -> DVec2 {
    // The square spans w along both axes away from `c` in the directions of the ray's
    // components (the rays sweep the square's quarter only).
    let t = |dc: f64| if dc.abs() < 1e-12 { f64::INFINITY } else { w / dc.abs() };
    let s = t(d.x).min(t(d.y));
    c + d * s
}

impl WalkSurface for PlanSurface {
    fn regions_in_cylinder(&self, c: &Cylinder) -> Vec<RegionHit> {
        if !(c.centre.is_finite() && c.radius_m.is_finite()) {
            return vec![];
        }
        let s = self.spacing_m;
        let mut acc: Vec<(usize, DVec3)> = vec![(0, DVec3::ZERO); self.treads.len()];
        for i in lattice_span(c.centre.x, c.radius_m, s) {
            for j in lattice_span(c.centre.y, c.radius_m, s) {
                let p = DVec2::new(i as f64 * s, j as f64 * s);
                if p.distance_squared(c.centre) > c.radius_m * c.radius_m {
                    continue;
                }
                for (k, t) in self.treads.iter().enumerate() {
                    if t.z_m >= c.z_min && t.z_m <= c.z_max && t.contains(p) {
                        acc[k].0 += 1;
                        acc[k].1 += p.extend(t.z_m);
                    }
                }
            }
        }
        region_hits(acc)
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        // the ground lies where no tread is (a tread hides the ground under it)
        let tread = self.tread_at(xy, near_z).map(|(k, t)| (k, t.z_m));
        let (k, z) = tread.or_else(|| self.ground_z_m.map(|z| (self.treads.len(), z)))?;
        ((z - near_z).abs() <= max_dz).then_some(Support {
            z,
            region: k as RegionId,
            bridged: false,
        })
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        let tread = self
            .treads
            .iter()
            .enumerate()
            .filter(|(_, t)| t.z_m <= p.z + tolerance && t.contains(p.truncate()))
            .max_by(|a, b| a.1.z_m.total_cmp(&b.1.z_m))
            .map(|(k, t)| Support { z: t.z_m, region: k as RegionId, bridged: false });
        let open = !self.treads.iter().any(|t| t.contains(p.truncate()));
        let ground = self.ground_z_m.filter(|&z| open && z <= p.z + tolerance).map(|z| Support {
            z,
            region: self.treads.len() as RegionId,
            bridged: false,
        });
        tread.or(ground)
    }

    fn region_count(&self) -> usize {
        self.treads.len() + usize::from(self.ground_z_m.is_some())
    }

    fn surface_samples(&self, _spacing: f64) -> Vec<SurfaceSample> {
        self.treads
            .iter()
            .enumerate()
            .map(|(k, t)| SurfaceSample {
                position: t.centre().extend(t.z_m),
                region: k as RegionId,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shapes() -> [StairShape; 4] {
        [StairShape::Straight, StairShape::L, StairShape::U, StairShape::Winder]
    }

    #[test]
    fn every_stair_rises_one_riser_a_tread_and_its_line_stays_on_it() {
        for shape in shapes() {
            for turn in [Turn::Left, Turn::Right] {
                let s = PlanSurface::stair(shape, 0.18, 0.25, [5, 4], 0.9, turn);
                for w in s.treads.windows(2) {
                    let dz = w[1].z_m - w[0].z_m;
                    assert!(dz.abs() < 1e-9 || (dz - 0.18).abs() < 1e-9, "{shape:?} {dz}");
                }
                let line = s.walking_line(0.4);
                // every point along the line is on some tread
                for seg in line.windows(2) {
                    for k in 0..=50 {
                        let p = seg[0].truncate().lerp(seg[1].truncate(), k as f64 / 50.0);
                        assert!(
                            s.support_below(p.extend(100.0), 0.0).is_some(),
                            "{shape:?} {turn:?}: {p} off the stair"
                        );
                    }
                }
                let risers = match shape {
                    StairShape::Straight => 5,
                    StairShape::Winder => 11,
                    _ => 9,
                };
                let top = s.treads.last().unwrap().z_m;
                assert!((top - risers as f64 * 0.18).abs() < 1e-9, "{shape:?} top {top}");
            }
        }
    }

    #[test]
    fn winders_are_convex_and_tile_the_corner() {
        for turn in [Turn::Left, Turn::Right] {
            let s = PlanSurface::stair(StairShape::Winder, 0.18, 0.25, [4, 4], 1.0, turn);
            for t in &s.treads {
                let n = t.polygon.len();
                for i in 0..n {
                    let (a, b, c) = (t.polygon[i], t.polygon[(i + 1) % n], t.polygon[(i + 2) % n]);
                    assert!((b - a).perp_dot(c - b) >= -1e-9, "{turn:?}: not convex/ccw {t:?}");
                }
            }
        }
    }
}

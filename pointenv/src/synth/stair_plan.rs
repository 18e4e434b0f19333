//! The plan of a stair case in its own frame: the surfaces one steps on, in order, with
//! the walking line's piece on each, and the clear edges on both sides.
//!
//! The frame is the canonical one of the [module docs](super): the first riser's middle at
//! the origin, the first flight rising along +x, a turning stair turning left (towards
//! +y). A right-turning stair is this plan mirrored in y, which [`super::stair`] does when
//! it places the plan in the world.

use std::f64::consts::FRAC_PI_2;

use glam::DVec2;

use super::stair_spec::{StairShape, StairSpec};

/// Distance of a turning stair's walking line from the inner edge (m): the brief's 0.5 m
/// (the line most people walk on a turning stair, and the one many codes measure goings
/// on), or the centre line on stairs narrower than 1 m.
pub const WALKING_LINE_FROM_INNER_M: f64 = 0.5;
/// Gap between the two flights of a U stair (m): wide enough for a wall between them
/// ([`super::stair::WALL_THICKNESS_M`] fills it from both sides), or an open well.
pub const U_GAP_M: f64 = 0.2;
/// The top floor reaches this far beyond the last flight's sides (m), but not on the inner
/// side of a U stair, where the bottom flight is: a floor to walk away on, wide enough to be
/// scanned densely from the stations on the stair.
const TOP_FLOOR_MARGIN_M: f64 = 1.0;
/// Largest angle (degrees) between the walking line's samples on an arc: the chord of a
/// 1° step of a 0.5 m arc is 3 µm shorter than the arc.
const ARC_STEP_DEG: f64 = 1.0;

/// What a surface of the plan is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StepKind {
    /// The bottom floor (before the first riser).
    Bottom,
    /// A straight tread of flight `flight`.
    Tread { flight: usize },
    /// A tapered winder tread.
    Winder,
    /// A landing between flights.
    Landing,
    /// The top floor (after the last riser).
    Top,
}

/// One surface one steps on: a convex polygon (counter-clockwise) at a height, with the
/// piece of the walking line on it (empty on the floors).
#[derive(Debug, Clone)]
pub(crate) struct Step {
    pub kind: StepKind,
    /// Height above the bottom floor (m).
    pub z: f64,
    pub polygon: Vec<DVec2>,
    pub walk: Vec<DVec2>,
    /// Length of the walking line on the step (m): exact, where `walk` follows an arc by
    /// chords.
    pub going: f64,
}

/// A straight flight: where its first riser's middle is, which way it rises, and its
/// risers (indices into the plan's risers, which are between consecutive steps).
#[derive(Debug, Clone)]
pub(crate) struct Flight {
    pub start: DVec2,
    pub dir: DVec2,
    pub first_riser: usize,
    pub risers: usize,
}

/// The whole plan.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    /// Bottom floor, treads, winders and landings in walking order, top floor last; riser
    /// `k` rises from step `k` to step `k + 1`.
    pub steps: Vec<Step>,
    pub flights: Vec<Flight>,
    /// The clear edge on the inner side (left in this frame), first riser to last.
    pub inner: Vec<DVec2>,
    /// The clear edge on the outer side (right in this frame).
    pub outer: Vec<DVec2>,
    /// The walking line's distance from the inner edge (m).
    pub walking_offset: f64,
    /// Where the last riser's middle is and which way one walks on to the top floor.
    pub end: DVec2,
    pub end_dir: DVec2,
}

fn rect(a: DVec2, u: DVec2, len: f64, half_w: f64) -> Vec<DVec2> {
    rect_sides(a, u, len, half_w, half_w)
}

/// The rectangle from `a` along `u` for `len`, reaching `left` to the left of the line and
/// `right` to the right.
fn rect_sides(a: DVec2, u: DVec2, len: f64, left: f64, right: f64) -> Vec<DVec2> {
    let v = u.perp();
    let b = a + u * len;
    vec![a - v * right, b - v * right, b + v * left, a + v * left]
}

/// Points on the arc of radius `r` about `c` from angle `a0` to `a1` (radians), both ends
/// included, at most [`ARC_STEP_DEG`] apart.
fn arc(c: DVec2, r: f64, a0: f64, a1: f64) -> Vec<DVec2> {
    let n = ((a1 - a0).abs() / ARC_STEP_DEG.to_radians()).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| {
            let a = a0 + (a1 - a0) * i as f64 / n as f64;
            c + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

struct Layout {
    steps: Vec<Step>,
    riser: f64,
    width: f64,
    going: f64,
}

impl Layout {
    fn push(&mut self, kind: StepKind, polygon: Vec<DVec2>, walk: Vec<DVec2>, going: f64) {
        let z = self.steps.len() as f64 * self.riser;
        self.steps.push(Step { kind, z, polygon, walk, going });
    }

    /// `treads` straight treads of flight `flight` from `start` along `u`, the walking line
    /// `offset` to the left of the centre line. Returns the flight.
    fn flight(
        &mut self,
        flight: usize,
        start: DVec2,
        u: DVec2,
        treads: usize,
        offset: f64,
    ) -> Flight {
        let first_riser = self.steps.len() - 1;
        let side = u.perp() * offset;
        for j in 0..treads {
            let a = start + u * (j as f64 * self.going);
            let poly = rect(a, u, self.going, self.width / 2.0);
            let walk = vec![a + side, a + u * self.going + side];
            self.push(StepKind::Tread { flight }, poly, walk, self.going);
        }
        Flight { start, dir: u, first_riser, risers: treads + 1 }
    }
}

/// Lays out `spec`'s stair (validated: enough risers for its shape) in the canonical
/// frame.
pub(crate) fn plan(spec: &StairSpec) -> Plan {
    let n = spec.riser_count() as usize;
    let (g, w) = (spec.going_m, spec.width_m);
    let floor = spec.floor_depth_m;
    let mut l = Layout { steps: Vec::new(), riser: spec.riser_height(), width: w, going: g };
    l.push(StepKind::Bottom, rect(DVec2::new(-floor, 0.0), DVec2::X, floor, w / 2.0), vec![], 0.0);
    let turning = spec.shape != StairShape::Straight;
    let d = if turning { WALKING_LINE_FROM_INNER_M.min(w / 2.0) } else { w / 2.0 };
    // The walking line's offset to the left of a flight's centre line.
    let off = w / 2.0 - d;
    let y_in = w / 2.0;
    let mut flights = Vec::new();
    let (inner, outer, end, end_dir);
    match spec.shape {
        StairShape::Straight => {
            flights.push(l.flight(0, DVec2::ZERO, DVec2::X, n - 1, 0.0));
            let x1 = (n - 1) as f64 * g;
            inner = vec![DVec2::new(0.0, y_in), DVec2::new(x1, y_in)];
            outer = vec![DVec2::new(0.0, -y_in), DVec2::new(x1, -y_in)];
            (end, end_dir) = (DVec2::new(x1, 0.0), DVec2::X);
        }
        StairShape::L | StairShape::U => {
            // Flight 1 takes the larger half of the risers (the one onto the landing).
            let n1 = n.div_ceil(2);
            let (k1, k2) = (n1 - 1, n - n1 - 1);
            flights.push(l.flight(0, DVec2::ZERO, DVec2::X, k1, off));
            let xc = k1 as f64 * g;
            let p1 = DVec2::new(xc, y_in);
            if spec.shape == StairShape::L {
                let square = rect(DVec2::new(xc, 0.0), DVec2::X, w, w / 2.0);
                l.push(StepKind::Landing, square, arc(p1, d, -FRAC_PI_2, 0.0), d * FRAC_PI_2);
                let s2 = DVec2::new(xc + w / 2.0, y_in);
                flights.push(l.flight(1, s2, DVec2::Y, k2, off));
                let y1 = y_in + k2 as f64 * g;
                inner = vec![DVec2::new(0.0, y_in), p1, DVec2::new(xc, y1)];
                outer =
                    vec![DVec2::new(0.0, -y_in), DVec2::new(xc + w, -y_in), DVec2::new(xc + w, y1)];
                (end, end_dir) = (DVec2::new(s2.x, y1), DVec2::Y);
            } else {
                let p2 = DVec2::new(xc, y_in + U_GAP_M);
                let y_far = w + w / 2.0 + U_GAP_M;
                let half = vec![
                    DVec2::new(xc, -y_in),
                    DVec2::new(xc + w, -y_in),
                    DVec2::new(xc + w, y_far),
                    DVec2::new(xc, y_far),
                ];
                let mut walk = arc(p1, d, -FRAC_PI_2, 0.0);
                walk.extend(arc(p2, d, 0.0, FRAC_PI_2));
                l.push(StepKind::Landing, half, walk, 2.0 * d * FRAC_PI_2 + U_GAP_M);
                let s2 = DVec2::new(xc, w + U_GAP_M);
                flights.push(l.flight(1, s2, -DVec2::X, k2, off));
                let x1 = xc - k2 as f64 * g;
                inner = vec![DVec2::new(0.0, y_in), p1, p2, DVec2::new(x1, p2.y)];
                outer = vec![
                    DVec2::new(0.0, -y_in),
                    DVec2::new(xc + w, -y_in),
                    DVec2::new(xc + w, y_far),
                    DVec2::new(x1, y_far),
                ];
                (end, end_dir) = (DVec2::new(x1, s2.y), -DVec2::X);
            }
        }
        StairShape::Winder => {
            let nw = spec.winders as usize;
            let straight = n - 1 - nw;
            let (a1, a2) = (straight.div_ceil(2), straight / 2);
            flights.push(l.flight(0, DVec2::ZERO, DVec2::X, a1, off));
            let xc = a1 as f64 * g;
            let p = DVec2::new(xc, y_in);
            let corner = DVec2::new(xc + w, -y_in);
            // The ray from the inner corner at angle φ from −y (towards +x) meets the outer
            // edge y = −w/2 while φ ≤ 45°, else the far edge x = xc + w.
            let hit = |phi: f64| {
                if phi <= std::f64::consts::FRAC_PI_4 {
                    DVec2::new(xc + w * phi.tan(), -y_in)
                } else {
                    DVec2::new(xc + w, y_in - w / phi.tan())
                }
            };
            let dphi = FRAC_PI_2 / nw as f64;
            for j in 0..nw {
                let (f0, f1) = (j as f64 * dphi, (j + 1) as f64 * dphi);
                let mut poly = vec![p, hit(f0)];
                if f0 < std::f64::consts::FRAC_PI_4 && f1 > std::f64::consts::FRAC_PI_4 {
                    poly.push(corner);
                }
                poly.push(hit(f1));
                let walk = arc(p, d, f0 - FRAC_PI_2, f1 - FRAC_PI_2);
                l.push(StepKind::Winder, poly, walk, d * dphi);
            }
            let s2 = DVec2::new(xc + w / 2.0, y_in);
            // Its first riser is the one off the last winder (parallel to its own).
            flights.push(l.flight(1, s2, DVec2::Y, a2, off));
            let y1 = y_in + a2 as f64 * g;
            inner = vec![DVec2::new(0.0, y_in), p, DVec2::new(xc, y1)];
            outer = vec![DVec2::new(0.0, -y_in), corner, DVec2::new(xc + w, y1)];
            (end, end_dir) = (DVec2::new(s2.x, y1), DVec2::Y);
        }
    }
    let inner_margin = if spec.shape == StairShape::U { 0.0 } else { TOP_FLOOR_MARGIN_M };
    let (left, right) = (w / 2.0 + inner_margin, w / 2.0 + TOP_FLOOR_MARGIN_M);
    l.push(StepKind::Top, rect_sides(end, end_dir, floor, left, right), vec![], 0.0);
    Plan { steps: l.steps, flights, inner, outer, walking_offset: d, end, end_dir }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shoelace(p: &[DVec2]) -> f64 {
        (0..p.len()).map(|i| p[i].perp_dot(p[(i + 1) % p.len()])).sum::<f64>() / 2.0
    }

    #[test]
    fn every_shape_has_its_risers_and_ccw_steps() {
        for shape in [StairShape::Straight, StairShape::L, StairShape::U, StairShape::Winder] {
            let spec = StairSpec { shape, risers: Some(12), ..StairSpec::default() };
            let p = plan(&spec);
            assert_eq!(p.steps.len(), 13, "{shape:?}");
            for s in &p.steps {
                assert!(shoelace(&s.polygon) > 0.0, "{shape:?}: {s:?}");
            }
            let last = p.flights.last().expect("flight");
            assert_eq!(last.first_riser + last.risers, 12, "{shape:?}");
        }
    }

    #[test]
    fn winders_fill_the_corner_square() {
        let spec =
            StairSpec { shape: StairShape::Winder, risers: Some(12), ..StairSpec::default() };
        let p = plan(&spec);
        let area: f64 = p
            .steps
            .iter()
            .filter(|s| s.kind == StepKind::Winder)
            .map(|s| shoelace(&s.polygon))
            .sum();
        assert!((area - spec.width_m * spec.width_m).abs() < 1e-12, "{area}");
    }
}

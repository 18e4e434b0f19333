//! The landings at a stair's two ends: how far the surface goes on in the direction of
//! travel, within the flight's width.

use glam::{DVec2, DVec3};
use pointenv::{Environment, Stair};

/// A landing at one end of a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct StairLanding {
    /// `"bottom"` or `"top"`.
    pub end: &'static str,
    /// Clear length in the direction of travel (m): from the end's nosing (the top's last
    /// nosing, the bottom's first riser) to the far edge of the surface, within the flight's
    /// width.
    pub length_m: f64,
    /// The middle of the landing's length, on the flight's centre line.
    pub at: DVec3,
}

/// The bottom and top landings of `s`: the length of each end surface's footprint beyond
/// the flight's end nosing, along the flight's direction, over the columns that lie
/// within the flight's width of its centre line (the landing a person steps onto, not
/// the floor's extent elsewhere). Half a column is added: the farthest column's centre
/// stands half a voxel inside the surface's edge. A floor measures long and passes; so
/// may a landing whose surface goes on round a wall within the band (the length is the
/// farthest column, not the first gap), and an obstacle standing on the landing is not
/// subtracted (the clear width criterion sees it). Empty for a stair without nosings or
/// direction.
pub fn landings(model: &dyn Environment, s: &Stair) -> Vec<StairLanding> {
    let dir = s.direction.normalize_or_zero();
    let (Some(first), Some(last)) = (s.nosings.first(), s.nosings.last()) else {
        return Vec::new();
    };
    if dir == DVec2::ZERO || !(s.width_m > 0.0) {
        return Vec::new();
    }
    let half = 0.5 * s.width_m;
    let voxel = model.resolution_m();
    let mut out = Vec::new();
    for (end, region, nosing, sign) in
        [("bottom", s.bottom, first, -1.0), ("top", s.top, last, 1.0)]
    {
        let mid = (nosing.a + nosing.b) * 0.5;
        let origin = mid.truncate();
        let mut cells = Vec::new();
        model.region_footprint(region, &mut cells);
        let beyond = cells
            .into_iter()
            .filter(|c| dir.perp_dot(*c - origin).abs() <= half)
            .map(|c| sign * dir.dot(c - origin))
            .filter(|d| *d > 0.0)
            .fold(f64::NEG_INFINITY, f64::max);
        if !beyond.is_finite() {
            continue;
        }
        let length_m = beyond + voxel * 0.5;
        let z = model.region_plane(region).map_or(mid.z, |r| r.height_m);
        let at2 = origin + dir * (sign * 0.5 * length_m);
        out.push(StairLanding { end, length_m, at: DVec3::new(at2.x, at2.y, z) });
    }
    out
}

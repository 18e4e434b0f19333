//! What the walker reads of the ground ahead, through [`WalkSurface`] only: the height
//! profile along the walking direction (risers found as jumps of the support height, their
//! edges refined by bisection), the grade of a slope, and the toe's clearance over the
//! surface during a swing.
//!
//! Numbers, and why:
//! * [`RISER_MIN`] 3 cm: a height change of the support between two samples 4 cm apart that
//!   a ramp would need a grade of 75 % to produce (ISO 21542 ramps: at most 1:12 = 8.3 %,
//!   short ones 1:8), but smaller than any stair riser (ISO 21542: 0.15–0.18 m; old and
//!   outdoor steps from about 0.10 m) and above the noise of a scanned floor (a few mm).
//! * [`SCAN_STEP`] 4 cm: at least five samples on the shallowest tread (0.22 m going, ISO
//!   21542's 0.28 m minimum for public stairs, 0.22 m in dwellings), the edge then bisected
//!   to 1 mm.

use glam::{DVec2, DVec3};
use pointenv::WalkSurface;

/// A support jump larger than this between neighbouring samples is a riser, m.
pub const RISER_MIN: f64 = 0.03;
/// Sample spacing of the profile scan, m.
pub const SCAN_STEP: f64 = 0.04;
/// Edge refinement: bisections of a 4 cm interval down to ≈ 1 mm.
const EDGE_BISECTIONS: usize = 5;

/// A riser found ahead: its edge at `distance_m` along the direction, from height `from_z_m`
/// to `to_z_m` (lower going down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Riser {
    /// Horizontal distance from the scan's origin to the edge, m.
    pub distance_m: f64,
    /// Support height before the edge, m.
    pub from_z_m: f64,
    /// Support height after the edge, m.
    pub to_z_m: f64,
}

impl Riser {
    /// Signed riser height: positive up, m.
    pub fn rise(&self) -> f64 {
        self.to_z_m - self.from_z_m
    }
}

/// The height profile along a direction: the risers met, in order, and where the scan ran
/// off the surface (a gap or a wall), if it did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HeightProfile {
    /// Risers ahead, nearest first.
    pub risers: Vec<Riser>,
    /// Distance at which no support was found any more, m.
    pub end_m: Option<f64>,
}

impl HeightProfile {
    /// Drop notches and ridges narrower than `width` m: a riser followed within `width` by
    /// one of the other sign back to about the same height (a scanned nosing's ragged
    /// columns, or the stance heel's own nosing under the scan's start) is no step.
    pub fn drop_notches(&mut self, width: f64) {
        let mut i = 0;
        while i + 1 < self.risers.len() {
            let (a, b) = (self.risers[i], self.risers[i + 1]);
            let opposite = a.rise() * b.rise() < 0.0;
            let back = (b.to_z_m - a.from_z_m).abs() < RISER_MIN;
            if opposite && back && b.distance_m - a.distance_m < width {
                self.risers.drain(i..i + 2);
                i = i.saturating_sub(1);
            } else {
                i += 1;
            }
        }
    }

    /// The profile seen from `by` m further back along its direction.
    pub fn shift(&mut self, by: f64) {
        for r in &mut self.risers {
            r.distance_m += by;
        }
        if let Some(e) = self.end_m.as_mut() {
            *e += by;
        }
    }
}

/// How far along `dir` from `origin` the surface first supports a point at `origin`'s
/// height (within [`RISER_MIN`]), in steps of 1 cm up to `limit` m: 0 where `origin` itself
/// is supported; `limit` if nothing is.
pub fn supported_from(surface: &dyn WalkSurface, origin: DVec3, dir: DVec2, limit: f64) -> f64 {
    const STEP: f64 = 0.01;
    let n = (limit / STEP).ceil() as usize;
    (0..=n)
        .map(|i| (i as f64 * STEP).min(limit))
        .find(|&d| surface.support(origin.truncate() + d * dir, origin.z, RISER_MIN).is_some())
        .unwrap_or(limit)
}

/// Half the width of the forefoot, m: ≈ 4 cm (adult forefoot width ≈ 9–10 cm); the toe's
/// line may also sit a couple of centimetres off the scan's line (the foot's toe-out).
const FOREFOOT_HALF_WIDTH: f64 = 0.04;

/// Where, between `from` and `to` m along `dir` from `origin`, a surface higher than
/// `origin.z` by more than [`RISER_MIN`] first lies under a point at `origin.z` (within
/// `reach` above it) on the line or beside it (half and all of ±[`FOREFOOT_HALF_WIDTH`]: a
/// model's 2 cm columns), in 1 cm steps; `to` if none does. The scan follows the surface nearest
/// its height, which at a scanned nosing (2 cm columns holding points of both treads) can
/// put a rising edge a few centimetres late; this is where a toe would meet the riser.
pub fn first_higher(
    surface: &dyn WalkSurface,
    origin: DVec3,
    dir: DVec2,
    from: f64,
    to: f64,
    reach: f64,
) -> f64 {
    const STEP: f64 = 0.01;
    let n = ((to - from) / STEP).ceil().max(0.0) as usize;
    (0..n)
        .map(|i| from + i as f64 * STEP)
        .find(|&d| {
            let w = FOREFOOT_HALF_WIDTH;
            [0.0, 0.5 * w, -0.5 * w, w, -w].iter().any(|&side| {
                let xy = origin.truncate() + d * dir + side * dir.perp();
                let p = xy.extend(origin.z);
                ground_under(surface, p, reach).is_some_and(|z| z > origin.z + RISER_MIN)
            })
        })
        .unwrap_or(to)
}

/// Scans the support along `dir` (unit, horizontal) from `origin` (on the surface) to
/// `length` m: each sample takes the surface nearest the previous sample's height within
/// `max_dz`, so the scan climbs (or descends) a stair one riser at a time. Risers higher than
/// `max_dz` end the scan (reported as `end_m`) unless the next support lies within `2·max_dz`,
/// in which case they are reported as risers too (so a too-high riser can be named).
pub fn scan(
    surface: &dyn WalkSurface,
    origin: DVec3,
    dir: DVec2,
    length: f64,
    max_dz: f64,
) -> HeightProfile {
    let mut out = HeightProfile::default();
    let o = origin.truncate();
    let mut z = origin.z;
    let n = (length / SCAN_STEP).ceil().max(1.0) as usize;
    let mut prev_d = 0.0;
    for i in 1..=n {
        let d = (i as f64 * SCAN_STEP).min(length);
        let xy = o + d * dir;
        let s = surface.support(xy, z, max_dz).or_else(|| surface.support(xy, z, 2.0 * max_dz));
        let Some(s) = s else {
            out.end_m = Some(d);
            break;
        };
        if (s.z - z).abs() > RISER_MIN {
            let edge = refine_edge(surface, o, dir, prev_d, d, z, max_dz);
            out.risers.push(Riser { distance_m: edge, from_z_m: z, to_z_m: s.z });
        }
        z = s.z;
        prev_d = d;
    }
    out
}

/// Bisects the edge between `lo` (support near `z`) and `hi` (the new height).
fn refine_edge(
    surface: &dyn WalkSurface,
    o: DVec2,
    dir: DVec2,
    mut lo: f64,
    mut hi: f64,
    z: f64,
    max_dz: f64,
) -> f64 {
    for _ in 0..EDGE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let same = surface
            .support(o + mid * dir, z, max_dz.min(RISER_MIN))
            .is_some_and(|s| (s.z - z).abs() <= RISER_MIN);
        if same {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Half the distance of the two support probes that measure a grade, m: a foot's length
/// apart (±12 cm), so the grade is the foot's, not the scan noise's.
const GRADE_HALF_BASE: f64 = 0.12;

/// The grade (rise over run, positive uphill) of the surface at `at` along `dir`, from two
/// support probes a foot's length apart; 0 where either is missing or across a riser.
pub fn grade(surface: &dyn WalkSurface, at: DVec3, dir: DVec2) -> f64 {
    let h = GRADE_HALF_BASE;
    let p = at.truncate();
    let a = surface.support(p - h * dir, at.z, RISER_MIN);
    let b = surface.support(p + h * dir, at.z, RISER_MIN);
    match (a, b) {
        (Some(a), Some(b)) if a.region == b.region || (b.z - a.z).abs() < RISER_MIN => {
            (b.z - a.z) / (2.0 * h)
        }
        _ => 0.0,
    }
}

/// The highest surface under `p` within `reach` above it: the ground a foot point at `p`
/// must stay above (a tread edge ahead counts, however high the point is).
pub fn ground_under(surface: &dyn WalkSurface, p: DVec3, reach: f64) -> Option<f64> {
    surface.support_below(p, reach).map(|s| s.z)
}

//! Whether a foot put down at a heel target rests on the surface it aims for: its sole,
//! sampled, must lie on that surface, never inside a riser or over an edge. A foothold
//! that fails is moved a few centimetres (back, forward, sideways) to the nearest place
//! where the sole fits, or refused.
//!
//! Each sample of the sole (three rows across the foot, heel to toe tip) is
//! - **on** the target surface: a support within [`ON_SURFACE_M`] of the target height;
//! - **inside** something: a surface above it by more than that (a riser, a wall's foot):
//!   never allowed;
//! - **over** a lower surface: allowed where people let the foot overhang, within one riser:
//!   the heel over the nosing below going up a going shorter than the foot, the toes over
//!   the nosing ahead going down; anywhere else, and for any drop beyond the profile's
//!   largest step, it is a foot beside an edge and refused;
//! - **unknown**: no surface at all under it (a scan's hole; an open side in a scan has
//!   the floor below it, a drop): two such samples are tolerated.
//!
//! Off stairs, a sample in a hole of the target surface narrower than a foot's breadth
//! (the surface is there on both sides of it) counts as on it: scans leave such holes in
//! sparsely covered floors, and a foot bridges them.

use glam::{DVec2, DVec3};
use pointenv::WalkSurface;

/// A sample is on the target surface within this height (m): 1.5 cm, the landing
/// tolerance for a heel on its tread, and above a scanned floor's few-millimetre noise.
pub const ON_SURFACE_M: f64 = 0.015;
/// Foot breadth as a share of stature: 0.055 (Drillis & Contini 1966, body segment
/// lengths as fractions of height); half of it either side of the foot's axis.
pub const FOOT_BREADTH_PER_STATURE: f64 = 0.055;
/// Samples with no surface under them that a sole may have (of 13): scans have holes.
const UNKNOWN_ALLOWED: usize = 2;
/// Share of the foot's length, from the heel, that may overhang the nosing below going up.
const HEEL_ZONE: f64 = 0.45;
/// Share of the foot's length, from the heel, beyond which the forefoot may overhang going
/// down: half, the ball of the foot (≈ 0.7 of its length) over the nosing, as people
/// descend treads shorter than their feet.
const TOE_ZONE: f64 = 0.5;
/// Fewest samples (of 13) on the target surface: the heel's row and the midfoot's, or the
/// forefoot's two rows overhanging.
const ON_MIN: usize = 5;

/// The sole of a foot: its length from the heel point to the toe tip and its half breadth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sole {
    /// Heel point to toe tip, m.
    pub length_m: f64,
    /// Half the foot's breadth, m.
    pub half_width_m: f64,
}

/// How a foot meets a surface: which way the step goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footing {
    /// Height of the surface the foot aims for, m.
    pub target_z_m: f64,
    /// The step's riser, m: positive up, negative down, 0 on the level.
    pub rise_m: f64,
    /// The profile's largest step, m: a lower surface farther down is an edge.
    pub max_step_m: f64,
    /// Grade of the target surface along the foot (rise over run; 0 on the level): the
    /// sole follows a ramp.
    pub grade: f64,
    /// The foot may overhang a nosing (heel going up, toes going down) as on a going
    /// shorter than the foot; `false` where it must rest wholly on its tread.
    pub overhang: bool,
}

/// What the samples of a sole found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SoleCount {
    /// On the target surface.
    pub on: usize,
    /// Inside a higher surface.
    pub inside: usize,
    /// Over a lower surface where the foot may overhang.
    pub overhang: usize,
    /// Beside an edge: over a lower surface where it may not, or over a drop.
    pub off: usize,
    /// Nothing under it.
    pub unknown: usize,
}

impl SoleCount {
    /// The sole fits: nothing inside or off, the holes few, and enough of the sole on the
    /// target surface.
    pub fn fits(&self) -> bool {
        self.inside == 0 && self.off == 0 && self.unknown <= UNKNOWN_ALLOWED && self.on >= ON_MIN
    }
}

/// Classifies the sole's samples for a foot with its heel at `heel` (xy) pointing along
/// `dir` (unit).
pub fn sole_count(
    surface: &dyn WalkSurface,
    heel: DVec2,
    dir: DVec2,
    sole: Sole,
    footing: &Footing,
) -> SoleCount {
    let mut count = SoleCount::default();
    for along in [0.0, 0.3, 0.55, 0.8, 1.0] {
        let z = footing.target_z_m + footing.grade * along * sole.length_m;
        for across in [-0.8, 0.0, 0.8] {
            // the toe tip is narrower than the forefoot: its outer rows are left out
            if along > 0.9 && across != 0.0 {
                continue;
            }
            let xy = heel + along * sole.length_m * dir + across * sole.half_width_m * dir.perp();
            // (a tread's scanned nosing is ragged: its notches are the edge, not holes)
            let on = surface.support(xy, z, ON_SURFACE_M).is_some()
                || (footing.rise_m == 0.0 && in_small_hole(surface, xy, z));
            if on {
                count.on += 1;
                continue;
            }
            let reach = footing.max_step_m.max(footing.rise_m.abs()) + ON_SURFACE_M;
            match surface.support_below(xy.extend(z + reach), 0.0) {
                Some(s) if s.z > z => count.inside += 1,
                Some(s) => {
                    let drop = z - s.z;
                    let riser = footing.rise_m.abs() + ON_SURFACE_M;
                    let may = footing.overhang
                        && ((footing.rise_m > 0.0 && along <= HEEL_ZONE)
                            || (footing.rise_m < 0.0 && along >= TOE_ZONE));
                    if may && drop <= riser {
                        count.overhang += 1;
                    } else {
                        count.off += 1;
                    }
                }
                // nothing seen under it at all: a scan's hole (an open side has the floor
                // below it in a scan, which is a drop, above)
                None => count.unknown += 1,
            }
        }
    }
    count
}

/// Half the widest gap in a scanned surface that a sole bridges (m): holes a scan leaves
/// in a sparsely covered floor (far from the scanners, or behind furniture) are a few
/// centimetres across, and a foot 9–10 cm wide and 25 cm long rests on the surface around
/// a hole up to about its breadth. Whether a real opening that small is allowed is a
/// finding of the rules (ADA 2010 §302.3: openings may not pass a ½ in sphere), not of
/// the walk.
const HOLE_HALF_M: f64 = 0.06;

/// True when `xy` lies in a hole of the surface at height `z` narrower than
/// 2 × [`HOLE_HALF_M`]: the surface is there on both sides of it, along x, along y or along
/// a diagonal. Beside an edge the surface lies on one side only.
fn in_small_hole(surface: &dyn WalkSurface, xy: DVec2, z: f64) -> bool {
    const AXES: [DVec2; 4] = [
        DVec2::X,
        DVec2::Y,
        DVec2::new(std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::FRAC_1_SQRT_2),
        DVec2::new(std::f64::consts::FRAC_1_SQRT_2, -std::f64::consts::FRAC_1_SQRT_2),
    ];
    let on = |q: DVec2| surface.support(q, z, ON_SURFACE_M).is_some();
    AXES.iter().any(|&d| on(xy + HOLE_HALF_M * d) && on(xy - HOLE_HALF_M * d))
}

/// The surface at `xy` near height `z` (within `max_dz`), or where `xy` lies in a hole of
/// the scan, the surface around it (within twice [`HOLE_HALF_M`], nearest first).
pub(crate) fn support_near(
    surface: &dyn WalkSurface,
    xy: DVec2,
    z: f64,
    max_dz: f64,
) -> Option<pointenv::Support> {
    surface.support(xy, z, max_dz).or_else(|| {
        [HOLE_HALF_M, 2.0 * HOLE_HALF_M].iter().find_map(|&r| {
            (0..8).find_map(|k| {
                let d = DVec2::from_angle(k as f64 * std::f64::consts::FRAC_PI_4) * r;
                surface.support(xy + d, z, max_dz)
            })
        })
    })
}

/// Offsets tried, in order, when a sole does not fit where B2 put it: (along, across) the
/// heading, m. Small moves first; along before across, since a tread's depth is what a
/// stair constrains most.
const NUDGES: [(f64, f64); 13] = [
    (0.0, 0.0),
    (-0.03, 0.0),
    (0.03, 0.0),
    (0.0, -0.03),
    (0.0, 0.03),
    (-0.06, 0.0),
    (0.06, 0.0),
    (0.0, -0.06),
    (0.0, 0.06),
    (-0.03, -0.05),
    (-0.03, 0.05),
    (0.0, -0.1),
    (0.0, 0.1),
];

/// The heel target nearest `heel` (by [`NUDGES`]) where the sole fits, with the height of
/// the surface under the heel's (or, overhanging, the midfoot's) point; `None` if no nudge
/// fits. B2's own placement comes first: it keeps the toe short of the next riser as the
/// scan's ragged nosing shows it, which the sole's samples cannot see as well.
pub fn fitting_heel(
    surface: &dyn WalkSurface,
    heel: DVec3,
    dir: DVec2,
    sole: Sole,
    footing: &Footing,
) -> Option<DVec3> {
    NUDGES.iter().find_map(|&(a, c)| {
        let xy = heel.truncate() + a * dir + c * dir.perp();
        if !sole_count(surface, xy, dir, sole, footing).fits() {
            return None;
        }
        let mid = xy + 0.5 * sole.length_m * dir;
        let s = surface
            .support(xy, footing.target_z_m, ON_SURFACE_M)
            .or_else(|| surface.support(mid, footing.target_z_m, ON_SURFACE_M))?;
        Some(xy.extend(s.z))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::ProfileSurface;

    const SOLE: Sole = Sole { length_m: 0.26, half_width_m: 0.048 };

    #[test]
    fn a_foot_on_the_floor_fits_and_one_across_a_riser_does_not() {
        let stair = ProfileSurface::stair(0.17, 0.28, 4);
        let level =
            Footing { target_z_m: 0.0, rise_m: 0.0, max_step_m: 0.27, grade: 0.0, overhang: true };
        let c = sole_count(&stair, DVec2::new(-1.0, 0.0), DVec2::X, SOLE, &level);
        assert!(c.fits(), "{c:?}");
        // toes into the first riser at x = 0
        let c = sole_count(&stair, DVec2::new(-0.1, 0.0), DVec2::X, SOLE, &level);
        assert!(c.inside > 0 && !c.fits(), "{c:?}");
        // and B2's nudge moves it back
        let h = fitting_heel(&stair, DVec3::new(-0.25, 0.0, 0.0), DVec2::X, SOLE, &level);
        assert!(h.is_some_and(|h| h.x + SOLE.length_m < 0.0), "{h:?}");
    }

    #[test]
    fn heels_overhang_up_a_short_going_and_toes_down_it() {
        // goings of 0.2 m under a 0.26 m foot
        let stair = ProfileSurface::stair(0.17, 0.2, 4);
        let up = Footing {
            target_z_m: 0.17,
            rise_m: 0.17,
            max_step_m: 0.27,
            grade: 0.0,
            overhang: true,
        };
        // forefoot on tread 1 (x 0–0.2), heel over the floor
        let c = sole_count(&stair, DVec2::new(-0.07, 0.0), DVec2::X, SOLE, &up);
        assert!(c.fits() && c.overhang > 0, "{c:?}");
        let down = Footing {
            target_z_m: 0.17,
            rise_m: -0.17,
            max_step_m: 0.27,
            grade: 0.0,
            overhang: true,
        };
        // heel on tread 1, toes over the floor below, walking -X
        let c = sole_count(&stair, DVec2::new(0.17, 0.0), -DVec2::X, SOLE, &down);
        assert!(c.fits() && c.overhang > 0, "{c:?}");
        // the same foot with its heel over the edge going down does not fit
        let c = sole_count(&stair, DVec2::new(-0.02, 0.0), DVec2::X, SOLE, &down);
        assert!(!c.fits(), "{c:?}");
    }

    #[test]
    fn a_sole_follows_a_ramp() {
        let ramp = ProfileSurface::ramp(1.0 / 8.0, 0.5);
        let z = 0.125; // heel at x = 1
        let flat =
            Footing { target_z_m: z, rise_m: 0.0, max_step_m: 0.27, grade: 0.0, overhang: true };
        let along = Footing { grade: 1.0 / 8.0, ..flat };
        assert!(!sole_count(&ramp, DVec2::new(1.0, 0.0), DVec2::X, SOLE, &flat).fits());
        assert!(sole_count(&ramp, DVec2::new(1.0, 0.0), DVec2::X, SOLE, &along).fits());
    }

    /// A floor at z = 0 with square holes of side `hole` centred on the x axis every 0.2 m
    /// from x = 0, the floor of the storey below 3 m under them (as an upper floor's
    /// sparse scan shows), and nothing beyond x = `end`.
    struct HoledFloor {
        hole: f64,
        end: f64,
    }

    impl HoledFloor {
        fn solid(&self, xy: DVec2) -> bool {
            let k = (xy.x / 0.2).round() * 0.2;
            let in_hole = (xy.x - k).abs() < 0.5 * self.hole && xy.y.abs() < 0.5 * self.hole;
            xy.x <= self.end && !in_hole
        }
    }

    impl WalkSurface for HoledFloor {
        fn regions_in_cylinder(&self, _: &pointenv::Cylinder) -> Vec<pointenv::RegionHit> {
            vec![]
        }
        fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<pointenv::Support> {
            let z = if self.solid(xy) { 0.0 } else { -3.0 };
            ((z - near_z).abs() <= max_dz).then_some(pointenv::Support {
                z,
                region: 0,
                bridged: false,
            })
        }
        fn support_below(&self, p: DVec3, tolerance: f64) -> Option<pointenv::Support> {
            let z = if self.solid(p.truncate()) && p.z + tolerance >= 0.0 { 0.0 } else { -3.0 };
            Some(pointenv::Support { z, region: 0, bridged: false })
        }
        fn region_count(&self) -> usize {
            1
        }
        fn surface_samples(&self, _: f64) -> Vec<pointenv::SurfaceSample> {
            vec![]
        }
    }

    #[test]
    fn a_sole_bridges_a_scans_small_holes_but_not_an_edge() {
        let level =
            Footing { target_z_m: 0.0, rise_m: 0.0, max_step_m: 0.27, grade: 0.0, overhang: true };
        // holes up to 10 cm across: a foot over them stands
        for hole in [0.03, 0.06, 0.1] {
            let floor = HoledFloor { hole, end: 10.0 };
            for x in [0.1, 0.13, 0.2, 0.37] {
                let c = sole_count(&floor, DVec2::new(x, 0.0), DVec2::X, SOLE, &level);
                assert!(c.fits(), "hole {hole} at {x}: {c:?}");
            }
        }
        // a hole wider than a foot is a hole: the sole is over it
        let floor = HoledFloor { hole: 0.16, end: 10.0 };
        let c = sole_count(&floor, DVec2::new(0.1, 0.0), DVec2::X, SOLE, &level);
        assert!(!c.fits(), "{c:?}");
        // and the floor's edge stays an edge, holes or not
        let floor = HoledFloor { hole: 0.06, end: 1.0 };
        let c = sole_count(&floor, DVec2::new(0.85, 0.0), DVec2::X, SOLE, &level);
        assert!(c.off > 0 && !c.fits(), "{c:?}");
    }

    #[test]
    fn support_near_a_hole_is_the_floor_around_it_and_beyond_an_edge_none() {
        let floor = HoledFloor { hole: 0.06, end: 1.0 };
        let hole = DVec2::new(0.4, 0.0);
        assert!(floor.support(hole, 0.0, 0.2).is_none());
        assert!(support_near(&floor, hole, 0.0, 0.2).is_some_and(|s| s.z == 0.0));
        assert!(support_near(&floor, DVec2::new(1.3, 0.0), 0.0, 0.2).is_none());
    }

    #[test]
    fn a_foot_beside_an_open_side_does_not_fit() {
        // a floor 0.3 m above the ground, 1.5 m either side of y = 0, for x from 0 to 3 m
        let floor = crate::testing::PlanSurface::stair(
            crate::testing::StairShape::Straight,
            0.3,
            0.3,
            [1, 1],
            3.0,
            crate::testing::Turn::Left,
        );
        let level =
            Footing { target_z_m: 0.3, rise_m: 0.0, max_step_m: 0.27, grade: 0.0, overhang: true };
        let c = sole_count(&floor, DVec2::new(1.0, 1.48), DVec2::X, SOLE, &level);
        assert!(c.off > 0 && !c.fits(), "{c:?}");
        let h = fitting_heel(&floor, DVec3::new(1.0, 1.49, 0.3), DVec2::X, SOLE, &level);
        // the outer rows (0.8 of the half breadth) on the floor
        assert!(h.is_some_and(|h| h.y + 0.8 * SOLE.half_width_m <= 1.5), "{h:?}");
    }
}

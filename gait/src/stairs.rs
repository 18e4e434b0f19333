//! Stairs and slopes in B2 and B4: where the heel lands on a tread, how the step shortens on
//! a slope, the ground under the swing foot, and the toe clearance it kept.
//!
//! Numbers, and why:
//! * [`HEEL_MARGIN`] 2 cm: the heel lands at least this far from a tread's edges: the 5 mm
//!   heel tolerance d_h plus the 2 cm voxel resolution of a scanned edge, halved (an edge is
//!   known to ±1 cm), rounded up.
//! * [`TOE_TO_RISER`] 1 cm: the toe tip stops this short of the riser ahead (see there).
//! * [`REACH_SLACK`] 1.15: a tread is stepped onto in one step when its heel position lies
//!   within 115 % of the keyframes' step length (a step onto a tread is at most one riser
//!   and one going: 0.35 m going + 2 cm: far inside any adult step).
//! * [`MIN_APPROACH_STEP`] 0.2 m: the shortest level step the walker takes to bring its foot
//!   up to a stair's first riser instead of straddling the edge.
//! * [`slope_step_scale`]: see there.

use glam::{DVec2, DVec3};
use pointenv::WalkSurface;

use crate::curves::SwingGround;
use crate::terrain::{ground_under, HeightProfile, RISER_MIN};

/// Heel to tread edge, smallest, m.
pub const HEEL_MARGIN: f64 = 0.02;
/// Toe tip to the riser ahead of a tread at landing, smallest, m: 1 cm, twice the heel
/// tolerance d_h, so the landing's scatter cannot put the toe into the riser.
pub const TOE_TO_RISER: f64 = 0.01;
/// Farthest tread heel position, as a share of the keyframes' step length.
pub const REACH_SLACK: f64 = 1.15;
/// Shortest approach step, m.
pub const MIN_APPROACH_STEP: f64 = 0.2;
/// Grades below this (2 %) count as level: a scanned floor's noise and drainage falls;
/// ISO 21542 calls walks of up to 1:20 (5 %) level-ish and demands no ramp features below.
pub const LEVEL_GRADE: f64 = 0.02;

/// Step-length scale on a slope of `grade` (rise over run, either sign): 1 up to 1:20 (5 %),
/// then shorter by 1.5 % of the step per percent of grade, at most by 30 %:
/// `1 − 1.5·(|g| − 0.05)`, ≥ 0.7. At 1:12 (8.3 %) that is 0.95, at 1:8 (12.5 %) 0.89, at 25 %
/// 0.7. Why: step length falls on inclines, up and down, by about 5–10 % at 8–10 % grades
/// and more on steeper ones (Kawamura et al. 1991, *Acta Med Okayama* 45:179–184; Leroux et
/// al. 2002, *Gait & Posture* 15:64–74; McIntosh et al. 2006, *J Biomech* 39:2491–2502);
/// 1:20 is where building codes (ISO 21542) begin to call a walk a ramp. The slope is a
/// line through those reports, not a fit.
pub fn slope_step_scale(grade: f64) -> f64 {
    let g = grade.abs();
    if !(g > 0.05) {
        return 1.0;
    }
    (1.0 - 1.5 * (g - 0.05)).max(0.7)
}

/// Where, along the heading from the stance heel, the heel lands on the tread that starts at
/// the edge `edge` (m) and is `depth` deep (None: a landing), for a foot `foot` long, given
/// the level step's forward landing `level_fwd`: the foot centred on a tread it fits on
/// (heel a little behind the middle), else the heel `HEEL_MARGIN` past the edge; on a landing
/// the level step if the foot clears the edge, else the heel just past it.
pub fn heel_on_tread(edge: f64, depth: Option<f64>, foot: f64, level_fwd: f64) -> f64 {
    match depth {
        Some(d) => edge + ((d - foot) / 2.0).max(HEEL_MARGIN),
        None => level_fwd.max(edge + HEEL_MARGIN),
    }
}

/// `heel` (along the heading from the stance heel, m) moved back, if need be, so that the
/// toe tip of a foot `foot` long stays [`TOE_TO_RISER`] short of the next riser up at
/// `next_up` (m; `None`: the next edge goes down or there is none). Going up a going shorter
/// than the foot (0.22 m under a 0.25 m foot) the heel then overhangs the nosing behind,
/// as people's heels do on such stairs, the forefoot bearing on the tread; going down the toe
/// may overhang the nosing ahead, over the lower tread, and nothing moves.
pub fn toe_clear_of(heel: f64, next_up: Option<f64>, foot: f64) -> f64 {
    match next_up {
        Some(edge) => heel.min(edge - foot - TOE_TO_RISER),
        None => heel,
    }
}

/// The first riser of `profile` the foot must take, if it is within reach of the level
/// step (its foot `foot` long landing `level_fwd` ahead).
pub fn riser_in_reach(profile: &HeightProfile, level_fwd: f64, foot: f64) -> Option<usize> {
    let first = profile.risers.first()?;
    (first.distance_m < level_fwd + foot + HEEL_MARGIN).then_some(0)
}

/// Samples of the ground under the swing foot along its ankle's path from `a0` to `a1`
/// (world, m): at each of `n` points, the highest ground under the heel, the midfoot and the
/// toe tip (the foot taken flat along `dir`: `back` behind the ankle, `front` ahead of it),
/// no higher than `top` + 1 cm (the higher of the two treads).
#[allow(clippy::too_many_arguments)]
pub(crate) fn swing_ground(
    surface: &dyn WalkSurface,
    a0: DVec2,
    a1: DVec2,
    dir: DVec2,
    back: f64,
    front: f64,
    top: f64,
    lift: f64,
) -> SwingGround {
    const N: usize = 26;
    let mut under = Vec::with_capacity(N);
    for j in 0..N {
        let a = a0.lerp(a1, j as f64 / (N - 1) as f64);
        let mut g = f64::NEG_INFINITY;
        for d in [-back, 0.5 * (front - back), front] {
            let p = (a + d * dir).extend(top + 0.01);
            if let Some(z) = ground_under(surface, p, 0.0) {
                g = g.max(z);
            }
        }
        under.push(if g.is_finite() { g } else { top - 1.0 });
    }
    SwingGround { under, lift }
}

/// The smallest height of the `points` (toe tips per frame, world) above the ground under
/// them; with `exact`, the ground is queried (stairs), otherwise taken as `floor(i)`.
pub(crate) fn clearance(
    surface: &dyn WalkSurface,
    points: impl Iterator<Item = (usize, DVec3)>,
    exact: bool,
    reach: f64,
    floor: impl Fn(usize) -> f64,
) -> f64 {
    let mut min = f64::INFINITY;
    for (i, p) in points {
        let g = if exact { ground_under(surface, p, reach) } else { Some(floor(i)) };
        if let Some(g) = g {
            min = min.min(p.z - g);
        }
    }
    min
}

/// A height change larger than this between stance and landing makes a stair step, m.
pub const STAIR_RISE: f64 = RISER_MIN;

/// The shallowest tread a stair can have, m: below every building code's least going (the
/// Japanese Building Standard Law's 15 cm for some private stairs, Order Art. 23; ADA
/// §504.2 asks 280 mm); two edges closer than this are one ragged scanned nosing.
pub const MIN_TREAD: f64 = 0.12;

/// Lateral offsets of the lines along which [`flight_turn`] finds a riser's bearing, m:
/// ±12 cm about the foot's line, inside the narrowest stair (0.6 m) with its feet; five
/// lines, so that a scanned nosing's ragged 2 cm columns average out.
const BEARING_LINES: [f64; 5] = [-0.12, -0.06, 0.0, 0.06, 0.12];
/// Bearings below this (radians, 6°) are a square riser seen through scan noise (a 2 cm
/// column over the 0.24 m base is 5°): the feet stay as they are.
const BEARING_MIN: f64 = 0.105;
/// Largest residual of the riser's line fit (m): a riser that is no straight line across
/// the lines (a corner, a post) gives no bearing.
const BEARING_FIT_M: f64 = 0.02;
/// A tread deeper than this (m) is a landing (or a floor): the walker turns there freely.
/// 0.6 m: deeper than any code's going (the office's largest is 0.5 m) and shorter than any
/// landing (ADA 504.6 and the codes ask a landing as deep as the stair is wide).
pub const LANDING_MIN_DEPTH: f64 = 0.6;

/// What lies ahead of a foot, as [`flight_ahead`] sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ahead {
    /// No riser within reach.
    Level,
    /// A riser onto a landing (or a floor): the walker turns there freely.
    Landing,
    /// A riser onto a tread of a flight, with the turn (radians, left positive) that
    /// squares the walking direction to it (0 for a riser already square within
    /// [`BEARING_MIN`]), or `None` where the riser is not one straight edge across the
    /// foot's way.
    Flight(Option<f64>),
}

impl Ahead {
    /// The turn that squares the feet to a flight's riser, if there is one.
    pub fn square_turn(self) -> Option<f64> {
        match self {
            Ahead::Flight(turn) => turn,
            Ahead::Level | Ahead::Landing => None,
        }
    }
}

/// The turn that squares the walking direction `dir` to the next riser ahead of `origin`
/// (within `reach` m), when that riser leads onto a tread rather than a landing: see
/// [`flight_ahead`].
pub fn flight_turn(
    surface: &dyn WalkSurface,
    origin: DVec3,
    dir: DVec2,
    reach: f64,
    max_step: f64,
) -> Option<f64> {
    flight_ahead(surface, origin, dir, reach, max_step).square_turn()
}

/// What the next riser ahead of `origin` along `dir` (within `reach` m) leads onto, and on
/// a flight the riser's bearing. People keep their feet square to the treads of a flight
/// and turn on landings; on winders the risers' bearing turns the walker with the stair.
pub fn flight_ahead(
    surface: &dyn WalkSurface,
    origin: DVec3,
    dir: DVec2,
    reach: f64,
    max_step: f64,
) -> Ahead {
    let first = |lateral: f64| {
        let o = (origin.truncate() + lateral * dir.perp()).extend(origin.z);
        let mut p = crate::terrain::scan(surface, o, dir, reach, max_step);
        p.drop_notches(MIN_TREAD);
        p.risers.first().copied()
    };
    let Some(mid) = first(0.0) else { return Ahead::Level };
    let tread = crate::terrain::scan(
        surface,
        (origin.truncate() + (mid.distance_m + 0.02) * dir).extend(mid.to_z_m),
        dir,
        LANDING_MIN_DEPTH,
        max_step,
    );
    // a landing beyond: free turns (no riser within a landing's depth)
    let Some(next) = tread.risers.iter().find(|r| r.distance_m > 0.1) else {
        return Ahead::Landing;
    };
    if next.distance_m >= LANDING_MIN_DEPTH {
        return Ahead::Landing;
    }
    // the riser's edge on each line, fitted by least squares: distance = a + b·lateral
    let mut pts = Vec::with_capacity(BEARING_LINES.len());
    for &l in &BEARING_LINES {
        let r = if l == 0.0 { Some(mid) } else { first(l) };
        let Some(r) = r.filter(|r| (r.rise() - mid.rise()).abs() < RISER_MIN) else {
            return Ahead::Flight(None);
        };
        pts.push((l, r.distance_m));
    }
    let n = pts.len() as f64;
    let (ml, md) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let sll: f64 = pts.iter().map(|p| (p.0 - ml).powi(2)).sum();
    let b = pts.iter().map(|p| (p.0 - ml) * (p.1 - md)).sum::<f64>() / sll;
    let worst = pts.iter().map(|p| (p.1 - md - b * (p.0 - ml)).abs()).fold(0.0, f64::max);
    if worst > BEARING_FIT_M {
        return Ahead::Flight(None);
    }
    let bearing = -b.atan();
    Ahead::Flight(Some(if bearing.abs() < BEARING_MIN { 0.0 } else { bearing }))
}

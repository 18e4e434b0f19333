//! Lays out a stand-alone stair case from a [`StairSpec`]: solids, ground truth and
//! scanner stations. The plan ([`super::stair_plan`]) is drawn in the canonical frame and
//! placed in the world here (mirrored for a right turn, turned by the spec's rotation,
//! moved to its origin).

use std::collections::BTreeMap;

use glam::{DVec2, DVec3};

use super::geometry::{Solid, SolidKind};
use super::scanner::{Station, SCANNER_HEAD_M};
use super::stair_plan::{self, Plan, StepKind};
use super::stair_spec::{Side, StairShape, StairSpec, Turn};
use super::truth::{
    BuildingSpec, BuildingTruth, FlightTruth, FloorTruth, LandingTruth, StairSideTruth, StairTruth,
    StationTruth, TreadTruth,
};
use crate::{Error, Result};

/// Thickness of the walls beside the stair (m): the office's interior walls.
pub const WALL_THICKNESS_M: f64 = 0.15;
/// Walls rise this far above the top floor (m): 2.0 m of headroom (the usual building-code
/// minimum over a stair) and a little more.
const WALL_ABOVE_TOP_M: f64 = 2.2;
/// Thickness of the ground slab (m); its top is the bottom floor.
const GROUND_SLAB_M: f64 = 0.2;
/// The ground reaches this far beyond the stair, its floors and walls on every side (m):
/// room to step aside at the foot, and a floor for the scanner to see around the stair.
const GROUND_MARGIN_M: f64 = 1.0;
/// The bottom station stands this far before the first riser (m): far enough for the
/// first treads to lie outside its blind disc (≈ 0.87 m radius).
const BOTTOM_STATION_M: f64 = 2.0;
/// The top station stands this far past the last riser (m), at least 0.5 m inside the
/// top floor's far edge: it looks down the last flight, the last treads just outside its
/// blind disc (≈ 0.87 m). (2 m loses a tread of a 0.23/0.35 straight stair: the station
/// on the flight stands on it, and the tread below is bridged over it.)
const TOP_STATION_M: f64 = 1.5;
/// The places `bottom` and `top` are this far before the first and past the last riser
/// (m): one stands there clear of the nosing, with room to turn.
const PLACE_FROM_RISER_M: f64 = 1.0;
/// A flight of this many treads or more gets two stations on it (a quarter and three
/// quarters up, as the office's stair), one of at least [`ONE_STATION_TREADS`] one in the
/// middle: a scanner sees the treads well from three to five treads away.
const TWO_STATION_TREADS: usize = 8;
/// See [`TWO_STATION_TREADS`].
const ONE_STATION_TREADS: usize = 3;

/// Flights steeper than this (degrees) get the stations of [`steep_view`]: from the top
/// station (1.5 m past the last riser, head 1.5 m up) sight lines down the flight fall at
/// most 45° (depth over distance ≤ (1.5 + rise) / (1.5 + run) < 1), flatter than the
/// flight, so its nosings hide every tread; from the bottom the treads are seen at grazing
/// angles only.
const STEEP_PITCH_DEG: f64 = 45.0;
/// A station sees a surface this far below its head at the least (m): a tread nearly at
/// head height is seen edge on.
const MIN_VIEW_DEPTH_M: f64 = 0.1;

/// The horizontal radius of a station's blind disc on a surface `depth` below its head
/// (m): the scanner sees down to −60°.
fn blind_radius(depth: f64) -> f64 {
    depth / 60f64.to_radians().tan()
}

/// On a steep flight, the treads a station standing on one sees: those from `nearest`
/// steps up (the first beyond its blind disc, `k · going ≥ blind_radius(head − k ·
/// riser)`) to the last below its head; the stations stand every `stride` treads (that
/// many are seen from each), from the first tread.
fn steep_view(riser: f64, going: f64) -> (usize, usize) {
    let nearest = (SCANNER_HEAD_M / (going * 60f64.to_radians().tan() + riser)).ceil() as usize;
    let farthest = ((SCANNER_HEAD_M - MIN_VIEW_DEPTH_M) / riser).floor() as usize;
    (nearest, (farthest + 1).saturating_sub(nearest).max(1))
}

/// How far before a steep flight's first riser its foot station stands (m): just past the
/// blind disc on the first tread, so that it sees the treads below those the first
/// station on the flight sees.
fn foot_station_m(riser: f64, going: f64) -> f64 {
    (blind_radius(SCANNER_HEAD_M - riser) - going * 0.5).max(0.0) + going
}

/// Where a steep flight's foot station stands: `distance` before its first riser's middle
/// `start` on the bottom floor; on a landing (too shallow for that) in its corner farthest
/// from `start`, [`STATION_FROM_EDGE_M`] in from its edges.
fn foot_station(below: &stair_plan::Step, start: DVec2, dir: DVec2, distance: f64) -> DVec2 {
    if below.kind != StepKind::Landing {
        return start - dir * distance;
    }
    let c = centroid(&below.polygon);
    let far = below
        .polygon
        .iter()
        .copied()
        .max_by(|a, b| a.distance_squared(start).total_cmp(&b.distance_squared(start)))
        .unwrap_or(c);
    // Landings are rectangles on the plan's axes: in from both edges towards the middle.
    far + (c - far).signum() * STATION_FROM_EDGE_M
}

/// A station in a landing's corner stands this far from both edges (m): a tripod's
/// footprint.
const STATION_FROM_EDGE_M: f64 = 0.15;

/// The treads of a flight's two stations: a quarter and three quarters up, or, when the
/// tread half way between them would lie in both stations' blind discs (a short flight:
/// the lower one sees the treads above it from `k · going ≥ blind_radius(head − k ·
/// riser)` on), its first and last treads, so that the lower sees the middle.
fn two_stations(treads: usize, riser: f64, going: f64) -> Vec<usize> {
    let (a, b) = (treads / 4, 3 * treads / 4);
    let half = (b - a) as f64 * 0.5;
    if half * going >= blind_radius(SCANNER_HEAD_M - half * riser) {
        vec![a, b]
    } else {
        vec![0, treads.saturating_sub(1)]
    }
}

/// The laid-out stair case.
pub(crate) struct StairCase {
    pub solids: Vec<Solid>,
    pub truth: BuildingTruth,
    pub stations: Vec<Station>,
}

/// The plan's frame in the world: mirror in y (a right turn), turn, move.
struct Frame {
    mirror: bool,
    cos: f64,
    sin: f64,
    origin: DVec3,
}

impl Frame {
    fn dir(&self, v: DVec2) -> DVec2 {
        let v = if self.mirror { DVec2::new(v.x, -v.y) } else { v };
        DVec2::new(self.cos * v.x - self.sin * v.y, self.sin * v.x + self.cos * v.y)
    }

    fn point(&self, p: DVec2) -> DVec2 {
        self.dir(p) + self.origin.truncate()
    }

    fn point3(&self, p: DVec2, z: f64) -> [f64; 3] {
        let q = self.point(p);
        [q.x, q.y, z + self.origin.z]
    }

    /// A polygon in the world, counter-clockwise again after a mirror.
    fn polygon(&self, poly: &[DVec2]) -> Vec<DVec2> {
        let mut out: Vec<DVec2> = poly.iter().map(|&p| self.point(p)).collect();
        if self.mirror {
            out.reverse();
        }
        out
    }
}

fn arr(poly: &[DVec2]) -> Vec<[f64; 2]> {
    poly.iter().map(|p| p.to_array()).collect()
}

fn bbox(points: impl Iterator<Item = DVec2>) -> (DVec2, DVec2) {
    points.fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)))
}

fn centroid(poly: &[DVec2]) -> DVec2 {
    poly.iter().fold(DVec2::ZERO, |a, &p| a + p) / poly.len().max(1) as f64
}

/// The wall footprints along a clear edge (canonical frame): one rectangle per segment,
/// `WALL_THICKNESS_M` thick on the side `outward` (+1 left of the edge's direction, −1
/// right), lengthened at the corners it turns away from, so that they close.
fn wall_footprints(edge: &[DVec2], outward: f64) -> Vec<Vec<DVec2>> {
    let t = WALL_THICKNESS_M;
    let mut out = Vec::new();
    for i in 0..edge.len().saturating_sub(1) {
        let (a, b) = (edge[i], edge[i + 1]);
        let Some(u) = (b - a).try_normalize() else { continue };
        // A corner turning towards the wall's side is filled by the walls' overlap; one
        // turning away leaves a notch of t × t, closed by lengthening both walls.
        let away = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - q) * outward < 0.0;
        let ext_a = if i > 0 && away(edge[i - 1], a, b) { t } else { 0.0 };
        let ext_b = if i + 2 < edge.len() && away(a, b, edge[i + 2]) { t } else { 0.0 };
        let n = u.perp() * outward * t;
        let (a, b) = (a - u * ext_a, b + u * ext_b);
        out.push(vec![a, b, b + n, a + n]);
    }
    out
}

fn prism(kind: SolidKind, poly: &[DVec2], z0: f64, z1: f64) -> Result<Solid> {
    Solid::prism(kind, poly, z0, z1).ok_or_else(|| Error::InvalidSpec {
        field: "stair".to_string(),
        value: format!("{kind:?} {poly:?} z {z0}..{z1}"),
        reason: "lays out a degenerate solid (a bug of the stair layout)".to_string(),
    })
}

/// Lays out the stair case of `spec` (validated).
pub(crate) fn build(spec: &StairSpec) -> Result<StairCase> {
    let plan = stair_plan::plan(spec);
    let mirror = spec.shape != StairShape::Straight && spec.turn == Turn::Right;
    let (sin, cos) = spec.rotation_deg.to_radians().sin_cos();
    let f = Frame { mirror, cos, sin, origin: DVec3::from_array(spec.origin) };
    let h = spec.total_rise();
    let z0 = f.origin.z;
    let wall_top = h + WALL_ABOVE_TOP_M;

    // ---- solids (built in the world frame from the canonical plan) ---------------------
    let mut solids = Vec::new();
    // The canonical inner edge is on the left unless mirrored.
    let (inner_side, outer_side) =
        if mirror { (Side::Right, Side::Left) } else { (Side::Left, Side::Right) };
    let mut walls = Vec::new();
    for (edge, side, outward) in [(&plan.inner, inner_side, 1.0), (&plan.outer, outer_side, -1.0)] {
        if spec.walls.has(side) {
            walls.extend(wall_footprints(edge, outward));
        }
    }
    let everything = plan.steps.iter().flat_map(|s| s.polygon.iter()).chain(walls.iter().flatten());
    let (lo, hi) = bbox(everything.copied());
    let m = DVec2::splat(GROUND_MARGIN_M);
    let ground =
        [lo - m, DVec2::new(hi.x + m.x, lo.y - m.y), hi + m, DVec2::new(lo.x - m.x, hi.y + m.y)];
    solids.push(prism(SolidKind::Floor, &f.polygon(&ground), z0 - GROUND_SLAB_M, z0)?);
    let t = spec.tread_thickness_m;
    for s in &plan.steps {
        let poly = f.polygon(&s.polygon);
        let top = z0 + s.z;
        let bottom = if spec.open_risers { top - t } else { z0 };
        let kind = match s.kind {
            StepKind::Bottom => continue,
            StepKind::Tread { .. } | StepKind::Winder => SolidKind::Stair,
            StepKind::Landing => SolidKind::Landing,
            StepKind::Top => SolidKind::Floor,
        };
        solids.push(prism(kind, &poly, bottom, top)?);
    }
    for w in &walls {
        solids.push(prism(SolidKind::Wall, &f.polygon(w), z0 - GROUND_SLAB_M, z0 + wall_top)?);
    }

    // ---- stations and places -----------------------------------------------------------
    let mut stations = Vec::new();
    let mut station = |name: &str, p: DVec2, z: f64| {
        let q = f.point3(p, z + SCANNER_HEAD_M);
        stations.push(Station { name: name.to_string(), position: DVec3::from_array(q) });
    };
    station("bottom", DVec2::new(-BOTTOM_STATION_M.min(spec.floor_depth_m), 0.0), 0.0);
    let (riser, going) = (spec.riser_height(), spec.going_m);
    let steep = riser.atan2(going).to_degrees() > STEEP_PITCH_DEG;
    for (k, fl) in plan.flights.iter().enumerate() {
        let treads = fl.risers - 1;
        let below = &plan.steps[fl.first_riser];
        if steep && matches!(below.kind, StepKind::Bottom | StepKind::Landing) {
            let at = foot_station(below, fl.start, fl.dir, foot_station_m(riser, going));
            station(&format!("foot_{}", k + 1), at, below.z);
        }
        let picks: Vec<usize> = if steep {
            let (nearest, stride) = steep_view(riser, going);
            (0..treads.saturating_sub(nearest)).step_by(stride).collect()
        } else if treads >= TWO_STATION_TREADS {
            two_stations(treads, riser, going)
        } else if treads >= ONE_STATION_TREADS {
            vec![treads / 2]
        } else {
            Vec::new()
        };
        for (j, i) in picks.into_iter().enumerate() {
            let s = &plan.steps[fl.first_riser + 1 + i];
            station(&format!("flight_{}_{}", k + 1, j + 1), centroid(&s.polygon), s.z);
        }
    }
    let winders: Vec<_> = plan.steps.iter().filter(|s| s.kind == StepKind::Winder).collect();
    if let Some(s) = winders.get(winders.len() / 2) {
        station("winders", centroid(&s.polygon), s.z);
    }
    let landing = plan.steps.iter().find(|s| s.kind == StepKind::Landing);
    if let Some(s) = landing {
        station("landing", centroid(&s.polygon), s.z);
    }
    let top_station = TOP_STATION_M.min(spec.floor_depth_m - 0.5);
    station("top", plan.end + plan.end_dir * top_station, h);

    let mut places = BTreeMap::new();
    places.insert("bottom".to_string(), f.point3(DVec2::new(-PLACE_FROM_RISER_M, 0.0), 0.0));
    places.insert("top".to_string(), f.point3(plan.end + plan.end_dir * PLACE_FROM_RISER_M, h));
    if let Some(s) = landing {
        places.insert("landing".to_string(), f.point3(centroid(&s.polygon), s.z));
    }

    // ---- truth -------------------------------------------------------------------------
    let truth = truth(spec, &plan, &f, &solids, &stations, places, (inner_side, outer_side))?;
    Ok(StairCase { solids, truth, stations })
}

fn truth(
    spec: &StairSpec,
    plan: &Plan,
    f: &Frame,
    solids: &[Solid],
    stations: &[Station],
    places: BTreeMap<String, [f64; 3]>,
    (inner_side, outer_side): (Side, Side),
) -> Result<BuildingTruth> {
    let (r, h, z0) = (spec.riser_height(), spec.total_rise(), f.origin.z);
    let mut treads = Vec::new();
    let mut tread_of_step = vec![None; plan.steps.len()];
    let mut landings = Vec::new();
    let mut walking_line: Vec<DVec2> = Vec::new();
    for (i, s) in plan.steps.iter().enumerate() {
        for p in s.walk.iter().map(|&p| f.point(p)) {
            if walking_line.last().is_none_or(|q| q.distance(p) > 1e-12) {
                walking_line.push(p);
            }
        }
        let poly = f.polygon(&s.polygon);
        let (lo, hi) = bbox(poly.iter().copied());
        match s.kind {
            StepKind::Tread { .. } | StepKind::Winder => {
                tread_of_step[i] = Some(treads.len());
                treads.push(TreadTruth {
                    z: z0 + s.z,
                    min: lo.to_array(),
                    max: hi.to_array(),
                    polygon: arr(&poly),
                    going: Some(s.going),
                    winder: s.kind == StepKind::Winder,
                });
            }
            StepKind::Landing => landings.push(LandingTruth {
                name: "landing".to_string(),
                z: z0 + s.z,
                min: lo.to_array(),
                max: hi.to_array(),
                polygon: arr(&poly),
            }),
            StepKind::Bottom | StepKind::Top => {}
        }
    }
    let flights = plan
        .flights
        .iter()
        .map(|fl| {
            let steps = fl.first_riser + 1..fl.first_riser + fl.risers;
            let tr: Vec<usize> = steps.clone().filter_map(|i| tread_of_step[i]).collect();
            let run = (fl.risers - 1) as f64 * spec.going_m;
            FlightTruth {
                first_riser: fl.first_riser,
                riser_heights: vec![r; fl.risers],
                goings: tr.iter().filter_map(|&k| treads[k].going).collect(),
                treads: tr,
                direction: f.dir(fl.dir).to_array(),
                width: spec.width_m,
                start: f.point3(fl.start, plan.steps[fl.first_riser].z),
                end: f.point3(fl.start + fl.dir * run, plan.steps[fl.first_riser + fl.risers].z),
            }
        })
        .collect();
    let sides = [(inner_side, &plan.inner), (outer_side, &plan.outer)];
    let mut sides: Vec<StairSideTruth> = sides
        .into_iter()
        .map(|(side, edge)| StairSideTruth {
            side,
            wall: spec.walls.has(side),
            edge: edge.iter().map(|&p| f.point(p).to_array()).collect(),
        })
        .collect();
    sides.sort_by_key(|s| s.side != Side::Left);
    let on_stair =
        plan.steps.iter().filter(|s| !matches!(s.kind, StepKind::Bottom | StepKind::Top));
    let (lo, hi) = bbox(on_stair.flat_map(|s| f.polygon(&s.polygon)));
    let stair = StairTruth {
        bottom_z: z0,
        top_z: z0 + h,
        riser_heights: vec![r; spec.riser_count() as usize],
        going: spec.going_m,
        width: spec.width_m,
        pitch_deg: (r / spec.going_m).atan().to_degrees(),
        direction: f.dir(DVec2::X).to_array(),
        treads,
        min: lo.to_array(),
        max: hi.to_array(),
        shape: Some(spec.shape),
        turn: (spec.shape != StairShape::Straight).then_some(spec.turn),
        flights,
        landings,
        walking_line: arr(&walking_line),
        walking_line_offset: Some(plan.walking_offset),
        sides,
    };
    let ceiling_z = z0 + h + WALL_ABOVE_TOP_M;
    let floors = vec![
        FloorTruth { name: "bottom".to_string(), z: z0, ceiling_z },
        FloorTruth { name: "top".to_string(), z: z0 + h, ceiling_z },
    ];
    let (mut bmin, mut bmax) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for s in solids {
        bmin = bmin.min(s.min);
        bmax = bmax.max(s.max);
    }
    if !(bmin.is_finite() && bmax.is_finite()) {
        return Err(Error::InvalidSpec {
            field: "stair".to_string(),
            value: String::new(),
            reason: "lays out no solid".to_string(),
        });
    }
    let stations = stations.iter().map(StationTruth::from).collect();
    Ok(BuildingTruth {
        spec: BuildingSpec::StairCase(spec.clone()),
        bounds_min: bmin.to_array(),
        bounds_max: bmax.to_array(),
        floors,
        stair,
        ramps: Vec::new(),
        platform: [[0.0; 3]; 2],
        doors: Vec::new(),
        rooms: Vec::new(),
        furniture: Vec::new(),
        stations,
        places,
        solids: solids.to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_close_the_outer_corner_and_overlap_at_the_inner_one() {
        let l = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.0, 2.0)];
        // Wall on the right of the edge: the corner turns left, away from it.
        let right = wall_footprints(&l, -1.0);
        assert_eq!(right[0][1], DVec2::new(2.0 + WALL_THICKNESS_M, 0.0));
        assert_eq!(right[1][0], DVec2::new(2.0, -WALL_THICKNESS_M));
        // On the left the walls overlap in the corner and are not lengthened.
        let left = wall_footprints(&l, 1.0);
        assert_eq!(left[0][1], DVec2::new(2.0, 0.0));
        assert_eq!(left[1][0], DVec2::new(2.0, 0.0));
    }

    #[test]
    fn every_shape_lays_out() {
        for shape in [StairShape::Straight, StairShape::L, StairShape::U, StairShape::Winder] {
            for turn in [Turn::Left, Turn::Right] {
                let spec = StairSpec { shape, turn, ..StairSpec::default() };
                let c = build(&spec).expect("stair case");
                assert!(c.solids.len() > 10, "{shape:?}");
                assert!(c.stations.len() >= 3, "{shape:?}");
            }
        }
    }
}

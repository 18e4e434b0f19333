//! Lays out the two-storey office from an [`OfficeSpec`]: solids, ground truth and
//! scanner stations. The plan is drawn in the [module docs](super).

use std::collections::BTreeMap;

use glam::DVec3;

use super::geometry::{Plane, Solid, SolidKind};
use super::scanner::{Station, SCANNER_HEAD_M};
use super::slab::{merge_edges, slab_with_holes, Edge, Exit, Rect};
use super::spec::OfficeSpec;
use super::truth::{
    BuildingSpec, BuildingTruth, DoorTruth, FloorTruth, FurnitureTruth, LandingTruth, RampRunTruth,
    RampTruth, RoomTruth, StairTruth, StationTruth, TreadTruth,
};
use crate::{Error, Result};

/// Outer length of the building along x (m).
pub const BUILDING_LENGTH_M: f64 = 30.0;
/// Outer width of the building along y (m).
pub const BUILDING_WIDTH_M: f64 = 20.0;
/// Clear corridor between y = 8 and y = 10 on both storeys.
const CORR_Y0: f64 = 8.0;
const CORR_Y1: f64 = 10.0;
/// The entrance (west wall) and the corridors' centre line.
const ENTRANCE_Y: f64 = 9.0;
/// West faces of the walls between the south rooms.
const S_DIV: [f64; 2] = [10.0, 20.0];
/// West face of the wall between room_n1 and the atrium.
const N1_EAST: f64 = 8.0;
/// Free strip in the atrium west of the stair and the ramp (upper floor there too).
const WEST_STRIP: f64 = 2.05;
/// Upper walkway between the corridor wall and the stair opening.
const WALKWAY: f64 = 1.75;
/// Thickness of stair and ramp parapets.
const PARAPET_T: f64 = 0.1;
/// Parapet heights above the stair's pitch line and above a ramp surface.
const STAIR_PARAPET_H: f64 = 0.9;
const RAMP_PARAPET_H: f64 = 1.0;
/// Balustrade members around the upper-floor opening.
const RAIL_T: f64 = 0.05;
const RAIL_TOP: f64 = 1.05;
const POST_SPACING: f64 = 1.5;
/// Platform in room_s3 and the steep ramp's lane.
const PLATFORM_X0: f64 = 26.0;
const PLATFORM_Y1: f64 = 5.0;
const STEEP_Y0: f64 = 1.5;
/// Smallest clear width of room_n2 east of the atrium.
const MIN_ROOM: f64 = 3.0;

fn invalid(field: &str, value: impl ToString, reason: String) -> Error {
    Error::InvalidSpec { field: field.to_string(), value: value.to_string(), reason }
}

fn v3(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// A doorway in a wall: centre along the wall, clear width, threshold, name.
struct Opening<'a> {
    name: &'a str,
    centre: f64,
    width: f64,
    threshold: f64,
}

#[derive(Clone, Copy, PartialEq)]
enum Axis {
    /// The wall runs along x (its thickness is in y).
    X,
    /// The wall runs along y.
    Y,
}

#[derive(Default)]
struct Builder {
    solids: Vec<Solid>,
    doors: Vec<DoorTruth>,
    rooms: Vec<RoomTruth>,
    furniture: Vec<FurnitureTruth>,
    places: BTreeMap<String, [f64; 3]>,
    stations: Vec<Station>,
}

impl Builder {
    fn push(&mut self, kind: SolidKind, a: DVec3, b: DVec3) {
        if (b - a).abs().min_element() > 1e-9 {
            self.solids.push(Solid::cuboid(kind, a, b));
        }
    }

    fn wedge(&mut self, kind: SolidKind, a: DVec3, b: DVec3, top: Plane) {
        if (b - a).abs().min_element() > 1e-9 {
            self.solids.push(Solid::wedge(kind, a, b, top));
        }
    }

    fn place(&mut self, name: &str, p: [f64; 3]) {
        self.places.insert(name.to_string(), p);
    }

    fn station(&mut self, name: &str, floor: [f64; 3]) {
        let position = v3(floor[0], floor[1], floor[2] + SCANNER_HEAD_M);
        self.stations.push(Station { name: name.to_string(), position });
    }

    fn room(&mut self, name: &str, storey: &str, z: f64, r: Rect) {
        self.rooms.push(RoomTruth {
            name: name.to_string(),
            storey: storey.to_string(),
            z,
            min: [r[0], r[1]],
            max: [r[2], r[3]],
        });
    }

    fn furnish(&mut self, kind: &str, room: &str, a: DVec3, b: DVec3) {
        self.push(SolidKind::Furniture, a, b);
        self.furniture.push(FurnitureTruth {
            kind: kind.to_string(),
            room: room.to_string(),
            min: a.min(b).to_array(),
            max: a.max(b).to_array(),
        });
    }

    /// A straight wall with doorways. `across` is the thickness range, `along` the length
    /// range, `z` the height range; openings are `door_h` high.
    #[allow(clippy::too_many_arguments)]
    fn wall(
        &mut self,
        axis: Axis,
        across: (f64, f64),
        along: (f64, f64),
        z: (f64, f64),
        door_h: f64,
        storey: &str,
        openings: &mut [Opening<'_>],
    ) -> Result<()> {
        openings.sort_by(|a, b| a.centre.total_cmp(&b.centre));
        let pt = |u: f64, w: f64, zz: f64| match axis {
            Axis::X => v3(u, w, zz),
            Axis::Y => v3(w, u, zz),
        };
        let mut cursor = along.0;
        for o in openings.iter() {
            let (a, b) = (o.centre - o.width / 2.0, o.centre + o.width / 2.0);
            if a < cursor + 0.05 - 1e-9 || b > along.1 - 0.05 + 1e-9 {
                return Err(invalid(
                    &format!("door_widths_m.{}", o.name),
                    o.width,
                    format!(
                        "the doorway ({a:.3}–{b:.3} m) does not fit its wall ({:.3}–{:.3} m) \
                         next to the other doorways",
                        cursor, along.1
                    ),
                ));
            }
            self.push(SolidKind::Wall, pt(cursor, across.0, z.0), pt(a, across.1, z.1));
            if z.0 + door_h < z.1 {
                self.push(SolidKind::Wall, pt(a, across.0, z.0 + door_h), pt(b, across.1, z.1));
            }
            if o.threshold > 0.0 {
                self.push(
                    SolidKind::Threshold,
                    pt(a, across.0, z.0),
                    pt(b, across.1, z.0 + o.threshold),
                );
            }
            let mid = (across.0 + across.1) / 2.0;
            let centre = pt(o.centre, mid, z.0);
            self.doors.push(DoorTruth {
                name: o.name.to_string(),
                storey: storey.to_string(),
                centre: centre.to_array(),
                clear_width: o.width,
                height: door_h,
                threshold_height: o.threshold,
                normal: if axis == Axis::X { [0.0, 1.0] } else { [1.0, 0.0] },
            });
            cursor = b;
        }
        self.push(SolidKind::Wall, pt(cursor, across.0, z.0), pt(along.1, across.1, z.1));
        Ok(())
    }

    /// Desks along the far wall and a cabinet on the west wall of `r`.
    fn office_furniture(&mut self, room: &str, r: Rect, z: f64, far_is_north: bool) {
        let (dw, dd, dh) = (1.4, 0.7, 0.75);
        let mut x = r[0] + 0.6;
        while x + dw <= r[2] - 0.6 + 1e-9 {
            let (y0, y1) = if far_is_north {
                (r[3] - 0.1 - dd, r[3] - 0.1)
            } else {
                (r[1] + 0.1, r[1] + 0.1 + dd)
            };
            self.furnish("desk", room, v3(x, y0, z), v3(x + dw, y1, z + dh));
            x += 2.0;
        }
        self.cabinet(room, r, z);
    }

    fn cabinet(&mut self, room: &str, r: Rect, z: f64) {
        let ym = (r[1] + r[3]) / 2.0;
        self.furnish("cabinet", room, v3(r[0], ym - 0.45, z), v3(r[0] + 0.45, ym + 0.45, z + 1.9));
    }

    /// A meeting table between the room's middle and its far wall, and a cabinet.
    fn meeting_furniture(&mut self, room: &str, r: Rect, z: f64, far_is_north: bool) {
        let (cx, cy) = ((r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0);
        let len = (r[2] - r[0] - 1.2).min(2.4);
        if len >= 1.0 {
            let (y0, y1) = if far_is_north { (cy + 0.7, cy + 1.7) } else { (cy - 1.7, cy - 0.7) };
            self.furnish(
                "table",
                room,
                v3(cx - len / 2.0, y0, z),
                v3(cx + len / 2.0, y1, z + 0.74),
            );
        }
        self.cabinet(room, r, z);
    }

    /// A balustrade (toe board, mid and top rails, posts) along one edge of the upper
    /// floor's opening, on the slab side.
    fn balustrade(&mut self, edge: &Edge, floor_z: f64) {
        let (c0, c1) = if edge.slab_positive {
            (edge.at, edge.at + RAIL_T)
        } else {
            (edge.at - RAIL_T, edge.at)
        };
        let pt = |u: f64, w: f64, z: f64| if edge.along_x { v3(u, w, z) } else { v3(w, u, z) };
        let (a, b) = (edge.from, edge.to);
        for (z0, z1) in [(0.0, 0.1), (0.5, 0.53), (RAIL_TOP - 0.05, RAIL_TOP)] {
            self.push(SolidKind::Guard, pt(a, c0, floor_z + z0), pt(b, c1, floor_z + z1));
        }
        let n = ((b - a) / POST_SPACING).ceil().max(1.0) as usize;
        for i in 0..=n {
            let u = a + (b - a - RAIL_T) * i as f64 / n as f64;
            self.push(
                SolidKind::Guard,
                pt(u, c0, floor_z + 0.1),
                pt(u + RAIL_T, c1, floor_z + RAIL_TOP - 0.05),
            );
        }
    }
}

/// Derived positions of the stair and ramp (all in metres).
struct Core {
    n: u32,
    riser: f64,
    going: f64,
    width: f64,
    xs0: f64,
    xs1: f64,
    ys0: f64,
    ys1: f64,
}

struct RampPlan {
    runs: u32,
    rise_per_run: f64,
    run_len: f64,
    width: f64,
    x_lw0: f64,
    x_run0: f64,
    x_run1: f64,
    x_le1: f64,
    block_end: f64,
    /// `(y0, y1)` of each lane's clear width, lane 1 (south) first.
    lanes: Vec<(f64, f64)>,
    y_b0: f64,
}

impl RampPlan {
    /// Surface plane of lane `k` (1-based): odd lanes rise towards +x, even towards −x.
    fn plane(&self, k: u32) -> Plane {
        let slope = self.rise_per_run / self.run_len;
        if k % 2 == 1 {
            Plane::through(self.x_run0, 0.0, f64::from(k - 1) * self.rise_per_run, slope, 0.0)
        } else {
            Plane::through(self.x_run0, 0.0, f64::from(k) * self.rise_per_run, -slope, 0.0)
        }
    }

    fn lane(&self, k: u32) -> (f64, f64) {
        self.lanes[(k - 1) as usize]
    }
}

/// Everything [`super::SyntheticBuilding`] needs.
pub(crate) struct Office {
    pub solids: Vec<Solid>,
    pub truth: BuildingTruth,
    pub stations: Vec<Station>,
}

/// Lays out the office. The spec must already be validated ([`OfficeSpec::validate`]).
pub(crate) fn build(spec: &OfficeSpec) -> Result<Office> {
    let plan = Plan::new(spec)?;
    // The parts push their solids and stations in this order, which the scan follows.
    let mut b = Builder::default();
    shell(&mut b, spec)?;
    for (si, storey) in storeys(spec).iter().enumerate() {
        storey_rooms(&mut b, spec, &plan, si == 0, *storey)?;
    }
    let h = spec.storey_height_m;
    b.place("entrance", [spec.exterior_wall_m + 0.6, ENTRANCE_Y, 0.0]);
    b.place("top", [plan.xi1 - 1.0, ENTRANCE_Y, h]);
    let (platform, steep_ramp) = platform_and_steep_ramp(&mut b, spec, &plan);
    let stair = stair(&mut b, spec, &plan);
    atrium_places(&mut b, spec, &plan);
    let long_ramp = plan.ramp.as_ref().map(|r| long_ramp(&mut b, spec, &plan, r));
    upper_floor(&mut b, spec, &plan);
    // The long ramp is ramp 0 (the reports name ramps by index).
    let ramps = long_ramp.into_iter().chain(steep_ramp).collect();
    Ok(truth(b, spec, stair, ramps, platform))
}

/// The two storeys: name, floor height and ceiling height (m).
fn storeys(spec: &OfficeSpec) -> [(&'static str, f64, f64); 2] {
    let (h, slab) = (spec.storey_height_m, spec.slab_thickness_m);
    [("ground", 0.0, h - slab), ("upper", h, 2.0 * h - slab)]
}

/// The positions derived from the spec that more than one part of the building needs.
struct Plan {
    xi1: f64,
    yi0: f64,
    yi1: f64,
    north_y0: f64,
    atrium_x0: f64,
    /// West end of the stair and the ramp block.
    xb0: f64,
    /// East face of the atrium.
    x_ae: f64,
    s3_x0: f64,
    steep_run: f64,
    core: Core,
    ramp: Option<RampPlan>,
    /// North face of the stair's north parapet.
    stair_north: f64,
    /// How far north the stair may reach: the ramp's lanes, or 1 m short of the north wall.
    limit: f64,
}

impl Plan {
    /// Places the stair and the ramps and checks that they fit the plan.
    fn new(spec: &OfficeSpec) -> Result<Self> {
        let te = spec.exterior_wall_m;
        let ti = spec.interior_wall_m;
        let h = spec.storey_height_m;
        let (xi1, yi0, yi1) = (BUILDING_LENGTH_M - te, te, BUILDING_WIDTH_M - te);
        let north_y0 = CORR_Y1 + ti;
        let atrium_x0 = N1_EAST + ti;
        let xb0 = atrium_x0 + WEST_STRIP;

        let n = spec.stair_riser_count();
        let core = Core {
            n,
            riser: h / f64::from(n),
            going: spec.stair_going_m,
            width: spec.stair_width_m,
            xs0: xb0,
            xs1: xb0 + f64::from(n - 1) * spec.stair_going_m,
            ys0: north_y0 + WALKWAY + PARAPET_T,
            ys1: north_y0 + WALKWAY + PARAPET_T + spec.stair_width_m,
        };
        let ramp = spec.long_ramp.then(|| RampPlan::new(spec, xb0, yi1));

        let stair_north = core.ys1 + PARAPET_T;
        let limit = ramp.as_ref().map_or(yi1 - 1.0, |r| r.y_b0);
        if stair_north > limit + 1e-9 {
            let what =
                if ramp.is_some() { "the long ramp's lanes" } else { "the north wall (less 1 m)" };
            return Err(invalid(
                if ramp.is_some() { "ramp_width_m" } else { "stair_width_m" },
                if ramp.is_some() { spec.ramp_width_m } else { spec.stair_width_m },
                format!(
                    "the stair reaches y = {stair_north:.3} m but {what} start at y = {limit:.3} \
                     m: the stair and the ramp do not fit side by side in the north wing"
                ),
            ));
        }
        let block_end = ramp.as_ref().map_or(xb0, |r| r.block_end);
        let x_ae = block_end.max(core.xs1 + 2.0).max(xb0 + 6.0);
        if xi1 - (x_ae + ti) < MIN_ROOM {
            let (field, value) = if ramp.as_ref().is_some_and(|r| r.block_end >= core.xs1 + 2.0) {
                ("ramp_slope", spec.ramp_slope)
            } else {
                ("stair_going_m", spec.stair_going_m)
            };
            return Err(invalid(
                field,
                value,
                format!(
                    "the atrium would have to reach x = {x_ae:.3} m (stair head {:.3} m, ramp \
                     end {block_end:.3} m), leaving less than {MIN_ROOM} m for room_n2 before \
                     the east wall at {xi1:.3} m",
                    core.xs1
                ),
            ));
        }
        let steep_run = spec.steep_ramp_rise_m / spec.steep_ramp_slope;
        let s3_x0 = S_DIV[1] + ti;
        if spec.steep_ramp && PLATFORM_X0 - steep_run < s3_x0 + 1.0 {
            return Err(invalid(
                "steep_ramp_slope",
                spec.steep_ramp_slope,
                format!(
                    "the steep ramp is {steep_run:.3} m long but room_s3 has only {:.3} m west \
                     of the platform (keeping 1 m free)",
                    PLATFORM_X0 - s3_x0 - 1.0
                ),
            ));
        }
        Ok(Self {
            xi1,
            yi0,
            yi1,
            north_y0,
            atrium_x0,
            xb0,
            x_ae,
            s3_x0,
            steep_run,
            core,
            ramp,
            stair_north,
            limit,
        })
    }
}

impl RampPlan {
    /// The long ramp's runs, lanes and landings, from `xb0` east, its last lane along the
    /// north wall's inner face `yi1`.
    fn new(spec: &OfficeSpec, xb0: f64, yi1: f64) -> Self {
        let runs = spec.ramp_run_count();
        let rise_per_run = spec.storey_height_m / f64::from(runs);
        let run_len = rise_per_run / spec.ramp_slope;
        let w = spec.ramp_width_m;
        let x_lw0 = xb0 + PARAPET_T;
        let x_run0 = x_lw0 + spec.ramp_landing_m;
        let x_run1 = x_run0 + run_len;
        let x_le1 = x_run1 + spec.ramp_landing_m;
        let lanes: Vec<(f64, f64)> = (1..=runs)
            .map(|k| {
                let y1 = yi1 - f64::from(runs - k) * (w + PARAPET_T);
                (y1 - w, y1)
            })
            .collect();
        let y_b0 = lanes[0].0 - PARAPET_T;
        Self {
            runs,
            rise_per_run,
            run_len,
            width: w,
            x_lw0,
            x_run0,
            x_run1,
            x_le1,
            block_end: x_le1 + PARAPET_T,
            lanes,
            y_b0,
        }
    }
}

/// The ground slab, the roof and the exterior walls, with the entrance.
fn shell(b: &mut Builder, spec: &OfficeSpec) -> Result<()> {
    let (lx, ly) = (BUILDING_LENGTH_M, BUILDING_WIDTH_M);
    let te = spec.exterior_wall_m;
    let h = spec.storey_height_m;
    let slab = spec.slab_thickness_m;
    b.push(SolidKind::Floor, v3(0.0, 0.0, -slab), v3(lx, ly, 0.0));
    b.push(SolidKind::Roof, v3(0.0, 0.0, 2.0 * h - slab), v3(lx, ly, 2.0 * h));
    b.push(SolidKind::Wall, v3(0.0, 0.0, 0.0), v3(lx, te, 2.0 * h - slab));
    b.push(SolidKind::Wall, v3(0.0, ly - te, 0.0), v3(lx, ly, 2.0 * h - slab));
    b.push(SolidKind::Wall, v3(lx - te, te, 0.0), v3(lx, ly - te, 2.0 * h - slab));
    let entrance_w = spec.door_width("entrance").unwrap_or(1.0);
    b.wall(
        Axis::Y,
        (0.0, te),
        (te, ly - te),
        (0.0, h - slab),
        spec.door_height_m,
        "ground",
        &mut [Opening {
            name: "entrance",
            centre: ENTRANCE_Y,
            width: entrance_w,
            threshold: spec.threshold("entrance"),
        }],
    )?;
    b.push(SolidKind::Wall, v3(0.0, te, h), v3(te, ly - te, 2.0 * h - slab));
    Ok(())
}

/// One storey's interior walls and doors, rooms, their places and stations, and furniture.
fn storey_rooms(
    b: &mut Builder,
    spec: &OfficeSpec,
    plan: &Plan,
    ground: bool,
    (storey, z0, zc): (&str, f64, f64),
) -> Result<()> {
    let lx = BUILDING_LENGTH_M;
    let te = spec.exterior_wall_m;
    let ti = spec.interior_wall_m;
    let door_h = spec.door_height_m;
    let (xi0, xi1, yi0, yi1) = (te, plan.xi1, plan.yi0, plan.yi1);
    let (north_y0, atrium_x0, x_ae) = (plan.north_y0, plan.atrium_x0, plan.x_ae);
    let rooms_s = [
        [xi0, yi0, S_DIV[0], CORR_Y0 - ti],
        [S_DIV[0] + ti, yi0, S_DIV[1], CORR_Y0 - ti],
        [plan.s3_x0, yi0, xi1, CORR_Y0 - ti],
    ];
    let room_n1 = [xi0, north_y0, N1_EAST, yi1];
    let room_n2 = [x_ae + ti, north_y0, xi1, yi1];
    let atrium = [atrium_x0, north_y0, x_ae, yi1];
    let (s_names, n_names) = if ground {
        (["room_s1", "room_s2", "room_s3"], ["room_n1", "room_n2"])
    } else {
        (["room_us1", "room_us2", "room_us3"], ["room_un1", "room_un2"])
    };
    let mid = |r: &Rect| (r[0] + r[2]) / 2.0;
    let door = |name: &'static str, centre: f64| Opening {
        name,
        centre,
        width: spec.door_width(name).unwrap_or(0.9),
        threshold: spec.threshold(name),
    };
    let mut south: Vec<Opening> =
        s_names.iter().zip(&rooms_s).map(|(nm, r)| door(nm, mid(r))).collect();
    b.wall(Axis::X, (CORR_Y0 - ti, CORR_Y0), (xi0, xi1), (z0, zc), door_h, storey, &mut south)?;
    let mut north = vec![door(n_names[0], mid(&room_n1)), door(n_names[1], mid(&room_n2))];
    if ground {
        let w = spec.door_width("atrium_g").unwrap_or(4.0);
        north.push(Opening {
            name: "atrium_g",
            centre: atrium_x0 + 0.15 + w / 2.0,
            width: w,
            threshold: spec.threshold("atrium_g"),
        });
    } else {
        let (a, c) = (atrium_x0 + 0.15, x_ae - 0.15);
        north.push(Opening {
            name: "atrium_u",
            centre: (a + c) / 2.0,
            width: c - a,
            threshold: 0.0,
        });
    }
    b.wall(Axis::X, (CORR_Y1, CORR_Y1 + ti), (xi0, xi1), (z0, zc), door_h, storey, &mut north)?;
    for x in S_DIV {
        b.push(SolidKind::Wall, v3(x, yi0, z0), v3(x + ti, CORR_Y0 - ti, zc));
    }
    b.push(SolidKind::Wall, v3(N1_EAST, north_y0, z0), v3(atrium_x0, yi1, zc));
    b.push(SolidKind::Wall, v3(x_ae, north_y0, z0), v3(x_ae + ti, yi1, zc));

    let corridor = if ground { "corridor_g" } else { "corridor_u" };
    b.room(corridor, storey, z0, [xi0, CORR_Y0, xi1, CORR_Y1]);
    for (nm, r) in s_names.iter().zip(&rooms_s) {
        b.room(nm, storey, z0, *r);
        b.place(nm, [mid(r), (r[1] + r[3]) / 2.0, z0]);
        b.station(nm, [mid(r), (r[1] + r[3]) / 2.0, z0]);
    }
    for (nm, r) in n_names.iter().zip([&room_n1, &room_n2]) {
        b.room(nm, storey, z0, *r);
        b.place(nm, [mid(r), (r[1] + r[3]) / 2.0, z0]);
        b.station(nm, [mid(r), (r[1] + r[3]) / 2.0, z0]);
    }
    b.room(if ground { "atrium" } else { "gallery" }, storey, z0, atrium);
    b.place(corridor, [lx / 2.0, ENTRANCE_Y, z0]);
    for (tag, x) in [("west", 5.0), ("mid", lx / 2.0), ("east", lx - 5.0)] {
        b.station(&format!("{corridor}_{tag}"), [x, ENTRANCE_Y, z0]);
    }
    if spec.furniture {
        if ground {
            b.office_furniture(s_names[0], rooms_s[0], z0, false);
            b.office_furniture(s_names[1], rooms_s[1], z0, false);
            b.cabinet(s_names[2], rooms_s[2], z0);
            b.meeting_furniture(n_names[0], room_n1, z0, true);
            b.office_furniture(n_names[1], room_n2, z0, true);
        } else {
            b.office_furniture(s_names[0], rooms_s[0], z0, false);
            b.meeting_furniture(s_names[1], rooms_s[1], z0, false);
            b.office_furniture(s_names[2], rooms_s[2], z0, false);
            b.office_furniture(n_names[0], room_n1, z0, true);
            b.meeting_furniture(n_names[1], room_n2, z0, true);
        }
    }
    Ok(())
}

/// The platform in room_s3, always there, and the steep ramp up to it when the spec has
/// one: the platform's box and the ramp's truth.
fn platform_and_steep_ramp(
    b: &mut Builder,
    spec: &OfficeSpec,
    plan: &Plan,
) -> ([[f64; 3]; 2], Option<RampTruth>) {
    let (xi1, yi0) = (plan.xi1, plan.yi0);
    let rise_p = spec.steep_ramp_rise_m;
    b.push(SolidKind::Platform, v3(PLATFORM_X0, yi0, 0.0), v3(xi1, PLATFORM_Y1, rise_p));
    let platform = [[PLATFORM_X0, yi0, 0.0], [xi1, PLATFORM_Y1, rise_p]];
    let platform_mid = [(PLATFORM_X0 + xi1) / 2.0, (yi0 + PLATFORM_Y1) / 2.0, rise_p];
    b.place("platform", platform_mid);
    b.station("platform", platform_mid);
    if !spec.steep_ramp {
        return (platform, None);
    }
    let steep_run = plan.steep_run;
    let w = spec.steep_ramp_width_m;
    let x0 = PLATFORM_X0 - steep_run;
    let ym = STEEP_Y0 + w / 2.0;
    let top = Plane::through(x0, 0.0, 0.0, spec.steep_ramp_slope, 0.0);
    b.wedge(SolidKind::Ramp, v3(x0, STEEP_Y0, 0.0), v3(PLATFORM_X0, STEEP_Y0 + w, rise_p), top);
    b.place("steep_ramp_bottom", [x0 - 0.4, ym, 0.0]);
    b.place("steep_ramp_top", [PLATFORM_X0 + 0.4, ym, rise_p]);
    let run = RampRunTruth {
        start: [x0, ym, 0.0],
        end: [PLATFORM_X0, ym, rise_p],
        width: w,
        min: [x0, STEEP_Y0],
        max: [PLATFORM_X0, STEEP_Y0 + w],
    };
    let ramp = RampTruth {
        name: "steep_ramp".to_string(),
        slope_deg: spec.steep_ramp_slope.atan().to_degrees(),
        slope_ratio: spec.steep_ramp_slope,
        rise: rise_p,
        run_length: steep_run,
        width: w,
        start: run.start,
        end: run.end,
        min: run.min,
        max: run.max,
        runs: vec![run],
        landings: Vec::new(),
    };
    (platform, Some(ramp))
}

/// The stair's treads, top riser and parapets, and the two stations on it.
fn stair(b: &mut Builder, spec: &OfficeSpec, plan: &Plan) -> StairTruth {
    let h = spec.storey_height_m;
    let core = &plan.core;
    let ym_s = (core.ys0 + core.ys1) / 2.0;
    let mut treads = Vec::new();
    for i in 1..core.n {
        let x0 = core.xs0 + f64::from(i - 1) * core.going;
        let z = f64::from(i) * core.riser;
        b.push(SolidKind::Stair, v3(x0, core.ys0, 0.0), v3(x0 + core.going, core.ys1, z));
        treads.push(TreadTruth {
            z,
            min: [x0, core.ys0],
            max: [x0 + core.going, core.ys1],
            polygon: Vec::new(),
            going: None,
            winder: false,
        });
    }
    // Close the top riser below the upper slab's edge.
    b.push(
        SolidKind::Floor,
        v3(core.xs1, core.ys0, h - core.riser),
        v3(core.xs1 + 0.02, core.ys1, h),
    );
    let pitch =
        Plane::through(core.xs0, 0.0, core.riser + STAIR_PARAPET_H, core.riser / core.going, 0.0);
    for (y0, y1) in [(core.ys0 - PARAPET_T, core.ys0), (core.ys1, core.ys1 + PARAPET_T)] {
        b.wedge(
            SolidKind::Guard,
            v3(core.xs0, y0, 0.0),
            v3(core.xs1, y1, h + STAIR_PARAPET_H),
            pitch,
        );
    }
    // Two stations on the stair, at a quarter and three quarters of its treads: a scanner
    // sees the treads from three above it upwards (below its head), and from five below
    // it downwards (steeply enough to look past the nosings); nearer treads are in its
    // blind cone. The stair head and the atrium stations see the ends.
    for (name, i) in [("stair_lower", treads.len() / 4), ("stair_upper", 3 * treads.len() / 4)] {
        if let Some(t) = treads.get(i.saturating_sub(1)) {
            b.station(name, [(t.min[0] + t.max[0]) / 2.0, ym_s, t.z]);
        }
    }
    StairTruth {
        bottom_z: 0.0,
        top_z: h,
        riser_heights: vec![core.riser; core.n as usize],
        going: core.going,
        width: core.width,
        pitch_deg: (core.riser / core.going).atan().to_degrees(),
        direction: [1.0, 0.0],
        treads,
        min: [core.xs0, core.ys0],
        max: [core.xs1, core.ys1],
        shape: None,
        turn: None,
        flights: Vec::new(),
        landings: Vec::new(),
        walking_line: Vec::new(),
        walking_line_offset: None,
        sides: Vec::new(),
    }
}

/// Places and stations at the stair's ends, in the atrium and on the upper floor around
/// the opening.
fn atrium_places(b: &mut Builder, spec: &OfficeSpec, plan: &Plan) {
    let h = spec.storey_height_m;
    let (core, atrium_x0, x_ae) = (&plan.core, plan.atrium_x0, plan.x_ae);
    let ym_s = (core.ys0 + core.ys1) / 2.0;
    b.place("stair_bottom", [core.xs0 - 0.4, ym_s, 0.0]);
    b.place("stair_top", [core.xs1 + 0.5, ym_s, h]);
    b.place("atrium", [atrium_x0 + WEST_STRIP / 2.0, ym_s, 0.0]);
    b.station("atrium", [atrium_x0 + WEST_STRIP / 2.0, ym_s, 0.0]);
    b.station("atrium_east", [(core.xs1 + x_ae) / 2.0, ym_s, 0.0]);
    b.place("walkway", [(core.xs0 + core.xs1) / 2.0, plan.north_y0 + WALKWAY / 2.0, h]);
    // Close to the opening's edge, so that it looks down onto the treads.
    b.station("walkway", [(core.xs0 + core.xs1) / 2.0, plan.north_y0 + WALKWAY - 0.4, h]);
    b.station("stair_top", [core.xs1 + 0.9, ym_s, h]);
    let gallery = [(core.xs1 + x_ae) / 2.0 + 0.5, ym_s, h];
    b.place("gallery", gallery);
    b.station("gallery", gallery);
    let west_strip = [atrium_x0 + WEST_STRIP / 2.0, (core.ys1 + plan.yi1) / 2.0 + 0.5, h];
    b.place("west_strip", west_strip);
    b.station("west_strip", west_strip);
}

/// Landing `k` of the long ramp (between lanes `k` and `k + 1`, from `min` to `max` at height
/// `z`): its place and station at its middle, and its truth.
fn ramp_landing(b: &mut Builder, k: u32, min: [f64; 2], max: [f64; 2], z: f64) -> LandingTruth {
    let name = format!("ramp_landing_{k}");
    let c = [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0, z];
    b.place(&name, c);
    b.station(&name, c);
    LandingTruth { name, z, min, max, polygon: Vec::new() }
}

/// The long ramp's runs, landings and parapets, with its places and stations.
fn long_ramp(b: &mut Builder, spec: &OfficeSpec, plan: &Plan, r: &RampPlan) -> RampTruth {
    let h = spec.storey_height_m;
    let xb0 = plan.xb0;
    let nr = r.runs;
    let hr = r.rise_per_run;
    let mut runs = Vec::new();
    let mut landings = Vec::new();
    for k in 1..=nr {
        let (y0, y1) = r.lane(k);
        let kz = f64::from(k) * hr;
        let pl = r.plane(k);
        b.wedge(SolidKind::Ramp, v3(r.x_run0, y0, 0.0), v3(r.x_run1, y1, kz), pl);
        b.wedge(
            SolidKind::Guard,
            v3(r.x_run0, y0 - PARAPET_T, 0.0),
            v3(r.x_run1, y0, kz + RAMP_PARAPET_H),
            pl.raised(RAMP_PARAPET_H),
        );
        let ym = (y0 + y1) / 2.0;
        let (xa, xb) = if k % 2 == 1 { (r.x_run0, r.x_run1) } else { (r.x_run1, r.x_run0) };
        runs.push(RampRunTruth {
            start: [xa, ym, kz - hr],
            end: [xb, ym, kz],
            width: r.width,
            min: [r.x_run0, y0],
            max: [r.x_run1, y1],
        });
        if k % 2 == 1 {
            // East end: landing of lanes k, k+1 and the parapet south of lane k.
            b.push(
                SolidKind::Guard,
                v3(r.x_run1, y0 - PARAPET_T, 0.0),
                v3(r.x_le1, y0, kz + RAMP_PARAPET_H),
            );
            if k < nr {
                let y1n = r.lane(k + 1).1;
                b.push(SolidKind::Landing, v3(r.x_run1, y0, 0.0), v3(r.x_le1, y1n, kz));
                b.push(
                    SolidKind::Guard,
                    v3(r.x_le1, y0 - PARAPET_T, 0.0),
                    v3(r.block_end, y1n, kz + RAMP_PARAPET_H),
                );
                landings.push(ramp_landing(b, k, [r.x_run1, y0], [r.x_le1, y1n], kz));
            }
        } else {
            // West end: the parapet south of lane k, and the landing of lanes k, k+1
            // (or the top block for the last lane).
            b.push(
                SolidKind::Guard,
                v3(xb0, y0 - PARAPET_T, 0.0),
                v3(r.x_run0, y0, kz + RAMP_PARAPET_H),
            );
            if k < nr {
                let y1n = r.lane(k + 1).1;
                b.push(SolidKind::Landing, v3(r.x_lw0, y0, 0.0), v3(r.x_run0, y1n, kz));
                b.push(SolidKind::Guard, v3(xb0, y0, 0.0), v3(r.x_lw0, y1n, kz + RAMP_PARAPET_H));
                landings.push(ramp_landing(b, k, [r.x_lw0, y0], [r.x_run0, y1n], kz));
            } else {
                b.push(SolidKind::Landing, v3(xb0, y0, 0.0), v3(r.x_run0, y1, h));
            }
        }
    }
    let (l1, ln) = (r.lane(1), r.lane(nr));
    let bottom = [r.x_run0 - 0.5, (l1.0 + l1.1) / 2.0, 0.0];
    let top = [r.x_run0 - 0.5, (ln.0 + ln.1) / 2.0, h];
    b.place("ramp_bottom", bottom);
    b.station("ramp_bottom", bottom);
    b.place("ramp_top", top);
    b.station("ramp_top", top);
    RampTruth {
        name: "ramp".to_string(),
        slope_deg: (hr / r.run_len).atan().to_degrees(),
        slope_ratio: hr / r.run_len,
        rise: h,
        run_length: f64::from(nr) * r.run_len,
        width: r.width,
        start: runs[0].start,
        end: runs[runs.len() - 1].end,
        runs,
        landings,
        min: [xb0, r.y_b0],
        max: [r.block_end, plan.yi1],
    }
}

/// The upper slab around the opening over the stair and the long ramp, and balustrades
/// along the opening's edges that no wall or parapet already guards.
fn upper_floor(b: &mut Builder, spec: &OfficeSpec, plan: &Plan) {
    let (lx, ly) = (BUILDING_LENGTH_M, BUILDING_WIDTH_M);
    let h = spec.storey_height_m;
    let slab = spec.slab_thickness_m;
    let core = &plan.core;
    let hole_a_y1 = if plan.ramp.is_some() { plan.limit } else { plan.stair_north };
    let mut holes = vec![[core.xs0, core.ys0 - PARAPET_T, core.xs1, hole_a_y1]];
    let mut exits = vec![Exit { along_x: false, at: core.xs1, from: core.ys0, to: core.ys1 }];
    if let Some(r) = &plan.ramp {
        let ln = r.lane(r.runs);
        holes.push([plan.xb0, r.y_b0, r.block_end, ln.0 - PARAPET_T]);
        holes.push([r.x_run0, ln.0 - PARAPET_T, r.block_end, ln.1]);
        exits.push(Exit { along_x: false, at: r.x_run0, from: ln.0, to: ln.1 });
    }
    let (pieces, edges) = slab_with_holes([0.0, 0.0, lx, ly], &holes, &exits);
    for p in &pieces {
        b.push(SolidKind::Floor, v3(p[0], p[1], h - slab), v3(p[2], p[3], h));
    }
    let walls_and_guards: Vec<Solid> = b
        .solids
        .iter()
        .filter(|s| matches!(s.kind, SolidKind::Wall | SolidKind::Guard))
        .cloned()
        .collect();
    let free: Vec<Edge> = edges
        .into_iter()
        .filter(|e| {
            let off = if e.slab_positive { RAIL_T / 2.0 } else { -RAIL_T / 2.0 };
            let m = (e.from + e.to) / 2.0;
            let p = if e.along_x { v3(m, e.at + off, h + 0.5) } else { v3(e.at + off, m, h + 0.5) };
            !walls_and_guards.iter().any(|s| s.contains(p))
        })
        .collect();
    for e in merge_edges(free) {
        b.balustrade(&e, h);
    }
}

/// The ground truth of the finished building.
fn truth(
    b: Builder,
    spec: &OfficeSpec,
    stair: StairTruth,
    ramps: Vec<RampTruth>,
    platform: [[f64; 3]; 2],
) -> Office {
    let (h, slab) = (spec.storey_height_m, spec.slab_thickness_m);
    let floors = storeys(spec)
        .iter()
        .map(|&(name, z, ceiling_z)| FloorTruth { name: name.to_string(), z, ceiling_z })
        .collect();
    let stations: Vec<StationTruth> = b.stations.iter().map(StationTruth::from).collect();
    let truth = BuildingTruth {
        spec: BuildingSpec::Office(spec.clone()),
        bounds_min: [0.0, 0.0, -slab],
        bounds_max: [BUILDING_LENGTH_M, BUILDING_WIDTH_M, 2.0 * h],
        floors,
        stair,
        ramps,
        platform,
        doors: b.doors,
        rooms: b.rooms,
        furniture: b.furniture,
        stations,
        places: b.places,
        solids: b.solids.clone(),
    };
    Office { solids: b.solids, truth, stations: b.stations }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_office_builds() {
        let o = build(&OfficeSpec::default()).expect("default office");
        assert!(o.solids.len() > 100);
        assert!(o.stations.len() >= 20);
    }
}

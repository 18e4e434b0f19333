//! Ground truth of a synthetic building: what tests and reports compare against.
//!
//! Points are `[x, y, z]` in metres, footprints `[x, y]` corners (`min`, `max`), slopes
//! both in degrees and as rise/run. Walk-surface places have z on the surface.

use std::collections::BTreeMap;
use std::path::Path;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::geometry::Solid;
use super::spec::OfficeSpec;
use super::stair_spec::{Side, StairShape, StairSpec, Turn};
use crate::{Error, Result};

/// What a synthetic building was laid out from.
///
/// Serialized as the spec itself (no tag): an office's truth reads as before, and a stair
/// case's spec is told apart by its fields (both specs reject unknown fields).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum BuildingSpec {
    /// The two-storey office ([`super::SyntheticBuilding::office`]).
    Office(OfficeSpec),
    /// A stand-alone stair case ([`super::SyntheticBuilding::stair_case`]).
    StairCase(StairSpec),
}

impl BuildingSpec {
    /// The office's spec, if this is an office.
    pub fn office(&self) -> Option<&OfficeSpec> {
        match self {
            BuildingSpec::Office(s) => Some(s),
            BuildingSpec::StairCase(_) => None,
        }
    }

    /// The stair case's spec, if this is a stair case.
    pub fn stair_case(&self) -> Option<&StairSpec> {
        match self {
            BuildingSpec::StairCase(s) => Some(s),
            BuildingSpec::Office(_) => None,
        }
    }
}

/// A storey's floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FloorTruth {
    /// `ground` or `upper` (the office), `bottom` or `top` (a stair case).
    pub name: String,
    /// Height of the floor surface (m).
    pub z: f64,
    /// Height of the ceiling above it (m); a stair case has none, and gives the top of its
    /// walls (or where they would be).
    pub ceiling_z: f64,
}

/// One tread of the stair (the floors at its foot and head, and landings, are not
/// treads).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TreadTruth {
    /// Height of the tread surface (m).
    pub z: f64,
    /// Lower corner of the tread's footprint (m; its bounding box when it is a polygon).
    pub min: [f64; 2],
    /// Upper corner of the tread's footprint (m).
    pub max: [f64; 2],
    /// The tread's footprint, counter-clockwise, riser line to riser line (m); empty when
    /// it is the rectangle `min`–`max` (the office).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygon: Vec<[f64; 2]>,
    /// Going on the walking line: the length of the walking line on this tread (m); absent
    /// for the office, whose goings are all [`StairTruth::going`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub going: Option<f64>,
    /// True for a tapered winder tread.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub winder: bool,
}

impl TreadTruth {
    /// The footprint's corners, counter-clockwise: the polygon, or the rectangle.
    pub fn corners(&self) -> Vec<[f64; 2]> {
        if self.polygon.is_empty() {
            let (a, b) = (self.min, self.max);
            vec![a, [b[0], a[1]], b, [a[0], b[1]]]
        } else {
            self.polygon.clone()
        }
    }
}

/// One straight flight of a stair case: a run of parallel risers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightTruth {
    /// Index of its first riser in [`StairTruth::riser_heights`].
    pub first_riser: usize,
    /// Its risers' heights, bottom first (m).
    pub riser_heights: Vec<f64>,
    /// Its treads' goings, riser to riser (m), one fewer than risers.
    pub goings: Vec<f64>,
    /// Indices of its treads in [`StairTruth::treads`].
    pub treads: Vec<usize>,
    /// Unit horizontal direction of ascent.
    pub direction: [f64; 2],
    /// Clear width (m).
    pub width: f64,
    /// Middle of the first riser at the height of the surface below it (m).
    pub start: [f64; 3],
    /// Middle of the last riser at the height of the surface above it (m).
    pub end: [f64; 3],
}

/// One side of a stair case, seen walking up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StairSideTruth {
    /// Left or right.
    pub side: Side,
    /// Whether a wall stands along it (an open side has no wall and no rail).
    pub wall: bool,
    /// The clear edge of the treads and landings on this side, first riser to last (m); a
    /// wall's face lies on it.
    pub edge: Vec<[f64; 2]>,
}

/// The straight stair between the storeys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StairTruth {
    /// Floor height at the foot of the stair (m).
    pub bottom_z: f64,
    /// Floor height at the head of the stair (m).
    pub top_z: f64,
    /// Every riser's height, bottom first (m); they sum to `top_z - bottom_z`.
    pub riser_heights: Vec<f64>,
    /// Going: horizontal depth of each tread (m).
    pub going: f64,
    /// Clear width between the parapets (m).
    pub width: f64,
    /// Pitch of the nosing line (degrees).
    pub pitch_deg: f64,
    /// Unit horizontal direction of ascent.
    pub direction: [f64; 2],
    /// The treads, bottom first.
    pub treads: Vec<TreadTruth>,
    /// Lower corner of the stair's footprint, first riser to last (m).
    pub min: [f64; 2],
    /// Upper corner of the stair's footprint (m).
    pub max: [f64; 2],
    /// A stair case's shape (absent for the office's straight stair).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<StairShape>,
    /// Which way a turning stair case turns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn: Option<Turn>,
    /// A stair case's straight flights, bottom first (empty for the office, whose one
    /// flight is the whole stair). Risers not in a flight are winders' or a landing's.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub flights: Vec<FlightTruth>,
    /// The landings between flights, bottom first. Landings are not treads, but the risers
    /// onto and off them are in [`riser_heights`](Self::riser_heights).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub landings: Vec<LandingTruth>,
    /// The walking line on the plan, first riser to last (m): the centre line of a
    /// straight stair; on a turning stair [`walking_line_offset`](Self::walking_line_offset)
    /// from the inner edge, round the inner corner on arcs (drawn by chords at most 1°
    /// apart: 3 µm short on a 0.26 m winder). Each tread's [`going`](TreadTruth::going) is
    /// its share, exact.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walking_line: Vec<[f64; 2]>,
    /// Distance of the walking line from the inner edge (m; half the width on a straight
    /// stair).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub walking_line_offset: Option<f64>,
    /// Both sides of a stair case, with or without a wall.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sides: Vec<StairSideTruth>,
}

/// A landing of a ramp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LandingTruth {
    /// Name, e.g. `ramp_landing_1`.
    pub name: String,
    /// Height of the landing surface (m).
    pub z: f64,
    /// Lower corner of the footprint (m).
    pub min: [f64; 2],
    /// Upper corner of the footprint (m).
    pub max: [f64; 2],
    /// The footprint, counter-clockwise (m), when it is not the rectangle `min`–`max`
    /// (a stair case's landing turned away from the axes).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygon: Vec<[f64; 2]>,
}

/// One sloped run of a ramp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RampRunTruth {
    /// Bottom of the run on its centre line, on the surface (m).
    pub start: [f64; 3],
    /// Top of the run on its centre line, on the surface (m).
    pub end: [f64; 3],
    /// Clear width (m).
    pub width: f64,
    /// Lower corner of the run's footprint (m).
    pub min: [f64; 2],
    /// Upper corner of the run's footprint (m).
    pub max: [f64; 2],
}

/// A ramp: one or more sloped runs with landings between them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RampTruth {
    /// `ramp` (the long switchback ramp) or `steep_ramp`.
    pub name: String,
    /// Slope of the runs in degrees.
    pub slope_deg: f64,
    /// Slope of the runs as rise/run (1/12 ≈ 0.0833 for 1:12).
    pub slope_ratio: f64,
    /// Total rise from bottom to top (m).
    pub rise: f64,
    /// Total horizontal length of the sloped runs, landings excluded (m).
    pub run_length: f64,
    /// Clear width of the runs (m).
    pub width: f64,
    /// The runs, bottom first.
    pub runs: Vec<RampRunTruth>,
    /// The intermediate landings, bottom first.
    pub landings: Vec<LandingTruth>,
    /// The bottom of the first run on its centre line (m).
    pub start: [f64; 3],
    /// The top of the last run on its centre line (m).
    pub end: [f64; 3],
    /// Lower corner of the footprint of runs and landings (m).
    pub min: [f64; 2],
    /// Upper corner of the footprint (m).
    pub max: [f64; 2],
}

/// A doorway.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DoorTruth {
    /// Name (see [`super::spec::DOOR_NAMES`]; also `atrium_u`, the upper opening).
    pub name: String,
    /// `ground` or `upper`.
    pub storey: String,
    /// Centre of the opening at floor level, mid-way through the wall (m).
    pub centre: [f64; 3],
    /// Clear width of the opening (m).
    pub clear_width: f64,
    /// Clear height of the opening (m).
    pub height: f64,
    /// Height of the threshold strip across the opening (m; 0 when none).
    pub threshold_height: f64,
    /// Unit horizontal direction through the doorway (perpendicular to the wall).
    pub normal: [f64; 2],
}

/// A room (or the corridor or the atrium), with its floor footprint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoomTruth {
    /// Name, e.g. `room_s1`, `corridor_g`.
    pub name: String,
    /// `ground` or `upper`.
    pub storey: String,
    /// Floor height (m).
    pub z: f64,
    /// Lower corner of the clear floor area between the walls (m).
    pub min: [f64; 2],
    /// Upper corner of the clear floor area (m).
    pub max: [f64; 2],
}

/// A piece of furniture: a box standing on a floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FurnitureTruth {
    /// `desk`, `cabinet` or `table`.
    pub kind: String,
    /// The room it stands in.
    pub room: String,
    /// Lower corner (m).
    pub min: [f64; 3],
    /// Upper corner (m).
    pub max: [f64; 3],
}

/// A scanner station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationTruth {
    /// Name, e.g. `room_s1`, `ramp_landing_2`.
    pub name: String,
    /// Position of the scanner head (m).
    pub position: [f64; 3],
    /// Height of the floor under it (m).
    pub floor_z: f64,
}

impl From<&super::scanner::Station> for StationTruth {
    fn from(s: &super::scanner::Station) -> Self {
        StationTruth {
            name: s.name.clone(),
            position: s.position.to_array(),
            floor_z: s.position.z - super::scanner::SCANNER_HEAD_M,
        }
    }
}

/// Everything known about a synthetic building.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BuildingTruth {
    /// The spec it was built from.
    pub spec: BuildingSpec,
    /// Lower corner of the building's bounding box (m).
    pub bounds_min: [f64; 3],
    /// Upper corner of the building's bounding box (m).
    pub bounds_max: [f64; 3],
    /// The storeys' floors, bottom first.
    pub floors: Vec<FloorTruth>,
    /// The stair (the office's, or the stair case).
    pub stair: StairTruth,
    /// The ramps (`ramp` when the long ramp exists, `steep_ramp` when that exists).
    pub ramps: Vec<RampTruth>,
    /// The raised platform in `room_s3`: lower and upper corners (m); all zero for a stair
    /// case.
    pub platform: [[f64; 3]; 2],
    /// Every doorway.
    pub doors: Vec<DoorTruth>,
    /// Rooms, corridors and the atrium.
    pub rooms: Vec<RoomTruth>,
    /// Furniture boxes.
    pub furniture: Vec<FurnitureTruth>,
    /// The scanner stations the default scan uses.
    pub stations: Vec<StationTruth>,
    /// Named points on walk surfaces (z = surface height). The office: at least `entrance`
    /// (ground floor, just inside the entrance) and `top` (upper floor, at the far end),
    /// and `stair_bottom`, `stair_top`, `ramp_bottom`, `ramp_top` (when the long ramp
    /// exists), `steep_ramp_bottom`, `steep_ramp_top`, `platform`, and a free point near
    /// the middle of every room. A stair case: `bottom`, `top`, and `landing` when it has
    /// one.
    pub places: BTreeMap<String, [f64; 3]>,
    /// Every solid of the building: the exact geometry that was scanned.
    pub solids: Vec<Solid>,
}

/// See [`BuildingTruth::walk_surface_height`].
pub(crate) fn walk_surface_height(solids: &[Solid], x: f64, y: f64, near_z: f64) -> Option<f64> {
    const PROBE: f64 = 0.005;
    let mut best: Option<f64> = None;
    for s in solids.iter().filter(|s| s.kind.is_walkable() && s.contains_xy(x, y)) {
        let z = s.top_z(x, y);
        let probe = DVec3::new(x, y, z + PROBE);
        if solids.iter().any(|o| o.contains(probe)) {
            continue;
        }
        if best.is_none_or(|b| (z - near_z).abs() < (b - near_z).abs()) {
            best = Some(z);
        }
    }
    best
}

/// See [`BuildingTruth::distance_to_surface`].
pub(crate) fn distance_to_surface(solids: &[Solid], p: DVec3) -> f64 {
    solids.iter().map(|s| s.boundary_distance(p)).fold(f64::INFINITY, f64::min)
}

impl BuildingTruth {
    /// Height (m) of the walk surface at `(x, y)` nearest to `near_z`, or `None` where
    /// there is none (inside a wall, under furniture, outside the building).
    ///
    /// A walk surface is the exposed top of a floor, tread, ramp, landing, platform or
    /// threshold: one with no solid just above it. Use `near_z` to pick a storey: the
    /// ground floor under the upper floor's slab is found with `near_z = 0`.
    pub fn walk_surface_height(&self, x: f64, y: f64, near_z: f64) -> Option<f64> {
        walk_surface_height(&self.solids, x, y, near_z)
    }

    /// Distance (m) from `p` to the nearest solid's boundary; see
    /// [`Solid::boundary_distance`] for its accuracy near sloped solids.
    pub fn distance_to_surface(&self, p: [f64; 3]) -> f64 {
        distance_to_surface(&self.solids, DVec3::from_array(p))
    }

    /// The named place `name`, if any.
    pub fn place(&self, name: &str) -> Option<[f64; 3]> {
        self.places.get(name).copied()
    }

    /// The ramp named `name` (`ramp` or `steep_ramp`), if it exists.
    pub fn ramp(&self, name: &str) -> Option<&RampTruth> {
        self.ramps.iter().find(|r| r.name == name)
    }

    /// The door named `name`, if it exists.
    pub fn door(&self, name: &str) -> Option<&DoorTruth> {
        self.doors.iter().find(|d| d.name == name)
    }

    /// The truth as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        // Serializing plain structs of numbers, strings and maps with string keys cannot
        // fail; NaN cannot occur in a validated building but would be written as null.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Parses a truth written by [`to_json`](Self::to_json) (`path` names the source in
    /// errors).
    pub fn from_json(text: &str, path: &Path) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| Error::Malformed {
            path: path.to_path_buf(),
            format: "building truth JSON",
            reason: e.to_string(),
        })
    }

    /// Writes the truth as JSON to `path` (conventionally `<cloud file>.truth.json`).
    pub fn write_json(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.to_json())
            .map_err(|source| Error::Io { path: path.to_path_buf(), source })
    }

    /// Reads a truth JSON file.
    pub fn read_json(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        Self::from_json(&text, path)
    }
}

//! Stairs and ramps: the walk-surface regions read as building elements.
//!
//! A stair is an ordered chain of tread regions, each one riser above the last, with the
//! floors (or landings) it joins at both ends; a ramp is a chain of sloped runs and the
//! flat landings between them. Accessibility rules are written about these elements
//! (riser heights, goings, rise per run, landing lengths), so the model names them.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::query::RegionId;

/// A straight edge on the plan at a height: a stair nosing, a ramp's end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// One end (m).
    pub a: DVec3,
    /// The other end (m).
    pub b: DVec3,
}

/// A flight of steps: treads bottom to top, each its own region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stair {
    /// Index in [`EnvironmentModel::stairs`](super::EnvironmentModel::stairs).
    pub id: usize,
    /// The surface the flight starts from (a floor or landing), below the first riser.
    pub bottom: RegionId,
    /// The surface it arrives at, above the last riser.
    pub top: RegionId,
    /// The tread regions, bottom to top (not counting `bottom` and `top`).
    pub treads: Vec<RegionId>,
    /// Height of each riser, bottom to top (m): `treads.len() + 1` of them, from `bottom`
    /// to the first tread, between treads, and from the last tread to `top`.
    pub riser_heights_m: Vec<f64>,
    /// Going of each tread, nosing to nosing on the walking line (m), bottom to top: on a
    /// straight flight along its direction; on a tapered (winder) tread the distance
    /// between its two nosings' meetings with the walking line (see
    /// [`walking_line`](Self::walking_line)).
    pub goings_m: Vec<f64>,
    /// Clear width of the flight across the walking direction (m): the median tread's
    /// extent across, from its points and its riser's face (a sparsely scanned tread's
    /// points may not reach both sides, so the narrowest would understate it).
    pub width_m: f64,
    /// Horizontal unit vector of the walking direction going up: the flight's, or on a
    /// stair that turns through winders its first riser's (see
    /// [`directions`](Self::directions)).
    pub direction: DVec2,
    /// Each riser's walking direction going up, bottom to top (`riser_heights_m.len()` of
    /// them): all the same on a straight flight, turning through the winders.
    #[serde(default)]
    pub directions: Vec<DVec2>,
    /// Where each riser's nosing meets the walking line on the plan, bottom to top: the
    /// centre line of a straight flight; on a turning stair 0.5 m from the inner edge (the
    /// centre line when narrower than 1 m). IBC 1011.5.3 measures winder treads on a line
    /// 12 in (0.305 m) from the narrow end instead.
    #[serde(default)]
    pub walking_line: Vec<DVec2>,
    /// The walking line's distance from the inner edge (m; half the width on a straight
    /// flight).
    #[serde(default)]
    pub walking_line_offset_m: f64,
    /// The nosing of each riser, bottom to top (`riser_heights_m.len()` of them): the
    /// front edge of the surface above it, across the flight, at that surface's height.
    pub nosings: Vec<Segment>,
}

impl Stair {
    /// Number of risers.
    pub fn risers(&self) -> usize {
        self.riser_heights_m.len()
    }

    /// How far the stair turns from its first riser to its last (degrees, counter-clockwise
    /// positive): 0 on a straight flight, ±90 through a quarter turn of winders.
    pub fn turn_deg(&self) -> f64 {
        match (self.directions.first(), self.directions.last()) {
            (Some(a), Some(b)) => a.perp_dot(*b).atan2(a.dot(*b)).to_degrees(),
            _ => 0.0,
        }
    }

    /// Total rise from `bottom` to `top` (m).
    pub fn rise_m(&self) -> f64 {
        self.riser_heights_m.iter().sum()
    }
}

/// One sloped run of a ramp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RampRun {
    /// The sloped region (the largest, when the run is split into several).
    pub region: RegionId,
    /// All regions of the run, largest first: a sparsely scanned run may be split into
    /// pieces on one plane.
    pub regions: Vec<RegionId>,
    /// Running slope, degrees from horizontal.
    pub slope_deg: f64,
    /// Cross slope (perpendicular to the running direction), degrees.
    pub cross_slope_deg: f64,
    /// Rise from its low end to its high end (m).
    pub rise_m: f64,
    /// Horizontal length in the running direction (m).
    pub length_m: f64,
    /// Clear width across the running direction (m).
    pub width_m: f64,
    /// Horizontal unit vector of the running direction, uphill.
    pub direction: DVec2,
    /// The low end's edge and the high end's edge.
    pub low_end: Segment,
    /// The high end's edge.
    pub high_end: Segment,
}

/// A flat surface a ramp run starts or ends on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Landing {
    /// The region.
    pub region: RegionId,
    /// Clear length in the direction of travel of the run that arrives (m); for the floors
    /// at the ramp's two ends, the free length beyond the run's end.
    pub length_m: f64,
    /// Height (m).
    pub z: f64,
}

/// A ramp: one or more sloped runs joined by landings, bottom to top.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ramp {
    /// Index in [`EnvironmentModel::ramps`](super::EnvironmentModel::ramps).
    pub id: usize,
    /// The runs, bottom to top.
    pub runs: Vec<RampRun>,
    /// The landings: the bottom surface, those between runs, the top surface
    /// (`runs.len() + 1` of them).
    pub landings: Vec<Landing>,
}

impl Ramp {
    /// The steepest run's running slope, degrees.
    pub fn slope_deg(&self) -> f64 {
        self.runs.iter().map(|r| r.slope_deg).fold(0.0, f64::max)
    }

    /// Total rise (m).
    pub fn rise_m(&self) -> f64 {
        self.runs.iter().map(|r| r.rise_m).sum()
    }

    /// Total horizontal length of the runs (m), landings not included.
    pub fn length_m(&self) -> f64 {
        self.runs.iter().map(|r| r.length_m).sum()
    }
}

/// The stairs and ramps of a built model (its `stairs` and `ramps` still empty).
pub(crate) fn detect(model: &super::EnvironmentModel) -> (Vec<Stair>, Vec<Ramp>) {
    let contacts = super::contacts::Contacts::find(model);
    (super::stairs::find(model, &contacts), super::ramps::find(model, &contacts))
}

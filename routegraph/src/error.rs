//! The crate's one error type.

use std::fmt;
use std::path::PathBuf;

use pointenv::RegionId;
use serde::{Deserialize, Serialize};

/// Result with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Which end of a route a point is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Endpoint {
    /// The start.
    Start,
    /// The goal.
    Goal,
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// A connected part of the route graph, described for error messages and reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComponentInfo {
    /// Component number: the graph's own ([`crate::RouteGraph::components`]), or, for the
    /// parts one profile can reach, a number counted in the same way over those parts.
    pub id: u32,
    /// Number of nodes.
    pub nodes: usize,
    /// Lowest and highest node height (m).
    pub z_range: [f64; 2],
    /// Lower corner of the nodes' horizontal bounds (m).
    pub min: [f64; 2],
    /// Upper corner of the nodes' horizontal bounds (m).
    pub max: [f64; 2],
    /// Walk-surface regions it covers, largest share first, at most eight.
    pub regions: Vec<RegionId>,
    /// How many more regions it covers beyond those listed.
    pub more_regions: usize,
}

impl fmt::Display for ComponentInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "component #{} ({} nodes on region", self.id, self.nodes)?;
        if self.regions.len() + self.more_regions != 1 {
            f.write_str("s")?;
        }
        for (k, r) in self.regions.iter().enumerate() {
            write!(f, "{}{r}", if k == 0 { " " } else { ", " })?;
        }
        if self.more_regions > 0 {
            write!(f, " and {} more", self.more_regions)?;
        }
        write!(
            f,
            "; z {:.2}–{:.2} m, x {:.2}–{:.2} m, y {:.2}–{:.2} m)",
            self.z_range[0], self.z_range[1], self.min[0], self.max[0], self.min[1], self.max[1]
        )
    }
}

/// Everything that can go wrong in building a route graph, searching it, or writing a plan.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is out of its range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's field name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },

    /// The environment offered no place to stand: no surface sample, or none free of a
    /// surface less than body height above it.
    #[error(
        "no walk surface to build a route graph on: {samples} surface samples, \
         {covered} of them covered by another surface less than body height above"
    )]
    EmptyGraph {
        /// Surface samples the environment gave.
        samples: usize,
        /// Of those, samples under another surface (tables, stair treads).
        covered: usize,
    },

    /// A start or goal coordinate is NaN or infinite.
    #[error("the {which} point [{}, {}, {}] is not a finite position", point[0], point[1], point[2])]
    NonFinitePoint {
        /// Start or goal.
        which: Endpoint,
        /// The point as given.
        point: [f64; 3],
    },

    /// A start or goal is too far from every walk surface.
    #[error(
        "the {which} ({:.2}, {:.2}, {:.2}) is off every walk surface: the nearest walk surface \
         is {nearest_m:.2} m away, at ({:.2}, {:.2}, {:.2}); points within {tolerance_m} m are \
         snapped onto it",
        point[0], point[1], point[2], nearest[0], nearest[1], nearest[2]
    )]
    OffSurface {
        /// Start or goal.
        which: Endpoint,
        /// The point as given.
        point: [f64; 3],
        /// Distance to the nearest node of the graph (m).
        nearest_m: f64,
        /// That node's position.
        nearest: [f64; 3],
        /// The snapping tolerance (m).
        tolerance_m: f64,
    },

    /// A start or goal is on a walk surface, but the profile cannot stand anywhere within
    /// the snapping tolerance (too narrow, or no way on from there).
    #[error(
        "the {which} ({:.2}, {:.2}, {:.2}) is on a walk surface, but within {tolerance_m} m \
         there is no place where `{profile}` fits and can move on: the widest free \
         half-width there is {widest_m:.2} m, the profile needs {half_width_m:.2} m",
        point[0], point[1], point[2]
    )]
    NoRoomAt {
        /// Start or goal.
        which: Endpoint,
        /// The point as given.
        point: [f64; 3],
        /// The cost model's name.
        profile: String,
        /// Largest node radius within the tolerance (m).
        widest_m: f64,
        /// The profile's half-width (m).
        half_width_m: f64,
        /// The snapping tolerance (m).
        tolerance_m: f64,
    },

    /// Start and goal lie in parts of the graph that the profile cannot get between.
    #[error(
        "no route for `{profile}`: the start is in {start} and the goal in {goal}, which \
         are not connected{}",
        barrier.as_deref().map(|b| format!(" for this profile; {b}")).unwrap_or_default()
    )]
    NoRoute {
        /// The cost model's name.
        profile: String,
        /// The part the start is in.
        start: Box<ComponentInfo>,
        /// The part the goal is in.
        goal: Box<ComponentInfo>,
        /// When the graph joins them through places the profile cannot pass: what they are.
        barrier: Option<String>,
    },

    /// Writing an output file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

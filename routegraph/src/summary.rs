//! A route and its trajectory as one serializable summary (the `scanwalk route` JSON).

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::search::Route;
use crate::trajectory::Trajectory;

/// What a route query found, for JSON output.
///
/// When `reachable`, the figures describe the walk: `length_m` and `min_clearance_m` are
/// measured along the target trajectory (continuous, the most accurate), `route_length_m`
/// and `route_min_clearance_m` along the graph's nodes. When not, the figures are `None`
/// (`null` in JSON) and `error` says why.
///
/// ```
/// use routegraph::RouteSummary;
/// let s = RouteSummary::unreachable("wheelchair", "no route");
/// assert!(!s.reachable && s.length_m.is_none() && s.trajectory.is_empty());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RouteSummary {
    /// The cost model's name.
    pub profile: String,
    /// Whether the goal can be reached.
    pub reachable: bool,
    /// Why not, when not.
    pub error: Option<String>,
    /// Length of the target trajectory (m, 3D).
    pub length_m: Option<f64>,
    /// Height of the goal above the start (m).
    pub rise_m: Option<f64>,
    /// Total height climbed (m).
    pub ascent_m: Option<f64>,
    /// Total height descended (m).
    pub descent_m: Option<f64>,
    /// Steps walked up.
    pub steps_up: Option<usize>,
    /// Steps walked down.
    pub steps_down: Option<usize>,
    /// Highest step (m).
    pub max_step_m: Option<f64>,
    /// Steepest slope off the steps (rise over run).
    pub max_grade: Option<f64>,
    /// Least free half-width along the target trajectory (m).
    pub min_clearance_m: Option<f64>,
    /// Length along the route's nodes (m).
    pub route_length_m: Option<f64>,
    /// Least free half-width of the route's nodes and edges (m).
    pub route_min_clearance_m: Option<f64>,
    /// Number of route nodes.
    pub nodes: usize,
    /// Edges walked over strips the scan missed: places to check on site.
    pub gap_edges: Option<usize>,
    /// The target trajectory S^0 as `[x, y, z]` points (m).
    pub trajectory: Vec<[f64; 3]>,
}

impl RouteSummary {
    /// The summary of a found route and its trajectory.
    pub fn new(route: &Route, trajectory: &Trajectory) -> Self {
        let traj = !trajectory.is_empty();
        Self {
            profile: route.profile.clone(),
            reachable: true,
            error: None,
            length_m: Some(if traj { trajectory.length_m() } else { route.length_m }),
            rise_m: Some(route.rise_m),
            ascent_m: Some(route.ascent_m),
            descent_m: Some(route.descent_m),
            steps_up: Some(route.steps_up),
            steps_down: Some(route.steps_down),
            max_step_m: Some(route.max_step_m),
            max_grade: Some(route.max_grade),
            min_clearance_m: Some(if traj {
                trajectory.min_clearance_m()
            } else {
                route.min_clearance_m
            }),
            route_length_m: Some(route.length_m),
            route_min_clearance_m: Some(route.min_clearance_m),
            nodes: route.nodes.len(),
            gap_edges: Some(route.gap_edges),
            trajectory: trajectory.points.iter().map(|p| p.to_array()).collect(),
        }
    }

    /// The summary of a query that found no route, with the reason.
    pub fn unreachable(profile: &str, reason: impl Into<String>) -> Self {
        Self {
            profile: profile.to_string(),
            reachable: false,
            error: Some(reason.into()),
            length_m: None,
            rise_m: None,
            ascent_m: None,
            descent_m: None,
            steps_up: None,
            steps_down: None,
            max_step_m: None,
            max_grade: None,
            min_clearance_m: None,
            route_length_m: None,
            route_min_clearance_m: None,
            nodes: 0,
            gap_edges: None,
            trajectory: Vec::new(),
        }
    }

    /// The summary of a query's result: found, or the error's message.
    pub fn from_result(profile: &str, result: &Result<crate::Plan, Error>) -> Self {
        match result {
            Ok(plan) => Self::new(&plan.route, &plan.trajectory),
            Err(e) => Self::unreachable(profile, e.to_string()),
        }
    }
}

//! What a route costs, and who can walk where: the [`RouteCost`] trait and the body
//! [`RouteProfile`]s.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::graph::{Edge, EdgeKind, Node};

/// A cost model for route search: which nodes and edges are passable, and what walking an
/// edge costs.
///
/// The search is A* with the 3D straight-line distance times
/// [`min_cost_per_m`](Self::min_cost_per_m) as its heuristic, so every passable edge must
/// cost at least `min_cost_per_m() × edge.length_m`; the default (1) suits any cost that is
/// the length plus penalties. Return 0 to make the search a plain Dijkstra.
///
/// ```
/// use routegraph::{Edge, EdgeKind, Node, RouteCost};
///
/// /// Shortest way, but steps cost 5 m extra each.
/// struct AvoidSteps;
/// impl RouteCost for AvoidSteps {
///     fn name(&self) -> &str { "avoid-steps" }
///     fn node_ok(&self, node: &Node) -> bool { node.fits(0.25) }
///     fn edge_cost(&self, edge: &Edge, _rise_m: f64) -> Option<f64> {
///         (edge.clearance_m >= 0.25)
///             .then(|| edge.length_m + if edge.kind == EdgeKind::Step { 5.0 } else { 0.0 })
///     }
/// }
/// ```
pub trait RouteCost {
    /// A short name for reports and errors.
    fn name(&self) -> &str;

    /// True when a body may stand on `node`.
    fn node_ok(&self, node: &Node) -> bool;

    /// Cost of walking `edge` with height change `rise_m` (positive uphill, as walked), or
    /// `None` when this body cannot walk it. Negative or non-finite costs count as
    /// impassable.
    fn edge_cost(&self, edge: &Edge, rise_m: f64) -> Option<f64>;

    /// A lower bound on the cost of an edge per metre of its length (see the trait docs).
    fn min_cost_per_m(&self) -> f64 {
        1.0
    }

    /// Half-width of the body (m): the target trajectory keeps this far inside the
    /// cylinders. 0 when the cost model has no body.
    fn half_width_m(&self) -> f64 {
        0.0
    }

    /// False promises that [`edge_cost`](Self::edge_cost) refuses every step edge; the
    /// search then uses a sharper heuristic. Default true.
    fn takes_steps(&self) -> bool {
        true
    }
}

impl<C: RouteCost + ?Sized> RouteCost for &C {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn node_ok(&self, node: &Node) -> bool {
        (**self).node_ok(node)
    }
    fn edge_cost(&self, edge: &Edge, rise_m: f64) -> Option<f64> {
        (**self).edge_cost(edge, rise_m)
    }
    fn min_cost_per_m(&self) -> f64 {
        (**self).min_cost_per_m()
    }
    fn half_width_m(&self) -> f64 {
        (**self).half_width_m()
    }
    fn takes_steps(&self) -> bool {
        (**self).takes_steps()
    }
}

/// Every node and edge passable, cost the length: the graph's own shortest paths.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ShortestLength;

impl RouteCost for ShortestLength {
    fn name(&self) -> &str {
        "shortest"
    }
    fn node_ok(&self, _node: &Node) -> bool {
        true
    }
    fn edge_cost(&self, edge: &Edge, _rise_m: f64) -> Option<f64> {
        Some(edge.length_m)
    }
}

/// A walking body and its preferences: who fits where, and how much narrowness and steps
/// cost. The cost of an edge is its length, times `1 + narrow_penalty × shortfall` where
/// the shortfall is how far (as a fraction) its clearance falls below
/// `comfort_half_width_m`, plus `step_penalty_m` for a step.
///
/// ```
/// use routegraph::RouteProfile;
///
/// let walker = RouteProfile::adult();
/// assert!(walker.max_step_m >= 0.2);
/// let chair = RouteProfile::wheelchair();
/// assert_eq!(chair.max_step_m, 0.0); // never a step
/// assert!(chair.half_width_m >= 0.4); // an 800 mm wide chair
/// let careful = RouteProfile::adult().with_narrow_penalty(0.6, 2.0);
/// assert!(careful.validate().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RouteProfile {
    /// Name for reports.
    pub name: String,
    /// Half the body's width (m): nodes and edges with less clearance are impassable.
    pub half_width_m: f64,
    /// Largest step up or down (m); 0 forbids every step edge.
    pub max_step_m: f64,
    /// Steepest slope walked (rise over run), on ramps and the edges between them.
    pub max_grade: f64,
    /// Below this clearance (m) narrowness costs extra; see `narrow_penalty`.
    pub comfort_half_width_m: f64,
    /// Extra cost per metre at zero clearance, relative to the length; 0 for none.
    pub narrow_penalty: f64,
    /// Extra cost of each step, in metres of walking.
    pub step_penalty_m: f64,
    /// Tolerance on step heights for scan noise (m).
    pub height_tolerance_m: f64,
}

impl Default for RouteProfile {
    fn default() -> Self {
        Self::adult()
    }
}

impl RouteProfile {
    /// An adult walker: 0.55 m wide (half-width 0.275 m), steps up to 0.27 m (the riser a
    /// 1.75 m adult walks: 0.30 × leg length, `dhm::capacity`; accessibility's profiles set
    /// it from their own body), slopes up to 1:3, plain shortest way.
    pub fn adult() -> Self {
        Self {
            name: "adult".into(),
            half_width_m: 0.275,
            max_step_m: 0.27,
            max_grade: 1.0 / 3.0,
            comfort_half_width_m: 0.0,
            narrow_penalty: 0.0,
            step_penalty_m: 0.0,
            height_tolerance_m: 0.01,
        }
    }

    /// A wheelchair user: an 800 mm wide chair (half-width 0.4 m), no steps at all, slopes
    /// up to 1:10 (a 1:12 ramp as built, with room for scan noise; 1:8 is too steep), and
    /// some preference for room to manoeuvre.
    pub fn wheelchair() -> Self {
        Self {
            name: "wheelchair".into(),
            half_width_m: 0.4,
            max_step_m: 0.0,
            max_grade: 0.1,
            comfort_half_width_m: 0.6,
            narrow_penalty: 0.5,
            step_penalty_m: 0.0,
            height_tolerance_m: 0.01,
        }
    }

    /// The preset named `name` (`adult`, `walker` or `wheelchair`).
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "adult" | "walker" => Some(Self::adult()),
            "wheelchair" => Some(Self::wheelchair()),
            _ => None,
        }
    }

    /// Names of the presets.
    pub const PRESETS: [&'static str; 2] = ["adult", "wheelchair"];

    /// This profile, preferring wide ways: clearance below `comfort_half_width_m` costs up
    /// to `penalty` times the length extra.
    pub fn with_narrow_penalty(mut self, comfort_half_width_m: f64, penalty: f64) -> Self {
        self.comfort_half_width_m = comfort_half_width_m;
        self.narrow_penalty = penalty;
        self
    }

    /// This profile with each step costing `metres` of walking extra.
    pub fn with_step_penalty(mut self, metres: f64) -> Self {
        self.step_penalty_m = metres;
        self
    }

    /// This profile with no step edges at all.
    pub fn without_steps(mut self) -> Self {
        self.max_step_m = 0.0;
        self
    }

    /// This profile with slopes limited to `grade` (rise over run).
    pub fn with_max_grade(mut self, grade: f64) -> Self {
        self.max_grade = grade;
        self
    }

    /// Checks every field.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first field out of range.
    pub fn validate(&self) -> Result<()> {
        let check = |name: &'static str, v: f64, hi: f64| {
            if v.is_finite() && (0.0..=hi).contains(&v) {
                Ok(())
            } else {
                Err(Error::InvalidParameter { name, value: v, reason: "must be finite and ≥ 0" })
            }
        };
        check("half_width_m", self.half_width_m, 10.0)?;
        check("max_step_m", self.max_step_m, 10.0)?;
        check("max_grade", self.max_grade, 100.0)?;
        check("comfort_half_width_m", self.comfort_half_width_m, 10.0)?;
        check("narrow_penalty", self.narrow_penalty, 1e6)?;
        check("step_penalty_m", self.step_penalty_m, 1e6)?;
        check("height_tolerance_m", self.height_tolerance_m, 1.0)?;
        Ok(())
    }
}

impl RouteCost for RouteProfile {
    fn name(&self) -> &str {
        &self.name
    }

    fn node_ok(&self, node: &Node) -> bool {
        node.radius_m >= self.half_width_m
    }

    fn edge_cost(&self, edge: &Edge, _rise_m: f64) -> Option<f64> {
        if !(edge.clearance_m >= self.half_width_m) {
            return None;
        }
        let mut extra = 0.0;
        if edge.kind == EdgeKind::Step {
            if self.max_step_m <= 0.0 || edge.step_m > self.max_step_m + self.height_tolerance_m {
                return None;
            }
            extra += self.step_penalty_m;
        } else if edge.grade > self.max_grade {
            return None;
        }
        let mut factor = 1.0;
        if self.narrow_penalty > 0.0 && self.comfort_half_width_m > 0.0 {
            let short = (self.comfort_half_width_m - edge.clearance_m) / self.comfort_half_width_m;
            factor += self.narrow_penalty * short.clamp(0.0, 1.0);
        }
        Some(edge.length_m * factor + extra)
    }

    fn half_width_m(&self) -> f64 {
        self.half_width_m
    }

    fn takes_steps(&self) -> bool {
        self.max_step_m > 0.0
    }
}

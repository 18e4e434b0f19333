//! Route search on G_N: snapping the ends onto the graph, A*, and explaining a failure.

use std::collections::VecDeque;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::cost::RouteCost;
use crate::error::{Endpoint, Error, Result};
use crate::graph::{Edge, EdgeId, EdgeKind, Node, NodeId, RouteGraph};
use crate::shortest::{shortest_paths, Settle};

/// Options of a route search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SearchOptions {
    /// Start and goal snap onto the nearest usable node within this 3D distance (m).
    /// Default 0.5.
    pub snap_tolerance_m: f64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self { snap_tolerance_m: 0.5 }
    }
}

/// A route on G_N: the nodes walked, with its figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Route {
    /// Name of the cost model it was found with.
    pub profile: String,
    /// The start as asked for.
    pub start: DVec3,
    /// The goal as asked for.
    pub goal: DVec3,
    /// The nodes walked, start first.
    pub nodes: Vec<NodeId>,
    /// The edges walked: `edges[k]` joins `nodes[k]` and `nodes[k + 1]`.
    pub edges: Vec<EdgeId>,
    /// Total cost under the cost model.
    pub cost: f64,
    /// Length along the nodes (m, 3D).
    pub length_m: f64,
    /// Height of the goal node above the start node (m).
    pub rise_m: f64,
    /// Total height climbed (m).
    pub ascent_m: f64,
    /// Total height descended (m).
    pub descent_m: f64,
    /// Step edges walked up.
    pub steps_up: usize,
    /// Step edges walked down.
    pub steps_down: usize,
    /// Highest step walked (m), 0 when none.
    pub max_step_m: f64,
    /// Steepest slope walked off the steps (rise over run).
    pub max_grade: f64,
    /// Least free half-width along the route (m): the narrowest of its nodes and edges, to
    /// the resolution of the node lattice.
    pub min_clearance_m: f64,
    /// Where that is (the narrowest node).
    pub narrowest: DVec3,
    /// Edges walked over strips the scan missed ([`Edge::over_gap`](crate::Edge::over_gap)).
    pub gap_edges: usize,
}

/// A* over the passable part of the graph; `None` when the goal is not reached. Returns
/// the cost and the nodes and edges walked.
pub(crate) fn astar<C: RouteCost + ?Sized>(
    g: &RouteGraph,
    s: NodeId,
    t: NodeId,
    cost: &C,
) -> Option<(f64, Vec<NodeId>, Vec<EdgeId>)> {
    let n = g.nodes.len();
    if s as usize >= n || t as usize >= n {
        return None;
    }
    let k = cost.min_cost_per_m();
    let k = if k.is_finite() && k > 0.0 { k } else { 0.0 };
    let goal = g.nodes[t as usize].position;
    let lm = &g.landmarks;
    let table = lm.table(cost.takes_steps());
    let to = lm.row(table, t);
    let h = |v: NodeId| {
        let straight = g.nodes[v as usize].position.distance(goal);
        if to.is_empty() {
            k * straight
        } else {
            k * straight.max(lm.bound(table, v, to))
        }
    };
    let mut dist = vec![f64::INFINITY; n];
    let mut prev: Vec<(NodeId, EdgeId)> = vec![(NodeId::MAX, EdgeId::MAX); n];
    shortest_paths(
        &mut dist,
        [s],
        h,
        |v, _| if v == t { Settle::Stop } else { Settle::Expand },
        |v| g.half_edges(v).iter().copied(),
        |v, m, e| {
            if !cost.node_ok(&g.nodes[m as usize]) {
                return None;
            }
            let edge = &g.edges[e as usize];
            cost.edge_cost(edge, edge.rise_from(v))
        },
        |m, v, e| prev[m as usize] = (v, e),
    );
    if !dist[t as usize].is_finite() {
        return None;
    }
    let mut nodes = vec![t];
    let mut edges = Vec::new();
    let mut v = t;
    while v != s {
        let (p, e) = prev[v as usize];
        if p == NodeId::MAX || nodes.len() > n {
            return None;
        }
        nodes.push(p);
        edges.push(e);
        v = p;
    }
    nodes.reverse();
    edges.reverse();
    Some((dist[t as usize], nodes, edges))
}

/// A cost model's costs, with what it refuses allowed at a high price: the search for
/// the way with the fewest barriers.
struct Relaxed<'a, C: ?Sized> {
    graph: &'a RouteGraph,
    cost: &'a C,
}

/// What passing one barrier costs in the relaxed search, in metres.
const BARRIER_COST_M: f64 = 1000.0;

impl<C: RouteCost + ?Sized> RouteCost for Relaxed<'_, C> {
    fn name(&self) -> &str {
        "relaxed"
    }
    fn node_ok(&self, _node: &Node) -> bool {
        true
    }
    fn edge_cost(&self, edge: &Edge, rise_m: f64) -> Option<f64> {
        // A narrow place costs the more the narrower it is, so that the way found passes
        // a door at its middle and reports its true width.
        let w = self.cost.half_width_m().max(0.0);
        let barrier = |clearance: f64| BARRIER_COST_M * (1.0 + (w - clearance).max(0.0));
        let k = self.cost.min_cost_per_m().max(0.0);
        let mut c = match self.cost.edge_cost(edge, rise_m) {
            Some(c) if c >= 0.0 && c.is_finite() => c,
            _ => k * edge.length_m + barrier(edge.clearance_m),
        };
        for v in [edge.a, edge.b] {
            if let Some(n) = self.graph.node(v).filter(|n| !self.cost.node_ok(n)) {
                c += barrier(n.radius_m);
            }
        }
        Some(c)
    }
    fn min_cost_per_m(&self) -> f64 {
        self.cost.min_cost_per_m()
    }
}

impl RouteGraph {
    /// The best route from `start` to `goal` under `cost`: both ends snap onto the nearest
    /// node within [`SearchOptions::snap_tolerance_m`] where the body fits and can move on,
    /// then A* finds the cheapest way.
    ///
    /// # Errors
    ///
    /// * [`Error::NonFinitePoint`]: a coordinate is NaN or infinite.
    /// * [`Error::OffSurface`]: no node within the tolerance; says how far the nearest is.
    /// * [`Error::NoRoomAt`]: nodes there, but none where the body fits.
    /// * [`Error::NoRoute`]: start and goal in parts the body cannot get between; names
    ///   both parts, and what blocks the way when the graph joins them.
    ///
    /// # Example
    ///
    /// ```
    /// use glam::DVec3;
    /// use pointenv::{EnvironmentBuilder, PointCloud};
    /// use routegraph::{GraphParams, RouteProfile, RouteGraph, SearchOptions};
    ///
    /// let pts = (0..250)
    ///     .flat_map(|i| (0..100).map(move |j| DVec3::new(i as f64 * 0.02, j as f64 * 0.02, 0.0)))
    ///     .collect();
    /// let env = EnvironmentBuilder::default().build(&PointCloud::from_positions(pts))?;
    /// let graph = RouteGraph::build(&env, &GraphParams::default())?;
    /// let route = graph.route(
    ///     DVec3::new(0.5, 1.0, 0.0),
    ///     DVec3::new(4.5, 1.0, 0.0),
    ///     &RouteProfile::adult(),
    ///     &SearchOptions::default(),
    /// )?;
    /// assert!((route.length_m - 4.0).abs() < 0.3);
    /// assert_eq!(route.steps_up, 0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn route<C: RouteCost + ?Sized>(
        &self,
        start: DVec3,
        goal: DVec3,
        cost: &C,
        opts: &SearchOptions,
    ) -> Result<Route> {
        let s = self.snap(start, Endpoint::Start, cost, opts)?;
        let t = self.snap(goal, Endpoint::Goal, cost, opts)?;
        let mut route = self.route_between(s, t, cost)?;
        route.start = start;
        route.goal = goal;
        Ok(route)
    }

    /// The best route between two nodes under `cost` (no snapping; the ends need not be
    /// passable themselves).
    ///
    /// # Errors
    ///
    /// [`Error::NoRoute`] as for [`route`](Self::route), also for ids out of range.
    pub fn route_between<C: RouteCost + ?Sized>(
        &self,
        s: NodeId,
        t: NodeId,
        cost: &C,
    ) -> Result<Route> {
        match astar(self, s, t, cost) {
            Some((c, nodes, edges)) => Ok(self.summarize(cost.name(), c, nodes, edges)),
            None => Err(self.no_route(s, t, cost)),
        }
    }

    /// The node `p` snaps onto for `cost`.
    ///
    /// # Errors
    ///
    /// As [`route`](Self::route), except [`Error::NoRoute`].
    pub fn snap<C: RouteCost + ?Sized>(
        &self,
        p: DVec3,
        which: Endpoint,
        cost: &C,
        opts: &SearchOptions,
    ) -> Result<NodeId> {
        if !p.is_finite() {
            return Err(Error::NonFinitePoint { which, point: p.to_array() });
        }
        let tol = opts.snap_tolerance_m;
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "snap_tolerance_m",
                value: tol,
                reason: "must be finite and ≥ 0",
            });
        }
        let near = self.nodes_near(p, tol);
        for &(v, _) in &near {
            if cost.node_ok(&self.nodes[v as usize]) && self.can_move_on(v, cost) {
                return Ok(v);
            }
        }
        if let Some(widest) =
            near.iter().map(|&(v, _)| self.nodes[v as usize].radius_m).max_by(f64::total_cmp)
        {
            return Err(Error::NoRoomAt {
                which,
                point: p.to_array(),
                profile: cost.name().to_string(),
                widest_m: widest,
                half_width_m: cost.half_width_m(),
                tolerance_m: tol,
            });
        }
        match self.nearest_node(p) {
            Some((v, d)) => Err(Error::OffSurface {
                which,
                point: p.to_array(),
                nearest_m: d,
                nearest: self.nodes[v as usize].position.to_array(),
                tolerance_m: tol,
            }),
            None => Err(Error::EmptyGraph { samples: 0, covered: 0 }),
        }
    }

    /// True when `v` has a passable edge to a passable node (or is the only node).
    fn can_move_on<C: RouteCost + ?Sized>(&self, v: NodeId, cost: &C) -> bool {
        self.nodes.len() == 1
            || self.half_edges(v).iter().any(|&(m, e)| {
                let edge = &self.edges[e as usize];
                cost.node_ok(&self.nodes[m as usize])
                    && cost.edge_cost(edge, edge.rise_from(v)).is_some_and(|c| c >= 0.0)
            })
    }

    fn summarize(&self, profile: &str, cost: f64, nodes: Vec<NodeId>, edges: Vec<EdgeId>) -> Route {
        let mut r = Route {
            profile: profile.to_string(),
            start: DVec3::ZERO,
            goal: DVec3::ZERO,
            nodes,
            edges,
            cost,
            length_m: 0.0,
            rise_m: 0.0,
            ascent_m: 0.0,
            descent_m: 0.0,
            steps_up: 0,
            steps_down: 0,
            max_step_m: 0.0,
            max_grade: 0.0,
            min_clearance_m: f64::INFINITY,
            narrowest: DVec3::ZERO,
            gap_edges: 0,
        };
        for (k, &e) in r.edges.iter().enumerate() {
            let edge = &self.edges[e as usize];
            let rise = edge.rise_from(r.nodes[k]);
            r.length_m += edge.length_m;
            if rise > 0.0 {
                r.ascent_m += rise;
            } else {
                r.descent_m -= rise;
            }
            if edge.kind == EdgeKind::Step {
                if rise > 0.0 {
                    r.steps_up += 1;
                } else {
                    r.steps_down += 1;
                }
                r.max_step_m = r.max_step_m.max(edge.step_m);
            } else {
                r.max_grade = r.max_grade.max(edge.grade);
            }
            r.min_clearance_m = r.min_clearance_m.min(edge.clearance_m);
            r.gap_edges += usize::from(edge.over_gap);
        }
        if let (Some(&a), Some(&b)) = (r.nodes.first(), r.nodes.last()) {
            let (pa, pb) = (self.nodes[a as usize].position, self.nodes[b as usize].position);
            r.start = pa;
            r.goal = pb;
            r.rise_m = pb.z - pa.z;
        }
        if let Some(&v) = r.nodes.iter().min_by(|&&a, &&b| {
            self.nodes[a as usize].radius_m.total_cmp(&self.nodes[b as usize].radius_m)
        }) {
            let node = &self.nodes[v as usize];
            r.min_clearance_m = r.min_clearance_m.min(node.radius_m);
            r.narrowest = node.position;
        }
        if !r.min_clearance_m.is_finite() {
            r.min_clearance_m = 0.0;
        }
        r
    }

    /// The NoRoute error: the parts of the graph `cost` can reach from each end, and,
    /// when the graph joins them anyway, what blocks the way.
    fn no_route<C: RouteCost + ?Sized>(&self, s: NodeId, t: NodeId, cost: &C) -> Error {
        let n = self.nodes.len() as NodeId;
        let (s, t) = (s.min(n.saturating_sub(1)), t.min(n.saturating_sub(1)));
        let labels = self.passable_components(cost);
        let info = |v: NodeId| {
            let l = labels[v as usize];
            let members = (0..n).filter(|&u| labels[u as usize] == l);
            Box::new(self.describe(l, members))
        };
        let (start, goal) = (info(s), info(t));
        let barrier = if self.nodes.get(s as usize).map(|x| x.component)
            == self.nodes.get(t as usize).map(|x| x.component)
        {
            self.barrier(s, t, cost)
        } else {
            None
        };
        Error::NoRoute { profile: cost.name().to_string(), start, goal, barrier }
    }

    /// Components of the part of the graph `cost` lets a body walk, numbered by their
    /// lowest node id.
    fn passable_components<C: RouteCost + ?Sized>(&self, cost: &C) -> Vec<u32> {
        let n = self.nodes.len();
        let mut label = vec![u32::MAX; n];
        let mut next = 0u32;
        let mut queue = VecDeque::new();
        for v0 in 0..n {
            if label[v0] != u32::MAX {
                continue;
            }
            label[v0] = next;
            if cost.node_ok(&self.nodes[v0]) {
                queue.push_back(v0 as NodeId);
            }
            while let Some(v) = queue.pop_front() {
                for &(m, e) in self.half_edges(v) {
                    let edge = &self.edges[e as usize];
                    if label[m as usize] != u32::MAX || !cost.node_ok(&self.nodes[m as usize]) {
                        continue;
                    }
                    if cost.edge_cost(edge, edge.rise_from(v)).is_some_and(|c| c >= 0.0) {
                        label[m as usize] = next;
                        queue.push_back(m);
                    }
                }
            }
            next += 1;
        }
        label
    }

    /// What `cost` cannot pass on the way from `s` to `t` that has the fewest such
    /// places (each costs as much as a long walk round).
    fn barrier<C: RouteCost + ?Sized>(&self, s: NodeId, t: NodeId, cost: &C) -> Option<String> {
        let relaxed = Relaxed { graph: self, cost };
        let (_, nodes, edges) = astar(self, s, t, &relaxed)?;
        let w = cost.half_width_m();
        let mut narrow: Option<(f64, DVec3)> = None;
        let mut n_narrow = 0;
        let (mut n_steps, mut max_step) = (0, 0.0f64);
        let mut stairs: Vec<usize> = Vec::new();
        let (mut n_slopes, mut max_grade) = (0, 0.0f64);
        let mut other = 0;
        let mut note_narrow = |c: f64, p: DVec3| {
            n_narrow += 1;
            if narrow.is_none_or(|(b, _)| c < b) {
                narrow = Some((c, p));
            }
        };
        for &v in &nodes {
            let node = &self.nodes[v as usize];
            if !cost.node_ok(node) {
                note_narrow(node.radius_m, node.position);
            }
        }
        for (k, &e) in edges.iter().enumerate() {
            let edge = &self.edges[e as usize];
            if cost.edge_cost(edge, edge.rise_from(nodes[k])).is_some() {
                continue;
            }
            if edge.kind == EdgeKind::Step {
                n_steps += 1;
                max_step = max_step.max(edge.step_m);
                if let Some(s) = edge.stair {
                    if !stairs.contains(&s) {
                        stairs.push(s);
                    }
                }
            } else if edge.clearance_m < w {
                let mid = (self.nodes[edge.a as usize].position
                    + self.nodes[edge.b as usize].position)
                    * 0.5;
                note_narrow(edge.clearance_m, mid);
            } else if edge.grade > 0.0 {
                n_slopes += 1;
                max_grade = max_grade.max(edge.grade);
            } else {
                other += 1;
            }
        }
        let mut parts = Vec::new();
        if let Some((c, p)) = narrow {
            parts.push(format!(
                "{n_narrow} spots narrower than its half-width of {w:.2} m (narrowest {c:.2} m \
                 free half-width, at ({:.2}, {:.2}, {:.2}))",
                p.x, p.y, p.z
            ));
        }
        if n_steps > 0 {
            let named: Vec<String> =
                stairs.iter().filter_map(|&s| self.stairs.get(s)).map(|s| s.to_string()).collect();
            let on =
                if named.is_empty() { String::new() } else { format!(" on {}", named.join(", ")) };
            parts.push(format!("{n_steps} steps (up to {max_step:.2} m){on}"));
        }
        if n_slopes > 0 {
            parts.push(format!(
                "{n_slopes} edges too steep (up to 1:{:.1})",
                if max_grade > 0.0 { 1.0 / max_grade } else { f64::INFINITY }
            ));
        }
        if other > 0 {
            parts.push(format!("{other} edges its cost model refuses"));
        }
        (!parts.is_empty()).then(|| {
            format!(
                "the graph joins them, but its least blocked way between them ({:.1} m) has {}",
                self.path_length(&edges),
                parts.join(", ")
            )
        })
    }

    fn path_length(&self, edges: &[EdgeId]) -> f64 {
        edges.iter().map(|&e| self.edges[e as usize].length_m).sum()
    }
}

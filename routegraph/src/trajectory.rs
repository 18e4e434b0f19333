//! The target walking trajectory S^0: the route turned into a smooth line on the walk
//! surfaces, inside the clearance cylinders.
//!
//! 1. Each route node's disc is its cylinder shrunk by the body's half-width plus a
//!    margin where the way is wide enough (people keep off walls; the body sways and
//!    swings its arms about the line), by less where it is not, and kept within the
//!    node's margin to the edge of its level surface (so the line does not cut across a
//!    step it does not walk, or off a platform).
//! 2. The string is pulled taut through the chain of discs (a funnel algorithm): corners
//!    are cut where the clearance allows. Up or down a stair the graph knows, the portal
//!    of an edge across a riser is that riser's nosing (less the half-width and margin at
//!    each end), and a tread node's region is the strip across the flight, so that the
//!    line runs straight up the flight wherever the lattice put the treads' nodes.
//! 3. The taut line is resampled, smoothed by a Catmull-Rom spline through the samples,
//!    and resampled again at a regular spacing.
//! 4. Each point is kept inside the disc of the route node it belongs to, and put on the
//!    walk surface there (z = the support height). Where no surface is found, the point
//!    falls back to that node's position.
//! 5. Where two consecutive points lie across a level change that the route's edges there
//!    do not cross (the corner of a ramp's open side, cut by the taut string), the discs of
//!    their nodes halve and the line is drawn again; where it still does after a few
//!    rounds, the line runs through those nodes, along the route.

use glam::{DVec2, DVec3};
use pointenv::{ObstacleQuery, WalkSurface};
use serde::{Deserialize, Serialize};
use splines::{Interpolation, Key, Spline};

use crate::crossing::{crossing, least_drop};
use crate::error::{Error, Result};
use crate::funnel;
use crate::graph::{EdgeKind, NodeId, RouteGraph};
use crate::search::Route;
use crate::standing;

/// Parameters of the target trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrajectoryParams {
    /// Spacing of the trajectory points (m). Default 0.35: half a step.
    pub spacing_m: f64,
    /// Whether to smooth the taut line (Catmull-Rom). Default true.
    pub smooth: bool,
    /// Samples of the spline per spacing, for measuring its length. Default 8.
    pub spline_samples: usize,
    /// Clearance kept beyond the body's half-width where the way is wide enough (m).
    /// Default [`DEFAULT_MARGIN_M`]. Where a node's clearance leaves less than this beyond
    /// the half-width, the line keeps to the middle of what is left (see
    /// [`disc_radius`]): it never comes nearer an obstacle than the half-width.
    pub margin_m: f64,
}

/// Default [`TrajectoryParams::margin_m`] (m). People walking keep clear of walls when
/// they can: pedestrians keep about 0.45 m (18 in) from a wall (Fruin 1971, *Pedestrian
/// Planning and Design*, the "edge effect"), and the walking body sways about its line by
/// ±2–3 cm at the pelvis (Saunders, Inman & Eberhart 1953, *J. Bone Joint Surg.* 35-A)
/// with its hands swinging a few centimetres outwards. 0.15 m is chosen well below
/// Fruin's figure so that the line still keeps its full margin in corridors from about
/// 0.85 m wide (twice an adult's 0.275 m half-width plus the margin).
pub const DEFAULT_MARGIN_M: f64 = 0.15;

impl Default for TrajectoryParams {
    fn default() -> Self {
        Self { spacing_m: 0.35, smooth: true, spline_samples: 8, margin_m: DEFAULT_MARGIN_M }
    }
}

/// Radius of a route node's disc for a body of half-width `w` keeping `margin` more where
/// there is room: the node's clearance `radius` less `w + margin`, but where that leaves
/// less than half of the slack `radius − w`, half the slack (a door just wider than the
/// body is passed through its middle half, not along a jamb). Never negative.
pub fn disc_radius(radius: f64, w: f64, margin: f64) -> f64 {
    let slack = (radius - w).max(0.0);
    (radius - w - margin).max(0.5 * slack).min(slack)
}

/// The target trajectory S^0 = {s_k}: points on the walk surfaces at a regular spacing,
/// for the walker to follow.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// The points s_k, on the walk surfaces (m).
    pub points: Vec<DVec3>,
    /// For each point, the route node whose cylinder holds it.
    pub nodes: Vec<NodeId>,
    /// For each point, the clearance there (m): the free half-width, capped at the graph's
    /// [`max_radius_m`](crate::GraphParams::max_radius_m).
    pub clearance_m: Vec<f64>,
    /// The spacing asked for (m).
    pub spacing_m: f64,
}

impl Trajectory {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when there is no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Length of the polyline through the points (m, 3D).
    pub fn length_m(&self) -> f64 {
        self.points.windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    /// Length of the polyline through the points, horizontally (m).
    pub fn horizontal_length_m(&self) -> f64 {
        self.points.windows(2).map(|w| w[0].truncate().distance(w[1].truncate())).sum()
    }

    /// Least clearance along it (m); 0 when empty.
    pub fn min_clearance_m(&self) -> f64 {
        let m = self.clearance_m.iter().copied().fold(f64::INFINITY, f64::min);
        if m.is_finite() {
            m
        } else {
            0.0
        }
    }

    /// The trajectory of `route` on `graph`, over environment `env`, for a body of
    /// half-width `half_width_m`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a spacing or half-width out of range, or a route
    /// with nodes not in `graph`.
    ///
    /// # Example
    ///
    /// ```
    /// use glam::DVec3;
    /// use pointenv::{EnvironmentBuilder, PointCloud};
    /// use routegraph::{GraphParams, RouteProfile, RouteGraph, SearchOptions, Trajectory, TrajectoryParams};
    ///
    /// let pts = (0..250)
    ///     .flat_map(|i| (0..100).map(move |j| DVec3::new(i as f64 * 0.02, j as f64 * 0.02, 0.0)))
    ///     .collect();
    /// let env = EnvironmentBuilder::default().build(&PointCloud::from_positions(pts))?;
    /// let graph = RouteGraph::build(&env, &GraphParams::default())?;
    /// let walker = RouteProfile::adult();
    /// let (a, b) = (DVec3::new(0.5, 0.6, 0.0), DVec3::new(4.5, 1.4, 0.0));
    /// let route = graph.route(a, b, &walker, &SearchOptions::default())?;
    /// let s0 = Trajectory::from_route(&env, &graph, &route, walker.half_width_m, &TrajectoryParams::default())?;
    /// // A straight line across the open floor, every 0.35 m.
    /// assert!((s0.length_m() - a.distance(b)).abs() < 0.05);
    /// assert!(s0.points.windows(2).all(|w| w[0].distance(w[1]) < 0.36));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_route<W>(
        env: &W,
        graph: &RouteGraph,
        route: &Route,
        half_width_m: f64,
        params: &TrajectoryParams,
    ) -> Result<Self>
    where
        W: WalkSurface + ObstacleQuery + ?Sized,
    {
        let spacing = params.spacing_m;
        if !(spacing.is_finite() && spacing >= 0.01) {
            return Err(Error::InvalidParameter {
                name: "spacing_m",
                value: spacing,
                reason: "must be finite and at least 0.01 m",
            });
        }
        if !(half_width_m.is_finite() && half_width_m >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "half_width_m",
                value: half_width_m,
                reason: "must be finite and ≥ 0",
            });
        }
        if !(params.margin_m.is_finite() && params.margin_m >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "margin_m",
                value: params.margin_m,
                reason: "must be finite and ≥ 0",
            });
        }
        if let Some(&bad) = route.nodes.iter().find(|&&v| graph.node(v).is_none()) {
            return Err(Error::InvalidParameter {
                name: "route.nodes",
                value: f64::from(bad),
                reason: "names a node that is not in the graph",
            });
        }
        let mut ctx = Ctx::new(env, graph, route, half_width_m, params.margin_m);
        let mut traj = Trajectory { spacing_m: spacing, ..Self::default() };
        if ctx.centres.is_empty() {
            return Ok(traj);
        }
        let start = ctx.end_point(route.start, 0);
        let goal = ctx.end_point(route.goal, ctx.centres.len() - 1);
        // 5. Where the line crosses a level change the route does not (a corner cut across
        //    a ramp's side), the discs of the nodes there shrink and the line is drawn
        //    again; where it still does, it follows the route's nodes there.
        let mut line = ctx.line(start, goal, params);
        for _ in 0..SHRINK_ROUNDS {
            let cut = ctx.cut_corners(route, &line);
            if cut.is_empty() {
                break;
            }
            for k in cut {
                ctx.rho[k] *= 0.5;
            }
            line = ctx.line(start, goal, params);
        }
        let cut = ctx.cut_corners(route, &line);
        if !cut.is_empty() {
            line = ctx.through_nodes(line, &cut);
        }
        for (node_k, p) in line {
            let v = route.nodes[node_k];
            let gp = graph.params();
            let c = env.clearance(p, gp.foot_height_m, gp.body_height_m, gp.max_radius_m);
            traj.points.push(p);
            traj.nodes.push(v);
            traj.clearance_m.push(if c.is_finite() { c.clamp(0.0, gp.max_radius_m) } else { 0.0 });
        }
        Ok(traj)
    }
}

/// Times the discs halve where the line cuts a corner the route does not, before the line
/// runs through the route's nodes there.
const SHRINK_ROUNDS: usize = 4;

/// What the trajectory needs of the route.
struct Ctx<'a, W: ?Sized> {
    env: &'a W,
    graph: &'a RouteGraph,
    /// Node positions.
    pos: Vec<DVec3>,
    /// Node positions, horizontally.
    centres: Vec<DVec2>,
    /// Disc radii: cylinder less half-width and margin ([`disc_radius`]), within the
    /// node's margin to its surface's edge.
    rho: Vec<f64>,
    /// Height range a point in node k's disc may take: the largest rise of the route's
    /// edges at k, plus the slope across the disc.
    reach: Vec<f64>,
    /// For each route edge k → k+1 up or down a stair's riser: the portal on its nosing,
    /// `(left, right)` walking from k, kept half a body width from the nosing's ends.
    risers: Vec<Option<(DVec2, DVec2)>>,
    /// For a node on a stair tread: the nosing's direction and how far across the flight
    /// a point may lie from it (its clearance less the half-width); along the flight it
    /// keeps within the disc, so on the tread.
    across: Vec<Option<(DVec2, f64)>>,
    /// The level change each route edge k → k+1 crosses ([`crossing`]), measured the
    /// first time step 5 asks for it: the rounds ask for the same edges again.
    edge_change: Vec<std::cell::OnceCell<f64>>,
}

impl<'a, W: WalkSurface + ObstacleQuery + ?Sized> Ctx<'a, W> {
    fn new(env: &'a W, graph: &'a RouteGraph, route: &Route, w: f64, margin: f64) -> Self {
        let nodes: Vec<_> = route.nodes.iter().filter_map(|&v| graph.node(v)).collect();
        let pos: Vec<DVec3> = nodes.iter().map(|n| n.position).collect();
        let centres = pos.iter().map(|p| p.truncate()).collect();
        let rho = nodes
            .iter()
            .map(|n| disc_radius(n.radius_m, w, margin).min(n.margin_m).clamp(0.0, n.radius_m))
            .collect();
        let gp = graph.params();
        let cap = gp.max_step_m + gp.height_tolerance_m;
        let reach = (0..nodes.len())
            .map(|k| {
                let mut r = nodes[k].grade() * nodes[k].radius_m;
                if k > 0 {
                    r = r.max((pos[k].z - pos[k - 1].z).abs());
                }
                if k + 1 < pos.len() {
                    r = r.max((pos[k + 1].z - pos[k].z).abs());
                }
                (r + 0.03).min(cap)
            })
            .collect();
        let risers: Vec<_> = (0..pos.len().saturating_sub(1))
            .map(|k| riser_portal(graph, route, k, pos[k], pos[k + 1], w, margin))
            .collect();
        let across = (0..pos.len())
            .map(|k| {
                let (l, r) = [k.checked_sub(1), Some(k)]
                    .into_iter()
                    .flatten()
                    .find_map(|e| risers.get(e).copied().flatten())?;
                let t = (r - l).try_normalize()?;
                Some((t, disc_radius(nodes[k].radius_m, w, margin)))
            })
            .collect();
        let edge_change = vec![std::cell::OnceCell::new(); pos.len().saturating_sub(1)];
        Self { env, graph, pos, centres, rho, reach, risers, across, edge_change }
    }

    /// Steps 2–4: the taut line through the discs, smoothed, resampled, each point with
    /// the route node it belongs to, on the surface.
    fn line(&self, start: DVec2, goal: DVec2, params: &TrajectoryParams) -> Vec<(usize, DVec3)> {
        let end = self.centres.len() - 1;
        // A start between lattice nodes is often inside the next node's disc too; the
        // portal between the two (clamped to their centres) may then lie behind it, and the
        // line would set off backwards (issue 15: from (0.5, 1.0) S^0's second point was
        // behind the start). From inside a disc the line may run straight to that disc's
        // far portal. (At the goal a portal beyond it bends nothing: the funnel only keeps
        // the line on the portals' sides as seen from its last corner.)
        let mut first = 0;
        while first < end && self.passes_inside(start, first) {
            first += 1;
        }
        let mut portals = Vec::with_capacity(end - first + 2);
        portals.push((start, start));
        for k in first..end {
            portals.push(self.risers[k].unwrap_or_else(|| {
                funnel::portal(self.centres[k], self.rho[k], self.centres[k + 1], self.rho[k + 1])
            }));
        }
        portals.push((goal, goal));
        let taut = funnel::pull(&portals);
        let spacing = params.spacing_m;
        let line = if params.smooth && taut.len() > 2 {
            let keys = resample(&taut, spacing);
            let dense = catmull_rom(&keys, params.spline_samples.clamp(1, 64));
            resample(&dense, spacing)
        } else {
            resample(&taut, spacing)
        };
        let mut out: Vec<(usize, DVec3)> = Vec::with_capacity(line.len());
        let mut k = first;
        let last = line.len().saturating_sub(1);
        for (i, q) in line.into_iter().enumerate() {
            let (node_k, p) = if i == 0 {
                (first, self.place(start, first))
            } else if i == last {
                (end, self.place(goal, end))
            } else {
                k = self.owner(q, k);
                (k, self.place(q, k))
            };
            if out.last().is_some_and(|l| l.1.distance(p) < 1e-9) {
                continue;
            }
            out.push((node_k, p));
        }
        out
    }

    /// `line` with its points owned by the nodes in `cut` (sorted) replaced by those
    /// nodes' positions: along the route itself there. Its ends stay.
    fn through_nodes(&self, line: Vec<(usize, DVec3)>, cut: &[usize]) -> Vec<(usize, DVec3)> {
        let mut out: Vec<(usize, DVec3)> = Vec::with_capacity(line.len() + cut.len());
        let last = line.len().saturating_sub(1);
        for (i, (k, p)) in line.into_iter().enumerate() {
            // the ends stay where the route was asked to start and end
            if i == 0 || i == last || cut.binary_search(&k).is_err() {
                out.push((k, p));
                continue;
            }
            // the nodes from the last one placed up to this one, each once
            let from = out.last().map_or(0, |&(j, _)| j + 1).min(k);
            for j in from..=k {
                if cut.binary_search(&j).is_ok()
                    && out.last().is_none_or(|&(placed, _)| placed != j)
                {
                    out.push((j, self.pos[j]));
                }
            }
        }
        out
    }

    /// The route nodes whose points the line joins across a level change that the route's
    /// own edges there do not cross (by more than [`least_drop`]): a corner cut across a
    /// ramp's side, or off a platform between two nodes that keep to it.
    fn cut_corners(&self, route: &Route, line: &[(usize, DVec3)]) -> Vec<usize> {
        let gp = self.graph.params();
        let least = least_drop(gp);
        let grade = |k: usize| self.graph.node(route.nodes[k]).map_or(0.0, |n| n.grade());
        let edge_change = |e: usize| {
            *self.edge_change[e].get_or_init(|| {
                let g = grade(e).max(grade(e + 1));
                crossing(self.env, self.pos[e], self.pos[e + 1], g).step
            })
        };
        let mut cut = Vec::new();
        for w in line.windows(2) {
            let ((ka, a), (kb, b)) = (w[0], w[1]);
            let (lo, hi) = (ka.min(kb), ka.max(kb));
            let g = grade(ka).max(grade(kb));
            if (b.z - a.z).abs() < least && g <= gp.flat_grade {
                continue;
            }
            let jump = crossing(self.env, a, b, g).step;
            if jump <= least {
                continue;
            }
            // the largest level change the route's own edges at these nodes cross
            let walked = (lo.saturating_sub(1)..=hi)
                .filter(|&e| e < self.edge_change.len())
                .map(edge_change)
                .fold(0.0, f64::max);
            if jump > walked + least {
                cut.extend(lo..=hi);
            }
        }
        cut.sort_unstable();
        cut.dedup();
        cut
    }

    /// `q` within node k's region: its disc, or on a tread the strip across the flight.
    fn inside(&self, q: DVec2, k: usize) -> bool {
        self.clamped(q, k).distance(q) < 1e-9
    }

    /// True when `q`, in node `k`'s disc, is also in the plain disc of route node `k + 1`
    /// on the same surface, with no riser between them: the line may leave node `k` out.
    fn passes_inside(&self, q: DVec2, k: usize) -> bool {
        self.risers[k].is_none()
            && self.across[k].is_none()
            && self.across[k + 1].is_none()
            && self.inside(q, k + 1)
            && match (self.surface(q, k), self.surface(q, k + 1)) {
                (Some(a), Some(b)) => (a - b).abs() < 1e-6,
                _ => false,
            }
    }

    /// `q` moved into node k's region (just inside, so that rounding cannot put it on the
    /// far side of the edge).
    fn clamped(&self, q: DVec2, k: usize) -> DVec2 {
        let c = self.centres[k];
        let rho = self.rho[k] * (1.0 - 1e-9);
        match self.across[k] {
            Some((t, half)) => {
                let d = q - c;
                let across = d.dot(t).clamp(-half.max(rho), half.max(rho));
                let along = d.dot(t.perp()).clamp(-rho, rho);
                c + across * t + along * t.perp()
            }
            None => {
                let d = q.distance(c);
                if d > rho && d > 0.0 {
                    c + (q - c) * (rho / d)
                } else {
                    q
                }
            }
        }
    }

    /// The route's requested end, if it lies in the end node's disc on a surface; else
    /// the node.
    fn end_point(&self, want: DVec3, k: usize) -> DVec2 {
        let xy = want.truncate();
        if want.is_finite() && self.inside(xy, k) && self.surface(xy, k).is_some() {
            xy
        } else {
            self.centres[k]
        }
    }

    /// The route node a point belongs to, searching ahead of `from`: the nearest whose
    /// disc holds it, else the nearest.
    fn owner(&self, q: DVec2, from: usize) -> usize {
        let hi = (from + 16).min(self.centres.len());
        let mut best_in: Option<(f64, usize)> = None;
        let mut best: (f64, usize) = (f64::INFINITY, from);
        for k in from..hi {
            let d = q.distance(self.centres[k]);
            if self.inside(q, k) && best_in.is_none_or(|b| d < b.0) {
                best_in = Some((d, k));
            }
            if d < best.0 {
                best = (d, k);
            }
        }
        best_in.map_or(best.1, |b| b.1)
    }

    /// Height of the walk surface at `xy` for node k, if there is one within reach.
    fn surface(&self, xy: DVec2, k: usize) -> Option<f64> {
        let z = self.pos[k].z;
        let r = self.reach[k];
        let body = self.graph.params().body_height_m;
        standing::stand(self.env, xy, z - r, z + r, body).map(|s| s.z)
    }

    /// `q` moved into node k's disc and put on the surface; node k's position if there is
    /// no surface there.
    fn place(&self, q: DVec2, k: usize) -> DVec3 {
        let q = self.clamped(q, k);
        match self.surface(q, k) {
            Some(z) if z >= self.pos[k].z - self.reach[k] - 1e-9 => DVec3::new(q.x, q.y, z),
            _ => self.pos[k],
        }
    }
}

/// The portal of route edge k (nodes at `a` and `b`) when it crosses a riser of a stair the
/// graph knows: the nosing, less the half-width `w` at each end, as `(left, right)` walking
/// from `a`. Disc portals between tread nodes only a lattice spacing apart would bend the
/// line toward wherever the lattice put each tread's nodes; the nosing lets it run straight
/// up the flight.
fn riser_portal(
    graph: &RouteGraph,
    route: &Route,
    k: usize,
    a: DVec3,
    b: DVec3,
    w: f64,
    margin: f64,
) -> Option<(DVec2, DVec2)> {
    let edge = graph.edge(*route.edges.get(k)?)?;
    if edge.kind != EdgeKind::Step {
        return None;
    }
    let stair = graph.stairs().get(edge.stair?)?;
    let k = stair.riser_between(a, b)?;
    let [n0, n1] = stair.nosings[k];
    let (n0, n1) = (n0.truncate(), n1.truncate());
    let len = n0.distance(n1);
    // too short for the body: the discs decide
    if len - 2.0 * w < PORTAL_MIN_M {
        return None;
    }
    let t = (n1 - n0) / len;
    // The nosing's ends are the flight's sides: keep the margin from them where the flight
    // is wide enough, as on the level (the half-width less what `disc_radius` keeps).
    let keep = 0.5 * len - disc_radius(0.5 * len, w, margin);
    let (mut lo, mut hi) = (keep, len - keep);
    // A riser that turns the stair is crossed on the walking line or outside it, never at
    // the narrow end of a tapered tread, where the taut string would pull it: people walk
    // winders on a line 0.3–0.5 m from the inner edge (the stair's walking line), where
    // the goings are the ones the codes measure.
    let on_line = stair.turning.get(k).copied().unwrap_or(false);
    if let Some(wl) = stair.walking_line.get(k).filter(|_| on_line) {
        let s = (*wl - n0).dot(t).clamp(lo, hi);
        if s < 0.5 * len {
            lo = s;
        } else {
            hi = s;
        }
    }
    let (p, q) = (n0 + lo * t, n0 + hi * t);
    let u = (b - a).truncate();
    Some(if u.perp_dot(p - a.truncate()) >= u.perp_dot(q - a.truncate()) { (p, q) } else { (q, p) })
}

/// Shortest riser portal kept (m): below it the way up the stair is the nodes' discs.
const PORTAL_MIN_M: f64 = 0.05;

/// Points along `line` every `spacing` of arc length, its ends included (the last piece
/// may be shorter).
fn resample(line: &[DVec2], spacing: f64) -> Vec<DVec2> {
    let Some(&first) = line.first() else { return Vec::new() };
    let mut out = vec![first];
    let mut carry = 0.0; // arc length since the last output point
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = a.distance(b);
        if !(len > 0.0) {
            continue;
        }
        let mut t = spacing - carry;
        while t <= len {
            out.push(a.lerp(b, t / len));
            t += spacing;
        }
        carry = len - (t - spacing);
    }
    if let Some(&last) = line.last() {
        match out.last() {
            // Drop a stub shorter than a tenth of the spacing: the goal replaces it.
            Some(&p) if out.len() > 1 && p.distance(last) < spacing * 0.1 => {
                let n = out.len();
                out[n - 1] = last;
            }
            Some(&p) if p != last => out.push(last),
            _ => {}
        }
    }
    out
}

/// A Catmull-Rom spline through `keys` (uniform parameter, one unit per key), sampled
/// `per` times per key interval, ends included.
fn catmull_rom(keys: &[DVec2], per: usize) -> Vec<DVec2> {
    let n = keys.len();
    if n < 3 || keys.iter().any(|k| !k.is_finite()) {
        return keys.to_vec();
    }
    // Phantom keys beyond the ends, so that the first and last intervals can be sampled.
    let before = keys[0] * 2.0 - keys[1];
    let after = keys[n - 1] * 2.0 - keys[n - 2];
    let all: Vec<(f64, DVec2)> = std::iter::once((-1.0, before))
        .chain(keys.iter().enumerate().map(|(i, &k)| (i as f64, k)))
        .chain(std::iter::once((n as f64, after)))
        .collect();
    let axis = |f: fn(DVec2) -> f64| {
        Spline::from_vec(
            all.iter().map(|&(t, v)| Key::new(t, f(v), Interpolation::CatmullRom)).collect(),
        )
    };
    let (sx, sy) = (axis(|v| v.x), axis(|v| v.y));
    let mut out = Vec::with_capacity((n - 1) * per + 1);
    for i in 0..n - 1 {
        for j in 0..per {
            let t = i as f64 + j as f64 / per as f64;
            // `sample` returns None at the last key and outside the keys; t is finite and
            // inside here, but keep the key itself as the answer in any such case.
            match (sx.sample(t), sy.sample(t)) {
                (Some(x), Some(y)) if x.is_finite() && y.is_finite() => out.push(DVec2::new(x, y)),
                _ => out.push(keys[i]),
            }
        }
    }
    out.push(keys[n - 1]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_spaces_points_evenly_with_both_ends() {
        let line = [DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)];
        let r = resample(&line, 0.35);
        assert_eq!(r[0], DVec2::ZERO);
        assert_eq!(*r.last().unwrap(), DVec2::new(1.0, 1.0));
        // Arc-length spacing: consecutive points (except the last) 0.35 apart along the line.
        assert_eq!(r.len(), 7);
        assert!((r[1].x - 0.35).abs() < 1e-12);
        assert!((r[3] - DVec2::new(1.0, 0.05)).length() < 1e-12);
        assert_eq!(resample(&[], 0.3), Vec::<DVec2>::new());
        assert_eq!(resample(&[DVec2::ONE], 0.3), vec![DVec2::ONE]);
    }

    #[test]
    fn catmull_rom_passes_through_its_keys_and_never_gives_nan() {
        let keys: Vec<DVec2> = (0..6).map(|i| DVec2::new(i as f64, (i % 2) as f64)).collect();
        let d = catmull_rom(&keys, 4);
        assert_eq!(d.len(), 5 * 4 + 1);
        for (i, k) in keys.iter().enumerate() {
            assert!(d[i * 4].distance(*k) < 1e-9);
        }
        assert!(d.iter().all(|p| p.is_finite()));
        let bad = [DVec2::ZERO, DVec2::NAN, DVec2::ONE];
        assert_eq!(catmull_rom(&bad, 4).len(), 3);
    }
}

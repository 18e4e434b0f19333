//! Building G_N from an environment, through the [`WalkSurface`] and [`ObstacleQuery`]
//! traits only.
//!
//! 1. **Nodes.** The walk surfaces are sampled on a square lattice
//!    ([`WalkSurface::surface_samples`], every [`GraphParams::spacing_m`]). Where one
//!    column holds several surfaces less than body height apart, only one can be stood on:
//!    a scanned surface beats a bridged guess, between guesses the one with scanned
//!    evidence nearest wins, between scanned ones the upper (the floor under a table is
//!    dropped; so is a stair tread that the scan model continued over or under its
//!    neighbours). A region the lattice missed altogether (a tread whose scanned part lies
//!    between lattice points) is sampled finer until it has nodes, and a stair with treads
//!    shallower than the spacing or a flight narrower than four spacings gets rows of nodes
//!    in the middle of each tread (`stair_nodes`). Each node's cylinder radius is the
//!    clearance there; a narrow lattice node moves, within its lattice cell, up the
//!    clearance to the middle of its passage, so that doors are measured at their middle.
//! 2. **Gradients.** Each node's surface gradient is fitted over its neighbours on the same
//!    region.
//! 3. **Edges.** Nodes within [`GraphParams::link_radius`] of each other (the straight,
//!    diagonal and knight's-move lattice neighbours) are joined when the level change
//!    between them that the slope of their surfaces does not explain is at most
//!    [`GraphParams::max_step_m`] (a step if at least [`GraphParams::step_min_m`]), and
//!    the straight way between them is free of obstacles: its free half-width is the least
//!    clearance at its ends and, where an obstacle could come nearer, at its middle. A
//!    surface must lie under the middle, unless the surfaces on both sides continue into
//!    each other without a step: then the edge crosses a strip the scan missed, and is
//!    marked [`Edge::over_gap`]. A way that leaves a ramp by its open side is no edge,
//!    whatever the heights at its ends: the drop there grows along the side (`off_side`).
//! 4. **Gaps.** Parts that no way without steps joins are joined across longer strips the
//!    scan missed (a blind spot under a scanner), up to [`GraphParams::max_gap_m`], where
//!    nothing was seen below the strip (a hole would show the floor under it).
//! 5. **Margins, components, landmarks.** Each node's distance to the edge of its level
//!    surface (the trajectory keeps within it); the connected components; and the
//!    landmark distances that sharpen the search's heuristic.

use std::time::Instant;

use glam::{DVec2, DVec3};
use pointenv::{
    BuildingFeatures, EnvironmentBuilder, ObstacleQuery, RegionId, Stair, SurfaceSample,
    WalkSurface,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::crossing::{crossing, least_drop};
use crate::error::{Error, Result};
use crate::graph::{Edge, EdgeKind, GraphStats, Node, NodeId, RouteGraph, StairInfo};
use crate::grid::NodeGrid;
use crate::landmarks::Landmarks;
use crate::shortest::{shortest_paths, Settle};
use crate::standing::{self, SAME_SURFACE_M as SAME};

/// Parameters of the graph build. Every field has a documented default suited to indoor
/// scans in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GraphParams {
    /// Node spacing on the walk surfaces (m). Default 0.25.
    pub spacing_m: f64,
    /// Edges join nodes up to this many spacings apart horizontally. Default 2.3: the
    /// 16-neighbour lattice (straight, diagonal, knight's move), whose paths are at most
    /// about 3 % longer than straight lines.
    pub link_spacings: f64,
    /// Largest level change an edge may have (m), up or down: the graph keeps every step
    /// some body may take, and each route profile refuses what its own body cannot.
    /// Default 0.3: the riser a tall adult walks (0.30 × leg length, `dhm::capacity`, is
    /// 0.30 m for a 2 m man).
    pub max_step_m: f64,
    /// Height measurement tolerance added to every height comparison (m). Default 0.01.
    pub height_tolerance_m: f64,
    /// A level change between regions at least this high is a step (m). Default 0.03.
    pub step_min_m: f64,
    /// Surfaces less steep than this (rise over run) are level. Default 0.02 (1:50).
    pub flat_grade: f64,
    /// Obstacles are counted from this height above the surface (m): lower relief is
    /// stepped over. Default 0.25, as the environment model's foot height.
    pub foot_height_m: f64,
    /// Body height: obstacles are counted up to this height above the surface, and the
    /// cylinders are this tall (m). Default 2.0, as the environment model's head height.
    pub body_height_m: f64,
    /// Cylinder radii are capped here (m). Default 1.2.
    pub max_radius_m: f64,
    /// Clearance that counts as wide (m): edges whose ends guarantee this much room all
    /// along need no clearance check at their middle, and nodes with less are moved to
    /// the middle of their passage. Default 0.5: more than a wheelchair's half-width.
    pub wide_m: f64,
    /// Edges narrower than this are not made: no one passes there (m). Default 0.1.
    pub min_passage_m: f64,
    /// Longest strip the scan missed that an edge may bridge between parts of the graph
    /// that are not joined otherwise (m); 0 for none. Default 2.0, the environment
    /// model's own `bridge_gap_m`. See [`Edge::over_gap`].
    pub max_gap_m: f64,
    /// Steepest slope such a bridging edge may have (rise over run). Default 0.1.
    pub gap_grade: f64,
    /// Landmarks for the search heuristic (at most 8; 0 for none). Default 8.
    pub landmarks: usize,
}

impl Default for GraphParams {
    fn default() -> Self {
        Self {
            spacing_m: 0.25,
            link_spacings: 2.3,
            max_step_m: 0.3,
            height_tolerance_m: 0.01,
            step_min_m: 0.03,
            flat_grade: 0.02,
            foot_height_m: 0.25,
            body_height_m: 2.0,
            max_radius_m: 1.2,
            wide_m: 0.5,
            min_passage_m: 0.1,
            max_gap_m: 2.0,
            gap_grade: 0.1,
            landmarks: 8,
        }
    }
}

impl GraphParams {
    /// The defaults, with foot and body height taken from the environment model's
    /// parameters, so that the graph sees the same obstacles as the model.
    pub fn for_environment(env: &EnvironmentBuilder) -> Self {
        Self {
            foot_height_m: env.foot_height_m,
            body_height_m: env.head_height_m,
            ..Self::default()
        }
    }

    /// Horizontal reach of the edges (m).
    pub fn link_radius(&self) -> f64 {
        self.spacing_m * self.link_spacings
    }

    /// Checks every field.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first field out of range.
    pub fn validate(&self) -> Result<()> {
        let check = |name: &'static str, v: f64, lo: f64, hi: f64, reason: &'static str| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(Error::InvalidParameter { name, value: v, reason })
            }
        };
        check("spacing_m", self.spacing_m, 0.01, 10.0, "must be between 0.01 and 10 m")?;
        check("link_spacings", self.link_spacings, 1.0, 4.0, "must be between 1 and 4")?;
        check("max_step_m", self.max_step_m, 0.0, 1.0, "must be between 0 and 1 m")?;
        check("height_tolerance_m", self.height_tolerance_m, 0.0, 0.1, "must be 0–0.1 m")?;
        check("step_min_m", self.step_min_m, 0.001, 0.5, "must be between 0.001 and 0.5 m")?;
        check("flat_grade", self.flat_grade, 0.0, 1.0, "must be between 0 and 1")?;
        check("foot_height_m", self.foot_height_m, 0.0, 1.0, "must be between 0 and 1 m")?;
        check("body_height_m", self.body_height_m, 0.5, 4.0, "must be between 0.5 and 4 m")?;
        check("max_radius_m", self.max_radius_m, 0.05, 20.0, "must be between 0.05 and 20 m")?;
        check("wide_m", self.wide_m, 0.0, 20.0, "must be between 0 and 20 m")?;
        check("min_passage_m", self.min_passage_m, 0.0, 1.0, "must be between 0 and 1 m")?;
        check("max_gap_m", self.max_gap_m, 0.0, 10.0, "must be between 0 and 10 m")?;
        check("gap_grade", self.gap_grade, 0.0, 1.0, "must be between 0 and 1")?;
        if self.landmarks > 8 {
            return Err(Error::InvalidParameter {
                name: "landmarks",
                value: self.landmarks as f64,
                reason: "must be at most 8",
            });
        }
        if self.foot_height_m >= self.body_height_m {
            return Err(Error::InvalidParameter {
                name: "foot_height_m",
                value: self.foot_height_m,
                reason: "must be below body_height_m",
            });
        }
        Ok(())
    }
}

/// Stage timer: each lap records the seconds since the previous one.
struct Lap(Instant);

impl Lap {
    fn start() -> Self {
        Self(Instant::now())
    }

    fn lap(&mut self, stats: &mut GraphStats, stage: &str) {
        let now = Instant::now();
        stats.seconds.push((stage.to_string(), (now - self.0).as_secs_f64()));
        self.0 = now;
    }
}

/// A surface sample that became a node.
enum Sampled {
    /// The node, and the lattice position it was sampled at.
    Node(Node, DVec2),
    Covered,
    /// Clearance below `min_passage_m`: no edge could leave it, so it is no node.
    Cramped,
    Off,
}

impl RouteGraph {
    /// Builds G_N over the walk surfaces and obstacles of `env` (see the [module
    /// docs](crate::build) for the steps); the edges between the surfaces of one of its
    /// [`stairs`](BuildingFeatures::stairs) (treads and the floors at both ends) are marked
    /// with that stair ([`Edge::stair`]), so that routes and errors can name it. `env` must
    /// be `Sync`: the nodes are sampled and their clearances measured on rayon's threads.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for parameters out of range; [`Error::EmptyGraph`] when
    /// no surface sample is left to stand on.
    ///
    /// # Example
    ///
    /// ```
    /// use glam::DVec3;
    /// use pointenv::{EnvironmentBuilder, PointCloud};
    /// use routegraph::{GraphParams, RouteGraph};
    ///
    /// // A 4 m × 2 m floor, sampled every 2 cm.
    /// let pts = (0..200)
    ///     .flat_map(|i| (0..100).map(move |j| DVec3::new(i as f64 * 0.02, j as f64 * 0.02, 0.0)))
    ///     .collect();
    /// let env = EnvironmentBuilder::default().build(&PointCloud::from_positions(pts))?;
    /// let graph = RouteGraph::build(&env, &GraphParams::default())?;
    /// assert!(graph.nodes().len() > 100);
    /// assert_eq!(graph.components().len(), 1);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn build<W>(env: &W, params: &GraphParams) -> Result<Self>
    where
        W: WalkSurface + ObstacleQuery + BuildingFeatures + Sync + ?Sized,
    {
        let stairs = env.stairs();
        params.validate()?;
        let mut stats = GraphStats::default();
        let mut clock = Lap::start();

        // 1. Nodes.
        let samples = env.surface_samples(params.spacing_m);
        stats.samples = samples.len();
        let mut sampled: Vec<Sampled> =
            samples.par_iter().map(|s| sample(env, s, params, true)).collect();
        clock.lap(&mut stats, "nodes");
        sampled.extend(missing_regions(env, &samples, &sampled, params));
        clock.lap(&mut stats, "missing");
        sampled.extend(stair_nodes(env, stairs, params));
        clock.lap(&mut stats, "stair nodes");
        drop(samples);
        let mut nodes = Vec::with_capacity(sampled.len());
        let mut lattice = Vec::with_capacity(sampled.len());
        for s in sampled {
            match s {
                Sampled::Node(n, xy) => {
                    nodes.push(n);
                    lattice.push(xy);
                }
                Sampled::Covered => stats.covered += 1,
                Sampled::Cramped => stats.cramped += 1,
                Sampled::Off => stats.off_surface += 1,
            }
        }
        if nodes.is_empty() {
            return Err(Error::EmptyGraph { samples: stats.samples, covered: stats.covered });
        }
        let link = params.link_radius();
        let xy: Vec<DVec2> = nodes.iter().map(|n| n.position.truncate()).collect();
        let (grid, order) = NodeGrid::build(&xy, link);
        let mut nodes: Vec<Node> = order.iter().map(|&i| nodes[i as usize]).collect();
        let lattice: Vec<DVec2> = order.iter().map(|&i| lattice[i as usize]).collect();
        drop(xy);

        // 2. Gradients.
        let gradients: Vec<DVec2> =
            (0..nodes.len()).into_par_iter().map(|i| gradient(&nodes, &grid, i, link)).collect();
        for (n, g) in nodes.iter_mut().zip(gradients) {
            n.gradient = g;
        }
        clock.lap(&mut stats, "gradients");

        // 3. Edges.
        let per_node: Vec<Vec<Edge>> = (0..nodes.len())
            .into_par_iter()
            .map(|i| edges_of(env, &nodes, &lattice, &grid, i, params))
            .collect();
        let mut edges: Vec<Edge> = per_node.into_iter().flatten().collect();
        mark_stairs(&mut edges, stairs);
        clock.lap(&mut stats, "edges");
        if params.max_gap_m > link {
            let gaps = gap_edges(env, &nodes, &lattice, &grid, &edges, params);
            edges.extend(gaps);
        }
        clock.lap(&mut stats, "gaps");

        // 4. Adjacency, margins, components.
        let (adj_start, adj) = adjacency(nodes.len(), &edges);
        let mut graph = RouteGraph {
            params: *params,
            nodes,
            edges,
            adj_start,
            adj,
            grid,
            components: Vec::new(),
            landmarks: Landmarks::default(),
            stats: GraphStats::default(),
            stairs: stairs.iter().map(StairInfo::of).collect(),
        };
        margins(&mut graph, &lattice);
        clock.lap(&mut stats, "margins");
        components(&mut graph);
        clock.lap(&mut stats, "components");
        graph.landmarks = Landmarks::build(&graph, params.landmarks);
        clock.lap(&mut stats, "landmarks");
        stats.nodes = graph.nodes.len();
        stats.edges = graph.edges.len();
        stats.step_edges = graph.edges.iter().filter(|e| e.kind == EdgeKind::Step).count();
        stats.sloped_edges = graph.edges.iter().filter(|e| e.kind == EdgeKind::Sloped).count();
        stats.components = graph.components.len();
        clock.lap(&mut stats, "stats");
        graph.stats = stats;
        Ok(graph)
    }
}

/// Marks each edge between two different surfaces of one stair with the stair.
fn mark_stairs(edges: &mut [Edge], stairs: &[Stair]) {
    if stairs.is_empty() {
        return;
    }
    // Region → the stairs it is part of (a floor may be the foot of several).
    let mut of_region: std::collections::HashMap<RegionId, Vec<usize>> = Default::default();
    for (k, s) in stairs.iter().enumerate() {
        for &r in s.treads.iter().chain([&s.bottom, &s.top]) {
            of_region.entry(r).or_default().push(k);
        }
    }
    for e in edges.iter_mut() {
        let [ra, rb] = e.regions;
        if ra == rb {
            continue;
        }
        let (Some(sa), Some(sb)) = (of_region.get(&ra), of_region.get(&rb)) else { continue };
        e.stair = sa.iter().find(|k| sb.contains(k)).copied();
    }
}

/// Turns one surface sample into a node: on the surface that support reports there, if it
/// can be stood on ([`standing`]), with its clearance; if `centre`, a narrow node is moved
/// (within its lattice cell) to where the clearance is largest, so that a door or a gap is
/// measured at its middle.
fn sample<W>(env: &W, s: &SurfaceSample, p: &GraphParams, centre: bool) -> Sampled
where
    W: WalkSurface + ObstacleQuery + ?Sized,
{
    if !s.position.is_finite() {
        return Sampled::Off;
    }
    let xy = s.position.truncate();
    let body = p.body_height_m;
    let own = match standing::own(env, xy, s.position.z, Some(s.region), body) {
        None => return Sampled::Off,
        Some(Err(())) => return Sampled::Covered,
        Some(Ok(own)) => own,
    };
    let clearance = |q: DVec3, cap: f64| {
        let r = env.clearance(q, p.foot_height_m, body, cap);
        if r.is_finite() {
            r.clamp(0.0, cap)
        } else {
            0.0
        }
    };
    let mut at = DVec3::new(xy.x, xy.y, own.z);
    let mut bridged = own.bridged;
    let mut radius = clearance(at, p.max_radius_m);
    if radius < p.min_passage_m {
        // Against a wall or in a gap no one passes: an isolated node would count as a part
        // of the building of its own and catch starts and goals that snap to it.
        return Sampled::Cramped;
    }
    if centre && radius < p.wide_m {
        // Move up the clearance: along its gradient (away from the nearest obstacle), to
        // where the other side starts to close in, within the lattice cell. The clearance
        // changes by at most the distance moved, so the queries can be capped.
        let h = 0.01;
        let cx = clearance(at + DVec3::X * h, radius + 2.0 * h);
        let cy = clearance(at + DVec3::Y * h, radius + 2.0 * h);
        let g = DVec2::new(cx - radius, cy - radius);
        if g.length() > 0.2 * h {
            let dir = g.normalize();
            // Longest move along `dir` that stays in the cell.
            let reach = p.spacing_m * 0.5;
            let off = at.truncate() - xy;
            let t_max =
                [(dir.x, off.x), (dir.y, off.y)]
                    .iter()
                    .map(|&(d, o)| {
                        if d.abs() < 1e-9 {
                            f64::INFINITY
                        } else {
                            ((reach * d.signum()) - o) / d
                        }
                    })
                    .fold(f64::INFINITY, f64::min)
                    .clamp(0.0, reach);
            let f = |t: f64| {
                let q = at.truncate() + dir * t;
                clearance(DVec3::new(q.x, q.y, at.z), radius + t + 0.01)
            };
            let phi = 0.5 * (5f64.sqrt() - 1.0);
            let fe = f(t_max);
            let (mut t1, mut f1, mut t2, mut f2) = (t_max, fe, t_max, fe);
            if fe < radius + t_max - 1e-3 {
                // The other side closes in before the cell's edge: golden-section search.
                let (mut lo, mut hi) = (0.0, t_max);
                t1 = hi - phi * (hi - lo);
                t2 = lo + phi * (hi - lo);
                (f1, f2) = (f(t1), f(t2));
                for _ in 0..4 {
                    if f1 < f2 {
                        lo = t1;
                        (t1, f1) = (t2, f2);
                        t2 = lo + phi * (hi - lo);
                        f2 = f(t2);
                    } else {
                        hi = t2;
                        (t2, f2) = (t1, f1);
                        t1 = hi - phi * (hi - lo);
                        f1 = f(t1);
                    }
                }
            }
            // The best point evaluated; its clearance is exact (the caps never bind).
            let (t, c) = [(t_max, fe), (t1, f1), (t2, f2)]
                .into_iter()
                .fold((0.0, radius), |b, x| if x.1 > b.1 { x } else { b });
            if t > 1e-3 {
                let q = at.truncate() + dir * t;
                if let Some(Ok(su)) = standing::own(env, q, at.z, Some(own.region), body) {
                    if su.region == own.region {
                        (at, radius, bridged) = (DVec3::new(q.x, q.y, su.z), c, su.bridged);
                    }
                }
            }
        }
    }
    Sampled::Node(
        Node {
            position: at,
            region: own.region,
            radius_m: radius,
            margin_m: 0.0,
            gradient: DVec2::ZERO,
            bridged,
            component: 0,
        },
        xy,
    )
}

/// Nodes for the regions that got none from the lattice (a stair tread whose scanned part
/// falls between lattice points): the region is sampled finer, and its standable samples
/// with the most clearance become nodes, at least one per region, about a spacing apart.
fn missing_regions<W>(
    env: &W,
    samples: &[SurfaceSample],
    sampled: &[Sampled],
    p: &GraphParams,
) -> Vec<Sampled>
where
    W: WalkSurface + ObstacleQuery + Sync + ?Sized,
{
    let mut has: Vec<(u32, bool)> = samples.iter().map(|s| (s.region, false)).collect();
    for (h, s) in has.iter_mut().zip(sampled) {
        h.1 = matches!(s, Sampled::Node(..));
    }
    has.sort_unstable();
    has.dedup_by(|b, a| {
        if a.0 == b.0 {
            a.1 |= b.1;
            true
        } else {
            false
        }
    });
    let mut missing: Vec<u32> = has.iter().filter(|h| !h.1).map(|h| h.0).collect();
    let mut out = Vec::new();
    let mut sp = p.spacing_m * 0.5;
    for _ in 0..2 {
        if missing.is_empty() {
            break;
        }
        let fine: Vec<SurfaceSample> = env
            .surface_samples(sp)
            .into_iter()
            .filter(|s| missing.binary_search(&s.region).is_ok() && s.position.is_finite())
            .collect();
        // Standable candidates with their clearance.
        let mut cands: Vec<(u32, f64, SurfaceSample)> = fine
            .par_iter()
            .filter_map(|s| {
                let xy = s.position.truncate();
                let own =
                    standing::own(env, xy, s.position.z, Some(s.region), p.body_height_m)?.ok()?;
                let at = DVec3::new(xy.x, xy.y, own.z);
                let c = env.clearance(at, p.foot_height_m, p.body_height_m, p.max_radius_m);
                (c.is_finite() && own.region == s.region).then_some((s.region, c, *s))
            })
            .collect();
        cands.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.total_cmp(&a.1)));
        let mut chosen: Vec<SurfaceSample> = Vec::new();
        let mut start = 0;
        while start < cands.len() {
            let region = cands[start].0;
            let end = start + cands[start..].iter().take_while(|c| c.0 == region).count();
            let first = chosen.len();
            for c in &cands[start..end] {
                let q = c.2.position.truncate();
                if chosen[first..]
                    .iter()
                    .all(|o| o.position.truncate().distance(q) >= p.spacing_m * 0.8)
                {
                    chosen.push(c.2);
                }
            }
            if let Ok(k) = missing.binary_search(&region) {
                missing.remove(k);
            }
            start = end;
        }
        out.extend(chosen.par_iter().map(|s| sample(env, s, p, true)).collect::<Vec<_>>());
        sp *= 0.5;
    }
    out
}

/// Nodes in the middle of every tread of the `stairs` the lattice cannot serve, in rows
/// along the flight. The lattice falls on a tread wherever its spacing puts it: on treads
/// shallower than the spacing some get no node in a column and the way up skips a riser (a
/// level change no profile steps), and on a narrow flight the nodes may sit near a side,
/// narrower than the flight is. So each tread of such a stair gets nodes halfway between
/// its nosing and the next, at the middle of the flight's width and in rows about a spacing
/// apart across it: consecutive treads' nodes are one going apart, one riser up. They stay
/// where they are put (rows moved up the clearance would bend the way up the flight).
fn stair_nodes<W>(env: &W, stairs: &[Stair], p: &GraphParams) -> Vec<Sampled>
where
    W: WalkSurface + ObstacleQuery + Sync + ?Sized,
{
    let mut at: Vec<SurfaceSample> = Vec::new();
    // The lattice serves a flight at least a spacing deep per tread and four spacings wide
    // (it puts a node within half a spacing of the middle of a 1 m flight, 0.38 m from its
    // sides, room for a walking body's half-width); rows are for the others.
    let served =
        |s: &&Stair| s.goings_m.iter().all(|&g| g >= p.spacing_m) && s.width_m >= 4.0 * p.spacing_m;
    for stair in stairs.iter().filter(|s| !served(s)) {
        for (t, &region) in stair.treads.iter().enumerate() {
            let (Some(front), Some(back)) = (stair.nosings.get(t), stair.nosings.get(t + 1)) else {
                continue;
            };
            let width = front.a.distance(front.b).max(back.a.distance(back.b));
            // rows about a spacing apart across the flight, one always in its middle
            let rows = (width / p.spacing_m).round().max(1.0) as usize | 1;
            for k in 0..rows {
                let f = (k as f64 + 0.5) / rows as f64;
                let q = 0.5 * (front.a.lerp(front.b, f) + back.a.lerp(back.b, f));
                if q.is_finite() {
                    at.push(SurfaceSample { position: DVec3::new(q.x, q.y, front.a.z), region });
                }
            }
        }
    }
    let nodes = at.par_iter().map(|s| sample(env, s, p, false));
    nodes.filter(|s| matches!(s, Sampled::Node(..))).collect()
}

/// Least-squares surface gradient at node `i` over its neighbours on the same region,
/// slightly damped so that a single row of nodes (a stair tread) gets no slope across it.
fn gradient(nodes: &[Node], grid: &NodeGrid, i: usize, link: f64) -> DVec2 {
    let me = &nodes[i];
    let p = me.position;
    let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for j in grid.near(p.truncate(), link) {
        let o = &nodes[j as usize];
        if o.region != me.region || j as usize == i {
            continue;
        }
        let d = o.position - p;
        if d.truncate().length_squared() > link * link {
            continue;
        }
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
        sxz += d.x * d.z;
        syz += d.y * d.z;
    }
    let damp = 0.01 * link * link;
    let (a, b, c) = (sxx + damp, sxy, syy + damp);
    let det = a * c - b * b;
    if !(det > 0.0) {
        return DVec2::ZERO;
    }
    let g = DVec2::new((c * sxz - b * syz) / det, (a * syz - b * sxz) / det);
    if g.is_finite() {
        g
    } else {
        DVec2::ZERO
    }
}

/// True when the straight way from `a` to `b` (a step edge) crosses one riser: every
/// surface under it lies at the height of one end or the other. An edge over a whole tread
/// (two low risers within the step limit) would call two risers one step.
fn one_riser<W: WalkSurface + ?Sized>(env: &W, a: DVec3, b: DVec3, step_min_m: f64) -> bool {
    let reach = (b.z - a.z).abs() * 0.5 + step_min_m;
    [0.25, 0.5, 0.75].iter().all(|&t| {
        let p = a.lerp(b, t);
        env.support(p.truncate(), p.z, reach)
            .is_none_or(|s| (s.z - a.z).abs() < step_min_m || (s.z - b.z).abs() < step_min_m)
    })
}

/// Surfaces steeper than this are ramps (rise over run: 1:20, ADA 2010 §402.2 and
/// ISO 21542 call steeper walking surfaces ramps).
const RAMP_GRADE: f64 = 1.0 / 20.0;

/// How far up and down the fall line [`off_side`] finds the edge a way crosses again
/// (m): beyond the few centimetres a scanned surface's modelled edge strays from the true
/// one; and how far either side of those points it looks for it, along the way.
const SIDE_PROBE_M: f64 = 0.1;
const SIDE_SEARCH_M: f64 = 0.2;

/// How far up or down its fall line [`on_ramp`] follows a sloped surface (m).
const RAMP_PROBE_M: f64 = 0.5;

/// True when `node` stands on a ramp: its gradient is steeper than [`RAMP_GRADE`] and its
/// surface continues on that plane for [`RAMP_PROBE_M`] up or down the fall line, within
/// half the rise over that distance. (A stair tread's nodes can be fitted a slope from a
/// centimetre of scan noise between two rows; the next tread up or down is not on it.)
fn on_ramp<W: WalkSurface + ?Sized>(env: &W, node: &Node) -> bool {
    let g = node.gradient;
    if g.length() <= RAMP_GRADE {
        return false;
    }
    let p = node.position;
    let tolerance = 0.5 * g.length() * RAMP_PROBE_M;
    [1.0, -1.0].iter().any(|&k| {
        let d = k * RAMP_PROBE_M * g.normalize();
        env.support(p.truncate() + d, p.z + g.dot(d), tolerance).is_some()
    })
}

/// True when the way from `node` (on a ramp) to `other`, which changes level from `on`
/// (the ramp's side of the change) to `off`, leaves the ramp by its side: found again on
/// ways parallel to it through points a little up and down the ramp's fall line, the
/// surface's edge runs within 45° of that fall line. Nobody's stair pattern steps sideways
/// off a slope; the drop there is not a riser but an open edge that grows along the side,
/// so no walk could be held to the height the graph measured: such steps are no edges. (A
/// step at a ramp's head or foot, across its fall line, is a lip, and stays.)
fn off_side<W: WalkSurface + ?Sized>(
    env: &W,
    node: &Node,
    other: &Node,
    [on, off]: [DVec3; 2],
    p: &GraphParams,
) -> bool {
    let g = node.gradient;
    if !on_ramp(env, node) {
        return false;
    }
    let fall = g.normalize();
    let way = (other.position - node.position).truncate().normalize();
    let grade = g.length().max(other.grade());
    let at = 0.5 * (on + off).truncate();
    let again = |k: f64| {
        let c = at + k * SIDE_PROBE_M * fall;
        let (from, to) = (c - SIDE_SEARCH_M * way, c + SIDE_SEARCH_M * way);
        let from = from.extend(on.z + g.dot(from - on.truncate()));
        let to = to.extend(off.z + other.gradient.dot(to - off.truncate()));
        let x = crossing(env, from, to, grade);
        (x.step >= least_drop(p)).then(|| 0.5 * (x.sides[0] + x.sides[1]).truncate())
    };
    match (again(1.0), again(-1.0)) {
        (Some(c1), Some(c2)) if c1.distance(c2) > 1e-6 => {
            (c1 - c2).normalize().dot(fall).abs() > std::f64::consts::FRAC_1_SQRT_2
        }
        // a corner, or an edge too ragged to follow: by the way's own bearing
        _ => way.dot(fall).abs() < 15f64.to_radians().cos(),
    }
}

/// The edges from node `i` to its neighbours with higher ids.
fn edges_of<W>(
    env: &W,
    nodes: &[Node],
    lattice: &[DVec2],
    grid: &NodeGrid,
    i: usize,
    p: &GraphParams,
) -> Vec<Edge>
where
    W: WalkSurface + ObstacleQuery + ?Sized,
{
    let link = p.link_radius();
    let me = &nodes[i];
    let a = me.position;
    let max_step = p.max_step_m + p.height_tolerance_m;
    let mut out = Vec::new();
    for j in grid.near(a.truncate(), link) {
        if j as usize <= i {
            continue;
        }
        // Two spacings straight across: redundant with the node between, if there is one.
        let o = (lattice[j as usize] - lattice[i]) / p.spacing_m;
        let two = |v: f64| (v.abs() - 2.0).abs() < 1e-3;
        if (two(o.x) && o.y.abs() < 1e-3) || (two(o.y) && o.x.abs() < 1e-3) {
            let mid = (lattice[j as usize] + lattice[i]) * 0.5;
            let z = (a.z + nodes[j as usize].position.z) * 0.5;
            if lattice_node(nodes, lattice, grid, mid, p.spacing_m)
                .any(|k| (nodes[k].position.z - z).abs() < p.step_min_m)
            {
                continue;
            }
        }
        let o = &nodes[j as usize];
        let b = o.position;
        let d = b - a;
        let dxy = d.truncate();
        let run = dxy.length();
        if run > link || run < 1e-9 {
            continue;
        }
        // The level change their surfaces' slopes do not explain.
        let explained = me.gradient.dot(dxy).abs().max(o.gradient.dot(dxy).abs());
        let step = (d.z.abs() - explained).max(0.0);
        let grade = me.grade().max(o.grade());
        // Off a ramp's side, most of the level change between a ramp node and one beside
        // it can look like the slope: where the way leaves it, it meets a drop.
        if grade > RAMP_GRADE && step <= max_step {
            let c = crossing(env, a, b, grade);
            let [sa, sb] = c.sides;
            if step.max(c.step) >= least_drop(p)
                && (off_side(env, me, o, [sa, sb], p) || off_side(env, o, me, [sb, sa], p))
            {
                continue;
            }
        }
        if step > max_step {
            continue;
        }
        // A surface under the middle. Where there is none, the scan missed a strip (a
        // shadow); the edge may cross it only when the surfaces on both sides continue
        // into each other (no step), and is marked.
        let mid = (a + b) * 0.5;
        let over_gap = env.support(mid.truncate(), mid.z, d.z.abs() * 0.5 + 0.03).is_none();
        if over_gap && step >= p.step_min_m {
            continue;
        }
        if step >= p.step_min_m && !one_riser(env, a, b, p.step_min_m) {
            continue;
        }
        // Free half-width along the edge, and whether the straight way is free at all.
        let (ca, cb) = (me.radius_m, o.radius_m);
        let lo = ca.min(cb);
        let mut clearance = lo;
        let mut cm = f64::INFINITY;
        // Obstacles lie outside both ends' discs; query the middle only where an obstacle
        // outside them could come nearer to it than the narrower end, by more than 2 cm.
        if lo >= p.min_passage_m && free_at_middle(run, ca, cb) < lo.min(p.wide_m) - MID_TOLERANCE_M
        {
            let q = env.clearance(mid, p.foot_height_m, p.body_height_m, lo);
            cm = if q.is_finite() { q.max(0.0) } else { 0.0 };
            clearance = clearance.min(cm);
        }
        if clearance < p.min_passage_m || !segment_free(env, a, ca, b, cb, cm, p) {
            continue;
        }
        let kind = if step >= p.step_min_m {
            EdgeKind::Step
        } else if grade > p.flat_grade {
            EdgeKind::Sloped
        } else {
            EdgeKind::Level
        };
        out.push(Edge {
            a: i as NodeId,
            b: j,
            length_m: d.length(),
            rise_m: d.z,
            regions: [me.region, o.region],
            kind,
            step_m: if kind == EdgeKind::Step { step } else { 0.0 },
            grade,
            clearance_m: clearance,
            over_gap,
            stair: None,
        });
    }
    out
}

/// Edges across strips the scan missed (blind spots under scanners, shadows), between
/// nodes on the edge of their surface that no way without steps joins: the straight way
/// longer than a normal edge, at most [`GraphParams::max_gap_m`], no steeper than
/// [`GraphParams::gap_grade`], with no surface under its middle, free of obstacles, and
/// with nothing seen below or just above it where it has no surface (a hole would show
/// the floor below).
fn gap_edges<W>(
    env: &W,
    nodes: &[Node],
    lattice: &[DVec2],
    grid: &NodeGrid,
    edges: &[Edge],
    p: &GraphParams,
) -> Vec<Edge>
where
    W: WalkSurface + ObstacleQuery + Sync + ?Sized,
{
    let n = nodes.len();
    let near = 1.5 * p.spacing_m + 1e-6;
    let mut open = vec![0u8; n];
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for e in edges {
        let (a, b) = (e.a as usize, e.b as usize);
        if e.kind != EdgeKind::Step && lattice[a].distance(lattice[b]) <= near {
            open[a] = open[a].saturating_add(1);
            open[b] = open[b].saturating_add(1);
        }
        if e.kind == EdgeKind::Step {
            continue;
        }
        let (ra, rb) = (find(&mut parent, e.a), find(&mut parent, e.b));
        if ra != rb {
            parent[ra.max(rb) as usize] = ra.min(rb);
        }
    }
    // Components without the steps: a strip is bridged only where there is no level way
    // around it (a walker may have the stairs, a wheelchair user has not).
    let comp: Vec<u32> = (0..n as u32).map(|v| find(&mut parent, v)).collect();
    let link = p.link_radius();
    let body = p.body_height_m;
    (0..n)
        .into_par_iter()
        .filter(|&i| open[i] < 8 && nodes[i].radius_m >= p.min_passage_m)
        .flat_map_iter(|i| {
            let me = &nodes[i];
            let a = me.position;
            let mut out = Vec::new();
            for j in grid.near(a.truncate(), p.max_gap_m) {
                let j = j as usize;
                if j <= i || open[j] >= 8 || comp[j] == comp[i] {
                    continue;
                }
                let o = &nodes[j];
                let b = o.position;
                let run = a.truncate().distance(b.truncate());
                if run <= link || run > p.max_gap_m || o.radius_m < p.min_passage_m {
                    continue;
                }
                let rise = b.z - a.z;
                if rise.abs() > p.gap_grade * run + p.height_tolerance_m {
                    continue;
                }
                let tol = SAME + p.gap_grade * p.spacing_m;
                let mid = (a + b) * 0.5;
                if env.support(mid.truncate(), mid.z, tol).is_some() {
                    continue;
                }
                // Walk along it every half spacing.
                let k = (run / (0.5 * p.spacing_m)).ceil().max(2.0) as usize;
                let mut clearance = me.radius_m.min(o.radius_m);
                let (mut prev, mut prev_c) = (a, me.radius_m);
                let mut ok = true;
                for s in 1..=k {
                    let q = a.lerp(b, s as f64 / k as f64);
                    let xy = q.truncate();
                    let c = if s == k {
                        o.radius_m
                    } else {
                        if env.support(xy, q.z, tol).is_none()
                            && (env.support_below(q + DVec3::Z * tol, 0.0).is_some()
                                || !standing::column(env, xy, q.z, q.z + body).is_empty())
                        {
                            ok = false;
                            break;
                        }
                        let c = env.clearance(q, p.foot_height_m, body, p.max_radius_m);
                        if c.is_finite() {
                            c
                        } else {
                            0.0
                        }
                    };
                    clearance = clearance.min(c);
                    if clearance < p.min_passage_m
                        || !segment_free(env, prev, prev_c, q, c, f64::INFINITY, p)
                    {
                        ok = false;
                        break;
                    }
                    (prev, prev_c) = (q, c);
                }
                if !ok {
                    continue;
                }
                let grade = me.grade().max(o.grade()).max(rise.abs() / run);
                out.push(Edge {
                    a: i as NodeId,
                    b: j as NodeId,
                    length_m: a.distance(b),
                    rise_m: rise,
                    regions: [me.region, o.region],
                    kind: if grade > p.flat_grade { EdgeKind::Sloped } else { EdgeKind::Level },
                    step_m: 0.0,
                    grade,
                    clearance_m: clearance,
                    over_gap: true,
                    stair: None,
                });
            }
            out
        })
        .collect()
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// How much less than the ends' clearance the middle of an edge may have before it is
/// measured (m).
const MID_TOLERANCE_M: f64 = 0.02;

/// A lower bound on the clearance at the middle of a segment of length `run` whose ends
/// have clearances `ca` and `cb`: the distance from the middle to the edge of the union of
/// the two discs of free space (where an obstacle may be).
fn free_at_middle(run: f64, ca: f64, cb: f64) -> f64 {
    if !(run > 0.0) {
        return ca.max(cb);
    }
    if ca + cb <= run {
        return 0.0;
    }
    if (ca - cb).abs() >= run {
        return ca.max(cb) - run * 0.5;
    }
    // The circles cross at x along the segment, h off it.
    let x = (run * run + ca * ca - cb * cb) / (2.0 * run);
    let h2 = (ca * ca - x * x).max(0.0);
    ((x - run * 0.5).powi(2) + h2).sqrt()
}

/// True when the discs of free space around points of the segment cover it, so that no
/// obstacle stands on it. `cm` is the clearance at its middle if known (else infinity).
fn segment_free<W>(env: &W, a: DVec3, ca: f64, b: DVec3, cb: f64, cm: f64, p: &GraphParams) -> bool
where
    W: ObstacleQuery + ?Sized,
{
    fn go<W: ObstacleQuery + ?Sized>(
        env: &W,
        a: DVec3,
        ca: f64,
        b: DVec3,
        cb: f64,
        depth: u32,
        p: &GraphParams,
    ) -> bool {
        let run = a.truncate().distance(b.truncate());
        if ca + cb > run {
            return true;
        }
        if depth == 0 || run < 0.02 {
            return false;
        }
        let m = (a + b) * 0.5;
        let cm = env.clearance(m, p.foot_height_m, p.body_height_m, run);
        let cm = if cm.is_finite() { cm } else { 0.0 };
        go(env, a, ca, m, cm, depth - 1, p) && go(env, m, cm, b, cb, depth - 1, p)
    }
    let run = a.truncate().distance(b.truncate());
    if ca + cb > run {
        return true;
    }
    if !cm.is_finite() {
        return go(env, a, ca, b, cb, 4, p);
    }
    let m = (a + b) * 0.5;
    go(env, a, ca, m, cm, 3, p) && go(env, m, cm, b, cb, 3, p)
}

/// Compressed adjacency lists: half-edges of node `n` in `adj[start[n]..start[n + 1]]`.
fn adjacency(n: usize, edges: &[Edge]) -> (Vec<u32>, Vec<(NodeId, u32)>) {
    let mut start = vec![0u32; n + 1];
    for e in edges {
        start[e.a as usize + 1] += 1;
        start[e.b as usize + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut adj = vec![(0, 0); edges.len() * 2];
    for (id, e) in edges.iter().enumerate() {
        for (from, to) in [(e.a, e.b), (e.b, e.a)] {
            adj[fill[from as usize] as usize] = (to, id as u32);
            fill[from as usize] += 1;
        }
    }
    (start, adj)
}

/// The nodes sampled at lattice position `at`.
fn lattice_node<'a>(
    nodes: &'a [Node],
    lattice: &'a [DVec2],
    grid: &'a NodeGrid,
    at: DVec2,
    spacing: f64,
) -> impl Iterator<Item = usize> + 'a {
    grid.near(at, spacing).map(|k| k as usize).filter(move |&k| {
        lattice[k].distance_squared(at) < 1e-6 * spacing * spacing && k < nodes.len()
    })
}

/// Each node's distance to the edge of its level surface: a node is on the edge when, at
/// one of its eight nearest lattice positions, there is no node on the same level (the
/// surface ends, or changes level by a step) although no obstacle is in the way (a wall
/// is the cylinders' business, not the margin's). The distance is measured along the
/// non-step edges, plus half a spacing. `lattice` holds the nodes' lattice positions
/// (before narrow nodes were centred).
fn margins(g: &mut RouteGraph, lattice: &[DVec2]) {
    let s = g.params.spacing_m;
    let cap = g.params.max_radius_m;
    let step_min = g.params.step_min_m;
    let n = g.nodes.len();
    let mut dist = vec![f64::INFINITY; n];
    const AROUND: [(f64, f64); 8] = [
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (-1.0, 1.0),
        (-1.0, 0.0),
        (-1.0, -1.0),
        (0.0, -1.0),
        (1.0, -1.0),
    ];
    let edge: Vec<bool> = (0..n)
        .into_par_iter()
        .map(|v| {
            let me = &g.nodes[v];
            AROUND.iter().any(|&(dx, dy)| {
                let at = lattice[v] + DVec2::new(dx, dy) * s;
                let level = lattice_node(&g.nodes, lattice, &g.grid, at, s).any(|k| {
                    let d = g.nodes[k].position - me.position;
                    let explained = me
                        .gradient
                        .dot(d.truncate())
                        .abs()
                        .max(g.nodes[k].gradient.dot(d.truncate()).abs());
                    d.z.abs() - explained < step_min
                });
                !level && me.radius_m > at.distance(me.position.truncate())
            })
        })
        .collect();
    let on_edge = (0..n as NodeId).filter(|&v| edge[v as usize]);
    shortest_paths(
        &mut dist,
        on_edge,
        |_| 0.0,
        |_, d| if d > cap { Settle::Skip } else { Settle::Expand },
        |v| g.half_edges(v).iter().copied(),
        |_, _, e| {
            let e = &g.edges[e as usize];
            (e.kind != EdgeKind::Step)
                .then(|| (e.length_m * e.length_m - e.rise_m * e.rise_m).max(0.0).sqrt())
        },
        |_, _, _| {},
    );
    for (node, d) in g.nodes.iter_mut().zip(dist) {
        node.margin_m = (d + 0.5 * s).min(cap);
    }
}

/// Connected components over all edges, numbered by size (largest first).
fn components(g: &mut RouteGraph) {
    let n = g.nodes.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for e in &g.edges {
        let (ra, rb) = (find(&mut parent, e.a), find(&mut parent, e.b));
        if ra != rb {
            parent[ra.max(rb) as usize] = ra.min(rb);
        }
    }
    let roots: Vec<u32> = (0..n as u32).map(|v| find(&mut parent, v)).collect();
    let mut size = vec![0usize; n];
    for &r in &roots {
        size[r as usize] += 1;
    }
    let mut order: Vec<u32> = (0..n as u32).filter(|&r| roots[r as usize] == r).collect();
    order.sort_by(|&a, &b| size[b as usize].cmp(&size[a as usize]).then(a.cmp(&b)));
    let mut label = vec![0u32; n];
    for (k, &r) in order.iter().enumerate() {
        label[r as usize] = k as u32;
    }
    let mut members: Vec<Vec<NodeId>> = vec![Vec::new(); order.len()];
    for v in 0..n {
        let c = label[roots[v] as usize];
        g.nodes[v].component = c;
        members[c as usize].push(v as NodeId);
    }
    g.components =
        members.iter().enumerate().map(|(k, m)| g.describe(k as u32, m.iter().copied())).collect();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert!(GraphParams::default().validate().is_ok());
        let bad = GraphParams { spacing_m: f64::NAN, ..GraphParams::default() };
        match bad.validate() {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "spacing_m"),
            other => panic!("{other:?}"),
        }
        let bad = GraphParams { foot_height_m: 0.9, body_height_m: 0.8, ..Default::default() };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn the_middle_of_an_edge_is_bounded_by_its_ends() {
        // Equal discs: the crossing points.
        let f = free_at_middle(0.5, 0.4, 0.4);
        assert!((f - (0.16f64 - 0.0625).sqrt()).abs() < 1e-12);
        // Disjoint discs bound nothing; a disc holding the other bounds by its own reach.
        assert_eq!(free_at_middle(1.0, 0.3, 0.3), 0.0);
        assert!((free_at_middle(0.2, 1.0, 0.5) - 0.9).abs() < 1e-12);
        // Never more than the wider end.
        for (r, a, b) in [(0.25, 0.3, 0.35), (0.56, 0.5, 0.2), (0.35, 0.2, 0.2)] {
            assert!(free_at_middle(r, a, b) <= a.max(b));
        }
    }

    #[test]
    fn adjacency_lists_both_directions() {
        let e = |a, b| Edge {
            a,
            b,
            length_m: 1.0,
            rise_m: 0.0,
            regions: [0, 0],
            kind: EdgeKind::Level,
            step_m: 0.0,
            grade: 0.0,
            clearance_m: 1.0,
            over_gap: false,
            stair: None,
        };
        let (start, adj) = adjacency(3, &[e(0, 1), e(1, 2)]);
        assert_eq!(start, vec![0, 1, 3, 4]);
        assert_eq!(&adj[1..3], &[(0, 0), (2, 1)]);
    }
}

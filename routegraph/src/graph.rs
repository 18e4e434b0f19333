//! The route graph G_N = ⟨V, E, c, t⟩: nodes on the walk surfaces with their clearance
//! cylinders, and the edges a person can walk.

use glam::{DVec2, DVec3};
use pointenv::{Cylinder, RegionId};
use serde::{Deserialize, Serialize};

use crate::build::GraphParams;
use crate::error::ComponentInfo;
use crate::grid::NodeGrid;
use crate::landmarks::Landmarks;

/// Index of a node in [`RouteGraph::nodes`].
pub type NodeId = u32;
/// Index of an edge in [`RouteGraph::edges`].
pub type EdgeId = u32;

/// A node v: a place on a walk surface where a body may stand.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// t(v): the position, on the walk surface (m).
    pub position: DVec3,
    /// The walk-surface region it stands on.
    pub region: RegionId,
    /// Radius of the clearance cylinder c(v): the free half-width there, the horizontal
    /// distance to the nearest obstacle between foot and head height (m), capped at
    /// [`GraphParams::max_radius_m`]. A body of half-width `w` fits where `radius_m ≥ w`.
    pub radius_m: f64,
    /// Distance to the edge of the level surface around the node: to the nearest place
    /// where the surface ends, or changes level by a step (m, at least half the spacing).
    /// The target trajectory keeps within it, so that it stays on the surfaces the route
    /// walks.
    pub margin_m: f64,
    /// Local gradient of the surface (dz/dx, dz/dy), fitted over the nodes around it on
    /// the same region.
    pub gradient: DVec2,
    /// True when the environment bridged this spot over a gap in the scan.
    pub bridged: bool,
    /// The connected component of the graph it belongs to.
    pub component: u32,
}

impl Node {
    /// Slope of the surface there, as rise over run.
    pub fn grade(&self) -> f64 {
        self.gradient.length()
    }

    /// True when a body of half-width `half_width_m` fits here.
    pub fn fits(&self, half_width_m: f64) -> bool {
        self.radius_m >= half_width_m
    }
}

/// What kind of way an edge is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EdgeKind {
    /// On a level surface (slope below [`GraphParams::flat_grade`]).
    Level,
    /// On a sloped surface (a ramp), or across the seam between sloped surfaces.
    Sloped,
    /// A level change between two regions: a stair riser, a step, a kerb.
    Step,
}

/// An edge: two adjacent nodes a person can walk between in a straight line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// One end (the lower id).
    pub a: NodeId,
    /// The other end.
    pub b: NodeId,
    /// Distance between the ends' positions, in 3D (m).
    pub length_m: f64,
    /// Height change from `a` to `b` (m).
    pub rise_m: f64,
    /// The regions of `a` and `b`.
    pub regions: [RegionId; 2],
    /// Level, sloped or a step.
    pub kind: EdgeKind,
    /// Height of the level change for a step (m); 0 for the others.
    pub step_m: f64,
    /// Steepest surface slope at either end, rise over run.
    pub grade: f64,
    /// Free half-width along the edge: the least clearance at its ends and, where that
    /// could be narrower, at its middle (m).
    pub clearance_m: f64,
    /// True when no walk surface was found under its middle: it bridges a strip the scan
    /// missed between two surfaces that continue into each other.
    pub over_gap: bool,
    /// The stair whose surfaces it joins (an index into [`RouteGraph::stairs`]), when the
    /// environment has stairs ([`pointenv::BuildingFeatures::stairs`]).
    pub stair: Option<usize>,
}

/// A stair the graph was built with, as routes and errors name it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StairInfo {
    /// Its id in the environment ([`pointenv::Stair::id`]).
    pub id: usize,
    /// Number of risers.
    pub risers: usize,
    /// Mean riser height (m).
    pub riser_m: f64,
    /// The middle of its lowest nosing: where the flight starts.
    pub foot: DVec3,
    /// Each riser's nosing, bottom to top ([`pointenv::Stair::nosings`]): the edge a way up
    /// the stair crosses, which the target trajectory crosses as a portal.
    #[serde(default)]
    pub nosings: Vec<[DVec3; 2]>,
    /// Where each riser's nosing meets the stair's walking line
    /// ([`pointenv::Stair::walking_line`]), bottom to top.
    #[serde(default)]
    pub walking_line: Vec<DVec2>,
    /// Each riser turns from a neighbour (a winder, or the riser next to one), bottom to
    /// top: people cross such risers on the walking line, not at the narrow end.
    #[serde(default)]
    pub turning: Vec<bool>,
}

/// Risers whose walking directions differ by more than this (degrees) turn the stair: a
/// winder's turn a riser is 15–45°; a straight flight's risers share one direction.
const TURNING_RISER_DEG: f64 = 3.0;

impl StairInfo {
    pub(crate) fn of(s: &pointenv::Stair) -> Self {
        let foot = s.nosings.first().map_or(DVec3::ZERO, |n| (n.a + n.b) * 0.5);
        let cos_turning = TURNING_RISER_DEG.to_radians().cos();
        let dirs = &s.directions;
        let turns = |j: usize, k: usize| match (dirs.get(j), dirs.get(k)) {
            (Some(a), Some(b)) => a.dot(*b) < cos_turning,
            _ => false,
        };
        let turning = (0..dirs.len())
            .map(|k| k.checked_sub(1).is_some_and(|j| turns(j, k)) || turns(k, k + 1))
            .collect();
        Self {
            id: s.id,
            risers: s.risers(),
            riser_m: s.rise_m() / s.risers().max(1) as f64,
            foot,
            nosings: s.nosings.iter().map(|n| [n.a, n.b]).collect(),
            walking_line: s.walking_line.clone(),
            turning,
        }
    }

    /// The nosing crossed going from `a` to `b` (either way): the one whose height lies
    /// between theirs and whose line the segment a–b crosses, nearest the segment's middle.
    pub fn nosing_between(&self, a: DVec3, b: DVec3) -> Option<[DVec3; 2]> {
        self.riser_between(a, b).map(|k| self.nosings[k])
    }

    /// The index of [`nosing_between`](Self::nosing_between)'s riser.
    pub fn riser_between(&self, a: DVec3, b: DVec3) -> Option<usize> {
        let (lo, hi) = (a.z.min(b.z), a.z.max(b.z));
        let mid = ((a + b) * 0.5).truncate();
        let side =
            |n: &[DVec3; 2], p: DVec3| (n[1] - n[0]).truncate().perp_dot((p - n[0]).truncate());
        self.nosings
            .iter()
            .enumerate()
            // the nosing is at the height of the surface above its riser
            .filter(|(_, n)| {
                let z = 0.5 * (n[0].z + n[1].z);
                z > lo + 0.015 && z < hi + 0.015
            })
            .filter(|(_, n)| side(n, a) * side(n, b) <= 0.0)
            .min_by(|(_, m), (_, n)| {
                let d = |n: &[DVec3; 2]| ((n[0] + n[1]) * 0.5).truncate().distance(mid);
                d(m).total_cmp(&d(n))
            })
            .map(|(k, _)| k)
    }
}

impl std::fmt::Display for StairInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "stair {} ({} risers of {:.2} m) at ({:.2}, {:.2})",
            self.id, self.risers, self.riser_m, self.foot.x, self.foot.y
        )
    }
}

impl Edge {
    /// The end that is not `n`.
    pub fn other(&self, n: NodeId) -> NodeId {
        if n == self.a {
            self.b
        } else {
            self.a
        }
    }

    /// The height change walking from `from` to the other end (m).
    pub fn rise_from(&self, from: NodeId) -> f64 {
        if from == self.a {
            self.rise_m
        } else {
            -self.rise_m
        }
    }

    /// True for a level change between regions.
    pub fn is_step(&self) -> bool {
        self.kind == EdgeKind::Step
    }
}

/// Counts and timings of one graph build.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GraphStats {
    /// Surface samples the environment gave.
    pub samples: usize,
    /// Samples dropped because another surface lies less than body height above them.
    pub covered: usize,
    /// Samples dropped because they have less clearance than
    /// [`min_passage_m`](crate::GraphParams::min_passage_m) (against a wall): no edge could
    /// leave them.
    #[serde(default)]
    pub cramped: usize,
    /// Samples dropped as off every surface, or not finite.
    pub off_surface: usize,
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// Of those, steps.
    pub step_edges: usize,
    /// Of those, sloped.
    pub sloped_edges: usize,
    /// Connected components.
    pub components: usize,
    /// Seconds per stage: `nodes`, `missing` (nodes for regions the lattice missed),
    /// `gradients`, `edges`, `gaps` (edges over missed strips), `margins`, `components`,
    /// `landmarks`, `stats`.
    pub seconds: Vec<(String, f64)>,
}

/// The route graph G_N = ⟨V, E, c, t⟩ over an environment's walk surfaces.
///
/// Build it with [`RouteGraph::build`]; search it with [`RouteGraph::route`].
#[derive(Debug, Clone)]
pub struct RouteGraph {
    pub(crate) params: GraphParams,
    pub(crate) nodes: Vec<Node>,
    pub(crate) edges: Vec<Edge>,
    /// Half-edges of node `n` are `adj[adj_start[n]..adj_start[n + 1]]`.
    pub(crate) adj_start: Vec<u32>,
    /// `(neighbour, edge)`.
    pub(crate) adj: Vec<(NodeId, EdgeId)>,
    pub(crate) grid: NodeGrid,
    pub(crate) components: Vec<ComponentInfo>,
    pub(crate) landmarks: Landmarks,
    pub(crate) stats: GraphStats,
    /// The stairs it was built with; [`Edge::stair`] indexes this list.
    pub(crate) stairs: Vec<StairInfo>,
}

impl RouteGraph {
    /// The parameters it was built with.
    pub fn params(&self) -> &GraphParams {
        &self.params
    }

    /// V: the nodes.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// One node, or `None` for an id out of range.
    pub fn node(&self, id: NodeId) -> Option<&Node> {
        self.nodes.get(id as usize)
    }

    /// E: the edges.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// One edge, or `None` for an id out of range.
    pub fn edge(&self, id: EdgeId) -> Option<&Edge> {
        self.edges.get(id as usize)
    }

    /// The neighbours of `n` with the edges joining them (empty for an id out of range).
    pub fn neighbours(&self, n: NodeId) -> impl Iterator<Item = (NodeId, &Edge)> + '_ {
        self.half_edges(n).iter().map(|&(m, e)| (m, &self.edges[e as usize]))
    }

    #[inline]
    pub(crate) fn half_edges(&self, n: NodeId) -> &[(NodeId, EdgeId)] {
        let n = n as usize;
        match (self.adj_start.get(n), self.adj_start.get(n + 1)) {
            (Some(&s), Some(&e)) => &self.adj[s as usize..e as usize],
            _ => &[],
        }
    }

    /// c(v): the clearance cylinder of node `n`. Its radius is the node's free half-width;
    /// it stands from one step below the node's surface (so the nearby part of a
    /// neighbouring tread, or the downhill side of a ramp, lies inside it) up to body
    /// height above it.
    pub fn cylinder(&self, n: NodeId) -> Option<Cylinder> {
        let node = self.node(n)?;
        let p = node.position;
        Some(Cylinder {
            centre: p.truncate(),
            radius_m: node.radius_m,
            z_min: p.z - self.params.max_step_m - self.params.height_tolerance_m,
            z_max: p.z + self.params.body_height_m,
        })
    }

    /// The nodes where a body of half-width `half_width_m` does not fit: the narrow places,
    /// kept in the graph for the evaluation to see.
    pub fn narrow_nodes(&self, half_width_m: f64) -> impl Iterator<Item = NodeId> + '_ {
        (0..self.nodes.len() as NodeId).filter(move |&v| !self.nodes[v as usize].fits(half_width_m))
    }

    /// The connected components over all edges (whoever walks them), largest first; the
    /// [`Node::component`] of a node indexes this list.
    pub fn components(&self) -> &[ComponentInfo] {
        &self.components
    }

    /// The stairs it was built with (its environment's
    /// [`stairs`](pointenv::BuildingFeatures::stairs)).
    pub fn stairs(&self) -> &[StairInfo] {
        &self.stairs
    }

    /// Counts and timings of the build.
    pub fn stats(&self) -> &GraphStats {
        &self.stats
    }

    /// Nodes whose position is within `radius` of `p` (3D distance), nearest first.
    pub fn nodes_near(&self, p: DVec3, radius: f64) -> Vec<(NodeId, f64)> {
        let mut out: Vec<(NodeId, f64)> = self
            .grid
            .near(p.truncate(), radius)
            .filter_map(|i| {
                let d = self.nodes[i as usize].position.distance(p);
                (d <= radius).then_some((i, d))
            })
            .collect();
        out.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        out
    }

    /// The node nearest to `p` (3D distance), whatever the distance; `None` for an empty
    /// graph or a non-finite `p`.
    pub fn nearest_node(&self, p: DVec3) -> Option<(NodeId, f64)> {
        if !p.is_finite() {
            return None;
        }
        // Look in growing squares; fall back to a full scan when the grid holds nothing
        // near (the error path of a point far off the building).
        let mut r = self.params.link_radius();
        for _ in 0..6 {
            if let Some(&best) = self.nodes_near(p, r).first() {
                return Some(best);
            }
            r *= 2.0;
        }
        self.nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (i as NodeId, n.position.distance(p)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// A description of the set of nodes `members` (for error messages), numbered `id`.
    pub(crate) fn describe(&self, id: u32, members: impl Iterator<Item = NodeId>) -> ComponentInfo {
        let mut count = 0usize;
        let (mut zlo, mut zhi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        let mut regions: Vec<(RegionId, usize)> = Vec::new();
        for n in members {
            let Some(node) = self.node(n) else { continue };
            count += 1;
            let p = node.position;
            zlo = zlo.min(p.z);
            zhi = zhi.max(p.z);
            lo = lo.min(p.truncate());
            hi = hi.max(p.truncate());
            match regions.iter_mut().find(|r| r.0 == node.region) {
                Some(r) => r.1 += 1,
                None => regions.push((node.region, 1)),
            }
        }
        if count == 0 {
            (zlo, zhi, lo, hi) = (0.0, 0.0, DVec2::ZERO, DVec2::ZERO);
        }
        regions.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let more = regions.len().saturating_sub(8);
        ComponentInfo {
            id,
            nodes: count,
            z_range: [zlo, zhi],
            min: lo.to_array(),
            max: hi.to_array(),
            regions: regions.iter().take(8).map(|r| r.0).collect(),
            more_regions: more,
        }
    }
}

//! Landmark distances for the A* heuristic (ALT: A*, landmarks, triangle inequality).
//!
//! For a few nodes L on the periphery of the largest component, the graph's own shortest
//! distances d(L, v) (edge lengths, every edge allowed) are stored. By the triangle
//! inequality |d(L, t) − d(L, v)| is a lower bound on the length of any way from v to t,
//! and so, times [`RouteCost::min_cost_per_m`](crate::RouteCost::min_cost_per_m), on its
//! cost under any cost model (a model can only forbid edges or make them dearer). Where the
//! straight line is a poor guess (the goal on the floor above, the ramp far round), this
//! keeps A* from searching the whole building. A second table leaves out the steps, for
//! cost models that never take one ([`RouteCost::takes_steps`](crate::RouteCost)): their
//! way up is the ramp, and the first table would keep pointing them at the stair.

use glam::DVec3;
use rayon::prelude::*;

use crate::graph::{EdgeKind, NodeId, RouteGraph};
use crate::shortest::{shortest_paths, Settle};

/// The landmark tables: `dist[v * count + k]` is the distance from landmark k to node v
/// over every edge, `level[..]` the same over the edges that are not steps (for cost
/// models that never take a step); infinite when not connected.
#[derive(Debug, Clone, Default)]
pub(crate) struct Landmarks {
    pub count: usize,
    pub dist: Vec<f64>,
    pub level: Vec<f64>,
}

impl Landmarks {
    /// Up to `count` landmarks on component 0: the nodes nearest the corners of its
    /// bounding box.
    pub fn build(g: &RouteGraph, count: usize) -> Self {
        let members: Vec<NodeId> =
            (0..g.nodes.len() as NodeId).filter(|&v| g.nodes[v as usize].component == 0).collect();
        if count == 0 || members.len() < 2 {
            return Self::default();
        }
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for &v in &members {
            lo = lo.min(g.nodes[v as usize].position);
            hi = hi.max(g.nodes[v as usize].position);
        }
        let mut picks: Vec<NodeId> = Vec::new();
        for k in 0..8usize {
            let corner = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let best = members.iter().copied().min_by(|&a, &b| {
                let (pa, pb) = (g.nodes[a as usize].position, g.nodes[b as usize].position);
                pa.distance_squared(corner).total_cmp(&pb.distance_squared(corner))
            });
            if let Some(b) = best {
                if !picks.contains(&b) {
                    picks.push(b);
                }
            }
        }
        picks.truncate(count);
        let n = g.nodes.len();
        // Compact adjacency for the searches: (neighbour, length, is a step) per half-edge.
        let half: Vec<(NodeId, f64, bool)> = g
            .adj
            .iter()
            .map(|&(m, e)| {
                let e = &g.edges[e as usize];
                (m, e.length_m, e.kind == EdgeKind::Step)
            })
            .collect();
        let jobs: Vec<(NodeId, bool)> =
            picks.iter().flat_map(|&l| [(l, false), (l, true)]).collect();
        let rows: Vec<Vec<f64>> = jobs
            .par_iter()
            .map(|&(l, level)| lengths_from(&g.adj_start, &half, l, level))
            .collect();
        let count = picks.len();
        let mut dist = vec![f64::INFINITY; n * count];
        let mut level = vec![f64::INFINITY; n * count];
        for (j, row) in rows.iter().enumerate() {
            let (k, table) = (j / 2, if j % 2 == 0 { &mut dist } else { &mut level });
            for (v, &d) in row.iter().enumerate() {
                table[v * count + k] = d;
            }
        }
        Self { count, dist, level }
    }

    /// The table for a cost model that takes steps or not.
    pub fn table(&self, steps: bool) -> &[f64] {
        if steps {
            &self.dist
        } else {
            &self.level
        }
    }

    /// The landmark lower bound on the length from `v` to the node whose row of `table`
    /// is `to`.
    #[inline]
    pub fn bound(&self, table: &[f64], v: NodeId, to: &[f64]) -> f64 {
        let k = self.count;
        let Some(row) = table.get(v as usize * k..v as usize * k + k) else { return 0.0 };
        let mut best: f64 = 0.0;
        for (a, b) in row.iter().zip(to) {
            let d = (a - b).abs();
            if d.is_finite() {
                best = best.max(d);
            } else if a.is_finite() != b.is_finite() {
                return f64::INFINITY; // connected to a landmark the other is not
            }
        }
        best
    }

    /// The row of `t` in `table`.
    pub fn row<'a>(&self, table: &'a [f64], t: NodeId) -> &'a [f64] {
        let k = self.count;
        table.get(t as usize * k..t as usize * k + k).unwrap_or(&[])
    }
}

/// Shortest lengths from `s` over every edge, or every edge but the steps (Dijkstra), on
/// the compact adjacency `half` (half-edges of node v in `start[v]..start[v + 1]`).
fn lengths_from(start: &[u32], half: &[(NodeId, f64, bool)], s: NodeId, level: bool) -> Vec<f64> {
    let n = start.len().saturating_sub(1);
    let mut dist = vec![f64::INFINITY; n];
    if (s as usize) >= n {
        return dist;
    }
    shortest_paths(
        &mut dist,
        [s],
        |_| 0.0,
        |_, _| Settle::Expand,
        |v| {
            let range = start[v as usize] as usize..start[v as usize + 1] as usize;
            half[range].iter().map(|&(m, len, step)| (m, (len, step)))
        },
        |_, _, (len, step)| (!(level && step)).then_some(len),
        |_, _, _| {},
    );
    dist
}

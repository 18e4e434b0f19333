//! The crate's one shortest-path loop: Dijkstra, or A* given a heuristic, over a graph
//! told by closures (in the manner of petgraph's `algo::dijkstra` and `algo::astar`).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::graph::NodeId;

/// What to do with a node the search has just settled.
pub(crate) enum Settle {
    /// Relax its neighbours.
    Expand,
    /// Leave its neighbours alone.
    Skip,
    /// End the search (the goal is reached).
    Stop,
}

/// Settles nodes cheapest first (by distance plus `estimate`) from `sources`, writing each
/// node's distance into `dist` (which must start infinite, one entry per node).
///
/// `neighbours(v)` lists `(m, via)`; `cost(v, m, via)` prices the step, `None` for no way,
/// and is not asked about nodes already settled. A cost that is not a finite non-negative
/// number is no way either. `reached(m, v, via)` is told each improvement, for the caller
/// to keep the way back. A neighbour whose `estimate` is infinite (the goal cannot be
/// reached from it) is not queued. `estimate` must be a consistent lower bound, zero for
/// Dijkstra.
pub(crate) fn shortest_paths<Via: Copy, I>(
    dist: &mut [f64],
    sources: impl IntoIterator<Item = NodeId>,
    mut estimate: impl FnMut(NodeId) -> f64,
    mut settle: impl FnMut(NodeId, f64) -> Settle,
    mut neighbours: impl FnMut(NodeId) -> I,
    mut cost: impl FnMut(NodeId, NodeId, Via) -> Option<f64>,
    mut reached: impl FnMut(NodeId, NodeId, Via),
) where
    I: IntoIterator<Item = (NodeId, Via)>,
{
    let mut closed = vec![false; dist.len()];
    // Keys are non-negative floats, which order like their bit patterns.
    let mut heap: BinaryHeap<Reverse<(u64, NodeId)>> = BinaryHeap::new();
    for s in sources {
        dist[s as usize] = 0.0;
        heap.push(Reverse((estimate(s).to_bits(), s)));
    }
    while let Some(Reverse((_, v))) = heap.pop() {
        if std::mem::replace(&mut closed[v as usize], true) {
            continue;
        }
        let d = dist[v as usize];
        match settle(v, d) {
            Settle::Expand => {}
            Settle::Skip => continue,
            Settle::Stop => break,
        }
        for (m, via) in neighbours(v) {
            if closed[m as usize] {
                continue;
            }
            let Some(c) = cost(v, m, via) else { continue };
            if !(c >= 0.0) || !c.is_finite() {
                continue;
            }
            let nd = d + c;
            if nd < dist[m as usize] {
                let f = nd + estimate(m);
                if !f.is_finite() {
                    continue;
                }
                dist[m as usize] = nd;
                reached(m, v, via);
                heap.push(Reverse((f.to_bits(), m)));
            }
        }
    }
}

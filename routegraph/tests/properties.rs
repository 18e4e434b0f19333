//! Invariants on random rooms: trajectories stay in their cylinders and on the walk
//! surfaces, edges keep within the step limits, and A* is never beaten by an independent
//! Dijkstra on the same graph.

mod common;

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use common::{Block, BoxWorld, Floor};
use glam::DVec3;
use pointenv::WalkSurface;
use proptest::prelude::*;
use routegraph::{
    plan_route, EdgeKind, Error, GraphParams, NodeId, PlanOptions, RouteCost, RouteGraph,
    RouteProfile, SearchOptions, ShortestLength,
};

/// A walled room with pillars, platforms (some too high to step on) and open ramps.
fn room() -> impl Strategy<Value = BoxWorld> {
    let size = (4.0..9.0f64, 3.0..6.0f64);
    let pillar = (0.0..1.0f64, 0.0..1.0f64, 0.15..0.9f64, 0.15..0.9f64);
    let platform = (0.0..1.0f64, 0.0..1.0f64, 0.6..2.5f64, 0.6..2.0f64, 0.03..0.35f64);
    let ramp = (0.0..1.0f64, 0.0..1.0f64, 1.5..4.0f64, 0.9..1.6f64, 0.02..0.15f64);
    (
        size,
        prop::collection::vec(pillar, 0..5),
        prop::collection::vec(platform, 0..3),
        prop::collection::vec(ramp, 0..2),
    )
        .prop_map(|((w, h), pillars, platforms, ramps)| {
            let mut world =
                BoxWorld { floors: vec![Floor::flat((0.0, 0.0), (w, h), 0.0)], blocks: vec![] };
            world.walls_around((0.0, 0.0), (w, h), 0.0, 0.2, 2.6);
            for (u, v, a, b) in pillars {
                let (x, y) = (u * (w - a), v * (h - b));
                world.blocks.push(Block::new((x, y, 0.0), (x + a, y + b, 2.6)));
            }
            for (u, v, a, b, z) in platforms {
                let (a, b) = (a.min(w), b.min(h));
                let (x, y) = (u * (w - a), v * (h - b));
                world.floors.push(Floor::flat((x, y), (x + a, y + b), z));
                world.blocks.push(Block::new((x, y, 0.0), (x + a, y + b, z)));
            }
            for (u, v, a, b, g) in ramps {
                let (a, b) = (a.min(w), b.min(h));
                let (x, y) = (u * (w - a), v * (h - b));
                world.floors.push(Floor::sloped((x, y), (x + a, y + b), 0.0, (g, 0.0)));
            }
            world
        })
}

/// Textbook Dijkstra over the graph's public adjacency, with the same cost model.
fn dijkstra<C: RouteCost>(g: &RouteGraph, s: NodeId, t: NodeId, cost: &C) -> Option<f64> {
    let mut dist = vec![f64::INFINITY; g.nodes().len()];
    let mut heap = BinaryHeap::new();
    dist[s as usize] = 0.0;
    heap.push(Reverse((ordered(0.0), s)));
    while let Some(Reverse((d, v))) = heap.pop() {
        let d = f64::from_bits(d);
        if d > dist[v as usize] {
            continue;
        }
        if v == t {
            return Some(d);
        }
        for (m, e) in g.neighbours(v) {
            if !cost.node_ok(&g.nodes()[m as usize]) {
                continue;
            }
            let Some(c) = cost.edge_cost(e, e.rise_from(v)) else { continue };
            if d + c < dist[m as usize] {
                dist[m as usize] = d + c;
                heap.push(Reverse((ordered(d + c), m)));
            }
        }
    }
    None
}

/// Non-negative floats order like their bits.
fn ordered(x: f64) -> u64 {
    x.to_bits()
}

fn check<C: RouteCost>(
    world: &BoxWorld,
    g: &RouteGraph,
    a: DVec3,
    b: DVec3,
    cost: &C,
    profile: Option<&RouteProfile>,
) -> Result<(), TestCaseError> {
    let opts = PlanOptions::default();
    match plan_route(world, g, a, b, cost, &opts) {
        Ok(plan) => {
            let route = &plan.route;
            // Every step within the profile's limit; no steps at all for a wheelchair.
            for &e in &route.edges {
                let e = &g.edges()[e as usize];
                prop_assert!(e.step_m <= g.params().max_step_m + g.params().height_tolerance_m);
                if let Some(p) = profile {
                    // The rise beyond what the surfaces' slope explains is the level change:
                    // within the profile's step limit, and below a step off the steps.
                    let a = g.nodes()[e.a as usize].position;
                    let run = a.truncate().distance(g.nodes()[e.b as usize].position.truncate());
                    let limit = if e.kind == EdgeKind::Step {
                        p.max_step_m + p.height_tolerance_m
                    } else {
                        g.params().step_min_m
                    };
                    prop_assert!(
                        e.rise_m.abs() <= limit + e.grade * run + 1e-9,
                        "rise {}",
                        e.rise_m
                    );
                    if e.kind == EdgeKind::Step {
                        prop_assert!(p.max_step_m > 0.0);
                        prop_assert!(e.step_m <= p.max_step_m + p.height_tolerance_m);
                    } else {
                        prop_assert!(e.grade <= p.max_grade);
                    }
                    prop_assert!(e.clearance_m >= p.half_width_m);
                }
            }
            // Each trajectory point in its node's cylinder, on a walk surface.
            let t = &plan.trajectory;
            prop_assert_eq!(t.points.len(), t.nodes.len());
            prop_assert!(!t.points.is_empty());
            for (p, &v) in t.points.iter().zip(&t.nodes) {
                prop_assert!(route.nodes.contains(&v));
                let cyl = g.cylinder(v).expect("node");
                prop_assert!(cyl.contains(*p), "{p} outside {cyl:?}");
                let s = world.support(p.truncate(), p.z, 1e-6);
                prop_assert!(s.is_some(), "{p} on no surface");
            }
            // Never longer than an independent Dijkstra's.
            let (s, e) = (route.nodes[0], *route.nodes.last().expect("nodes"));
            let best = dijkstra(g, s, e, cost).expect("Dijkstra finds it too");
            prop_assert!(
                route.cost <= best + 1e-9 * (1.0 + best),
                "A* {} > Dijkstra {best}",
                route.cost
            );
        }
        Err(Error::NoRoute { .. }) => {
            // Then Dijkstra finds none either, between the same snapped nodes.
            let so = SearchOptions::default();
            let s = g.snap(a, routegraph::Endpoint::Start, cost, &so).expect("snapped");
            let e = g.snap(b, routegraph::Endpoint::Goal, cost, &so).expect("snapped");
            prop_assert!(dijkstra(g, s, e, cost).is_none());
        }
        Err(Error::OffSurface { .. } | Error::NoRoomAt { .. }) => {}
        Err(other) => prop_assert!(false, "unexpected {other}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn routes_keep_every_invariant(
        world in room(),
        ends in prop::array::uniform4(0.0..1.0f64),
    ) {
        let g = RouteGraph::build(&world, &GraphParams::default()).expect("graph");
        // The graph's own edges keep the build's step limit.
        for e in g.edges() {
            prop_assert!(e.step_m <= g.params().max_step_m + g.params().height_tolerance_m);
            prop_assert!(e.length_m > 0.0 && e.clearance_m >= g.params().min_passage_m);
            if e.kind == EdgeKind::Step {
                prop_assert!(e.step_m >= g.params().step_min_m);
            }
        }
        let f = &world.floors[0];
        let at = |u: f64, v: f64| {
            let xy = f.min + (f.max - f.min) * glam::DVec2::new(u, v);
            let z = world.support_below(xy.extend(5.0), 0.0).map_or(0.0, |s| s.z);
            xy.extend(z)
        };
        let (a, b) = (at(ends[0], ends[1]), at(ends[2], ends[3]));
        for p in [RouteProfile::adult(), RouteProfile::wheelchair(), RouteProfile::adult().with_narrow_penalty(0.6, 3.0)] {
            check(&world, &g, a, b, &p, Some(&p))?;
        }
        check(&world, &g, a, b, &ShortestLength, None)?;
    }
}

//! Route graph build and route queries on the synthetic office.
//!
//! `cargo bench -p routegraph --bench graph` (set SCANWALK_BENCH_POINTS to change the scan
//! size; default 7 M, the target size). The environment model is built in the
//! setup, not timed.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use pointenv::{synth, EnvironmentBuilder};
use routegraph::{plan_route, GraphParams, PlanOptions, RouteGraph, RouteProfile, SearchOptions};

fn bench(c: &mut Criterion) {
    let points = std::env::var("SCANWALK_BENCH_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7_000_000);
    let Ok((cloud, truth)) = synth::office(points, 1) else { return };
    let Ok(model) = EnvironmentBuilder::default().build(&cloud) else { return };
    drop(cloud);
    let params = GraphParams::for_environment(model.params());
    let mut group = c.benchmark_group("routegraph");
    group.sample_size(10);
    group.bench_function(format!("build_graph_{}k", points / 1000), |b| {
        b.iter(|| RouteGraph::build(&model, &params).map(|g| g.nodes().len()))
    });
    group.finish();

    let Ok(graph) = RouteGraph::build(&model, &params) else { return };
    let place = |name: &str| DVec3::from_array(truth.places[name]);
    let opts = SearchOptions::default();
    let mut group = c.benchmark_group("route");
    for (name, a, b, profile) in [
        ("adult_entrance_top", place("entrance"), place("top"), RouteProfile::adult()),
        ("wheelchair_entrance_top", place("entrance"), place("top"), RouteProfile::wheelchair()),
        ("adult_room_s1_room_n2", place("room_s1"), place("room_n2"), RouteProfile::adult()),
    ] {
        group.bench_function(name, |bch| {
            bch.iter(|| graph.route(black_box(a), black_box(b), &profile, &opts).map(|r| r.cost))
        });
    }
    let (a, b) = (place("entrance"), place("top"));
    group.bench_function("plan_adult_entrance_top_with_trajectory", |bch| {
        bch.iter(|| {
            plan_route(&model, &graph, a, b, &RouteProfile::adult(), &PlanOptions::default())
                .map(|p| p.trajectory.len())
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

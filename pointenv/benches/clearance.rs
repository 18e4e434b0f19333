//! Body-segment clearance against obstacle points: the model's horizontal hash grid
//! (`ObstacleGrid::segment_clearance`, what body clearance and the walker ask) against a
//! kiddo k-d tree over the same points (issue 13 part 5: the design card's k-d tree, used
//! where it is the better tool, or not at all; this bench decides).
//!
//! The k-d tree answers a segment's clearance as a k-d tree can: every point within the
//! cap plus the segment's half-length of its midpoint (a radius query), then the exact
//! distance to the segment for each. Both answers are checked equal before timing.
//!
//! `cargo bench -p pointenv --bench clearance` (set `SCANWALK_BENCH_CLEARANCE_POINTS` to
//! change the office's size; default 3 M, the main job's).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use pointenv::model::point_segment_distance;
use pointenv::{synth, EnvironmentBuilder, EnvironmentModel};

fn points() -> usize {
    std::env::var("SCANWALK_BENCH_CLEARANCE_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3_000_000)
}

/// Body segments where a walker's would be: over walk-surface points, 0.2–1.6 m up, 0.25
/// or 0.45 m long, in turning directions; with the cap body clearance searches to.
fn segments(model: &EnvironmentModel, n: usize) -> Vec<(DVec3, DVec3, f64)> {
    let walk: Vec<DVec3> = model
        .regions()
        .iter()
        .flat_map(|r| r.points.iter().map(|&i| model.q()[i as usize]))
        .collect();
    let step = (walk.len() / n).max(1);
    walk.iter()
        .step_by(step)
        .take(n)
        .enumerate()
        .map(|(k, p)| {
            let angle = k as f64 * 2.399_963;
            let len = if k % 2 == 0 { 0.25 } else { 0.45 };
            let up = 0.2 + (k % 8) as f64 * 0.2;
            let a = *p + DVec3::new(0.0, 0.0, up);
            let b = a + DVec3::new(angle.cos() * 0.3, angle.sin() * 0.3, -0.2).normalize() * len;
            (a, b, 0.4)
        })
        .collect()
}

fn kd_clearance(
    tree: &ImmutableKdTree<f64, 3>,
    pts: &[DVec3],
    a: DVec3,
    b: DVec3,
    cap: f64,
) -> f64 {
    let mid = (a + b) * 0.5;
    let reach = cap + a.distance(b) * 0.5;
    tree.query(&mid.to_array())
        .within::<SquaredEuclidean<f64>>(reach * reach)
        .unsorted()
        .execute()
        .iter()
        .map(|hit| point_segment_distance(pts[hit.item as usize], a, b))
        .fold(cap, f64::min)
}

fn clearance(c: &mut Criterion) {
    let Ok((cloud, _)) = synth::office(points(), 1) else { return };
    let Ok(model) = EnvironmentBuilder::default().build(&cloud) else { return };
    let obstacles: Vec<DVec3> = model.obstacles().iter().map(|&i| model.q()[i as usize]).collect();
    let coords: Vec<[f64; 3]> = obstacles.iter().map(|p| p.to_array()).collect();
    let Ok(tree) = ImmutableKdTree::<f64, 3>::new_from_slice(&coords) else { return };
    let queries = segments(&model, 20_000);
    let grid = model.obstacle_grid();
    for &(a, b, cap) in &queries {
        let (g, k) =
            (grid.segment_clearance(a, b, cap), kd_clearance(&tree, &obstacles, a, b, cap));
        assert!((g - k).abs() < 1e-9, "grid {g} vs k-d tree {k} for {a} – {b}");
    }
    let mut group = c.benchmark_group("segment_clearance_20k");
    group.bench_function("obstacle_grid", |bch| {
        bch.iter(|| {
            queries.iter().map(|&(a, b, cap)| grid.segment_clearance(a, b, cap)).sum::<f64>()
        })
    });
    group.bench_function("kiddo_immutable", |bch| {
        bch.iter(|| {
            queries
                .iter()
                .map(|&(a, b, cap)| kd_clearance(&tree, &obstacles, a, b, cap))
                .sum::<f64>()
        })
    });
    group.finish();
    let mut build = c.benchmark_group("obstacle_index_build");
    build.sample_size(10);
    build.bench_function("kiddo_immutable", |bch| {
        bch.iter(|| ImmutableKdTree::<f64, 3>::new_from_slice(black_box(&coords)).map(|t| t.size()))
    });
    build.finish();
}

criterion_group!(benches, clearance);
criterion_main!(benches);

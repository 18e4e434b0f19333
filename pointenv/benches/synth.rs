//! Synthetic office benchmarks: layout from the spec, scan planning (pilot scan), the
//! scan itself at 7 M points (the paper's size), and single-ray casting.
//!
//! `CARGO_TARGET_DIR=/work/target-synth cargo bench -p pointenv --bench synth`
//! (set `SCANWALK_BENCH_SYNTH_POINTS` to change the scan size).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use pointenv::synth::{OfficeSpec, Ray, ScanOptions, SyntheticBuilding};

fn points() -> usize {
    std::env::var("SCANWALK_BENCH_SYNTH_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7_000_000)
}

fn synth(c: &mut Criterion) {
    let mut group = c.benchmark_group("synth");
    group.bench_function("layout_office", |b| {
        b.iter(|| {
            SyntheticBuilding::office(black_box(OfficeSpec::default())).map(|o| o.solids().len())
        })
    });
    let Ok(building) = SyntheticBuilding::office(OfficeSpec::default()) else { return };
    let n = points();
    let opts = ScanOptions { target_points: n, seed: 1, ..Default::default() };
    group.bench_function("plan_scan", |b| b.iter(|| building.plan_scan(black_box(&opts))));
    let Ok(pattern) = building.plan_scan(&opts) else { return };
    group.sample_size(10);
    group.bench_function(format!("scan_{}k", n / 1000), |b| {
        b.iter(|| building.scan_with(building.stations(), black_box(&pattern), &opts).len())
    });
    group.sample_size(30);
    // 10 000 rays from the corridor's middle station, in a fan over all directions.
    let origin = building
        .stations()
        .iter()
        .find(|s| s.name == "corridor_g_mid")
        .map_or(DVec3::splat(1.5), |s| s.position);
    let rays: Vec<Ray> = (0..10_000)
        .map(|i| {
            let (az, el) = (i as f64 * 2.399_963, ((i % 97) as f64 / 96.0 - 0.4) * 2.6);
            Ray::new(origin, DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin()))
        })
        .collect();
    group.bench_function("cast_10k_rays", |b| {
        b.iter(|| rays.iter().filter_map(|r| building.cast_ray(r, 60.0)).count())
    });
    group.finish();
}

criterion_group!(benches, synth);
criterion_main!(benches);

//! Environment model build (Q, normals, W, obstacles) on the synthetic office.
//!
//! `cargo bench --bench environment` (set SCANWALK_BENCH_POINTS to change the size;
//! default 7 M, the target size).

use criterion::{criterion_group, criterion_main, Criterion};
use scanwalk::pointenv::{synth, EnvironmentBuilder};

fn build(c: &mut Criterion) {
    let points = std::env::var("SCANWALK_BENCH_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7_000_000);
    let Ok((cloud, _)) = synth::office(points, 1) else { return };
    let mut group = c.benchmark_group("environment");
    group.sample_size(10);
    group.bench_function(format!("build_{}k", points / 1000), |b| {
        b.iter(|| EnvironmentBuilder::default().build(&cloud).map(|m| m.regions().len()))
    });
    group.finish();
}

criterion_group!(benches, build);
criterion_main!(benches);

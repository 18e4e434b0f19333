//! Environment model build (Q, normals, W, obstacles) on the synthetic office, raw and as
//! 5 cm voxel centres (a pre-voxelized cloud: an OctoMap export, a grid-subsampled cloud),
//! and on the bundled real scan, each also reported per point of Q; and the raw office
//! modelled while it streams from a binary PLY file (reading included, the cloud never
//! held whole), as every command reads a file.
//!
//! `cargo bench --bench environment` (set SCANWALK_BENCH_POINTS to change the size;
//! default 7 M, the target size).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use scanwalk::pointenv::io::{read_cloud, write_cloud, CloudFile, ReadOptions, WriteOptions};
use scanwalk::pointenv::{synth, EnvironmentBuilder, PointCloud};

/// The pre-voxelized cloud's grid: Q's own default voxel (the hardest case, issue 13).
const VOXEL_CENTRES_M: f64 = 0.05;

fn build(c: &mut Criterion) {
    let points = std::env::var("SCANWALK_BENCH_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7_000_000);
    let Ok((cloud, _)) = synth::office(points, 1) else { return };
    let Ok(centres) = synth::voxel_centres(&cloud, VOXEL_CENTRES_M) else { return };
    let real = concat!(env!("CARGO_MANIFEST_DIR"), "/data/scans/indoor_room_lidar.pcd");
    let Ok(real) = read_cloud(real.as_ref(), &ReadOptions::default()) else { return };
    let clouds: [(String, &PointCloud); 3] = [
        (format!("build_{}k", points / 1000), &cloud),
        (format!("build_{}k_voxel_centres", points / 1000), &centres),
        ("build_real_scan".to_string(), &real.cloud),
    ];
    let mut group = c.benchmark_group("environment");
    group.sample_size(10);
    for (name, cloud) in clouds {
        let Ok(model) = EnvironmentBuilder::default().build(cloud) else { continue };
        // Throughput in points of Q: criterion then prints the time per Q point's inverse,
        // comparable across the three kinds of cloud.
        group.throughput(Throughput::Elements(model.q().len() as u64));
        group.bench_function(name, |b| {
            b.iter(|| EnvironmentBuilder::default().build(cloud).map(|m| m.regions().len()))
        });
    }
    // The same office streamed from disk: the file written once beside the other bench
    // clouds (target/bench-clouds), read twice a build.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench-clouds");
    let file = std::path::PathBuf::from(dir).join(format!("bench_office_{points}.ply"));
    let written = file.exists()
        || (std::fs::create_dir_all(dir).is_ok()
            && write_cloud(&file, &cloud, &WriteOptions::default()).is_ok());
    let opts = ReadOptions::default();
    if let (true, Ok(model)) = (written, EnvironmentBuilder::default().build(&cloud)) {
        group.throughput(Throughput::Elements(model.q().len() as u64));
        group.bench_function(format!("build_{}k_streamed_from_ply", points / 1000), |b| {
            b.iter(|| {
                EnvironmentBuilder::default()
                    .build_streamed(&mut CloudFile::new(&file, &opts), &mut |_| {})
                    .map(|m| m.regions().len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, build);
criterion_main!(benches);

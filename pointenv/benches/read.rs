//! Point I/O benchmarks: a 7 M-point binary little-endian PLY (written once into the
//! temp directory by this crate's writer), read by the fast reader and by ply-rs-bw's
//! generic reader, written; and the bundled real scan (PCD, binary_compressed).
//!
//! `CARGO_TARGET_DIR=/work/target-io cargo bench -p pointenv --bench read`

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use pointenv::io::{
    read_cloud, read_ply_generic_from_bytes, write_cloud, ReadOptions, WriteOptions,
};
use pointenv::PointCloud;

const POINTS: usize = 7_000_000;

/// A 7 M-point cloud shaped like a scanned floor of rooms (20 × 15 × 3 m), with colour.
fn cloud() -> PointCloud {
    let mut s = 0x243f_6a88_85a3_08d3u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let positions =
        (0..POINTS).map(|_| DVec3::new(next() * 20.0, next() * 15.0, next() * 3.0 - 1.3)).collect();
    let colors = Some((0..POINTS).map(|i| [i as u8, (i >> 8) as u8, (i >> 16) as u8]).collect());
    PointCloud { positions, intensity: None, colors }
}

fn ply_path() -> PathBuf {
    std::env::temp_dir().join(format!("pointenv-bench-7m-{}.ply", std::process::id()))
}

fn bundled_scan() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/scans/indoor_room_lidar.pcd")
}

fn bench_io(c: &mut Criterion) {
    let cloud = cloud();
    let ply = ply_path();
    write_cloud(&ply, &cloud, &WriteOptions::default()).expect("write the bench PLY");
    let opts = ReadOptions::default();

    let mut g = c.benchmark_group("ply_7m");
    g.sample_size(10);
    g.bench_function("read_binary_le_fast", |b| {
        b.iter(|| black_box(read_cloud(&ply, &opts).expect("read")).points_read)
    });
    let bytes = std::fs::read(&ply).expect("bench PLY bytes");
    g.bench_function("read_binary_le_ply_rs_bw_from_memory", |b| {
        b.iter(|| black_box(read_ply_generic_from_bytes(&bytes, &opts).expect("read")).points_read)
    });
    drop(bytes);
    let out = std::env::temp_dir().join(format!("pointenv-bench-out-{}.ply", std::process::id()));
    g.bench_function("write_binary_le", |b| {
        b.iter(|| write_cloud(&out, black_box(&cloud), &WriteOptions::default()).expect("write"))
    });
    g.finish();
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(&ply);

    let scan = bundled_scan();
    let mut g = c.benchmark_group("pcd_bundled");
    g.bench_function("read_binary_compressed_112k", |b| {
        b.iter(|| black_box(read_cloud(&scan, &opts).expect("read")).points_read)
    });
    g.finish();
}

criterion_group!(benches, bench_io);
criterion_main!(benches);

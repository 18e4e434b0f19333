//! Helpers shared by the `io_*` integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::DVec3;
use pointenv::io::{read_cloud, ReadOptions, ReadResult};
use pointenv::PointCloud;

/// The bundled real scan.
pub fn real_scan() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/scans/indoor_room_lidar.pcd")
}

/// A fresh temporary file path with the given extension (removed on drop).
pub struct TempFile(pub PathBuf);

impl TempFile {
    pub fn new(ext: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join("pointenv-io-tests");
        std::fs::create_dir_all(&dir).unwrap();
        TempFile(dir.join(format!("t{}-{n}.{ext}", std::process::id())))
    }

    pub fn path(&self) -> &Path {
        &self.0
    }

    pub fn write(&self, bytes: &[u8]) -> &Path {
        std::fs::write(&self.0, bytes).unwrap();
        &self.0
    }

    pub fn bytes(&self) -> Vec<u8> {
        std::fs::read(&self.0).unwrap()
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// A small deterministic cloud (a room-sized box of points) with optional attributes.
pub fn sample_cloud(n: usize, intensity: bool, colors: bool) -> PointCloud {
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let positions: Vec<DVec3> = (0..n)
        .map(|_| DVec3::new(next() * 8.0 - 4.0, next() * 6.0 - 3.0, next() * 3.0 - 1.3))
        .collect();
    let intensity = intensity.then(|| (0..n).map(|i| (i % 1000) as f32).collect());
    let colors = colors.then(|| (0..n).map(|i| [i as u8, (i * 7) as u8, (i * 13) as u8]).collect());
    PointCloud { positions, intensity, colors }
}

/// Reads with default options, panicking with the error on failure.
pub fn read(path: &Path) -> ReadResult {
    read_cloud(path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Asserts two clouds have equal positions within `tol` (m) and equal attributes.
pub fn assert_close(a: &PointCloud, b: &PointCloud, tol: f64) {
    assert_eq!(a.len(), b.len(), "point counts");
    for (i, (p, q)) in a.positions.iter().zip(&b.positions).enumerate() {
        assert!((*p - *q).abs().max_element() <= tol, "point {i}: {p} vs {q}");
    }
    assert_eq!(a.intensity, b.intensity, "intensity");
    assert_eq!(a.colors, b.colors, "colors");
}

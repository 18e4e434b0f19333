//! The bundled real scan (PCD, binary_compressed, 112,586 points).

mod io_support;

use io_support::{read, real_scan};
use pointenv::io::{read_cloud_from_bytes, read_cloud_with_progress, Format, ReadOptions, UpAxis};

#[test]
fn reads_every_point_of_the_bundled_scan() {
    let r = read(&real_scan());
    assert_eq!(r.points_read, 112_586);
    assert_eq!(r.points_dropped + r.cloud.len() as u64, 112_586);
    assert!(r.cloud.intensity.is_none() && r.cloud.colors.is_none());
    let mut z: Vec<f64> = r.cloud.positions.iter().map(|p| p.z).collect();
    z.sort_by(f64::total_cmp);
    let p1 = z[z.len() / 100];
    assert!((p1 - -1.31).abs() < 0.05, "1st percentile of z = {p1}");
}

#[test]
fn progress_is_called_per_chunk_and_ends_at_total() {
    let mut calls = Vec::new();
    let r = read_cloud_with_progress(&real_scan(), &ReadOptions::default(), &mut |d, t| {
        calls.push((d, t))
    })
    .unwrap();
    assert!(!calls.is_empty() && calls.len() < 10, "{} calls", calls.len());
    assert_eq!(calls.last(), Some(&(r.points_read, 112_586)));
    assert!(calls.windows(2).all(|w| w[0].0 <= w[1].0));
}

#[test]
fn bytes_and_file_agree_and_up_axis_rotates() {
    let bytes = std::fs::read(real_scan()).unwrap();
    let a = read(&real_scan());
    let b = read_cloud_from_bytes(&bytes, Format::Pcd, &ReadOptions::default()).unwrap();
    assert_eq!(a, b);
    let opts = ReadOptions { up: UpAxis::Y, ..ReadOptions::default() };
    let c = read_cloud_from_bytes(&bytes, Format::Pcd, &opts).unwrap();
    for (p, q) in a.cloud.positions.iter().zip(&c.cloud.positions) {
        assert_eq!(*q, glam::DVec3::new(p.x, -p.z, p.y));
    }
}

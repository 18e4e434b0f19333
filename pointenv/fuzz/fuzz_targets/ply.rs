//! The PLY reader: header checks, the hand-written binary and ascii body readers, and
//! ply-rs-bw's generic path on the same bytes. For binary files the two must agree.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pointenv::io::{read_cloud_from_bytes, read_ply_generic_from_bytes, Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    let opts = ReadOptions::default();
    let fast = read_cloud_from_bytes(data, Format::Ply, &opts);
    let generic = read_ply_generic_from_bytes(data, &opts);
    let binary = data.windows(13).take(256).any(|w| w == b"format binary");
    if let (true, Ok(f), Ok(g)) = (binary, &fast, &generic) {
        assert_eq!(f.points_read, g.points_read);
        assert_eq!(f.points_dropped, g.points_dropped);
        let bits = |v: &[glam::DVec3]| {
            v.iter().map(|p| p.to_array().map(f64::to_bits)).collect::<Vec<_>>()
        };
        assert_eq!(bits(&f.cloud.positions), bits(&g.cloud.positions));
        assert_eq!(f.cloud.colors, g.cloud.colors);
    }
    if let Ok(r) = &fast {
        assert_eq!(r.points_read - r.points_dropped, r.cloud.len() as u64);
        assert!(r.cloud.positions.iter().all(|p| p.is_finite()));
    }
});

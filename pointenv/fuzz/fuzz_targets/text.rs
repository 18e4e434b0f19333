//! The hand-written text (XYZ/CSV/TXT/PTS) reader.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pointenv::io::{read_cloud_from_bytes, Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    if let Ok(r) = read_cloud_from_bytes(data, Format::Xyz, &ReadOptions::default()) {
        assert_eq!(r.points_read - r.points_dropped, r.cloud.len() as u64);
        assert!(r.cloud.positions.iter().all(|p| p.is_finite()));
        if let Some(c) = &r.cloud.colors {
            assert_eq!(c.len(), r.cloud.len());
        }
    }
});

//! The synthetic scan: deterministic by seed, meets its point budget, lies on the
//! geometry within the noise, leaves a blind spot under each scanner and covers the
//! stair and the ramps. Clouds stay small (≤ 200 k points) for debug builds.

use std::sync::OnceLock;

use glam::DVec3;
use pointenv::synth::{OfficeSpec, ScanOptions, ScanPattern, SyntheticBuilding};
use pointenv::{Error, PointCloud};

fn building() -> &'static SyntheticBuilding {
    static B: OnceLock<SyntheticBuilding> = OnceLock::new();
    B.get_or_init(|| match SyntheticBuilding::office(OfficeSpec::default()) {
        Ok(b) => b,
        Err(e) => panic!("default office: {e}"),
    })
}

fn scan(opts: &ScanOptions) -> PointCloud {
    match building().scan(opts) {
        Ok(c) => c,
        Err(e) => panic!("scan: {e}"),
    }
}

/// The 200 k-point scan several tests share.
fn shared_cloud() -> &'static PointCloud {
    static C: OnceLock<PointCloud> = OnceLock::new();
    C.get_or_init(|| scan(&ScanOptions { target_points: 200_000, seed: 11, ..Default::default() }))
}

#[test]
fn same_seed_same_cloud_other_seed_other_cloud() {
    let opts = ScanOptions { target_points: 20_000, seed: 5, ..Default::default() };
    let a = scan(&opts);
    let b = scan(&opts);
    assert_eq!(a, b);
    let c = scan(&ScanOptions { seed: 6, ..opts.clone() });
    assert_ne!(a.positions, c.positions);
    // Without noise the seed only turns each station's azimuth origin.
    let quiet = ScanOptions { range_noise_m: 0.0, ..opts };
    assert_eq!(scan(&quiet), scan(&quiet));
}

#[test]
fn point_count_meets_the_target() {
    for target in [5_000, 40_000] {
        let c = scan(&ScanOptions { target_points: target, seed: 2, ..Default::default() });
        let ratio = c.len() as f64 / target as f64;
        assert!((ratio - 1.0).abs() < 0.1, "{target}: {} points", c.len());
    }
    let c = shared_cloud();
    assert!((c.len() as f64 / 200_000.0 - 1.0).abs() < 0.1, "{} points", c.len());
    let intensity = c.intensity.as_ref().expect("intensity");
    assert_eq!(intensity.len(), c.len());
    assert!(intensity.iter().all(|i| (0.0..=1.0).contains(i)));
    assert!(c.colors.is_none());
}

#[test]
fn points_lie_on_surfaces_within_the_noise() {
    let sigma = ScanOptions::default().range_noise_m;
    let c = shared_cloud();
    let t = building().truth();
    let mut max_d: f64 = 0.0;
    let mut noisy = 0;
    for p in c.positions.iter().step_by(7) {
        assert!(p.is_finite());
        for a in 0..3 {
            assert!(
                p[a] >= t.bounds_min[a] - 0.05 && p[a] <= t.bounds_max[a] + 0.05,
                "{p} outside"
            );
        }
        let d = building().distance_to_surface(*p);
        max_d = max_d.max(d);
        if d > 1e-6 {
            noisy += 1;
        }
    }
    assert!(max_d <= 4.0 * sigma + 1e-6, "a point is {max_d} m off the geometry");
    assert!(noisy > 1000, "the noise is missing");
    // Noise-free: exactly on the surfaces.
    let quiet =
        scan(&ScanOptions { target_points: 10_000, range_noise_m: 0.0, ..Default::default() });
    for p in &quiet.positions {
        assert!(building().distance_to_surface(*p) < 1e-6);
    }
}

#[test]
fn floor_under_a_scanner_is_blind() {
    let b = building();
    let st = b.stations().iter().find(|s| s.name == "room_s1").expect("station room_s1").clone();
    let opts = ScanOptions::default();
    let pattern = ScanPattern { azimuth_steps: 360, elevation_steps: 150 };
    let c = b.scan_with(std::slice::from_ref(&st), &pattern, &opts);
    let floor_z = st.position.z - 1.5;
    let blind = 1.5 * (30f64).to_radians().tan();
    let floor: Vec<f64> = c
        .positions
        .iter()
        .filter(|p| (p.z - floor_z).abs() < 0.02)
        .map(|p| ((p.x - st.position.x).powi(2) + (p.y - st.position.y).powi(2)).sqrt())
        .collect();
    assert!(!floor.is_empty());
    let nearest = floor.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(nearest > blind - 0.02, "floor point {nearest} m from the scanner");
    assert!(nearest < blind + 0.1, "blind spot too large: {nearest}");
    // Density falls off with range.
    let near = floor.iter().filter(|&&r| r < 2.0).count() as f64
        / (std::f64::consts::PI * (4.0 - blind * blind));
    let far = floor.iter().filter(|&&r| (3.0..3.5).contains(&r)).count() as f64
        / (std::f64::consts::PI * (3.5f64.powi(2) - 9.0));
    assert!(near > 2.0 * far, "near {near}/m² vs far {far}/m²");
    // Everything lies within the range limits.
    for p in &c.positions {
        let r = (*p - st.position).length();
        assert!(r >= opts.min_range_m - 0.02 && r <= opts.max_range_m + 0.02);
    }
}

#[test]
fn stair_treads_ramps_and_landings_are_covered() {
    let c = shared_cloud();
    let t = building().truth();
    let count_on = |min: [f64; 2], max: [f64; 2], z: &dyn Fn(f64, f64) -> f64| {
        c.positions
            .iter()
            .filter(|p| p.x > min[0] && p.x < max[0] && p.y > min[1] && p.y < max[1])
            .filter(|p| (p.z - z(p.x, p.y)).abs() < 0.015)
            .count()
    };
    for (i, tr) in t.stair.treads.iter().enumerate() {
        let n = count_on(tr.min, tr.max, &|_, _| tr.z);
        assert!(n >= 8, "tread {i} has {n} points");
    }
    for r in &t.ramps {
        for l in &r.landings {
            let n = count_on(l.min, l.max, &|_, _| l.z);
            assert!(n >= 20, "{} has {n} points", l.name);
        }
        for (i, run) in r.runs.iter().enumerate() {
            let (s, e) = (DVec3::from_array(run.start), DVec3::from_array(run.end));
            let z = |x: f64, _y: f64| s.z + (e.z - s.z) * (x - s.x) / (e.x - s.x);
            let n = count_on(run.min, run.max, &z);
            assert!(n >= 20, "{} run {i} has {n} points", r.name);
        }
    }
}

#[test]
fn every_station_contributes() {
    let b = building();
    let pattern = ScanPattern { azimuth_steps: 60, elevation_steps: 25 };
    for st in b.stations() {
        let c = b.scan_with(std::slice::from_ref(st), &pattern, &ScanOptions::default());
        assert!(
            c.len() as f64 > 0.9 * pattern.rays_per_station() as f64,
            "station {}: {} returns",
            st.name,
            c.len()
        );
    }
}

#[test]
fn scan_options_are_validated() {
    for opts in [
        ScanOptions { target_points: 0, ..Default::default() },
        ScanOptions { range_noise_m: f64::NAN, ..Default::default() },
        ScanOptions { max_range_m: -1.0, ..Default::default() },
        ScanOptions { elevation_min_deg: 90.0, ..Default::default() },
    ] {
        assert!(matches!(building().scan(&opts), Err(Error::InvalidSpec { .. })), "{opts:?}");
    }
}

#[test]
fn convenience_office() {
    let (cloud, truth) = pointenv::synth::office(8_000, 3).expect("office");
    assert!((cloud.len() as f64 / 8_000.0 - 1.0).abs() < 0.1);
    assert_eq!(&truth, building().truth());
}

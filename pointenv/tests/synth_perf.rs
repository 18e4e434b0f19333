//! Timing of the synthetic scan at full size. Ignored by default (it needs a release
//! build to be meaningful):
//!
//! ```text
//! cargo test -p pointenv --release --test synth_perf -- --ignored --nocapture
//! ```

use std::time::Instant;

use pointenv::synth::{OfficeSpec, ScanOptions, SyntheticBuilding};

#[test]
#[ignore = "timing at 7 M points; run in release with --ignored --nocapture"]
fn scan_seven_million_points() {
    let t0 = Instant::now();
    let building = SyntheticBuilding::office(OfficeSpec::default()).expect("default office");
    let t_build = t0.elapsed();
    let opts = ScanOptions { target_points: 7_000_000, seed: 1, ..Default::default() };
    let t1 = Instant::now();
    let pattern = building.plan_scan(&opts).expect("plan");
    let t_plan = t1.elapsed();
    let t2 = Instant::now();
    let cloud = building.scan_with(building.stations(), &pattern, &opts);
    let t_scan = t2.elapsed();
    println!(
        "solids {}, stations {}, pattern {:?}: {} points; layout {:.3} s, plan {:.3} s, scan {:.3} s ({} threads)",
        building.solids().len(),
        building.stations().len(),
        pattern,
        cloud.len(),
        t_build.as_secs_f64(),
        t_plan.as_secs_f64(),
        t_scan.as_secs_f64(),
        rayon::current_num_threads()
    );
    assert!((cloud.len() as f64 / 7e6 - 1.0).abs() < 0.1);
}

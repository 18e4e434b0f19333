//! `scanwalk evaluate` end to end on the 7 M-point synthetic office, platform → room_un1
//! (the 50 m route: down the steep ramp, along the ground-floor corridor, up the
//! stair, through the upper corridor to a 0.75 m door; about 50 m walked): read the PLY
//! file, build the model and the route graph, route, walk, run the criteria, write the
//! report folder. Adult profile, ADA 2010 rules.
//!
//! `cargo bench --bench evaluate` (SCANWALK_BENCH_POINTS changes the size; default 7 M).

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use scanwalk::accessibility::{Profile, RuleSet};
use scanwalk::evaluation_report::{write_report, Traced};
use scanwalk::pointenv::io::{self, ReadOptions, WriteOptions};
use scanwalk::pointenv::{synth, EnvironmentBuilder};
use scanwalk::scenario::Building;

fn end_to_end(c: &mut Criterion) {
    let points = std::env::var("SCANWALK_BENCH_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7_000_000);
    let dir = std::env::temp_dir().join("scanwalk-bench-evaluate");
    let cloud_path = dir.join("office.ply");
    let Ok((cloud, truth)) = synth::office(points, 1) else { return };
    if std::fs::create_dir_all(&dir).is_err()
        || io::write_cloud(&cloud_path, &cloud, &WriteOptions::default()).is_err()
    {
        return;
    }
    drop(cloud);
    let [from, to] = ["platform", "room_un1"].map(|p| glam::DVec3::from_array(truth.places[p]));
    let report = dir.join("report");

    let mut group = c.benchmark_group("evaluate");
    group.sample_size(10);
    group.bench_function(format!("end_to_end_{}k", points / 1000), |b| {
        b.iter(|| {
            let building = Building::read(
                Path::new(&cloud_path),
                &ReadOptions::default(),
                &EnvironmentBuilder::default(),
                &mut |_| {},
            )
            .expect("building");
            let outcomes = building
                .evaluate(from, to, &[Profile::adult()], RuleSet::Ada2010)
                .expect("evaluation");
            let traced: Vec<Traced> = outcomes.iter().map(|(e, o)| Traced::of(e, o)).collect();
            write_report(&report, &building.model, &traced).expect("report").len()
        })
    });
    group.finish();
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);

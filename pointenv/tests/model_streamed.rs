//! A cloud modelled while it streams from disk, never held whole (issue 13), is the model
//! of the same cloud in memory, bit for bit: across file formats, buildings, seeds, voxel
//! sizes, lattice clouds and clouds with non-finite points.

use glam::DVec3;
use pointenv::io::{read_cloud, write_cloud, CloudFile, Precision, ReadOptions, WriteOptions};
use pointenv::synth::{self, ScanOptions, StairShape, StairSpec, SyntheticBuilding};
use pointenv::{EnvironmentBuilder, EnvironmentModel, Error, PointCloud, PointSource};
use proptest::prelude::*;

/// Everything a model is made of, compared exactly.
fn assert_same(streamed: &EnvironmentModel, whole: &EnvironmentModel, what: &str) {
    assert_eq!(streamed.q(), whole.q(), "{what}: Q");
    assert_eq!(streamed.point_counts(), whole.point_counts(), "{what}: counts");
    assert_eq!(streamed.normals(), whole.normals(), "{what}: normals");
    assert_eq!(streamed.classes(), whole.classes(), "{what}: classes");
    assert_eq!(streamed.regions(), whole.regions(), "{what}: regions");
    assert_eq!(streamed.stairs(), whole.stairs(), "{what}: stairs");
    assert_eq!(streamed.ramps(), whole.ramps(), "{what}: ramps");
    assert_eq!(streamed.obstacles(), whole.obstacles(), "{what}: obstacles");
    let (s, w) = (streamed.stats(), whole.stats());
    assert_eq!(
        (s.input_points, s.dropped_points, s.q_points),
        (w.input_points, w.dropped_points, w.q_points)
    );
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("pointenv-streamed-{}-{name}", std::process::id()))
}

/// Writes `cloud` as `name`, models it read whole and streamed, and compares.
fn check_file(cloud: &PointCloud, name: &str, builder: &EnvironmentBuilder) -> EnvironmentModel {
    let path = temp(name);
    write_cloud(&path, cloud, &WriteOptions { precision: Precision::F64, ..Default::default() })
        .expect("write");
    let opts = ReadOptions::default();
    let read = read_cloud(&path, &opts).expect("read");
    let whole = builder.build(&read.cloud).expect("model of the cloud in memory");
    let mut file = CloudFile::new(&path, &opts);
    let streamed = builder.build_streamed(&mut file, &mut |_| {}).expect("streamed model");
    assert_eq!(file.points_read(), read.points_read, "{name}");
    assert_eq!(file.points_dropped(), read.points_dropped, "{name}");
    std::fs::remove_file(&path).ok();
    assert_same(&streamed, &whole, name);
    streamed
}

#[test]
fn the_office_streamed_from_every_format_is_the_office_in_memory() {
    let (cloud, _) = synth::office(300_000, 4).expect("office");
    let builder = EnvironmentBuilder::default();
    let formats = ["ply", "pcd", "las", "laz", "xyz", "e57"];
    for name in formats.map(|f| format!("office.{f}")) {
        let m = check_file(&cloud, &name, &builder);
        assert!(m.regions().len() > 5, "{name}: the floors are found");
    }
}

#[test]
fn stair_cases_and_voxel_sizes_stream_to_the_same_model() {
    let shapes = [
        (StairShape::Straight, 0.17, 0.28),
        (StairShape::L, 0.19, 0.26),
        (StairShape::U, 0.21, 0.24),
    ];
    for (k, (shape, riser, going)) in shapes.into_iter().enumerate() {
        let b =
            SyntheticBuilding::stair_case(StairSpec::new(shape, riser, going, 1.0)).expect("stair");
        let seed = 11 + k as u64;
        let cloud = b
            .scan(&ScanOptions { target_points: 150_000, seed, ..ScanOptions::default() })
            .expect("scan");
        for voxel in [0.04, 0.05, 0.07] {
            let builder = EnvironmentBuilder {
                voxel_size_m: voxel,
                normal_radius_m: 1.5 * voxel,
                ..EnvironmentBuilder::default()
            };
            let m = check_file(&cloud, &format!("stair{k}-{voxel}.ply"), &builder);
            // The detector's own reach (4 voxels a going at 7 cm) is not this test's.
            assert!(voxel > 0.06 || !m.stairs().is_empty(), "stair {k} at {voxel} m: found");
        }
    }
}

#[test]
fn a_lattice_cloud_streams_onto_the_same_grid() {
    let (cloud, _) = synth::office(300_000, 2).expect("office");
    let centres = synth::voxel_centres(&cloud, 0.05).expect("centres");
    check_file(&centres, "centres.ply", &EnvironmentBuilder::default());
}

/// A source whose second pass is not its first.
struct Changing {
    cloud: PointCloud,
    passes: usize,
}

impl PointSource for Changing {
    fn for_each_chunk(&mut self, chunk: &mut dyn FnMut(&[DVec3])) -> pointenv::Result<()> {
        self.passes += 1;
        let n = if self.passes == 1 { self.cloud.len() } else { self.cloud.len() / 2 };
        chunk(&self.cloud.positions[..n]);
        Ok(())
    }
}

#[test]
fn a_source_that_changes_between_passes_is_an_error() {
    let floor: Vec<DVec3> = (0..10_000)
        .map(|i| DVec3::new((i % 100) as f64 * 0.02, (i / 100) as f64 * 0.02, 0.0))
        .collect();
    let mut src = Changing { cloud: PointCloud::from_positions(floor), passes: 0 };
    let err = EnvironmentBuilder::default().build_streamed(&mut src, &mut |_| {}).unwrap_err();
    assert!(matches!(err, Error::SourceChanged { first: 10_000, second: 5_000 }), "{err}");
}

#[test]
fn a_failing_source_fails_the_build_with_its_error() {
    let path = temp("missing.ply");
    let opts = ReadOptions::default();
    let err = EnvironmentBuilder::default()
        .build_streamed(&mut CloudFile::new(&path, &opts), &mut |_| {})
        .unwrap_err();
    assert!(matches!(err, Error::Io { .. }), "{err}");
}

#[test]
fn streamed_stages_are_named_and_timed() {
    let (mut cloud, _) = synth::office(200_000, 1).expect("office");
    let mut stages = Vec::new();
    let m = EnvironmentBuilder::default()
        .build_streamed(&mut cloud, &mut |s| stages.push(s))
        .expect("model");
    assert_eq!(&stages[..3], ["bounds", "voxel", "normals"]);
    let timed: Vec<&str> = m.stats().seconds.iter().map(|(s, _)| s.as_str()).collect();
    assert_eq!(&timed[..2], ["bounds", "voxel"]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random boxes of floor and wall points in random order, with non-finite points
    /// among them, streamed in memory: the same model as built whole.
    #[test]
    fn any_cloud_streams_to_its_model(
        seed in any::<u64>(),
        rooms in 1usize..4,
        nans in 0usize..20,
        size in 0.03f64..0.09,
    ) {
        let mut s = seed | 1;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pts = Vec::new();
        for r in 0..rooms {
            let (x0, y0, z0) = (r as f64 * 3.0, next() * 2.0, r as f64 * 0.15);
            for _ in 0..15_000 {
                pts.push(DVec3::new(x0 + 3.0 * next(), y0 + 2.5 * next(), z0 + 0.004 * next()));
            }
            for _ in 0..4_000 {
                pts.push(DVec3::new(x0 + 3.0 * next(), y0, z0 + 2.4 * next()));
            }
        }
        for k in 0..nans {
            let i = (next() * pts.len() as f64) as usize;
            pts.insert(i, if k % 2 == 0 { DVec3::NAN } else { DVec3::new(f64::INFINITY, 0.0, 0.0) });
        }
        let builder = EnvironmentBuilder { voxel_size_m: size, normal_radius_m: 1.5 * size, ..EnvironmentBuilder::default() };
        let mut cloud = PointCloud::from_positions(pts);
        let whole = builder.build(&cloud);
        let streamed = builder.build_streamed(&mut cloud, &mut |_| {});
        match (streamed, whole) {
            (Ok(s), Ok(w)) => assert_same(&s, &w, "random rooms"),
            (Err(s), Err(w)) => prop_assert_eq!(s.to_string(), w.to_string()),
            (s, w) => prop_assert!(false, "streamed {:?} vs whole {:?}", s.err(), w.err()),
        }
    }
}

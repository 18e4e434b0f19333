//! Units, up axis and origin: order, exactness, precision of georeferenced input.

mod io_support;

use glam::DVec3;
use io_support::TempFile;
use pointenv::io::{
    read_cloud, read_cloud_from_bytes, write_cloud, Format, Precision, ReadOptions, Units, UpAxis,
    WriteOptions,
};
use pointenv::PointCloud;
use proptest::prelude::*;

fn xyz(p: DVec3) -> Vec<u8> {
    format!("{} {} {}\n", p.x, p.y, p.z).into_bytes()
}

fn read_one(bytes: &[u8], opts: &ReadOptions) -> DVec3 {
    read_cloud_from_bytes(bytes, Format::Xyz, opts).unwrap().cloud.positions[0]
}

#[test]
fn units_scale_to_metres() {
    let p = DVec3::new(1000.0, -250.0, 3.0);
    for (units, s) in [
        (Units::Metre, 1.0),
        (Units::Millimetre, 0.001),
        (Units::Centimetre, 0.01),
        (Units::Foot, 0.3048),
        (Units::UsSurveyFoot, 1200.0 / 3937.0),
    ] {
        let got = read_one(&xyz(p), &ReadOptions { units, ..Default::default() });
        assert_eq!(got, p * s, "{units:?}");
    }
    assert_eq!("us-ft".parse::<Units>().unwrap().metres_per_unit(), 1200.0 / 3937.0);
}

#[test]
fn each_up_axis_goes_to_z() {
    for (up, file_up) in [
        (UpAxis::X, DVec3::X),
        (UpAxis::Y, DVec3::Y),
        (UpAxis::Z, DVec3::Z),
        (UpAxis::NegX, -DVec3::X),
        (UpAxis::NegY, -DVec3::Y),
        (UpAxis::NegZ, -DVec3::Z),
    ] {
        let got = read_one(&xyz(file_up * 2.0), &ReadOptions { up, ..Default::default() });
        assert_eq!(got, DVec3::new(0.0, 0.0, 2.0), "{up:?}");
        assert!((up.rotation().determinant() - 1.0).abs() < 1e-15);
    }
}

#[test]
fn origin_is_subtracted_in_file_units_then_scaled_then_rotated() {
    let opts = ReadOptions {
        units: Units::Millimetre,
        up: UpAxis::Y,
        origin: DVec3::new(0.0, 1000.0, 0.0),
        ..Default::default()
    };
    let got = read_one(&xyz(DVec3::new(0.0, 2000.0, 500.0)), &opts);
    assert_eq!(got, DVec3::new(0.0, -0.5, 1.0));
}

#[test]
fn georeferenced_coordinates_keep_sub_millimetre_precision() {
    let base = DVec3::new(500_000.0, 5_400_000.0, 250.0);
    let local = [DVec3::new(0.0012, 0.0034, 0.0056), DVec3::new(12.3456, -7.8912, 1.2345)];
    let cloud = PointCloud::from_positions(local.iter().map(|p| *p + base).collect());
    for ext in ["ply", "pcd", "xyz", "las", "e57"] {
        let f = TempFile::new(ext);
        write_cloud(f.path(), &cloud, &WriteOptions::default()).unwrap();
        let r = read_cloud(f.path(), &ReadOptions { origin: base, ..Default::default() }).unwrap();
        for (got, want) in r.cloud.positions.iter().zip(&local) {
            let tol = if ext == "las" { 0.5e-4 + 1e-9 } else { 1e-9 };
            assert!((*got - *want).abs().max_element() <= tol, "{ext}: {got} vs {want}");
        }
    }
}

#[test]
fn f32_files_lose_only_what_f32_holds() {
    let cloud = PointCloud::from_positions(vec![DVec3::new(8_000.123_456, -0.000_1, 3.0)]);
    let f = TempFile::new("ply");
    write_cloud(
        f.path(),
        &cloud,
        &WriteOptions { precision: Precision::F32, ..Default::default() },
    )
    .unwrap();
    let got = read_cloud(f.path(), &ReadOptions::default()).unwrap().cloud.positions[0];
    assert!((got - cloud.positions[0]).abs().max_element() < 0.25e-3, "{got}");
}

fn axis() -> impl Strategy<Value = UpAxis> {
    proptest::sample::select(vec![
        UpAxis::X,
        UpAxis::Y,
        UpAxis::Z,
        UpAxis::NegX,
        UpAxis::NegY,
        UpAxis::NegZ,
    ])
}

fn units() -> impl Strategy<Value = Units> {
    proptest::sample::select(vec![
        Units::Metre,
        Units::Millimetre,
        Units::Centimetre,
        Units::Foot,
        Units::UsSurveyFoot,
    ])
}

proptest! {
    #[test]
    fn transform_is_origin_then_scale_then_a_proper_rotation(
        p in proptest::array::uniform3(-1e6f64..1e6),
        o in proptest::array::uniform3(-1e6f64..1e6),
        up in axis(),
        units in units(),
    ) {
        let (p, o) = (DVec3::from_array(p), DVec3::from_array(o));
        let opts = ReadOptions { units, up, origin: o, ..Default::default() };
        let got = read_one(&xyz(p), &opts);
        let want = up.rotation() * ((p - o) * units.metres_per_unit());
        prop_assert!((got - want).abs().max_element() <= 1e-9 * (1.0 + want.abs().max_element()));
        // Lengths are kept: a rotation, not a reflection or a shear.
        let q = read_one(&xyz(p + DVec3::X), &opts);
        prop_assert!(((q - got).length() - units.metres_per_unit()).abs() < 1e-6);
    }
}

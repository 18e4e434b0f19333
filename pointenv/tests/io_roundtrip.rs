//! Write with this crate's (or the format crates') writers, read back, compare.

mod io_support;

use glam::DVec3;
use io_support::{assert_close, read, sample_cloud, TempFile};
use pointenv::io::{
    read_cloud, read_cloud_from_bytes, read_ply_generic_from_bytes, write_cloud, Encoding, Format,
    Precision, ReadOptions, ScalarField, ScalarValues, WriteOptions,
};
use pointenv::{Error, PointCloud};

fn write(ext: &str, cloud: &PointCloud, opts: &WriteOptions<'_>) -> TempFile {
    let f = TempFile::new(ext);
    write_cloud(f.path(), cloud, opts).unwrap_or_else(|e| panic!("{e}"));
    f
}

#[test]
fn ply_every_encoding_and_precision_round_trips_through_both_readers() {
    let cloud = sample_cloud(3000, true, true);
    for encoding in [Encoding::Binary, Encoding::BinaryBigEndian, Encoding::Ascii] {
        for precision in [Precision::F32, Precision::F64, Precision::Auto] {
            let f =
                write("ply", &cloud, &WriteOptions { encoding, precision, ..Default::default() });
            let fast = read(f.path());
            let generic = read_ply_generic_from_bytes(&f.bytes(), &ReadOptions::default()).unwrap();
            assert_eq!(
                fast, generic,
                "{encoding:?} {precision:?}: fast and ply-rs-bw paths differ"
            );
            assert_eq!(fast.points_read, 3000);
            let tol = if precision == Precision::F64 { 0.0 } else { 1e-6 };
            assert_close(&fast.cloud, &cloud, tol);
        }
    }
}

#[test]
fn ply_auto_precision_picks_f64_for_georeferenced_coordinates() {
    let cloud = PointCloud::from_positions(vec![DVec3::new(500_000.123_4, 5_400_000.567_8, 312.1)]);
    let f = write("ply", &cloud, &WriteOptions::default());
    let text = String::from_utf8_lossy(&f.bytes()).into_owned();
    assert!(text.contains("property double x"), "{text}");
    assert_eq!(read(f.path()).cloud, cloud);
    let small = sample_cloud(10, false, false);
    let g = write("ply", &small, &WriteOptions::default());
    assert!(String::from_utf8_lossy(&g.bytes()).contains("property float x"));
}

#[test]
fn ply_extra_fields_are_declared_and_ignored_on_read() {
    let cloud = sample_cloud(100, false, true);
    let region: Vec<i32> = (0..100).map(|i| i % 5 - 1).collect();
    let class: Vec<u8> = (0..100).map(|i| (i % 3) as u8).collect();
    let extra = [
        ScalarField { name: "region", values: ScalarValues::I32(&region) },
        ScalarField { name: "class", values: ScalarValues::U8(&class) },
    ];
    for encoding in [Encoding::Binary, Encoding::Ascii] {
        let f = write(
            "ply",
            &cloud,
            &WriteOptions { extra_fields: &extra, encoding, ..Default::default() },
        );
        let bytes = f.bytes();
        let text = String::from_utf8_lossy(&bytes);
        assert!(
            text.contains("property int region\nproperty uchar class\nend_header"),
            "{text:.400}"
        );
        assert_close(&read(f.path()).cloud, &cloud, 1e-6);
    }
}

/// A PLY made by ply-rs-bw's own writer: a `face` element with a list before the
/// vertices, double coordinates, ushort colours, and a list property on the vertex
/// (which sends the vertex body through the crate's generic reader).
fn ply_rs_bw_file(encoding: ply_rs_bw::ply::Encoding, vertex_list: bool) -> Vec<u8> {
    use ply_rs_bw::ply::{
        Addable, DefaultElement, ElementDef, Ply, Property, PropertyDef, PropertyType, ScalarType,
    };
    let mut ply = Ply::<DefaultElement>::new();
    ply.header.encoding = encoding;
    let mut face = ElementDef::new("face".into());
    face.properties.add(PropertyDef::new(
        "vertex_indices".into(),
        PropertyType::List(ScalarType::UChar, ScalarType::Int),
    ));
    ply.header.elements.add(face);
    let mut vertex = ElementDef::new("vertex".into());
    for n in ["x", "y", "z"] {
        vertex.properties.add(PropertyDef::new(n.into(), PropertyType::Scalar(ScalarType::Double)));
    }
    for n in ["red", "green", "blue"] {
        vertex.properties.add(PropertyDef::new(n.into(), PropertyType::Scalar(ScalarType::UShort)));
    }
    if vertex_list {
        vertex.properties.add(PropertyDef::new(
            "tags".into(),
            PropertyType::List(ScalarType::UChar, ScalarType::Float),
        ));
    }
    ply.header.elements.add(vertex);
    let faces = (0..3)
        .map(|i| {
            let mut e = DefaultElement::new();
            e.insert("vertex_indices".into(), Property::ListInt(vec![i, i + 1, i + 2]));
            e
        })
        .collect();
    let vertices = (0..5)
        .map(|i| {
            let mut e = DefaultElement::new();
            e.insert("x".into(), Property::Double(f64::from(i) + 0.25));
            e.insert("y".into(), Property::Double(-f64::from(i)));
            e.insert("z".into(), Property::Double(f64::from(i) * 1e-3));
            e.insert("red".into(), Property::UShort(65535));
            e.insert("green".into(), Property::UShort(i as u16 * 257));
            e.insert("blue".into(), Property::UShort(0));
            if vertex_list {
                e.insert("tags".into(), Property::ListFloat(vec![1.0; i as usize]));
            }
            e
        })
        .collect();
    ply.payload.insert("face".into(), faces);
    ply.payload.insert("vertex".into(), vertices);
    let mut buf = Vec::new();
    ply_rs_bw::writer::Writer::new().write_ply(&mut buf, &mut ply).unwrap();
    buf
}

#[test]
fn ply_files_written_by_ply_rs_bw_read_back() {
    use ply_rs_bw::ply::Encoding as E;
    for encoding in [E::Ascii, E::BinaryLittleEndian, E::BinaryBigEndian] {
        for vertex_list in [false, true] {
            let bytes = ply_rs_bw_file(encoding, vertex_list);
            let r = read_cloud_from_bytes(&bytes, Format::Ply, &ReadOptions::default())
                .unwrap_or_else(|e| panic!("{encoding:?} list={vertex_list}: {e}"));
            assert_eq!(r.points_read, 5);
            for (i, p) in r.cloud.positions.iter().enumerate() {
                let i = i as f64;
                assert_eq!(*p, DVec3::new(i + 0.25, -i, i * 1e-3));
            }
            let colors = r.cloud.colors.unwrap();
            assert_eq!(colors[3], [255, 3, 0], "ushort colour scaled to 8 bits");
            assert!(r.cloud.intensity.is_none());
        }
    }
}

#[test]
fn pcd_every_encoding_round_trips() {
    let plain = sample_cloud(2000, false, false);
    let full = sample_cloud(2000, true, true);
    for cloud in [&plain, &full] {
        for encoding in [Encoding::Binary, Encoding::Ascii, Encoding::Compressed] {
            for precision in [Precision::F32, Precision::F64] {
                let f = write(
                    "pcd",
                    cloud,
                    &WriteOptions { encoding, precision, ..Default::default() },
                );
                let r = read(f.path());
                let tol = if precision == Precision::F64 { 0.0 } else { 1e-6 };
                assert_close(&r.cloud, cloud, tol);
                assert_eq!(r.points_read, 2000);
            }
        }
    }
}

#[test]
fn pcd_extra_fields_take_the_dynamic_path() {
    let cloud = sample_cloud(50, false, false);
    let region: Vec<i32> = (0..50).collect();
    let extra = [ScalarField { name: "region", values: ScalarValues::I32(&region) }];
    let f = write("pcd", &cloud, &WriteOptions { extra_fields: &extra, ..Default::default() });
    let head = String::from_utf8_lossy(&f.bytes()[..200]).into_owned();
    assert!(head.contains("FIELDS x y z region"), "{head}");
    assert_close(&read(f.path()).cloud, &cloud, 1e-6);
}

#[test]
fn las_and_laz_round_trip_at_a_tenth_of_a_millimetre() {
    for ext in ["las", "laz"] {
        for (i, c) in [(false, false), (true, true)] {
            let cloud = sample_cloud(5000, i, c);
            let f = write(ext, &cloud, &WriteOptions::default());
            let r = read(f.path());
            assert_eq!(r.points_read, 5000);
            let expected = PointCloud {
                intensity: Some(cloud.intensity.clone().unwrap_or_else(|| vec![0.0; 5000])),
                ..cloud.clone()
            };
            assert_close(&r.cloud, &expected, 0.5e-4 + 1e-9);
        }
    }
}

#[test]
fn las_keeps_millimetres_of_georeferenced_coordinates_with_an_origin() {
    let base = DVec3::new(500_000.0, 5_400_000.0, 300.0);
    let local = sample_cloud(1000, false, false);
    let geo = PointCloud::from_positions(local.positions.iter().map(|p| *p + base).collect());
    let f = write("las", &geo, &WriteOptions::default());
    let r = read_cloud(f.path(), &ReadOptions { origin: base, ..Default::default() }).unwrap();
    let expected = PointCloud { intensity: Some(vec![0.0; 1000]), ..local };
    assert_close(&r.cloud, &expected, 1e-4);
}

#[test]
fn e57_round_trips_exactly() {
    for (i, c) in [(false, false), (true, true)] {
        let cloud = sample_cloud(3000, i, c);
        let f = write("e57", &cloud, &WriteOptions::default());
        let r = read(f.path());
        assert_eq!(r.points_read, 3000);
        assert_close(&r.cloud, &cloud, 0.0);
    }
}

#[test]
fn text_formats_round_trip_exactly() {
    for ext in ["xyz", "csv", "txt"] {
        for (i, c) in [(false, false), (true, false), (false, true), (true, true)] {
            let cloud = sample_cloud(500, i, c);
            let f = write(ext, &cloud, &WriteOptions::default());
            let r = read(f.path());
            assert_close(&r.cloud, &cloud, 0.0);
        }
    }
}

#[test]
fn text_with_extra_fields_keeps_its_columns() {
    let cloud = sample_cloud(20, true, true);
    let region: Vec<i32> = (0..20).collect();
    let extra = [ScalarField { name: "region", values: ScalarValues::I32(&region) }];
    for ext in ["xyz", "csv"] {
        let f = write(ext, &cloud, &WriteOptions { extra_fields: &extra, ..Default::default() });
        assert_close(&read(f.path()).cloud, &cloud, 0.0);
    }
}

#[test]
fn write_origin_is_added_and_read_origin_subtracted() {
    let cloud = sample_cloud(100, false, false);
    let origin = DVec3::new(1000.0, -2000.0, 30.0);
    for ext in ["ply", "pcd", "xyz", "e57"] {
        let f = write(
            ext,
            &cloud,
            &WriteOptions { origin, precision: Precision::F64, ..Default::default() },
        );
        let r = read_cloud(f.path(), &ReadOptions { origin, ..Default::default() }).unwrap();
        assert_close(&r.cloud, &cloud, 1e-9);
    }
}

#[test]
fn writers_refuse_inconsistent_input() {
    let mut cloud = sample_cloud(10, true, false);
    let f = TempFile::new("ply");
    let short = [1u8; 3];
    let extra = [ScalarField { name: "class", values: ScalarValues::U8(&short) }];
    let e =
        write_cloud(f.path(), &cloud, &WriteOptions { extra_fields: &extra, ..Default::default() });
    assert!(matches!(e, Err(Error::FieldLength { expected: 10, found: 3, .. })), "{e:?}");
    let ten = [1u8; 10];
    let extra = [ScalarField { name: "my class", values: ScalarValues::U8(&ten) }];
    let e =
        write_cloud(f.path(), &cloud, &WriteOptions { extra_fields: &extra, ..Default::default() });
    assert!(matches!(e, Err(Error::Unsupported { .. })), "{e:?}");
    let las = TempFile::new("las");
    let extra = [ScalarField { name: "class", values: ScalarValues::U8(&ten) }];
    let e = write_cloud(
        las.path(),
        &cloud,
        &WriteOptions { extra_fields: &extra, ..Default::default() },
    );
    assert!(matches!(e, Err(Error::Unsupported { .. })), "{e:?}");
    cloud.positions[3].x = f64::NAN;
    let e = write_cloud(las.path(), &cloud, &WriteOptions::default());
    assert!(matches!(e, Err(Error::Unsupported { .. })), "{e:?}");
    cloud.intensity = Some(vec![0.0; 9]);
    let e = write_cloud(f.path(), &cloud, &WriteOptions::default());
    assert!(matches!(e, Err(Error::FieldLength { .. })), "{e:?}");
    let unknown = TempFile::new("obj");
    let e = write_cloud(unknown.path(), &cloud, &WriteOptions::default());
    assert!(matches!(e, Err(Error::UnknownFormat { .. })), "{e:?}");
}

#[test]
fn format_option_overrides_the_extension() {
    let cloud = sample_cloud(10, false, false);
    let f = write("dat", &cloud, &WriteOptions { format: Some(Format::Ply), ..Default::default() });
    let e = read_cloud(f.path(), &ReadOptions::default());
    assert!(matches!(e, Err(Error::UnknownFormat { .. })), "{e:?}");
    let r = read_cloud(f.path(), &ReadOptions { format: Some(Format::Ply), ..Default::default() });
    assert_close(&r.unwrap().cloud, &cloud, 1e-6);
    let upper = write("PLY", &cloud, &WriteOptions::default());
    assert_close(&read(upper.path()).cloud, &cloud, 1e-6);
}

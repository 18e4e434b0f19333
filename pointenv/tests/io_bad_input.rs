//! Bad input for every reader: truncations, flipped bytes, lying counts, NaN rows, empty
//! and header-only files. Each must give a typed error naming the file (or drop and
//! count the bad points), never a panic, a hang or a huge allocation.

mod io_support;

use glam::DVec3;
use io_support::{real_scan, sample_cloud, TempFile};
use pointenv::io::{
    read_cloud, read_cloud_from_bytes, write_cloud, Encoding, Format, Precision, ReadOptions,
    ReadResult, WriteOptions,
};
use pointenv::{Error, PointCloud};

fn bytes_of(ext: &str, cloud: &PointCloud, opts: &WriteOptions<'_>) -> Vec<u8> {
    let f = TempFile::new(ext);
    write_cloud(f.path(), cloud, opts).unwrap();
    f.bytes()
}

fn read_bytes(bytes: &[u8], format: Format) -> pointenv::Result<ReadResult> {
    read_cloud_from_bytes(bytes, format, &ReadOptions::default())
}

/// The error is one of the I/O variants and its message names the input.
#[track_caller]
fn assert_typed(r: &pointenv::Result<ReadResult>, context: &str) -> String {
    match r {
        Err(
            e @ (Error::Malformed { .. } | Error::EmptyCloud { .. } | Error::Unsupported { .. }),
        ) => {
            let msg = e.to_string();
            assert!(
                msg.contains("<memory>") || msg.contains("pointenv-io-tests"),
                "{context}: {msg}"
            );
            msg
        }
        Err(e) => panic!("{context}: unexpected error variant {e:?}"),
        Ok(r) => panic!("{context}: expected an error, read {} points", r.points_read),
    }
}

#[track_caller]
fn assert_malformed(r: &pointenv::Result<ReadResult>, context: &str, needle: &str) {
    assert!(matches!(r, Err(Error::Malformed { .. })), "{context}: {r:?}");
    let msg = assert_typed(r, context);
    assert!(msg.to_lowercase().contains(needle), "{context}: `{needle}` not in: {msg}");
}

/// Every strict prefix of a binary file is an error; of a text file, an error or fewer
/// points.
fn check_truncations(bytes: &[u8], format: Format, n: u64, text: bool) {
    let step = (bytes.len() / 400).max(1);
    let cuts = (0..bytes.len()).step_by(step).chain([bytes.len() - 1]);
    for cut in cuts {
        let r = read_bytes(&bytes[..cut], format);
        match &r {
            Ok(got) if text => assert!(got.points_read <= n, "{format} cut at {cut}"),
            _ => {
                assert_typed(&r, &format!("{format} truncated at {cut} of {}", bytes.len()));
            }
        }
    }
}

/// Flipping bytes never panics (the result may be an error or a different cloud).
fn check_flips(bytes: &[u8], format: Format) {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    for _ in 0..300 {
        let mut b = bytes.to_vec();
        for _ in 0..1 + (s % 4) {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let at = (s % b.len() as u64) as usize;
            if let Some(x) = b.get_mut(at) {
                *x ^= 1 << (s >> 60 & 7);
            }
        }
        let _ = read_bytes(&b, format);
    }
}

fn every_format_file() -> Vec<(Format, Vec<u8>, bool)> {
    let cloud = sample_cloud(40, true, true);
    let w = |encoding, precision| WriteOptions { encoding, precision, ..Default::default() };
    let mut out = vec![];
    for (encoding, text) in
        [(Encoding::Binary, false), (Encoding::BinaryBigEndian, false), (Encoding::Ascii, true)]
    {
        out.push((Format::Ply, bytes_of("ply", &cloud, &w(encoding, Precision::F32)), text));
    }
    for (encoding, text) in
        [(Encoding::Binary, false), (Encoding::Compressed, false), (Encoding::Ascii, true)]
    {
        out.push((Format::Pcd, bytes_of("pcd", &cloud, &w(encoding, Precision::F64)), text));
    }
    out.push((Format::Las, bytes_of("las", &cloud, &WriteOptions::default()), false));
    out.push((Format::Laz, bytes_of("laz", &cloud, &WriteOptions::default()), false));
    out.push((Format::E57, bytes_of("e57", &cloud, &WriteOptions::default()), false));
    out.push((Format::Xyz, bytes_of("xyz", &cloud, &WriteOptions::default()), true));
    out.push((Format::Csv, bytes_of("csv", &cloud, &WriteOptions::default()), true));
    out
}

#[test]
fn truncated_files_of_every_format_are_typed_errors() {
    for (format, bytes, text) in every_format_file() {
        assert_eq!(read_bytes(&bytes, format).unwrap().points_read, 40, "{format} intact");
        check_truncations(&bytes, format, 40, text);
    }
}

#[test]
fn flipped_bytes_never_panic() {
    for (format, bytes, _) in every_format_file() {
        check_flips(&bytes, format);
    }
}

#[test]
fn empty_files_are_typed_errors() {
    for format in [Format::Ply, Format::Pcd, Format::Las, Format::Laz, Format::E57, Format::Xyz] {
        let r = read_bytes(b"", format);
        assert_typed(&r, &format!("empty {format}"));
    }
    let f = TempFile::new("ply");
    let e = read_cloud(f.write(b""), &ReadOptions::default()).unwrap_err().to_string();
    assert!(e.contains(&f.path().display().to_string()) && e.contains("empty"), "{e}");
    let missing = read_cloud("/nonexistent/cloud.ply".as_ref(), &ReadOptions::default());
    assert!(matches!(missing, Err(Error::Io { .. })), "{missing:?}");
}

#[test]
fn garbage_is_a_typed_error() {
    let garbage: Vec<u8> =
        (0..5000u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8).collect();
    for format in [Format::Ply, Format::Pcd, Format::Las, Format::Laz, Format::E57, Format::Xyz] {
        assert_typed(&read_bytes(&garbage, format), &format!("garbage {format}"));
    }
    assert_malformed(&read_bytes(b"hello\nworld\n", Format::Ply), "not ply", "not a ply file");
    let r = read_bytes(&vec![b'a'; 2 << 20], Format::Ply);
    assert_malformed(&r, "long line", "not a ply file");
}

// ---- PLY ------------------------------------------------------------------------------

#[test]
fn ply_lying_and_header_only_files() {
    let head = |count: &str, format: &str| {
        format!("ply\nformat {format} 1.0\nelement vertex {count}\nproperty float x\nproperty float y\nproperty float z\nend_header\n")
    };
    for format in ["binary_little_endian", "binary_big_endian", "ascii"] {
        let mut b = head("4000000000", format).into_bytes();
        b.extend_from_slice(&[0u8; 120]);
        assert_malformed(&read_bytes(&b, Format::Ply), format, "4000000000");
        let r = read_bytes(head("0", format).as_bytes(), Format::Ply);
        assert!(matches!(r, Err(Error::EmptyCloud { read: 0, .. })), "{format}: {r:?}");
        let r = read_bytes(head("10", format).as_bytes(), Format::Ply);
        assert_malformed(&r, format, "10");
        let r = read_bytes(head("99999999999999999999999", format).as_bytes(), Format::Ply);
        assert_malformed(&r, format, "header");
    }
    let no_end = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n";
    assert_malformed(&read_bytes(no_end, Format::Ply), "no end_header", "end_header");
    let no_vertex =
        b"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int i\nend_header\n";
    assert_malformed(&read_bytes(no_vertex, Format::Ply), "no vertex", "vertex");
    let no_z = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n";
    assert_malformed(&read_bytes(no_z, Format::Ply), "no z", "`z`");
    let list_x = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\nend_header\n1 1 2 3\n";
    assert_malformed(&read_bytes(list_x, Format::Ply), "list x", "list");
    // A lying element count before the vertex element.
    let face_lie = b"ply\nformat binary_little_endian 1.0\nelement face 1000000\nproperty list uchar int i\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0\0\0\0\0\0\0\0\0\0";
    assert_malformed(&read_bytes(face_lie, Format::Ply), "face lie", "1000000");
}

#[test]
fn ply_ascii_errors_name_the_line() {
    let b = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 five 6\n7 8 9\n";
    assert_malformed(&read_bytes(b, Format::Ply), "bad number", "line 9");
    let b = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5          \n";
    assert_malformed(&read_bytes(b, Format::Ply), "short line", "line 9");
}

#[test]
fn ply_nan_rows_are_dropped_and_counted() {
    let mut cloud = sample_cloud(100, true, true);
    for i in [3, 50, 99] {
        cloud.positions[i].y = f64::NAN;
    }
    cloud.positions[7].z = f64::INFINITY;
    for encoding in [Encoding::Binary, Encoding::BinaryBigEndian, Encoding::Ascii] {
        let b = bytes_of("ply", &cloud, &WriteOptions { encoding, ..Default::default() });
        let r = read_bytes(&b, Format::Ply).unwrap();
        assert_eq!((r.points_read, r.points_dropped, r.cloud.len()), (100, 4, 96), "{encoding:?}");
        assert_eq!(r.cloud.intensity.as_ref().map(Vec::len), Some(96));
        assert_eq!(r.cloud.colors.as_ref().map(Vec::len), Some(96));
    }
    let all_nan = PointCloud::from_positions(vec![DVec3::NAN; 5]);
    let b = bytes_of("ply", &all_nan, &WriteOptions::default());
    let r = read_bytes(&b, Format::Ply);
    assert!(matches!(r, Err(Error::EmptyCloud { read: 5, dropped: 5, .. })), "{r:?}");
}

// ---- PCD ------------------------------------------------------------------------------

fn replace(bytes: &[u8], from: &str, to: &str) -> Vec<u8> {
    let at = bytes.windows(from.len()).position(|w| w == from.as_bytes()).unwrap();
    [&bytes[..at], to.as_bytes(), &bytes[at + from.len()..]].concat()
}

#[test]
fn pcd_lying_counts_and_sizes_are_refused_before_reading() {
    let scan = std::fs::read(real_scan()).unwrap();
    let r = read_bytes(&replace(&scan, "POINTS 112586", "POINTS 4000000000"), Format::Pcd);
    assert_malformed(&r, "compressed POINTS", "4000000000");
    let header_end = scan.windows(23).position(|w| w == b"DATA binary_compressed\n").unwrap() + 23;
    for (at, what) in [(header_end, "compressed size"), (header_end + 4, "uncompressed size")] {
        let mut b = scan.clone();
        b[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert_malformed(&read_bytes(&b, Format::Pcd), what, "bytes");
    }
    let cloud = sample_cloud(30, true, false);
    for encoding in [Encoding::Binary, Encoding::Ascii] {
        let b = bytes_of("pcd", &cloud, &WriteOptions { encoding, ..Default::default() });
        let r = read_bytes(&replace(&b, "POINTS 30", "POINTS 4000000000"), Format::Pcd);
        assert_malformed(&r, &format!("{encoding:?} POINTS"), "4000000000");
        let r =
            read_bytes(&replace(&b, "COUNT 1 1 1 1", "COUNT 1 1 1 99999999999999999"), Format::Pcd);
        assert_typed(&r, "huge COUNT");
    }
}

#[test]
fn pcd_header_only_missing_fields_and_nan_rows() {
    let head = |points: u32, data: &str| {
        format!("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n")
    };
    for data in ["ascii", "binary", "binary_compressed"] {
        let r = read_bytes(head(0, data).as_bytes(), Format::Pcd);
        assert!(
            matches!(r, Err(Error::EmptyCloud { .. }) | Err(Error::Malformed { .. })),
            "{data}: {r:?}"
        );
        assert_typed(&read_bytes(head(10, data).as_bytes(), Format::Pcd), data);
    }
    let no_z = "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
    let r = read_bytes(no_z.as_bytes(), Format::Pcd);
    assert!(matches!(r, Err(Error::Unsupported { .. })), "{r:?}");
    let body = "1 2 3\nnan 0 0\n4 inf 6\n7 8 9\n";
    let b = head(4, "ascii") + body;
    let r = read_bytes(b.as_bytes(), Format::Pcd).unwrap();
    assert_eq!((r.points_read, r.points_dropped), (4, 2));
    let bad = head(2, "ascii") + "1 2 3\n4 x 6\n";
    assert_malformed(&read_bytes(bad.as_bytes(), Format::Pcd), "bad token", "point 2");
    let mut cloud = sample_cloud(20, false, true);
    cloud.positions[4].x = f64::NAN;
    for encoding in [Encoding::Binary, Encoding::Compressed] {
        let b = bytes_of("pcd", &cloud, &WriteOptions { encoding, ..Default::default() });
        let r = read_bytes(&b, Format::Pcd).unwrap();
        assert_eq!((r.points_read, r.points_dropped), (20, 1), "{encoding:?}");
    }
}

// ---- LAS / LAZ ------------------------------------------------------------------------

/// Byte offsets in a LAS 1.2 public header.
const LAS_POINT_COUNT: usize = 107;
const LAS_X_SCALE: usize = 131;
const LAS_OFFSET_TO_POINTS: usize = 96;

#[test]
fn las_lying_counts_and_header_only_files() {
    let cloud = sample_cloud(50, true, true);
    for (ext, format) in [("las", Format::Las), ("laz", Format::Laz)] {
        let b = bytes_of(ext, &cloud, &WriteOptions::default());
        let mut lie = b.clone();
        lie[LAS_POINT_COUNT..LAS_POINT_COUNT + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        let r = read_bytes(&lie, format);
        if format == Format::Las {
            assert_malformed(&r, "LAS count", "4294967295");
        } else {
            assert_typed(&r, "LAZ count");
        }
        let offset = u32::from_le_bytes(
            b[LAS_OFFSET_TO_POINTS..LAS_OFFSET_TO_POINTS + 4].try_into().unwrap(),
        );
        let header_only = &b[..offset as usize];
        assert_typed(&read_bytes(header_only, format), &format!("{ext} header only"));
        let mut far = b.clone();
        far[LAS_OFFSET_TO_POINTS..LAS_OFFSET_TO_POINTS + 4]
            .copy_from_slice(&u32::MAX.to_le_bytes());
        assert_malformed(&read_bytes(&far, format), "offset", "byte");
    }
    let empty = bytes_of("las", &PointCloud::default(), &WriteOptions::default());
    let r = read_bytes(&empty, Format::Las);
    assert!(matches!(r, Err(Error::EmptyCloud { read: 0, .. })), "{r:?}");
}

#[test]
fn las_non_finite_coordinates_are_dropped_and_counted() {
    let b = bytes_of("las", &sample_cloud(30, false, false), &WriteOptions::default());
    let mut inf = b.clone();
    inf[LAS_X_SCALE..LAS_X_SCALE + 8].copy_from_slice(&f64::INFINITY.to_le_bytes());
    let r = read_bytes(&inf, Format::Las);
    assert!(matches!(r, Err(Error::EmptyCloud { read: 30, dropped: 30, .. })), "{r:?}");
}

// ---- E57 ------------------------------------------------------------------------------

#[test]
fn e57_nan_points_are_dropped_and_counted() {
    use e57::{E57Writer, Record, RecordDataType, RecordName, RecordValue};
    let f = TempFile::new("e57");
    {
        let mut w = E57Writer::from_file(f.path(), "guid-file").unwrap();
        let double = RecordDataType::Double { min: None, max: None };
        let proto = [RecordName::CartesianX, RecordName::CartesianY, RecordName::CartesianZ]
            .map(|name| Record { name, data_type: double.clone() })
            .to_vec();
        let mut pc = w.add_pointcloud("guid-pc", proto).unwrap();
        for i in 0..10 {
            let x = if i % 3 == 0 { f64::NAN } else { f64::from(i) };
            pc.add_point(vec![
                RecordValue::Double(x),
                RecordValue::Double(1.0),
                RecordValue::Double(2.0),
            ])
            .unwrap();
        }
        pc.finalize().unwrap();
        w.finalize().unwrap();
    }
    let r = read_cloud(f.path(), &ReadOptions::default()).unwrap();
    assert_eq!((r.points_read, r.points_dropped, r.cloud.len()), (10, 4, 6));
}

// ---- text -----------------------------------------------------------------------------

#[test]
fn text_errors_name_the_line_and_nan_rows_are_counted() {
    let b = b"1 2 3\n4 5 6\n7 eight 9\n";
    assert_malformed(&read_bytes(b, Format::Xyz), "bad number", "line 3");
    let b = b"1,2,3\n4,5\n";
    assert_malformed(&read_bytes(b, Format::Csv), "short", "line 2");
    let b = b"1,2,3\n4,,6\n";
    assert_malformed(&read_bytes(b, Format::Csv), "empty field", "line 2");
    let b = b"1 2 3\n\xff\xfe 1 1\n";
    assert_malformed(&read_bytes(b, Format::Xyz), "utf-8", "line 2");
    let b = b"1 2 3\nnan 1 1\n1 inf 1\n-inf 1 1\n5 5 5\n";
    let r = read_bytes(b, Format::Xyz).unwrap();
    assert_eq!((r.points_read, r.points_dropped), (5, 3));
    for header_only in [&b"x y z\n"[..], b"# nothing\n", b"\n\n", b""] {
        let r = read_bytes(header_only, Format::Xyz);
        assert!(matches!(r, Err(Error::EmptyCloud { .. })), "{r:?}");
    }
    let r = read_bytes(b"x y z\n1 2 3\nfoo bar baz\n", Format::Xyz);
    assert_malformed(&r, "late header", "line 3");
    let long = vec![b'1'; 100_000];
    assert_malformed(&read_bytes(&long, Format::Xyz), "long line", "line 1");
}

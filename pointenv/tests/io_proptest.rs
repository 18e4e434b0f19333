//! Property tests: no reader panics on arbitrary bytes or on mutations of valid files.

mod io_support;

use std::sync::OnceLock;

use io_support::{sample_cloud, TempFile};
use pointenv::io::{
    read_cloud_from_bytes, read_ply_generic_from_bytes, write_cloud, Encoding, Format, ReadOptions,
    WriteOptions,
};
use proptest::prelude::*;

const FORMATS: [Format; 7] =
    [Format::Ply, Format::Pcd, Format::Las, Format::Laz, Format::E57, Format::Xyz, Format::Csv];

/// Valid small files of every format and encoding, made once.
fn seeds() -> &'static [(Format, Vec<u8>)] {
    static SEEDS: OnceLock<Vec<(Format, Vec<u8>)>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        let cloud = sample_cloud(12, true, true);
        let mut out = Vec::new();
        let mut add = |ext: &str, format: Format, encoding: Encoding| {
            let f = TempFile::new(ext);
            let opts = WriteOptions { encoding, ..Default::default() };
            write_cloud(f.path(), &cloud, &opts).unwrap();
            out.push((format, f.bytes()));
        };
        for e in [Encoding::Binary, Encoding::BinaryBigEndian, Encoding::Ascii] {
            add("ply", Format::Ply, e);
        }
        for e in [Encoding::Binary, Encoding::Ascii, Encoding::Compressed] {
            add("pcd", Format::Pcd, e);
        }
        add("las", Format::Las, Encoding::Binary);
        add("laz", Format::Laz, Encoding::Binary);
        add("e57", Format::E57, Encoding::Binary);
        add("xyz", Format::Xyz, Encoding::Binary);
        add("csv", Format::Csv, Encoding::Binary);
        out
    })
}

/// Magic prefixes that get random bytes past the first check.
fn prefix(format: Format) -> &'static [u8] {
    match format {
        Format::Ply => b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
        Format::Pcd => b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n",
        Format::Las | Format::Laz => b"LASF",
        Format::E57 => b"ASTM-E57",
        Format::Xyz | Format::Csv => b"",
    }
}

fn read_all_ways(bytes: &[u8], format: Format) {
    let opts = ReadOptions::default();
    let _ = read_cloud_from_bytes(bytes, format, &opts);
    if format == Format::Ply {
        let _ = read_ply_generic_from_bytes(bytes, &opts);
    }
}

/// Counts, position bits, intensity bits and colours of a read.
type Bits = (u64, u64, Vec<[u64; 3]>, Option<Vec<u32>>, Option<Vec<[u8; 3]>>);

/// A read result as bits (NaN intensities compare equal).
fn bits(r: pointenv::io::ReadResult) -> Bits {
    let c = r.cloud;
    let p = c.positions.iter().map(|p| p.to_array().map(f64::to_bits)).collect();
    let i = c.intensity.map(|v| v.iter().map(|x| x.to_bits()).collect());
    (r.points_read, r.points_dropped, p, i, c.colors)
}

proptest! {
    // 128 cases by default; `PROPTEST_CASES=20000` for a longer hunt.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(128),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_bytes_never_panic(
        format in proptest::sample::select(FORMATS.to_vec()),
        with_prefix in any::<bool>(),
        tail in proptest::collection::vec(any::<u8>(), 0..2048),
    ) {
        let mut bytes = if with_prefix { prefix(format).to_vec() } else { Vec::new() };
        bytes.extend_from_slice(&tail);
        read_all_ways(&bytes, format);
    }

    #[test]
    fn mutated_valid_files_never_panic(
        seed in 0usize..11,
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
        cut in proptest::option::of(any::<prop::sample::Index>()),
    ) {
        let (format, bytes) = &seeds()[seed % seeds().len()];
        let mut b = bytes.clone();
        for (at, x) in &flips {
            let i = at.index(b.len());
            b[i] ^= x;
        }
        if let Some(cut) = cut {
            b.truncate(cut.index(b.len()));
        }
        read_all_ways(&b, *format);
    }

    #[test]
    fn fast_and_generic_ply_readers_agree(
        seed in 0usize..3,
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..3),
    ) {
        let (_, bytes) = &seeds()[seed];
        let mut b = bytes.clone();
        // Only the body: a mutated header may be read differently by design.
        let body = b.windows(11).position(|w| w == b"end_header\n").map_or(0, |p| p + 11);
        for (at, x) in &flips {
            let i = body + at.index(b.len() - body);
            b[i] ^= x;
        }
        let opts = ReadOptions::default();
        let fast = read_cloud_from_bytes(&b, Format::Ply, &opts).ok().map(bits);
        let generic = read_ply_generic_from_bytes(&b, &opts).ok().map(bits);
        if seed == 2 {
            // Ascii: the crate's grammar refuses `nan`/`1.` forms the fast reader takes.
            if let (Some(f), Some(g)) = (&fast, &generic) {
                prop_assert_eq!(f, g);
            }
        } else {
            prop_assert_eq!(fast, generic);
        }
    }
}

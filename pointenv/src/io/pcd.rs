//! PCD reading and writing via pcd-rs.
//!
//! pcd-rs trusts its header (a lying `POINTS` count or compressed size makes it allocate
//! gigabytes and abort), so the header is parsed and checked against the file size here
//! first; the body is then read by pcd-rs record by record straight into the sink (never
//! collected). The common `x y z` float layouts use pcd-rs's typed reader, anything else
//! its dynamic one.

use std::io::{BufRead, Read, Seek, SeekFrom};
use std::path::Path;

use glam::DVec3;
use pcd_rs::{DataKind, DynRecord, Field, FieldDef, PcdMeta, Schema, ValueKind, WriterInit};

use super::limits::{
    capacity, check_fits, io_error, malformed, read_error, unsupported, Counting, CHUNK_POINTS,
    MAX_HEADER_BYTES,
};
use super::transform::{float_to_u8, int_to_u8, u16_to_u8, ColorKind, PointSink};
use super::{Ctx, Encoding, ReadResult, ScalarValues, WriteOptions};
use crate::{Error, PointCloud};

const FORMAT: &str = "PCD";

/// LZF expands at most ~88× (a 3-byte back reference to 264 bytes); anything claiming
/// more is a lie.
const MAX_LZF_RATIO: u64 = 100;

#[derive(pcd_rs::PcdDeserialize)]
struct XyzF32 {
    x: f32,
    y: f32,
    z: f32,
}

#[derive(pcd_rs::PcdDeserialize)]
struct XyzF64 {
    x: f64,
    y: f64,
    z: f64,
}

/// Where the fields the reader wants are, as indices into a `DynRecord` (which leaves
/// out `_` padding fields).
#[derive(Debug, Clone, Copy)]
struct Wanted {
    xyz: [usize; 3],
    intensity: Option<usize>,
    packed_rgb: Option<usize>,
    rgb: Option<[usize; 3]>,
}

fn wanted(fields: &[FieldDef], path: &Path) -> crate::Result<Wanted> {
    let named: Vec<&FieldDef> = fields.iter().filter(|f| !f.is_padding()).collect();
    let find = |names: &[&str]| named.iter().position(|f| names.contains(&f.name.as_str()));
    let mut xyz = [0; 3];
    for (slot, axis) in xyz.iter_mut().zip(["x", "y", "z"]) {
        *slot = find(&[axis])
            .ok_or_else(|| unsupported(path, FORMAT, format!("a cloud without field `{axis}`")))?;
    }
    let intensity = find(&["intensity", "i"]);
    let packed_rgb = find(&["rgb", "rgba"]);
    let rgb = match (find(&["r", "red"]), find(&["g", "green"]), find(&["b", "blue"])) {
        (Some(r), Some(g), Some(b)) => Some([r, g, b]),
        _ => None,
    };
    Ok(Wanted { xyz, intensity, packed_rgb, rgb })
}

/// Reads a PCD file.
pub(crate) fn read<R: BufRead + Seek>(mut src: R, ctx: &mut Ctx<'_>) -> crate::Result<ReadResult> {
    let path = ctx.path;
    if ctx.len == 0 {
        return Err(malformed(path, FORMAT, "the file is empty"));
    }
    let mut counted = Counting::new((&mut src).take(MAX_HEADER_BYTES));
    let meta = PcdMeta::from_reader(&mut counted)
        .map_err(|e| malformed(path, FORMAT, format!("bad header: {e}")))?;
    let body = ctx.len.saturating_sub(counted.pos);

    let fields = &meta.field_defs.fields;
    let mut record = 0u64;
    let mut tokens = 0u64;
    for f in fields {
        let bytes = (f.kind.byte_size() as u64).checked_mul(f.count);
        record = bytes.and_then(|b| record.checked_add(b)).ok_or_else(|| {
            malformed(path, FORMAT, format!("field `{}` has an absurd COUNT {}", f.name, f.count))
        })?;
        tokens = tokens.saturating_add(f.count);
    }
    let w = wanted(fields, path)?;
    for (i, axis) in w.xyz.iter().zip(["x", "y", "z"]) {
        let def = fields.iter().filter(|f| !f.is_padding()).nth(*i);
        if def.is_some_and(|d| d.count != 1) {
            return Err(unsupported(
                path,
                FORMAT,
                format!("field `{axis}` with COUNT other than 1"),
            ));
        }
    }
    let n = meta.num_points;
    let max_points = match meta.data {
        DataKind::Binary => {
            check_fits(path, FORMAT, "points", n, record, body)?;
            body / record.max(1)
        }
        DataKind::Ascii => {
            let min = tokens.saturating_mul(2);
            check_fits(path, FORMAT, "points", n, min, body.saturating_add(1))?;
            body / min.max(1)
        }
        DataKind::BinaryCompressed => {
            let mut sizes = [0u8; 8];
            src.read_exact(&mut sizes)
                .map_err(|e| read_error(path, FORMAT, "in the compressed block's sizes", e))?;
            let [c0, c1, c2, c3, u0, u1, u2, u3] = sizes;
            let compressed = u64::from(u32::from_le_bytes([c0, c1, c2, c3]));
            let uncompressed = u64::from(u32::from_le_bytes([u0, u1, u2, u3]));
            check_fits(path, FORMAT, "compressed bytes", compressed, 1, body.saturating_sub(8))?;
            let expected = n.checked_mul(record);
            if n > 0 && expected != Some(uncompressed) {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!(
                        "header declares {n} points of {record} bytes but the compressed block \
                         holds {uncompressed} bytes"
                    ),
                ));
            }
            if uncompressed > compressed.saturating_mul(MAX_LZF_RATIO) {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!("{compressed} compressed bytes cannot hold {uncompressed} bytes"),
                ));
            }
            n
        }
    };
    src.seek(SeekFrom::Start(0)).map_err(|e| io_error(path, e))?;

    let has_color = w.packed_rgb.is_some() || w.rgb.is_some();
    let colors = if has_color { ColorKind::Narrow } else { ColorKind::None };
    let mut sink = PointSink::new(
        ctx.opts,
        ctx.stream.take(),
        capacity(n, max_points),
        w.intensity.is_some(),
        colors,
    );
    let names: Vec<(&str, ValueKind)> = fields.iter().map(|f| (f.name.as_str(), f.kind)).collect();
    let progress = &mut *ctx.progress;
    let bad = |i: u64, e: pcd_rs::Error| match e {
        pcd_rs::Error::IoError(io) => read_error(path, FORMAT, &format!("in point {}", i + 1), io),
        e => malformed(path, FORMAT, format!("point {}: {e}", i + 1)),
    };
    let open = |e: pcd_rs::Error| malformed(path, FORMAT, format!("cannot read the body: {e}"));
    let mut done = 0u64;
    let mut tick = |done: u64| {
        if done % CHUNK_POINTS as u64 == 0 || done == n {
            progress(done, n);
        }
    };
    match names.as_slice() {
        [("x", ValueKind::F32), ("y", ValueKind::F32), ("z", ValueKind::F32)] => {
            let reader = pcd_rs::Reader::<XyzF32, _>::from_reader(src).map_err(open)?;
            for r in reader {
                let p = r.map_err(|e| bad(done, e))?;
                sink.push(DVec3::new(p.x.into(), p.y.into(), p.z.into()), 0.0, [0; 3]);
                done += 1;
                tick(done);
            }
        }
        [("x", ValueKind::F64), ("y", ValueKind::F64), ("z", ValueKind::F64)] => {
            let reader = pcd_rs::Reader::<XyzF64, _>::from_reader(src).map_err(open)?;
            for r in reader {
                let p = r.map_err(|e| bad(done, e))?;
                sink.push(DVec3::new(p.x, p.y, p.z), 0.0, [0; 3]);
                done += 1;
                tick(done);
            }
        }
        _ => {
            let reader = pcd_rs::DynReader::from_reader(src).map_err(open)?;
            for r in reader {
                let rec = r.map_err(|e| bad(done, e))?;
                push_dyn(&rec, &w, &mut sink);
                done += 1;
                tick(done);
            }
        }
    }
    if done < n {
        return Err(malformed(path, FORMAT, format!("file truncated after {done} of {n} points")));
    }
    sink.finish(path)
}

fn first(f: Option<&Field>) -> f64 {
    macro_rules! v {
        ($v:expr) => {
            $v.first().map_or(f64::NAN, |&x| x as f64)
        };
    }
    match f {
        Some(Field::I8(v)) => v!(v),
        Some(Field::I16(v)) => v!(v),
        Some(Field::I32(v)) => v!(v),
        Some(Field::I64(v)) => v!(v),
        Some(Field::U8(v)) => v!(v),
        Some(Field::U16(v)) => v!(v),
        Some(Field::U32(v)) => v!(v),
        Some(Field::U64(v)) => v!(v),
        Some(Field::F32(v)) => v!(v),
        Some(Field::F64(v)) => v!(v),
        None => f64::NAN,
    }
}

/// PCL's packed colour: `0x00RRGGBB` in the bits of a float, or a u32.
fn packed(f: Option<&Field>) -> [u8; 3] {
    let bits = match f {
        Some(Field::F32(v)) => v.first().map(|x| x.to_bits()),
        Some(Field::U32(v)) => v.first().copied(),
        Some(Field::I32(v)) => v.first().map(|&x| x as u32),
        _ => None,
    };
    bits.map_or([0; 3], |b| [(b >> 16) as u8, (b >> 8) as u8, b as u8])
}

fn channel(f: Option<&Field>) -> u8 {
    match f {
        Some(Field::U8(v)) => v.first().copied().unwrap_or(0),
        Some(Field::U16(v)) => v.first().copied().map_or(0, u16_to_u8),
        Some(Field::F32(_) | Field::F64(_)) => float_to_u8(first(f)),
        other => int_to_u8(first(other) as i64),
    }
}

fn push_dyn(rec: &DynRecord, w: &Wanted, sink: &mut PointSink) {
    let get = |i: usize| rec.0.get(i);
    let [x, y, z] = w.xyz.map(|i| first(get(i)));
    let intensity = w.intensity.map_or(0.0, |i| first(get(i)) as f32);
    let color = match (w.packed_rgb, w.rgb) {
        (Some(i), _) => packed(get(i)),
        (None, Some(c)) => c.map(|i| channel(get(i))),
        (None, None) => [0; 3],
    };
    sink.push(DVec3::new(x, y, z), intensity, color);
}

/// Writes `cloud` as PCD (see [`super::write_cloud`]).
pub(crate) fn write(
    path: &Path,
    cloud: &PointCloud,
    opts: &WriteOptions<'_>,
    f32_coords: bool,
) -> crate::Result<()> {
    let data_kind = match opts.encoding {
        Encoding::Binary => DataKind::Binary,
        Encoding::Ascii => DataKind::Ascii,
        Encoding::Compressed => DataKind::BinaryCompressed,
        Encoding::BinaryBigEndian => {
            return Err(unsupported(path, FORMAT, "big-endian encoding"));
        }
    };
    let coord = if f32_coords { ValueKind::F32 } else { ValueKind::F64 };
    let mut schema: Vec<(String, ValueKind, u64)> =
        ["x", "y", "z"].iter().map(|a| (a.to_string(), coord, 1)).collect();
    if cloud.intensity.is_some() {
        schema.push(("intensity".into(), ValueKind::F32, 1));
    }
    if cloud.colors.is_some() {
        schema.push(("rgb".into(), ValueKind::F32, 1));
    }
    for f in opts.extra_fields {
        let kind = match f.values {
            ScalarValues::U8(_) => ValueKind::U8,
            ScalarValues::I32(_) => ValueKind::I32,
            ScalarValues::F32(_) => ValueKind::F32,
            ScalarValues::F64(_) => ValueKind::F64,
        };
        schema.push((f.name.to_owned(), kind, 1));
    }
    let pcd_err = |e: pcd_rs::Error| match e {
        pcd_rs::Error::IoError(io) => io_error(path, io),
        e => Error::Unsupported { path: path.to_path_buf(), format: FORMAT, what: e.to_string() },
    };
    let n = cloud.positions.len() as u64;
    let init = WriterInit {
        width: n,
        height: 1,
        viewpoint: Default::default(),
        data_kind,
        schema: Some(schema.into_iter().collect::<Schema>()),
        version: None,
    };
    let mut writer = init.create::<DynRecord, _>(path).map_err(pcd_err)?;
    for (k, p) in cloud.positions.iter().enumerate() {
        let p = *p + opts.origin;
        let mut fields = Vec::with_capacity(5 + opts.extra_fields.len());
        if f32_coords {
            fields.extend([p.x, p.y, p.z].map(|c| Field::F32(vec![c as f32])));
        } else {
            fields.extend([p.x, p.y, p.z].map(|c| Field::F64(vec![c])));
        }
        if let Some(v) = &cloud.intensity {
            fields.push(Field::F32(vec![v.get(k).copied().unwrap_or(0.0)]));
        }
        if let Some(v) = &cloud.colors {
            let [r, g, b] = v.get(k).copied().unwrap_or([0; 3]);
            let bits = u32::from(r) << 16 | u32::from(g) << 8 | u32::from(b);
            fields.push(Field::F32(vec![f32::from_bits(bits)]));
        }
        for f in opts.extra_fields {
            fields.push(match f.values {
                ScalarValues::U8(v) => Field::U8(vec![v.get(k).copied().unwrap_or(0)]),
                ScalarValues::I32(v) => Field::I32(vec![v.get(k).copied().unwrap_or(0)]),
                ScalarValues::F32(v) => Field::F32(vec![v.get(k).copied().unwrap_or(0.0)]),
                ScalarValues::F64(v) => Field::F64(vec![v.get(k).copied().unwrap_or(0.0)]),
            });
        }
        writer.push(&DynRecord(fields)).map_err(pcd_err)?;
    }
    writer.finish().map_err(pcd_err)
}

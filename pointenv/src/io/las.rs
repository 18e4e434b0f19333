//! LAS and LAZ reading and writing via the `las` crate (with its `laz` feature).
//!
//! The raw header is read and checked against the file size first (point count × record
//! length, the extended VLR's length, the LAZ chunk count), because `las` trusts it:
//! `read_all` on a lying count aborts allocating ~136 GB. Points are then read in
//! batches with `fill_points` straight into the sink.

use std::io::{BufWriter, Read, Seek, SeekFrom};
use std::path::Path;

use ::las::{raw, Builder, Color, Point, PointDataBuilder, Transform, Vector, Version};
use glam::DVec3;

use super::limits::{
    capacity, check_fits, io_error, malformed, read_error, unsupported, CHUNK_POINTS,
};
use super::transform::{ColorKind, PointSink};
use super::{Ctx, ReadResult};
use crate::{Error, PointCloud};

const FORMAT: &str = "LAS";

/// LAS coordinate resolution when writing (0.1 mm).
const WRITE_SCALE: f64 = 1e-4;

fn las_error(path: &Path, what: &str, e: ::las::Error) -> Error {
    match e {
        ::las::Error::Io(io) => read_error(path, FORMAT, what, io),
        e => malformed(path, FORMAT, format!("{what}: {e}")),
    }
}

/// Checks the raw header against the file size; returns the point count and an upper
/// bound on the points the file can hold.
fn validate<R: Read + Seek>(src: &mut R, len: u64, path: &Path) -> crate::Result<(u64, u64)> {
    let h = raw::Header::read_from(&mut *src).map_err(|e| las_error(path, "bad header", e))?;
    let offset = u64::from(h.offset_to_point_data);
    if offset > len || u64::from(h.header_size) > len {
        return Err(malformed(
            path,
            FORMAT,
            format!("header puts the points at byte {offset} of a {len}-byte file"),
        ));
    }
    let n = if h.number_of_point_records > 0 {
        u64::from(h.number_of_point_records)
    } else {
        h.large_file.map_or(0, |l| l.number_of_point_records)
    };
    let record = u64::from(h.point_data_record_length);
    let compressed = h.point_data_record_format & 0xC0 != 0;
    let body = len - offset;
    if n.checked_mul(record).and_then(|b| b.checked_add(offset)).is_none() {
        return Err(malformed(path, FORMAT, format!("header declares an absurd {n} points")));
    }
    if !compressed {
        check_fits(path, FORMAT, "points", n, record, body)?;
    }
    if let Some(evlr) = h.evlr.filter(|e| e.start_of_first_evlr > 0 && e.number_of_evlrs > 0) {
        let start = evlr.start_of_first_evlr;
        let mut head = [0u8; 60];
        let at = src.seek(SeekFrom::Start(start)).and_then(|_| src.read_exact(&mut head));
        let length = head.get(20..28).and_then(|b| <[u8; 8]>::try_from(b).ok());
        match (at, length) {
            (Ok(()), Some(l)) if u64::from_le_bytes(l) <= len.saturating_sub(start + 60) => {}
            _ => {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!("the extended VLR at byte {start} does not fit in the file"),
                ))
            }
        }
    }
    if compressed {
        check_chunk_table(src, offset, len, path)?;
    }
    let max_points = if compressed { body } else { body / record.max(1) };
    Ok((n, max_points))
}

/// LAZ: the chunk count at the chunk table must be one a file of this size can hold
/// (laz reserves memory for it up front). Each chunk takes at least a few bytes.
fn check_chunk_table<R: Read + Seek>(
    src: &mut R,
    offset: u64,
    len: u64,
    path: &Path,
) -> crate::Result<()> {
    let mut word = [0u8; 8];
    let mut read_i64_at = |src: &mut R, at: SeekFrom| -> Option<i64> {
        src.seek(at).ok()?;
        src.read_exact(&mut word).ok()?;
        Some(i64::from_le_bytes(word))
    };
    let mut table = read_i64_at(src, SeekFrom::Start(offset));
    if table.is_some_and(|t| t <= offset as i64) && len >= 8 {
        table = read_i64_at(src, SeekFrom::Start(len - 8));
    }
    let Some(table) = table.filter(|&t| t > offset as i64).map(|t| t as u64) else {
        return Ok(()); // no table: laz reads without one, or fails cleanly
    };
    let mut head = [0u8; 8];
    if table.saturating_add(8) > len
        || src.seek(SeekFrom::Start(table)).is_err()
        || src.read_exact(&mut head).is_err()
    {
        return Ok(()); // laz will fail to read it and report the error
    }
    let [_, _, _, _, c0, c1, c2, c3] = head;
    let chunks = u64::from(u32::from_le_bytes([c0, c1, c2, c3]));
    if chunks > len / 4 {
        return Err(malformed(
            path,
            FORMAT,
            format!("LAZ chunk table declares {chunks} chunks; a {len}-byte file holds far fewer"),
        ));
    }
    Ok(())
}

/// Reads a LAS or LAZ file.
pub(crate) fn read<R>(mut src: R, ctx: &mut Ctx<'_>) -> crate::Result<ReadResult>
where
    R: Read + Seek + Send + Sync + 'static,
{
    let path = ctx.path;
    if ctx.len == 0 {
        return Err(malformed(path, FORMAT, "the file is empty"));
    }
    let (n, max_points) = validate(&mut src, ctx.len, path)?;
    src.seek(SeekFrom::Start(0)).map_err(|e| io_error(path, e))?;
    let mut reader = ::las::Reader::new(src).map_err(|e| las_error(path, "bad header", e))?;
    let header = reader.header();
    let compressed = header.point_format().is_compressed;
    let mut pd = PointDataBuilder::new().for_header(header).build();
    if compressed {
        // laz panics when its items do not add up to the record length.
        let items =
            header.laz_vlr().map_err(|e| las_error(path, "bad LAZ header", e))?.items_size();
        if items != pd.record_len() as u64 {
            return Err(malformed(
                path,
                FORMAT,
                format!("LAZ items take {items} bytes but a point record has {}", pd.record_len()),
            ));
        }
    }
    let has_color = header.point_format().has_color;
    let colors = if has_color { ColorKind::Wide } else { ColorKind::None };
    let mut sink =
        PointSink::new(ctx.opts, ctx.stream.take(), capacity(n, max_points), true, colors);
    let mut done = 0u64;
    while done < n {
        let fill = |reader: &mut ::las::Reader, pd: &mut ::las::PointData| {
            let what = format!("in point {} of {n}", done + 1);
            if !compressed {
                return reader
                    .fill_points(CHUNK_POINTS as u64, pd)
                    .map_err(|e| las_error(path, &what, e));
            }
            // Last resort for the LAZ decompressor, which can panic on corrupt data that
            // passes every check above: its panic becomes an error (the reader and
            // buffer are discarded with it).
            let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                reader.fill_points(CHUNK_POINTS as u64, pd)
            }));
            match caught {
                Ok(r) => r.map_err(|e| las_error(path, &what, e)),
                Err(_) => Err(malformed(path, "LAZ", format!("corrupt compressed data {what}"))),
            }
        };
        let got = fill(&mut reader, &mut pd)?;
        if got == 0 {
            break;
        }
        let xyz = pd.x().zip(pd.y()).zip(pd.z()).map(|((x, y), z)| DVec3::new(x, y, z));
        let with_i = xyz.zip(pd.intensity());
        match pd.rgb() {
            Some(rgb) => {
                for ((p, i), (r, g, b)) in with_i.zip(rgb) {
                    sink.push_wide(p, f32::from(i), [r, g, b]);
                }
            }
            None => {
                for (p, i) in with_i {
                    sink.push(p, f32::from(i), [0; 3]);
                }
            }
        }
        done += got;
        (ctx.progress)(done, n);
    }
    if done < n {
        return Err(malformed(path, FORMAT, format!("file truncated after {done} of {n} points")));
    }
    sink.finish(path)
}

/// Writes `cloud` as LAS 1.2 (compressed when `laz`).
pub(crate) fn write(
    path: &Path,
    cloud: &PointCloud,
    origin: DVec3,
    laz: bool,
) -> crate::Result<()> {
    let format = if laz { "LAZ" } else { FORMAT };
    if let Some(k) = cloud.positions.iter().position(|p| !p.is_finite()) {
        let what = format!("the non-finite position of point {k}");
        return Err(unsupported(path, format, what));
    }
    let centre = cloud.bounds().map_or(DVec3::ZERO, |(lo, hi)| ((lo + hi) * 0.5 + origin).round());
    let t = |offset: f64| Transform { scale: WRITE_SCALE, offset };
    let mut builder = Builder::default();
    builder.version = Version::new(1, 2);
    builder.point_format = ::las::point::Format::new(if cloud.colors.is_some() { 2 } else { 0 })
        .map_err(|e| unsupported(path, format, e.to_string()))?;
    builder.point_format.is_compressed = laz;
    builder.transforms = Vector { x: t(centre.x), y: t(centre.y), z: t(centre.z) };
    builder.generating_software = "scanwalk pointenv".into();
    let header = builder.into_header().map_err(|e| unsupported(path, format, e.to_string()))?;
    let file = std::fs::File::create(path).map_err(|e| io_error(path, e))?;
    let werr = |e: ::las::Error| match e {
        ::las::Error::Io(io) => io_error(path, io),
        e => unsupported(path, format, e.to_string()),
    };
    let mut writer = ::las::Writer::new(BufWriter::new(file), header).map_err(werr)?;
    for (k, p) in cloud.positions.iter().enumerate() {
        let p = *p + origin;
        let intensity = cloud.intensity.as_ref().and_then(|v| v.get(k)).copied().unwrap_or(0.0);
        let color = cloud.colors.as_ref().and_then(|v| v.get(k)).map(|c| {
            let [red, green, blue] = c.map(|v| u16::from(v) * 257);
            Color { red, green, blue }
        });
        let point = Point {
            x: p.x,
            y: p.y,
            z: p.z,
            intensity: intensity.round().clamp(0.0, 65535.0) as u16,
            color,
            ..Point::default()
        };
        writer.write_point(point).map_err(werr)?;
    }
    writer.close().map_err(werr)
}

//! E57 reading and writing via the `e57` crate.
//!
//! Every point cloud of the file is read, with its pose applied and spherical
//! coordinates converted to Cartesian. The crate's point iterator returns `Err` forever
//! after a checksum error and never ends, so reading stops at the first `Err` (and
//! reports it).

use std::io::{Read, Seek};
use std::path::Path;

use ::e57::{
    CartesianCoordinate, E57Reader, E57Writer, Record, RecordDataType, RecordName, RecordValue,
};
use glam::DVec3;

use super::limits::{capacity, malformed, unsupported, CHUNK_POINTS};
use super::transform::{float_to_u8, ColorKind, PointSink};
use super::{Ctx, ReadResult};
use crate::PointCloud;

const FORMAT: &str = "E57";

/// Fewest bits a record of `prototype` takes in the file.
fn min_record_bits(prototype: &[Record]) -> u64 {
    prototype
        .iter()
        .map(|r| match r.data_type {
            RecordDataType::Single { .. } => 32,
            RecordDataType::Double { .. } => 64,
            RecordDataType::ScaledInteger { min, max, .. }
            | RecordDataType::Integer { min, max } => {
                let range = max.abs_diff(min);
                u64::from(u64::BITS - range.leading_zeros())
            }
        })
        .sum()
}

/// Checks the signature and that the XML section fits in the file (the crate allocates
/// the header's XML length, up to 50 MB, before reading it).
fn check_header<R: Read + Seek>(src: &mut R, len: u64, path: &Path) -> crate::Result<()> {
    let mut head = [0u8; 48];
    src.read_exact(&mut head)
        .map_err(|_| malformed(path, FORMAT, format!("a {len}-byte file is too short for E57")))?;
    let word = |at: usize| head.get(at..at + 8).and_then(|b| <[u8; 8]>::try_from(b).ok());
    if head.get(..8) != Some(&b"ASTM-E57"[..]) {
        return Err(malformed(path, FORMAT, "not an E57 file: no `ASTM-E57` signature"));
    }
    let offset = word(24).map_or(u64::MAX, u64::from_le_bytes);
    let xml = word(32).map_or(u64::MAX, u64::from_le_bytes);
    if offset.checked_add(xml).is_none_or(|end| end > len) {
        return Err(malformed(
            path,
            FORMAT,
            format!("header puts {xml} bytes of XML at byte {offset} of a {len}-byte file"),
        ));
    }
    src.seek(std::io::SeekFrom::Start(0)).map_err(|e| super::limits::io_error(path, e))?;
    Ok(())
}

/// Reads an E57 file.
pub(crate) fn read<R: Read + Seek>(src: R, ctx: &mut Ctx<'_>) -> crate::Result<ReadResult> {
    let path = ctx.path;
    if ctx.len == 0 {
        return Err(malformed(path, FORMAT, "the file is empty"));
    }
    let mut src = src;
    check_header(&mut src, ctx.len, path)?;
    let mut reader =
        E57Reader::new(src).map_err(|e| malformed(path, FORMAT, format!("bad file: {e}")))?;
    let clouds = reader.pointclouds();
    let has_intensity = !clouds.is_empty() && clouds.iter().all(|pc| pc.has_intensity());
    let has_color = !clouds.is_empty() && clouds.iter().all(|pc| pc.has_color());
    let total: u64 = clouds.iter().map(|pc| pc.records).fold(0, u64::saturating_add);
    let max_points: u64 = clouds
        .iter()
        .map(|pc| ctx.len.saturating_mul(8) / min_record_bits(&pc.prototype).max(1))
        .fold(0, u64::saturating_add);
    let colors = if has_color { ColorKind::Narrow } else { ColorKind::None };
    let mut sink = PointSink::new(
        ctx.opts,
        ctx.stream.take(),
        capacity(total, max_points),
        has_intensity,
        colors,
    );
    let mut done = 0u64;
    for (k, pc) in clouds.iter().enumerate() {
        let name = pc.name.clone().unwrap_or_else(|| format!("#{}", k + 1));
        let bad = |i: u64, e: ::e57::Error| {
            malformed(path, FORMAT, format!("point cloud {name}, point {}: {e}", i + 1))
        };
        let mut points = reader.pointcloud_simple(pc).map_err(|e| bad(0, e))?;
        points.spherical_to_cartesian(true);
        points.apply_pose(true);
        points.intensity_to_color(false);
        points.normalize_intensity(false);
        points.normalize_color(true);
        let mut read = 0u64;
        for p in points.by_ref() {
            let p = p.map_err(|e| bad(read, e))?;
            let xyz = match p.cartesian {
                CartesianCoordinate::Valid { x, y, z } => DVec3::new(x, y, z),
                _ => DVec3::NAN,
            };
            let i = p.intensity.unwrap_or(0.0);
            let c = p
                .color
                .map_or([0; 3], |c| [c.red, c.green, c.blue].map(|v| float_to_u8(f64::from(v))));
            sink.push(xyz, i, c);
            read += 1;
            done += 1;
            if done % CHUNK_POINTS as u64 == 0 {
                (ctx.progress)(done, total);
            }
            if read >= pc.records {
                break;
            }
        }
    }
    (ctx.progress)(done, total);
    sink.finish(path)
}

/// Writes `cloud` as one E57 point cloud.
pub(crate) fn write(path: &Path, cloud: &PointCloud, origin: DVec3) -> crate::Result<()> {
    if let Some(k) = cloud.positions.iter().position(|p| !p.is_finite()) {
        return Err(unsupported(path, FORMAT, format!("the non-finite position of point {k}")));
    }
    let err = |e: ::e57::Error| unsupported(path, FORMAT, format!("cannot write: {e}"));
    let double = RecordDataType::Double { min: None, max: None };
    let mut prototype = vec![
        Record { name: RecordName::CartesianX, data_type: double.clone() },
        Record { name: RecordName::CartesianY, data_type: double.clone() },
        Record { name: RecordName::CartesianZ, data_type: double },
    ];
    if cloud.intensity.is_some() {
        let single = RecordDataType::Single { min: None, max: None };
        prototype.push(Record { name: RecordName::Intensity, data_type: single });
    }
    if cloud.colors.is_some() {
        for name in [RecordName::ColorRed, RecordName::ColorGreen, RecordName::ColorBlue] {
            prototype
                .push(Record { name, data_type: RecordDataType::Integer { min: 0, max: 255 } });
        }
    }
    let mut file = E57Writer::from_file(path, "scanwalk-pointenv-file").map_err(err)?;
    {
        let mut pc = file.add_pointcloud("scanwalk-pointenv-cloud", prototype).map_err(err)?;
        for (k, p) in cloud.positions.iter().enumerate() {
            let p = *p + origin;
            let mut values =
                vec![RecordValue::Double(p.x), RecordValue::Double(p.y), RecordValue::Double(p.z)];
            if let Some(v) = &cloud.intensity {
                values.push(RecordValue::Single(v.get(k).copied().unwrap_or(0.0)));
            }
            if let Some(v) = &cloud.colors {
                let c = v.get(k).copied().unwrap_or([0; 3]);
                values.extend(c.map(|c| RecordValue::Integer(i64::from(c))));
            }
            pc.add_point(values).map_err(err)?;
        }
        pc.finalize().map_err(err)?;
    }
    file.finalize().map_err(err)
}

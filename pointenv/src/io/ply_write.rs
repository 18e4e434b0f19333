//! PLY writing (binary little- or big-endian, or ascii), hand-written and chunked.

use std::io::{self, Write};

use glam::DVec3;

use super::{Encoding, ScalarField, ScalarValues};
use crate::PointCloud;

/// Writes `cloud` as PLY: `x y z` as `float` (when `f32`) or `double`, then `intensity`
/// (`float`), `red green blue` (`uchar`) and the extra fields. Attribute and extra-field
/// lengths must have been checked by the caller.
pub(crate) fn write<W: Write>(
    out: &mut W,
    cloud: &PointCloud,
    origin: DVec3,
    f32_coords: bool,
    encoding: Encoding,
    extra: &[ScalarField<'_>],
) -> io::Result<()> {
    let format = match encoding {
        Encoding::Ascii => "ascii",
        Encoding::BinaryBigEndian => "binary_big_endian",
        Encoding::Binary | Encoding::Compressed => "binary_little_endian",
    };
    let coord = if f32_coords { "float" } else { "double" };
    let mut h = format!(
        "ply\nformat {format} 1.0\ncomment written by scanwalk pointenv (metres, Z up)\n\
         element vertex {}\nproperty {coord} x\nproperty {coord} y\nproperty {coord} z\n",
        cloud.positions.len()
    );
    if cloud.intensity.is_some() {
        h.push_str("property float intensity\n");
    }
    if cloud.colors.is_some() {
        h.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    }
    for f in extra {
        let t = match f.values {
            ScalarValues::U8(_) => "uchar",
            ScalarValues::I32(_) => "int",
            ScalarValues::F32(_) => "float",
            ScalarValues::F64(_) => "double",
        };
        h.push_str(&format!("property {t} {}\n", f.name));
    }
    h.push_str("end_header\n");
    out.write_all(h.as_bytes())?;

    let big = encoding == Encoding::BinaryBigEndian;
    let ascii = encoding == Encoding::Ascii;
    let mut buf: Vec<u8> = Vec::with_capacity(1 << 20);
    for (k, p) in cloud.positions.iter().enumerate() {
        let p = *p + origin;
        let intensity = cloud.intensity.as_ref().and_then(|v| v.get(k)).copied();
        let color = cloud.colors.as_ref().and_then(|v| v.get(k)).copied();
        if ascii {
            if f32_coords {
                write!(buf, "{} {} {}", p.x as f32, p.y as f32, p.z as f32)?;
            } else {
                write!(buf, "{} {} {}", p.x, p.y, p.z)?;
            }
            if let Some(i) = intensity {
                write!(buf, " {i}")?;
            }
            if let Some([r, g, b]) = color {
                write!(buf, " {r} {g} {b}")?;
            }
            for f in extra {
                match f.values {
                    ScalarValues::U8(v) => write!(buf, " {}", v.get(k).copied().unwrap_or(0))?,
                    ScalarValues::I32(v) => write!(buf, " {}", v.get(k).copied().unwrap_or(0))?,
                    ScalarValues::F32(v) => write!(buf, " {}", v.get(k).copied().unwrap_or(0.0))?,
                    ScalarValues::F64(v) => write!(buf, " {}", v.get(k).copied().unwrap_or(0.0))?,
                }
            }
            buf.push(b'\n');
        } else {
            macro_rules! put {
                ($v:expr) => {
                    if big {
                        buf.extend_from_slice(&$v.to_be_bytes())
                    } else {
                        buf.extend_from_slice(&$v.to_le_bytes())
                    }
                };
            }
            if f32_coords {
                put!(p.x as f32);
                put!(p.y as f32);
                put!(p.z as f32);
            } else {
                put!(p.x);
                put!(p.y);
                put!(p.z);
            }
            if let Some(i) = intensity {
                put!(i);
            }
            if let Some(c) = color {
                buf.extend_from_slice(&c);
            }
            for f in extra {
                match f.values {
                    ScalarValues::U8(v) => buf.push(v.get(k).copied().unwrap_or(0)),
                    ScalarValues::I32(v) => put!(v.get(k).copied().unwrap_or(0)),
                    ScalarValues::F32(v) => put!(v.get(k).copied().unwrap_or(0.0)),
                    ScalarValues::F64(v) => put!(v.get(k).copied().unwrap_or(0.0)),
                }
            }
        }
        if buf.len() >= (1 << 20) - 256 {
            out.write_all(&buf)?;
            buf.clear();
        }
    }
    out.write_all(&buf)?;
    Ok(())
}

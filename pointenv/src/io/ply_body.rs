//! Hand-written PLY vertex body readers for the common case: a vertex element whose
//! properties are all scalars (`x y z [intensity] [red green blue] [anything else]`, any
//! scalar types, any order).
//!
//! The binary reader reads whole chunks with `read_exact` and decodes records with
//! `from_le_bytes`/`from_be_bytes` straight into the [`PointSink`]; the ascii reader
//! tokenises lines itself (ply-rs-bw's ascii grammar rejects `nan` and `inf`). Both are
//! only called after the header's counts were checked against the file size, and both
//! are fuzzed (`pointenv/fuzz`).

use std::io::{BufRead, Read};
use std::path::Path;

use glam::DVec3;
use ply_rs_bw::ply::{ElementDef, PropertyType, ScalarType};

use super::limits::{malformed, read_error, read_line_bounded, CHUNK_POINTS};
use super::transform::{float_to_u8, int_to_u8, u16_to_u8, PointSink};

const FORMAT: &str = "PLY";

/// Longest ascii body line accepted.
const MAX_LINE: u64 = 64 * 1024;

/// A scalar type of the PLY header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    pub(crate) fn of(t: &ScalarType) -> Self {
        match t {
            ScalarType::Char => Scalar::I8,
            ScalarType::UChar => Scalar::U8,
            ScalarType::Short => Scalar::I16,
            ScalarType::UShort => Scalar::U16,
            ScalarType::Int => Scalar::I32,
            ScalarType::UInt => Scalar::U32,
            ScalarType::Float => Scalar::F32,
            ScalarType::Double => Scalar::F64,
        }
    }

    /// Bytes in binary encoding.
    pub(crate) fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// A colour channel of this type in 8 bits: `uchar` as is, `ushort` scaled down,
    /// floats taken as 0–1, other integers clamped.
    #[inline]
    pub(crate) fn color_u8(self, v: f64) -> u8 {
        match self {
            Scalar::U8 => v as u8,
            Scalar::U16 => u16_to_u8(v as u16),
            Scalar::F32 | Scalar::F64 => float_to_u8(v),
            Scalar::I8 | Scalar::I16 | Scalar::I32 | Scalar::U32 => int_to_u8(v as i64),
        }
    }
}

/// Names readers recognise for intensity, in order of preference.
pub(crate) const INTENSITY_NAMES: [&str; 4] =
    ["intensity", "scalar_intensity", "reflectance", "scalar_reflectance"];
/// Names readers recognise for colour channels, in order of preference.
pub(crate) const COLOR_NAMES: [[&str; 3]; 3] =
    [["red", "green", "blue"], ["r", "g", "b"], ["diffuse_red", "diffuse_green", "diffuse_blue"]];

/// Where one property is: its byte offset in a binary record and its index in an ascii
/// line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Field {
    pub(crate) offset: usize,
    pub(crate) index: usize,
    pub(crate) ty: Scalar,
}

/// The layout of an all-scalar vertex element.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Layout {
    /// Bytes per binary record.
    pub(crate) stride: usize,
    /// Every property's type, in order (an ascii line's values).
    pub(crate) kinds: Vec<Scalar>,
    pub(crate) xyz: [Field; 3],
    pub(crate) intensity: Option<Field>,
    pub(crate) color: Option<[Field; 3]>,
}

/// What a vertex element's properties are: the layout when all are scalars, or `Err`
/// with a reason (a missing or list-typed coordinate); `Ok(None)` when some other
/// property is a list (then only the crate's generic reader can read it).
pub(crate) fn layout(def: &ElementDef) -> Result<Option<Layout>, String> {
    let mut fields: Vec<(&str, Option<Field>)> = Vec::with_capacity(def.properties.len());
    let mut kinds = Vec::with_capacity(def.properties.len());
    let mut offset = 0usize;
    let mut all_scalar = true;
    for (index, (name, p)) in def.properties.iter().enumerate() {
        match &p.data_type {
            PropertyType::Scalar(t) => {
                let ty = Scalar::of(t);
                fields.push((name.as_str(), Some(Field { offset, index, ty })));
                kinds.push(ty);
                offset += ty.size();
            }
            PropertyType::List(..) => {
                all_scalar = false;
                fields.push((name.as_str(), None));
            }
        }
    }
    let find = |want: &str| fields.iter().find(|(n, _)| *n == want).map(|(_, f)| *f);
    let mut xyz = Vec::with_capacity(3);
    for axis in ["x", "y", "z"] {
        match find(axis) {
            Some(Some(f)) => xyz.push(f),
            Some(None) => return Err(format!("vertex property `{axis}` is a list, not a scalar")),
            None => return Err(format!("the vertex element has no `{axis}` property")),
        }
    }
    let xyz: [Field; 3] = xyz.try_into().map_err(|_| "internal: three axes".to_owned())?;
    if !all_scalar {
        return Ok(None);
    }
    let intensity = INTENSITY_NAMES.iter().find_map(|n| find(n).flatten());
    let color = COLOR_NAMES.iter().find_map(|names| {
        let [r, g, b] = names.map(|n| find(n).flatten());
        Some([r?, g?, b?])
    });
    Ok(Some(Layout { stride: offset, kinds, xyz, intensity, color }))
}

#[inline]
fn bytes<const N: usize>(rec: &[u8], offset: usize) -> Option<[u8; N]> {
    rec.get(offset..offset.checked_add(N)?)?.try_into().ok()
}

/// One scalar of a binary record as f64 (NaN if the record is too short, which the
/// layout rules out).
#[inline(always)]
fn get<const BIG: bool>(rec: &[u8], f: Field) -> f64 {
    macro_rules! num {
        ($t:ty, $n:literal) => {
            bytes::<$n>(rec, f.offset).map_or(f64::NAN, |a| {
                (if BIG { <$t>::from_be_bytes(a) } else { <$t>::from_le_bytes(a) }) as f64
            })
        };
    }
    match f.ty {
        Scalar::I8 => num!(i8, 1),
        Scalar::U8 => num!(u8, 1),
        Scalar::I16 => num!(i16, 2),
        Scalar::U16 => num!(u16, 2),
        Scalar::I32 => num!(i32, 4),
        Scalar::U32 => num!(u32, 4),
        Scalar::F32 => num!(f32, 4),
        Scalar::F64 => num!(f64, 8),
    }
}

fn decode<const BIG: bool>(chunk: &[u8], l: &Layout, sink: &mut PointSink) {
    let all = |t: Scalar| l.xyz.iter().all(|f| f.ty == t);
    // Monomorphic loops for the common coordinate types; `get` handles any mix.
    if all(Scalar::F32) {
        decode_with::<BIG, _>(chunk, l, sink, |rec, f| {
            bytes::<4>(rec, f.offset).map_or(f64::NAN, |a| {
                f64::from(if BIG { f32::from_be_bytes(a) } else { f32::from_le_bytes(a) })
            })
        });
    } else if all(Scalar::F64) {
        decode_with::<BIG, _>(chunk, l, sink, |rec, f| {
            bytes::<8>(rec, f.offset).map_or(f64::NAN, |a| {
                if BIG {
                    f64::from_be_bytes(a)
                } else {
                    f64::from_le_bytes(a)
                }
            })
        });
    } else {
        decode_with::<BIG, _>(chunk, l, sink, get::<BIG>);
    }
}

#[inline(always)]
fn decode_with<const BIG: bool, F: Fn(&[u8], Field) -> f64>(
    chunk: &[u8],
    l: &Layout,
    sink: &mut PointSink,
    coord: F,
) {
    let [fx, fy, fz] = l.xyz;
    let byte_colors = l.color.filter(|c| c.iter().all(|f| f.ty == Scalar::U8));
    for rec in chunk.chunks_exact(l.stride) {
        let p = DVec3::new(coord(rec, fx), coord(rec, fy), coord(rec, fz));
        let i = l.intensity.map_or(0.0, |f| get::<BIG>(rec, f) as f32);
        let c = match (byte_colors, l.color) {
            (Some(fs), _) => fs.map(|f| rec.get(f.offset).copied().unwrap_or(0)),
            (None, Some(fs)) => fs.map(|f| f.ty.color_u8(get::<BIG>(rec, f))),
            (None, None) => [0; 3],
        };
        sink.push(p, i, c);
    }
}

/// Reads `count` binary vertex records (already checked to fit in the file).
pub(crate) fn read_binary<R: Read>(
    src: &mut R,
    l: &Layout,
    count: u64,
    big_endian: bool,
    sink: &mut PointSink,
    progress: &mut dyn FnMut(u64, u64),
    path: &Path,
) -> crate::Result<()> {
    if l.stride == 0 {
        return Err(malformed(path, FORMAT, "the vertex element has no property"));
    }
    let per_chunk = ((1usize << 20) / l.stride).max(1) as u64;
    let first = usize::try_from(per_chunk.min(count)).unwrap_or(0);
    let mut buf = vec![0u8; first.saturating_mul(l.stride)];
    let mut done = 0u64;
    while done < count {
        let n = per_chunk.min(count - done) as usize;
        let chunk = buf
            .get_mut(..n * l.stride)
            .ok_or_else(|| malformed(path, FORMAT, "internal: chunk larger than its buffer"))?;
        src.read_exact(chunk).map_err(|e| {
            read_error(path, FORMAT, &format!("in vertex {} of {count}", done + 1), e)
        })?;
        if big_endian {
            decode::<true>(chunk, l, sink);
        } else {
            decode::<false>(chunk, l, sink);
        }
        done += n as u64;
        progress(done, count);
    }
    Ok(())
}

/// Reads `count` ascii vertex lines; `line_no` is the file line number before the first.
/// Blank lines are skipped.
pub(crate) fn read_ascii<R: BufRead>(
    src: &mut R,
    l: &Layout,
    count: u64,
    mut line_no: u64,
    sink: &mut PointSink,
    progress: &mut dyn FnMut(u64, u64),
    path: &Path,
) -> crate::Result<u64> {
    let mut line = Vec::with_capacity(128);
    let mut values = vec![0f64; l.kinds.len()];
    let mut done = 0u64;
    while done < count {
        line_no += 1;
        let n = read_line_bounded(src, &mut line, MAX_LINE)
            .map_err(|e| read_error(path, FORMAT, &format!("at line {line_no}"), e))?;
        match n {
            None => {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!("line {line_no} is longer than {MAX_LINE} bytes"),
                ))
            }
            Some(0) => {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!(
                        "file truncated: it ends at line {line_no} after {done} of {count} vertices"
                    ),
                ))
            }
            Some(_) => {}
        }
        let text = std::str::from_utf8(&line)
            .map_err(|_| malformed(path, FORMAT, format!("line {line_no} is not ascii text")))?;
        let mut tokens = text.split_ascii_whitespace().peekable();
        if tokens.peek().is_none() {
            continue;
        }
        let mut found = 0;
        for ((slot, tok), kind) in values.iter_mut().zip(&mut tokens).zip(&l.kinds) {
            // A `float` is parsed as f32, as the binary encoding would hold it.
            let parsed = match kind {
                Scalar::F32 => tok.parse::<f32>().map(f64::from),
                _ => tok.parse::<f64>(),
            };
            *slot = parsed.map_err(|_| {
                malformed(
                    path,
                    FORMAT,
                    format!("line {line_no}, value {}: `{tok}` is not a number", found + 1),
                )
            })?;
            found += 1;
        }
        if found < l.kinds.len() {
            return Err(malformed(
                path,
                FORMAT,
                format!("line {line_no}: {found} values, the vertex element has {}", l.kinds.len()),
            ));
        }
        let v = |f: Field| values.get(f.index).copied().unwrap_or(f64::NAN);
        let [fx, fy, fz] = l.xyz;
        let p = DVec3::new(v(fx), v(fy), v(fz));
        let i = l.intensity.map_or(0.0, |f| v(f) as f32);
        let c = l.color.map_or([0; 3], |fs| fs.map(|f| f.ty.color_u8(v(f))));
        sink.push(p, i, c);
        done += 1;
        if done % CHUNK_POINTS as u64 == 0 {
            progress(done, count);
        }
    }
    progress(done, count);
    Ok(line_no)
}

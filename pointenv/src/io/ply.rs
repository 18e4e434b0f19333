//! PLY reading: the header via ply-rs-bw, the vertex body via the hand-written readers in
//! [`super::ply_body`] when all vertex properties are scalars, else via ply-rs-bw with
//! this module's own element type ([`PlyVertex`], a `PropertyAccess`).

use std::io::{self, BufRead, Cursor, Read};
use std::path::Path;

use glam::DVec3;
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{
    BeginList, ElementDef, Encoding, Header, PropertyAccess, PropertyAccessResult, PropertyType,
};

use super::limits::{
    capacity, check_fits, io_error, malformed, read_error, read_line_bounded, Counting,
    CHUNK_POINTS, MAX_HEADER_BYTES,
};
use super::ply_body::{self, Scalar, COLOR_NAMES, INTENSITY_NAMES};
use super::transform::{float_to_u8, int_to_u8, u16_to_u8, ColorKind, PointSink};
use super::{Ctx, ReadResult};

const FORMAT: &str = "PLY";

/// Reads a PLY file from `src` (`ctx.len` bytes long). With `generic`, the vertex body
/// always goes through ply-rs-bw (used to cross-check the fast readers).
pub(crate) fn read<R: BufRead>(
    src: R,
    ctx: &mut Ctx<'_>,
    generic: bool,
) -> crate::Result<ReadResult> {
    let path = ctx.path;
    let mut src = Counting::new(src);
    let (header_bytes, header_lines) = read_header_bytes(&mut src, path)?;
    let header = Parser::<PlyVertex>::new()
        .read_header(&mut Reader::new(Cursor::new(&header_bytes[..])))
        .map_err(|e| malformed(path, FORMAT, format!("bad header: {e}")))?;
    let body = ctx.len.saturating_sub(src.pos);

    let vertex_at = header
        .elements
        .values()
        .position(|e| e.name == "vertex")
        .ok_or_else(|| malformed(path, FORMAT, "the header declares no `vertex` element"))?;
    let upto = header.elements.values().take(vertex_at + 1);
    check_body_size(&header, upto, body, path)?;
    let vdef = header
        .elements
        .get_index(vertex_at)
        .map(|(_, d)| d)
        .ok_or_else(|| malformed(path, FORMAT, "internal: vertex element vanished"))?;
    let count = vdef.count as u64;
    let layout = ply_body::layout(vdef).map_err(|reason| malformed(path, FORMAT, reason))?;

    let (has_i, has_c) = match &layout {
        Some(l) => (l.intensity.is_some(), l.color.is_some()),
        None => attributes_of(vdef),
    };
    let min_vertex = min_record_bytes(vdef, header.encoding);
    let cap = capacity(count, body / min_vertex.max(1));
    let colors = if has_c { ColorKind::Narrow } else { ColorKind::None };
    let mut sink = PointSink::new(ctx.opts, ctx.stream.take(), cap, has_i, colors);

    let mut line_no = header_lines;
    for def in header.elements.values().take(vertex_at) {
        line_no = skip_element(&mut src, def, header.encoding, line_no, path)?;
    }
    let progress = &mut *ctx.progress;
    match (header.encoding, layout, generic) {
        (Encoding::Ascii, Some(l), false) => {
            ply_body::read_ascii(&mut src, &l, count, line_no, &mut sink, progress, path)?;
        }
        (Encoding::BinaryLittleEndian, Some(l), false) => {
            ply_body::read_binary(&mut src, &l, count, false, &mut sink, progress, path)?;
        }
        (Encoding::BinaryBigEndian, Some(l), false) => {
            ply_body::read_binary(&mut src, &l, count, true, &mut sink, progress, path)?;
        }
        (encoding, _, _) => {
            read_generic(&mut src, vdef, encoding, line_no, &mut sink, progress, path)?;
        }
    }
    sink.finish(path)
}

/// Reads the header through `end_header` (at most [`MAX_HEADER_BYTES`]); returns its
/// bytes and its number of lines.
fn read_header_bytes<R: BufRead>(src: &mut R, path: &Path) -> crate::Result<(Vec<u8>, u64)> {
    let mut header = Vec::with_capacity(512);
    let mut line = Vec::with_capacity(128);
    let mut lines = 0u64;
    loop {
        let room = MAX_HEADER_BYTES.saturating_sub(header.len() as u64);
        let n = read_line_bounded(src, &mut line, room).map_err(|e| io_error(path, e))?;
        match n {
            None if lines == 0 => {
                return Err(malformed(path, FORMAT, "not a PLY file: the first line is not `ply`"))
            }
            None => {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!("no `end_header` line in the first {MAX_HEADER_BYTES} bytes"),
                ))
            }
            Some(0) if lines == 0 => return Err(malformed(path, FORMAT, "the file is empty")),
            Some(0) => {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!("file truncated in the header: no `end_header` after {lines} lines"),
                ))
            }
            Some(_) => {}
        }
        lines += 1;
        let text = line.trim_ascii();
        if lines == 1 && text != b"ply" {
            return Err(malformed(path, FORMAT, "not a PLY file: the first line is not `ply`"));
        }
        header.extend_from_slice(&line);
        if text == b"end_header" {
            return Ok((header, lines));
        }
    }
}

/// Smallest bytes (binary) or characters (ascii: a digit and a separator per value) a
/// record of `def` takes.
fn min_record_bytes(def: &ElementDef, encoding: Encoding) -> u64 {
    def.properties
        .values()
        .map(|p| match (&p.data_type, encoding) {
            (_, Encoding::Ascii) => 2,
            (PropertyType::Scalar(t), _) => Scalar::of(t).size() as u64,
            (PropertyType::List(index, _), _) => Scalar::of(index).size() as u64,
        })
        .sum()
}

/// Checks that the elements up to and including `vertex` fit in the `body` bytes after
/// the header (a lying count is refused before anything is read or allocated).
fn check_body_size<'a>(
    header: &Header,
    upto: impl Iterator<Item = &'a ElementDef>,
    body: u64,
    path: &Path,
) -> crate::Result<()> {
    let mut need = 0u64;
    for def in upto {
        let min = min_record_bytes(def, header.encoding);
        // An ascii file's last line may lack its newline.
        let slack = u64::from(header.encoding == Encoding::Ascii);
        let room = body.saturating_sub(need).saturating_add(slack);
        let what = format!("`{}` elements", def.name);
        check_fits(path, FORMAT, &what, def.count as u64, min, room)?;
        need = need.saturating_add((def.count as u64).saturating_mul(min));
    }
    Ok(())
}

/// Skips an element that precedes the vertex element; returns the updated line number.
fn skip_element<R: BufRead>(
    src: &mut R,
    def: &ElementDef,
    encoding: Encoding,
    mut line_no: u64,
    path: &Path,
) -> crate::Result<u64> {
    let what = format!("in element `{}`", def.name);
    let all_scalar =
        def.properties.values().all(|p| matches!(p.data_type, PropertyType::Scalar(_)));
    match encoding {
        Encoding::Ascii => {
            let mut line = Vec::new();
            for _ in 0..def.count {
                line_no += 1;
                match read_line_bounded(src, &mut line, MAX_HEADER_BYTES)
                    .map_err(|e| read_error(path, FORMAT, &what, e))?
                {
                    Some(0) => {
                        return Err(malformed(path, FORMAT, format!("file truncated {what}")))
                    }
                    None => {
                        return Err(malformed(path, FORMAT, format!("line {line_no} is too long")))
                    }
                    Some(_) => {}
                }
            }
        }
        _ if all_scalar => {
            let bytes = (def.count as u64).saturating_mul(min_record_bytes(def, encoding));
            let copied = io::copy(&mut src.take(bytes), &mut io::sink())
                .map_err(|e| read_error(path, FORMAT, &what, e))?;
            if copied < bytes {
                return Err(malformed(path, FORMAT, format!("file truncated {what}")));
            }
        }
        _ => {
            let parser = Parser::<Skip>::new();
            for i in 0..def.count {
                let r = if encoding == Encoding::BinaryBigEndian {
                    parser.read_big_endian_element(src, def)
                } else {
                    parser.read_little_endian_element(src, def)
                };
                r.map_err(|e| crate_error(path, &format!("{what}, record {}", i + 1), e))?;
            }
        }
    }
    Ok(line_no)
}

fn crate_error(path: &Path, what: &str, e: ply_rs_bw::parser::ParseError) -> crate::Error {
    if e.kind() == io::ErrorKind::UnexpectedEof {
        malformed(path, FORMAT, format!("file truncated {what}: {e}"))
    } else {
        malformed(path, FORMAT, format!("{what}: {e}"))
    }
}

/// Whether a vertex element (read by the generic path) has intensity and colour.
fn attributes_of(def: &ElementDef) -> (bool, bool) {
    let scalar = |n: &str| {
        def.properties.get(n).is_some_and(|p| matches!(p.data_type, PropertyType::Scalar(_)))
    };
    let has_i = INTENSITY_NAMES.iter().any(|n| scalar(n));
    let has_c = COLOR_NAMES.iter().any(|names| names.iter().all(|n| scalar(n)));
    (has_i, has_c)
}

/// Reads the vertex element through ply-rs-bw, one element at a time, into the sink.
fn read_generic<R: BufRead>(
    src: &mut R,
    def: &ElementDef,
    encoding: Encoding,
    mut line_no: u64,
    sink: &mut PointSink,
    progress: &mut dyn FnMut(u64, u64),
    path: &Path,
) -> crate::Result<()> {
    let parser = Parser::<PlyVertex>::new();
    let count = def.count as u64;
    let mut line = Vec::with_capacity(128);
    let mut done = 0u64;
    while done < count {
        let v = match encoding {
            Encoding::Ascii => {
                line_no += 1;
                let n = read_line_bounded(src, &mut line, MAX_HEADER_BYTES)
                    .map_err(|e| read_error(path, FORMAT, &format!("at line {line_no}"), e))?;
                match n {
                    Some(0) => {
                        return Err(malformed(
                            path,
                            FORMAT,
                            format!("file truncated: it ends after {done} of {count} vertices"),
                        ))
                    }
                    None => {
                        return Err(malformed(path, FORMAT, format!("line {line_no} is too long")))
                    }
                    Some(_) => {}
                }
                let text = std::str::from_utf8(&line).map_err(|_| {
                    malformed(path, FORMAT, format!("line {line_no} is not ascii text"))
                })?;
                if text.trim().is_empty() {
                    continue;
                }
                parser
                    .read_ascii_element(text, def)
                    .map_err(|e| crate_error(path, &format!("line {line_no}"), e))?
            }
            Encoding::BinaryBigEndian => parser
                .read_big_endian_element(src, def)
                .map_err(|e| crate_error(path, &format!("in vertex {}", done + 1), e))?,
            Encoding::BinaryLittleEndian => parser
                .read_little_endian_element(src, def)
                .map_err(|e| crate_error(path, &format!("in vertex {}", done + 1), e))?,
        };
        sink.push(DVec3::from_array(v.p), v.intensity, v.color);
        done += 1;
        if done % CHUNK_POINTS as u64 == 0 {
            progress(done, count);
        }
    }
    progress(done, count);
    Ok(())
}

/// This crate's PLY vertex for ply-rs-bw: position, intensity and 8-bit colour, set by
/// the typed setters (no `Property` values, no map).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PlyVertex {
    p: [f64; 3],
    intensity: f32,
    color: [u8; 3],
}

enum Slot {
    Axis(usize),
    Intensity,
    Color(usize),
    Other,
}

fn slot(name: &str) -> Slot {
    match name {
        "x" => Slot::Axis(0),
        "y" => Slot::Axis(1),
        "z" => Slot::Axis(2),
        n if INTENSITY_NAMES.contains(&n) => Slot::Intensity,
        n => COLOR_NAMES
            .iter()
            .find_map(|names| names.iter().position(|c| *c == n))
            .map_or(Slot::Other, Slot::Color),
    }
}

impl PlyVertex {
    fn set(&mut self, name: &str, v: f64, color: impl FnOnce(f64) -> u8) -> PropertyAccessResult {
        match slot(name) {
            Slot::Axis(i) => {
                if let Some(a) = self.p.get_mut(i) {
                    *a = v;
                }
            }
            Slot::Intensity => self.intensity = v as f32,
            Slot::Color(i) => {
                if let Some(c) = self.color.get_mut(i) {
                    *c = color(v);
                }
            }
            Slot::Other => return PropertyAccessResult::Ignored,
        }
        PropertyAccessResult::Set
    }
}

fn clamp_int(v: f64) -> u8 {
    int_to_u8(v as i64)
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self::default()
    }
    fn set_char(&mut self, name: &str, v: i8) -> PropertyAccessResult {
        self.set(name, f64::from(v), clamp_int)
    }
    fn set_uchar(&mut self, name: &str, v: u8) -> PropertyAccessResult {
        self.set(name, f64::from(v), |_| v)
    }
    fn set_short(&mut self, name: &str, v: i16) -> PropertyAccessResult {
        self.set(name, f64::from(v), clamp_int)
    }
    fn set_ushort(&mut self, name: &str, v: u16) -> PropertyAccessResult {
        self.set(name, f64::from(v), |_| u16_to_u8(v))
    }
    fn set_int(&mut self, name: &str, v: i32) -> PropertyAccessResult {
        self.set(name, f64::from(v), clamp_int)
    }
    fn set_uint(&mut self, name: &str, v: u32) -> PropertyAccessResult {
        self.set(name, f64::from(v), clamp_int)
    }
    fn set_float(&mut self, name: &str, v: f32) -> PropertyAccessResult {
        self.set(name, f64::from(v), float_to_u8)
    }
    fn set_double(&mut self, name: &str, v: f64) -> PropertyAccessResult {
        self.set(name, v, float_to_u8)
    }
}

/// An element that keeps nothing (to skip elements before the vertex element); list
/// values are read into one reused buffer.
#[derive(Debug, Default)]
struct Skip {
    buf: Vec<u8>,
}

impl PropertyAccess for Skip {
    fn new() -> Self {
        Self::default()
    }
    fn begin_list_uchar(&mut self, _: &str, _: usize) -> BeginList<'_, u8> {
        BeginList::Fill(&mut self.buf)
    }
}

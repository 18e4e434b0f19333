//! Plain text point files (XYZ, CSV, TXT, PTS): one point a line. The reading rules are
//! documented on the `io` module.

use std::io::{BufRead, Write};

use glam::DVec3;

use super::limits::{capacity, malformed, read_error, read_line_bounded, CHUNK_POINTS};
use super::transform::{ColorKind, PointSink};
use super::{Ctx, ReadResult, ScalarField, ScalarValues};
use crate::{Error, PointCloud};

const FORMAT: &str = "text";
const MAX_LINE: u64 = 64 * 1024;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Sep {
    Whitespace,
    Char(char),
}

#[derive(Debug, Clone, Copy)]
struct Columns {
    xyz: [usize; 3],
    intensity: Option<usize>,
    rgb: Option<[usize; 3]>,
    /// Fields a data line must have.
    needed: usize,
}

impl Columns {
    fn positional(n: usize) -> Self {
        let (intensity, rgb) = match n {
            0..=3 => (None, None),
            4 | 5 => (Some(3), None),
            6 => (None, Some([3, 4, 5])),
            _ => (Some(3), Some([4, 5, 6])),
        };
        Self::new([0, 1, 2], intensity, rgb)
    }

    fn new(xyz: [usize; 3], intensity: Option<usize>, rgb: Option<[usize; 3]>) -> Self {
        let max = xyz.iter().chain(intensity.iter()).chain(rgb.iter().flatten()).max();
        Self { xyz, intensity, rgb, needed: max.map_or(3, |m| m + 1) }
    }

    /// Columns named by a header line, if it names `x`, `y` and `z`.
    fn from_names(names: &[String]) -> Option<Self> {
        let find = |alts: &[&str]| names.iter().position(|n| alts.contains(&n.as_str()));
        let xyz = [find(&["x"])?, find(&["y"])?, find(&["z"])?];
        let intensity = find(&["intensity", "i", "scalar_intensity", "reflectance"]);
        let rgb = match (find(&["red", "r"]), find(&["green", "g"]), find(&["blue", "b"])) {
            (Some(r), Some(g), Some(b)) => Some([r, g, b]),
            _ => None,
        };
        Some(Self::new(xyz, intensity, rgb))
    }
}

fn separator(line: &str) -> Sep {
    if line.contains(',') {
        Sep::Char(',')
    } else if line.contains(';') {
        Sep::Char(';')
    } else {
        Sep::Whitespace
    }
}

/// Splits `line` into `out` (reused) as byte ranges of `line`.
fn split(line: &str, sep: Sep, out: &mut Vec<(usize, usize)>) {
    out.clear();
    let base = line.as_ptr() as usize;
    let range = |f: &str| {
        let start = f.as_ptr() as usize - base;
        (start, start + f.len())
    };
    match sep {
        Sep::Whitespace => out.extend(line.split_ascii_whitespace().map(range)),
        Sep::Char(c) => out.extend(line.split(c).map(str::trim).map(range)),
    }
}

/// The fields of `line` given by `ranges`.
fn field<'a>(line: &'a str, ranges: &[(usize, usize)], i: usize) -> &'a str {
    ranges.get(i).and_then(|&(a, b)| line.get(a..b)).unwrap_or("")
}

fn is_comment(t: &str) -> bool {
    t.starts_with('#') || t.starts_with("//") || t.starts_with('%')
}

/// Header names of a line whose fields are not all numbers (lowercased, quotes and a
/// leading `//` or `#` stripped).
fn header_names(t: &str) -> Option<Vec<String>> {
    let body = t.trim_start_matches("//").trim_start_matches('#').trim();
    let mut ranges = Vec::new();
    split(body, separator(body), &mut ranges);
    let fields: Vec<&str> = (0..ranges.len()).map(|i| field(body, &ranges, i)).collect();
    if fields.is_empty() || fields.iter().all(|f| f.parse::<f64>().is_ok()) {
        return None;
    }
    let unquote = |f: &&str| f.trim_matches(|c| c == '"' || c == '\'').to_ascii_lowercase();
    Some(fields.iter().map(unquote).collect())
}

/// Reads a text point file.
pub(crate) fn read<R: BufRead>(mut src: R, ctx: &mut Ctx<'_>) -> crate::Result<ReadResult> {
    let path = ctx.path;
    let total = ctx.len;
    let mut line = Vec::with_capacity(256);
    let mut line_no = 0u64;
    let mut consumed = 0u64;
    let mut header: Option<Columns> = None;
    let mut layout: Option<(Sep, Columns, PointSink)> = None;
    let mut fields: Vec<(usize, usize)> = Vec::with_capacity(16);
    let mut first_content = true;
    loop {
        line_no += 1;
        let n = read_line_bounded(&mut src, &mut line, MAX_LINE)
            .map_err(|e| read_error(path, FORMAT, &format!("at line {line_no}"), e))?;
        let n = match n {
            Some(0) => break,
            Some(n) => n,
            None => {
                return Err(malformed(
                    path,
                    FORMAT,
                    format!(
                        "line {line_no} is longer than {MAX_LINE} bytes (not a text point file?)"
                    ),
                ))
            }
        };
        consumed += n as u64;
        let text = std::str::from_utf8(&line)
            .map_err(|_| malformed(path, FORMAT, format!("line {line_no} is not UTF-8 text")))?;
        let t = text.trim_start_matches('\u{feff}').trim();
        if t.is_empty() {
            continue;
        }
        if layout.is_none() {
            if header.is_none() {
                if let Some(names) = header_names(t) {
                    match Columns::from_names(&names) {
                        Some(c) => header = Some(c),
                        // A comment, or a first-line header that names no `x y z`:
                        // positional columns.
                        None if is_comment(t) || first_content => {}
                        None => {
                            return Err(malformed(
                                path,
                                FORMAT,
                                format!("line {line_no}: `{t}` is neither a header nor numbers"),
                            ))
                        }
                    }
                    first_content = false;
                    continue;
                }
            }
            if first_content && t.parse::<u64>().is_ok() {
                first_content = false;
                continue; // the PTS point count
            }
            first_content = false;
        }
        if is_comment(t) {
            continue;
        }
        let (sep, cols, sink) = match &mut layout {
            Some(l) => (l.0, l.1, &mut l.2),
            None => {
                let sep = separator(t);
                split(t, sep, &mut fields);
                let cols = header.unwrap_or_else(|| Columns::positional(fields.len()));
                // The first line's length estimates the number of lines.
                let cap = capacity(total / (t.len() as u64 + 1).max(6) + 16, total / 6);
                let colors = if cols.rgb.is_some() { ColorKind::Wide } else { ColorKind::None };
                let sink = PointSink::new(
                    ctx.opts,
                    ctx.stream.take(),
                    cap,
                    cols.intensity.is_some(),
                    colors,
                );
                let l = layout.insert((sep, cols, sink));
                (l.0, l.1, &mut l.2)
            }
        };
        split(t, sep, &mut fields);
        if fields.len() < cols.needed {
            return Err(malformed(
                path,
                FORMAT,
                format!("line {line_no}: {} columns, {} needed", fields.len(), cols.needed),
            ));
        }
        let num = |i: usize, what: &str| -> crate::Result<f64> {
            let f = field(t, &fields, i);
            if f.is_empty() {
                return Err(malformed(path, FORMAT, format!("line {line_no}: {what} is empty")));
            }
            f.parse::<f64>().map_err(|_| {
                malformed(path, FORMAT, format!("line {line_no}: {what} `{f}` is not a number"))
            })
        };
        let [ix, iy, iz] = cols.xyz;
        let p = DVec3::new(num(ix, "x")?, num(iy, "y")?, num(iz, "z")?);
        let i = match cols.intensity {
            Some(c) => num(c, "intensity")? as f32,
            None => 0.0,
        };
        match cols.rgb {
            Some([r, g, b]) => {
                let c = [num(r, "red")?, num(g, "green")?, num(b, "blue")?].map(|v| {
                    if v.is_nan() {
                        0
                    } else {
                        v.round().clamp(0.0, 65535.0) as u16
                    }
                });
                sink.push_wide(p, i, c);
            }
            None => {
                sink.push(p, i, [0; 3]);
            }
        }
        if sink.read() % CHUNK_POINTS as u64 == 0 {
            (ctx.progress)(consumed, total);
        }
    }
    (ctx.progress)(consumed, total);
    match layout {
        Some((_, _, sink)) => sink.finish(path),
        None => Err(Error::EmptyCloud { path: path.to_path_buf(), read: 0, dropped: 0 }),
    }
}

/// Writes a text point file: `x y z [intensity] [r g b] [extra...]`, separated by `sep`,
/// with a header line when `header` (always written when there are extra fields, so the
/// columns stay readable).
pub(crate) fn write<W: Write>(
    out: &mut W,
    cloud: &PointCloud,
    origin: DVec3,
    extra: &[ScalarField<'_>],
    sep: char,
    header: bool,
) -> std::io::Result<()> {
    let s = sep;
    if header || !extra.is_empty() {
        let mut names = vec!["x", "y", "z"];
        if cloud.intensity.is_some() {
            names.push("intensity");
        }
        if cloud.colors.is_some() {
            names.extend(["red", "green", "blue"]);
        }
        names.extend(extra.iter().map(|f| f.name));
        let prefix = if header { "" } else { "//" };
        writeln!(out, "{prefix}{}", names.join(&s.to_string()))?;
    }
    for (k, p) in cloud.positions.iter().enumerate() {
        let p = *p + origin;
        write!(out, "{}{s}{}{s}{}", p.x, p.y, p.z)?;
        if let Some(i) = cloud.intensity.as_ref().and_then(|v| v.get(k)) {
            write!(out, "{s}{i}")?;
        }
        if let Some([r, g, b]) = cloud.colors.as_ref().and_then(|v| v.get(k)) {
            write!(out, "{s}{r}{s}{g}{s}{b}")?;
        }
        for f in extra {
            match f.values {
                ScalarValues::U8(v) => write!(out, "{s}{}", v.get(k).copied().unwrap_or(0))?,
                ScalarValues::I32(v) => write!(out, "{s}{}", v.get(k).copied().unwrap_or(0))?,
                ScalarValues::F32(v) => write!(out, "{s}{}", v.get(k).copied().unwrap_or(0.0))?,
                ScalarValues::F64(v) => write!(out, "{s}{}", v.get(k).copied().unwrap_or(0.0))?,
            }
        }
        writeln!(out)?;
    }
    Ok(())
}

//! Point-cloud readers and writers: PLY, PCD, LAS/LAZ, E57 and plain text (XYZ/CSV/TXT).
//!
//! [`read_cloud`] reads any of them into a [`PointCloud`] in the project's frame (metres,
//! Z up, f64), converting units, up axis and origin as [`ReadOptions`] says, and dropping
//! (and counting) non-finite points. [`write_cloud`] writes PLY, PCD, LAS/LAZ, E57 or
//! text.
//!
//! Each binary format is a cargo feature of pointenv (`ply`, `pcd`, `las`, `e57`; all on
//! by default as `formats`); text needs none. A format left out of the build reads as
//! an [`Error::Unsupported`] naming its feature, and so writes, except PLY, which this
//! crate writes itself.
//!
//! Untrusted input is safe to read: a truncated, garbage or lying file gives a typed
//! [`Error`] naming the file and what is wrong, never a panic or a hang, and every header
//! count is checked against the file's size before anything is allocated or read (the
//! format crates trust their headers and would otherwise try to allocate tens of
//! gigabytes and abort). As a last resort the LAZ decompressor, which can panic on
//! corrupt data, runs under `catch_unwind`; no panic of it has been seen once the
//! checks are in place. Bodies are read in chunks straight into the cloud's vectors, so
//! peak memory is the cloud itself plus a chunk (LAS and text colours take a transient
//! 6 bytes a point more, to decide their 8- or 16-bit scale).
//!
//! Which attributes are read:
//! * PLY (ascii, binary little- and big-endian): `x y z` (any scalar type), `intensity`
//!   (or `scalar_intensity`, `reflectance`), `red green blue` (or `r g b`,
//!   `diffuse_red ...`; `uchar` as is, `ushort` scaled to 8 bits, floats taken as 0–1,
//!   other integers clamped). Elements other than `vertex` are skipped. A vertex element
//!   of scalars only (the usual case) is decoded by a small hand-written chunked reader;
//!   one with list properties goes through ply-rs-bw with this crate's own element type.
//!   Ascii values may be `nan` or `inf` (dropped and counted).
//! * PCD (ascii, binary, binary_compressed): `x y z`, `intensity`, `rgb`/`rgba` (packed,
//!   as PCL writes it) or `r g b`.
//! * LAS/LAZ: scaled and offset `x y z` (f64), `intensity`, RGB (16-bit scaled to 8 bits,
//!   unless no value in the file exceeds 255: some writers store 8-bit values).
//! * E57: every point cloud in the file with its pose applied and spherical coordinates
//!   converted; intensity in the file's own scale, colour normalised by the file's
//!   limits. Intensity and colour are kept when every cloud of the file has them.
//! * Text (XYZ, CSV, TXT, PTS), one point a line:
//!   - columns are separated by whitespace, commas or semicolons, the separator taken
//!     from the first data line (comma, else semicolon, else whitespace); around commas
//!     and semicolons spaces are ignored, and an empty field is an error;
//!   - blank lines and lines starting with `#`, `//` or `%` are skipped;
//!   - an optional header line (possibly as such a comment, like CloudCompare's
//!     `//X,Y,Z,R,G,B`) names the columns: `x y z` (case-insensitive, required for the
//!     names to count), `intensity` (or `i`, `scalar_intensity`, `reflectance`), `red
//!     green blue` (or `r g b`);
//!   - otherwise columns are positional by their count on the first data line: 3 → `x y
//!     z`; 4–5 → `x y z intensity`; 6 → `x y z r g b`; 7 or more → `x y z intensity r g
//!     b` (the PTS layout); further columns are ignored;
//!   - a first line holding one integer (the PTS point count) is skipped;
//!   - colours are integers 0–255, or 0–65535 when any value in the file exceeds 255;
//!   - `nan` and `inf` are numbers (such points are dropped and counted); any other
//!     problem is an error naming the line.

use std::fs::File;
use std::io::{BufReader, BufWriter, Cursor, Write};
use std::path::{Path, PathBuf};

use glam::DVec3;

use crate::{Error, PointCloud, Result};

#[cfg(feature = "e57")]
mod e57;
#[cfg(feature = "las")]
mod las;
// Helpers the format readers share: some go unused in a build that leaves formats out.
#[cfg_attr(not(feature = "formats"), allow(dead_code))]
mod limits;
mod options;
#[cfg(feature = "pcd")]
mod pcd;
#[cfg(feature = "ply")]
mod ply;
#[cfg(feature = "ply")]
mod ply_body;
mod ply_write;
mod text;
#[cfg_attr(not(feature = "formats"), allow(dead_code))]
mod transform;

pub use options::{
    Encoding, Format, ParseOptionError, Precision, ReadOptions, ReadResult, ScalarField,
    ScalarValues, Units, UpAxis, WriteOptions,
};

/// What every format reader gets: the file's name (for errors), its length in bytes, the
/// options, and the progress callback.
pub(crate) struct Ctx<'a> {
    pub(crate) path: &'a Path,
    pub(crate) len: u64,
    pub(crate) opts: &'a ReadOptions,
    pub(crate) progress: &'a mut dyn FnMut(u64, u64),
    /// Where a streaming read hands its chunks of positions; `None` reads into a cloud.
    pub(crate) stream: Option<transform::Consumer<'a>>,
}

/// The name errors give to in-memory input.
const MEMORY: &str = "<memory>";

/// Reads a point cloud file into the project's frame (metres, Z up, f64).
///
/// The format is `opts.format`, or else chosen by the extension (case-insensitive; see
/// [`Format::from_path`]). Coordinates have `opts.origin` subtracted (file units, f64),
/// are scaled to metres and rotated to Z up; non-finite points are dropped and counted.
///
/// # Errors
///
/// [`Error::UnknownFormat`] for an unknown extension, [`Error::Io`] when the file cannot
/// be opened or read, [`Error::Malformed`] for a bad header, a count larger than the file
/// can hold, a truncated body or a value that does not parse (naming the line or
/// record), [`Error::Unsupported`] for a feature this crate does not read, and
/// [`Error::EmptyCloud`] when no finite point is left (also for an empty text file).
///
/// # Example
///
/// ```
/// use pointenv::io::{read_cloud, ReadOptions, Units};
///
/// # fn main() -> pointenv::Result<()> {
/// let path = std::env::temp_dir().join(format!("pointenv-doc-{}.xyz", std::process::id()));
/// std::fs::write(&path, "# x y z in millimetres\n1000 0 0\n0 2000 0\nnan 0 0\n").unwrap();
///
/// let opts = ReadOptions { units: Units::Millimetre, ..ReadOptions::default() };
/// let read = read_cloud(&path, &opts)?;
/// assert_eq!(read.points_read, 3);
/// assert_eq!(read.points_dropped, 1); // the NaN row
/// assert_eq!(read.cloud.positions[1], glam::DVec3::new(0.0, 2.0, 0.0));
/// # std::fs::remove_file(&path).ok();
/// # Ok(())
/// # }
/// ```
pub fn read_cloud(path: &Path, opts: &ReadOptions) -> Result<ReadResult> {
    read_cloud_with_progress(path, opts, &mut |_, _| {})
}

/// [`read_cloud`] with a progress callback `progress(done, total)`, called once a chunk
/// (tens of thousands of points), not once a point. The unit is whatever the reader
/// knows: points for PLY, PCD, LAS/LAZ and E57 (`total` is the header's count, summed
/// over an E57 file's clouds), bytes for text. The last call has `done == total` unless
/// the read fails.
///
/// # Errors
///
/// As [`read_cloud`].
pub fn read_cloud_with_progress(
    path: &Path,
    opts: &ReadOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<ReadResult> {
    read_file(path, opts, progress, None)
}

/// Streams a point cloud file: hands its points, in the project's frame and in file order,
/// to `consumer` in chunks of up to 65,536 as they are decoded, so that the cloud is never
/// held whole (memory is a chunk, whatever the file's size). Non-finite points are dropped
/// and counted as by [`read_cloud`]; intensity and colour are not kept. The returned
/// [`ReadResult`] has the counts and an empty cloud. `progress` is as for
/// [`read_cloud_with_progress`].
///
/// Every format streams except what its crate holds whole: a PCD `binary_compressed` body
/// (one LZF block, decompressed whole by pcd-rs) and an E57 file's own buffers.
///
/// # Errors
///
/// As [`read_cloud`]; an error may come after some chunks were delivered.
///
/// # Example
///
/// ```
/// use pointenv::io::{stream_cloud, ReadOptions};
///
/// # fn main() -> pointenv::Result<()> {
/// let path = std::env::temp_dir().join(format!("pointenv-stream-{}.xyz", std::process::id()));
/// std::fs::write(&path, "0 0 0\n1 0 0\nnan 0 0\n0 1 0\n").unwrap();
/// let mut highest = f64::NEG_INFINITY;
/// let read = stream_cloud(&path, &ReadOptions::default(), &mut |_, _| {}, &mut |chunk| {
///     highest = chunk.iter().fold(highest, |h, p| h.max(p.y));
/// })?;
/// assert_eq!((read.points_read, read.points_dropped), (4, 1));
/// assert!(read.cloud.is_empty());
/// assert_eq!(highest, 1.0);
/// # std::fs::remove_file(&path).ok();
/// # Ok(())
/// # }
/// ```
pub fn stream_cloud(
    path: &Path,
    opts: &ReadOptions,
    progress: &mut dyn FnMut(u64, u64),
    consumer: &mut dyn FnMut(&[DVec3]),
) -> Result<ReadResult> {
    read_file(path, opts, progress, Some(consumer))
}

/// A point cloud file as a [`PointSource`](crate::PointSource): each pass streams it from
/// disk with [`stream_cloud`], so a scan larger than memory can be modelled with
/// [`EnvironmentBuilder::build_streamed`](crate::EnvironmentBuilder::build_streamed).
///
/// ```
/// use pointenv::io::{CloudFile, ReadOptions};
/// use pointenv::EnvironmentBuilder;
///
/// # fn main() -> pointenv::Result<()> {
/// // A 4 m × 3 m floor every 2 cm, as text.
/// let path = std::env::temp_dir().join(format!("pointenv-cloudfile-{}.xyz", std::process::id()));
/// let text: String = (0..200)
///     .flat_map(|i| (0..150).map(move |j| format!("{} {} 0\n", i as f64 * 0.02, j as f64 * 0.02)))
///     .collect();
/// std::fs::write(&path, text).unwrap();
/// let opts = ReadOptions::default();
/// let mut file = CloudFile::new(&path, &opts);
/// let model = EnvironmentBuilder::default().build_streamed(&mut file, &mut |_| {})?;
/// assert_eq!(file.points_read(), 30_000);
/// assert!((model.walkable_area_m2() - 12.0).abs() < 0.5);
/// # std::fs::remove_file(&path).ok();
/// # Ok(())
/// # }
/// ```
pub struct CloudFile<'a> {
    path: &'a Path,
    opts: &'a ReadOptions,
    progress: Box<dyn FnMut(u64, u64) + 'a>,
    last: Option<ReadResult>,
}

impl<'a> CloudFile<'a> {
    /// The file at `path`, read with `opts`.
    pub fn new(path: &'a Path, opts: &'a ReadOptions) -> Self {
        Self { path, opts, progress: Box::new(|_, _| {}), last: None }
    }

    /// Calls `progress(done, total)` during each pass, as [`read_cloud_with_progress`].
    pub fn with_progress(mut self, progress: impl FnMut(u64, u64) + 'a) -> Self {
        self.progress = Box::new(progress);
        self
    }

    /// Records the last pass read, kept or dropped (0 before the first).
    pub fn points_read(&self) -> u64 {
        self.last.as_ref().map_or(0, |r| r.points_read)
    }

    /// Records the last pass dropped as non-finite.
    pub fn points_dropped(&self) -> u64 {
        self.last.as_ref().map_or(0, |r| r.points_dropped)
    }
}

impl crate::PointSource for CloudFile<'_> {
    fn for_each_chunk(&mut self, chunk: &mut dyn FnMut(&[DVec3])) -> Result<()> {
        self.last = Some(stream_cloud(self.path, self.opts, &mut *self.progress, chunk)?);
        Ok(())
    }
}

/// Opens `path` and reads it with its format's reader, into a cloud or into `stream`.
fn read_file<'a>(
    path: &'a Path,
    opts: &'a ReadOptions,
    progress: &'a mut dyn FnMut(u64, u64),
    stream: Option<transform::Consumer<'a>>,
) -> Result<ReadResult> {
    let format = match opts.format {
        Some(f) => f,
        None => Format::from_path(path)
            .ok_or_else(|| Error::UnknownFormat { path: path.to_path_buf() })?,
    };
    let io = |e| Error::Io { path: path.to_path_buf(), source: e };
    let file = File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    let ctx = &mut Ctx { path, len, opts, progress, stream };
    let src = BufReader::with_capacity(1 << 16, file);
    match format {
        #[cfg(feature = "las")]
        Format::Las | Format::Laz => las::read(src, ctx),
        _ => read_seekable(src, format, ctx),
    }
}

/// The error for a format whose reader or writer this build left out (its cargo feature
/// is off).
#[cfg_attr(feature = "formats", allow(dead_code))]
fn left_out(path: &Path, format: Format, feature: &str) -> Error {
    limits::unsupported(
        path,
        format.name(),
        format!("this build (pointenv was built without its `{feature}` feature)"),
    )
}

/// Reads a point cloud from bytes in memory, as [`read_cloud`] reads a file (errors name
/// the file `<memory>`). LAS and LAZ input is copied once (the `las` crate needs an owned
/// reader).
///
/// # Errors
///
/// As [`read_cloud`].
pub fn read_cloud_from_bytes(
    bytes: &[u8],
    format: Format,
    opts: &ReadOptions,
) -> Result<ReadResult> {
    let path = PathBuf::from(MEMORY);
    let mut progress = |_, _| {};
    let mut ctx =
        Ctx { path: &path, len: bytes.len() as u64, opts, progress: &mut progress, stream: None };
    match format {
        #[cfg(feature = "las")]
        Format::Las | Format::Laz => las::read(Cursor::new(bytes.to_vec()), &mut ctx),
        _ => read_seekable(Cursor::new(bytes), format, &mut ctx),
    }
}

/// Reads PLY bytes with the vertex body always going through ply-rs-bw's generic
/// element reader instead of the hand-written fast readers. For cross-checking the two
/// in tests and fuzzing; not a stable API.
#[doc(hidden)]
#[cfg(feature = "ply")]
pub fn read_ply_generic_from_bytes(bytes: &[u8], opts: &ReadOptions) -> Result<ReadResult> {
    let path = PathBuf::from(MEMORY);
    let mut progress = |_, _| {};
    let mut ctx =
        Ctx { path: &path, len: bytes.len() as u64, opts, progress: &mut progress, stream: None };
    ply::read(Cursor::new(bytes), &mut ctx, true)
}

fn read_seekable<R>(src: R, format: Format, ctx: &mut Ctx<'_>) -> Result<ReadResult>
where
    R: std::io::BufRead + std::io::Seek,
{
    match format {
        #[cfg(feature = "ply")]
        Format::Ply => ply::read(src, ctx, false),
        #[cfg(not(feature = "ply"))]
        Format::Ply => Err(left_out(ctx.path, format, "ply")),
        #[cfg(feature = "pcd")]
        Format::Pcd => pcd::read(src, ctx),
        #[cfg(not(feature = "pcd"))]
        Format::Pcd => Err(left_out(ctx.path, format, "pcd")),
        #[cfg(feature = "e57")]
        Format::E57 => e57::read(src, ctx),
        #[cfg(not(feature = "e57"))]
        Format::E57 => Err(left_out(ctx.path, format, "e57")),
        Format::Xyz | Format::Csv => text::read(src, ctx),
        #[cfg(feature = "las")]
        Format::Las | Format::Laz => Err(limits::unsupported(
            ctx.path,
            format.name(),
            "internal: LAS is read through its own entry",
        )),
        #[cfg(not(feature = "las"))]
        Format::Las | Format::Laz => Err(left_out(ctx.path, format, "las")),
    }
}

/// Writes a point cloud.
///
/// The format is `opts.format`, or else chosen by the extension. Positions have
/// `opts.origin` added. Per format:
/// * PLY: binary little-endian by default (`opts.encoding` may choose big-endian or
///   ascii); `x y z` as `float` or `double` per `opts.precision` ([`Precision::Auto`]:
///   float when every coordinate is below 8192 m in magnitude), `intensity` as `float`,
///   `red green blue` as `uchar`, then the extra fields (`uchar`, `int`, `float`,
///   `double`), which CloudCompare shows as scalar fields.
/// * PCD: `binary` by default (`ascii` or `binary_compressed` by `opts.encoding`); `x y z`
///   `F 4` or `F 8` as for PLY, `intensity` `F 4`, colour as PCL's packed `rgb` float,
///   then the extra fields.
/// * LAS/LAZ: LAS 1.2, point format 0 (or 2 with colour), 0.1 mm resolution with an
///   offset at the cloud's centre; intensity rounded and clamped to 0–65535; colour
///   scaled to 16 bits. Extra fields are refused.
/// * E57: one point cloud of `double` coordinates, `float` intensity and 8-bit colour.
///   Extra fields are refused.
/// * XYZ / CSV: `x y z [intensity] [r g b] [extra...]` with shortest round-trip decimal
///   numbers, space (XYZ) or comma (CSV) separated; CSV has a header line, XYZ only when
///   there are extra fields (as a `//x y z ...` comment).
///
/// Non-finite positions are written as they are to PLY, PCD and text (readers drop them);
/// LAS and E57 refuse them.
///
/// # Errors
///
/// [`Error::UnknownFormat`], [`Error::Io`], [`Error::FieldLength`] when an attribute or
/// extra field does not have one value per point, [`Error::Unsupported`] for an
/// encoding or field the format cannot hold (or a field name that is not a single word
/// of letters, digits and `_`).
///
/// # Example
///
/// ```
/// use glam::DVec3;
/// use pointenv::io::{read_cloud, write_cloud, ReadOptions, ScalarField, ScalarValues, WriteOptions};
/// use pointenv::PointCloud;
///
/// # fn main() -> pointenv::Result<()> {
/// let cloud = PointCloud::from_positions(vec![DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0)]);
/// let region = [0, 7];
/// let extra = [ScalarField { name: "region", values: ScalarValues::I32(&region) }];
/// let path = std::env::temp_dir().join(format!("pointenv-doc-{}.ply", std::process::id()));
/// write_cloud(&path, &cloud, &WriteOptions { extra_fields: &extra, ..Default::default() })?;
/// let back = read_cloud(&path, &ReadOptions::default())?;
/// assert_eq!(back.cloud.positions, cloud.positions);
/// # std::fs::remove_file(&path).ok();
/// # Ok(())
/// # }
/// ```
pub fn write_cloud(path: &Path, cloud: &PointCloud, opts: &WriteOptions<'_>) -> Result<()> {
    let format = match opts.format {
        Some(f) => f,
        None => Format::from_path(path)
            .ok_or_else(|| Error::UnknownFormat { path: path.to_path_buf() })?,
    };
    check_lengths(path, cloud, opts.extra_fields)?;
    let f32_coords = match opts.precision {
        Precision::F32 => true,
        Precision::F64 => false,
        Precision::Auto => fits_f32(cloud, opts.origin),
    };
    let io = |e| Error::Io { path: path.to_path_buf(), source: e };
    let buffered = || File::create(path).map(|f| BufWriter::with_capacity(1 << 20, f)).map_err(io);
    match format {
        Format::Ply => {
            check_names(path, format, opts.extra_fields)?;
            if opts.encoding == Encoding::Compressed {
                return Err(limits::unsupported(path, "PLY", "compressed encoding"));
            }
            let mut out = buffered()?;
            ply_write::write(
                &mut out,
                cloud,
                opts.origin,
                f32_coords,
                opts.encoding,
                opts.extra_fields,
            )
            .and_then(|()| out.flush())
            .map_err(io)
        }
        Format::Xyz | Format::Csv => {
            check_names(path, format, opts.extra_fields)?;
            let mut out = buffered()?;
            let (sep, header) = if format == Format::Csv { (',', true) } else { (' ', false) };
            text::write(&mut out, cloud, opts.origin, opts.extra_fields, sep, header)
                .and_then(|()| out.flush())
                .map_err(io)
        }
        Format::Pcd => {
            check_names(path, format, opts.extra_fields)?;
            #[cfg(feature = "pcd")]
            return pcd::write(path, cloud, opts, f32_coords);
            #[cfg(not(feature = "pcd"))]
            return Err(left_out(path, format, "pcd"));
        }
        Format::Las | Format::Laz | Format::E57 => {
            if let Some(f) = opts.extra_fields.first() {
                let what = format!("extra field `{}` (only PLY, PCD and text take them)", f.name);
                return Err(limits::unsupported(path, format.name(), what));
            }
            if format == Format::E57 {
                #[cfg(feature = "e57")]
                return e57::write(path, cloud, opts.origin);
                #[cfg(not(feature = "e57"))]
                return Err(left_out(path, format, "e57"));
            }
            #[cfg(feature = "las")]
            return las::write(path, cloud, opts.origin, format == Format::Laz);
            #[cfg(not(feature = "las"))]
            return Err(left_out(path, format, "las"));
        }
    }
}

fn check_lengths(path: &Path, cloud: &PointCloud, extra: &[ScalarField<'_>]) -> Result<()> {
    let n = cloud.positions.len();
    let mismatch = |field: &str, found: usize| Error::FieldLength {
        path: path.to_path_buf(),
        field: field.to_owned(),
        expected: n,
        found,
    };
    if let Some(v) = cloud.intensity.as_ref().filter(|v| v.len() != n) {
        return Err(mismatch("intensity", v.len()));
    }
    if let Some(v) = cloud.colors.as_ref().filter(|v| v.len() != n) {
        return Err(mismatch("colors", v.len()));
    }
    if let Some(f) = extra.iter().find(|f| f.values.len() != n) {
        return Err(mismatch(f.name, f.values.len()));
    }
    Ok(())
}

fn check_names(path: &Path, format: Format, extra: &[ScalarField<'_>]) -> Result<()> {
    let bad = |n: &str| n.is_empty() || !n.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
    match extra.iter().find(|f| bad(f.name)) {
        Some(f) => Err(limits::unsupported(
            path,
            format.name(),
            format!("field name `{}` (use letters, digits and `_`)", f.name),
        )),
        None => Ok(()),
    }
}

/// True when every finite coordinate (after adding `origin`) is below 8192 m in
/// magnitude, where f32 keeps 0.25 mm or better.
fn fits_f32(cloud: &PointCloud, origin: DVec3) -> bool {
    cloud.positions.iter().all(|p| {
        let q = (*p + origin).abs();
        !q.is_finite() || q.max_element() < 8192.0
    })
}

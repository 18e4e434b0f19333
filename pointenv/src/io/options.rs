//! Read and write options: formats, units, up axis, origin shift, writer settings.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use glam::{DMat3, DVec3};

/// A point-cloud file format.
///
/// [`Format::from_path`] picks one from a file's extension (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Stanford PLY (`.ply`): ascii, binary little- or big-endian.
    Ply,
    /// Point Cloud Library PCD (`.pcd`): ascii, binary or binary_compressed.
    Pcd,
    /// ASPRS LAS (`.las`). Reading also accepts compressed content.
    Las,
    /// LASzip-compressed LAS (`.laz`).
    Laz,
    /// ASTM E57 (`.e57`).
    E57,
    /// Plain text, whitespace separated (`.xyz`, `.txt`, `.pts`, `.asc`). Reading accepts
    /// whitespace, comma or semicolon separated columns alike.
    Xyz,
    /// Plain text, comma separated, with a header line (`.csv`). Reading is the same as
    /// [`Format::Xyz`].
    Csv,
}

impl Format {
    /// The format named by `path`'s extension (case-insensitive), or `None` if the
    /// extension is missing or unknown.
    ///
    /// ```
    /// use pointenv::io::Format;
    /// assert_eq!(Format::from_path("scan.PLY".as_ref()), Some(Format::Ply));
    /// assert_eq!(Format::from_path("room.txt".as_ref()), Some(Format::Xyz));
    /// assert_eq!(Format::from_path("notes".as_ref()), None);
    /// ```
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?;
        ext.parse().ok()
    }

    /// The format's short name as used in error messages ("PLY", "PCD", ...).
    pub fn name(self) -> &'static str {
        match self {
            Format::Ply => "PLY",
            Format::Pcd => "PCD",
            Format::Las => "LAS",
            Format::Laz => "LAZ",
            Format::E57 => "E57",
            Format::Xyz => "XYZ",
            Format::Csv => "CSV",
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Format {
    type Err = ParseOptionError;

    /// Accepts an extension or name, case-insensitive, with or without a leading dot:
    /// `ply`, `pcd`, `las`, `laz`, `e57`, `xyz`, `txt`, `pts`, `asc`, `csv`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().trim_start_matches('.').to_ascii_lowercase();
        Ok(match t.as_str() {
            "ply" => Format::Ply,
            "pcd" => Format::Pcd,
            "las" => Format::Las,
            "laz" => Format::Laz,
            "e57" => Format::E57,
            "xyz" | "txt" | "pts" | "asc" => Format::Xyz,
            "csv" => Format::Csv,
            _ => {
                return Err(ParseOptionError {
                    what: "point-cloud format",
                    given: s.to_owned(),
                    expected: "ply, pcd, las, laz, e57, xyz, txt, pts, asc, csv",
                })
            }
        })
    }
}

/// The length unit of a file's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Units {
    /// Metres (the project's unit).
    #[default]
    Metre,
    /// Millimetres (0.001 m).
    Millimetre,
    /// Centimetres (0.01 m).
    Centimetre,
    /// International foot (exactly 0.3048 m).
    Foot,
    /// US survey foot (exactly 1200/3937 m ≈ 0.304 800 6 m), used by many US state plane
    /// coordinate systems.
    UsSurveyFoot,
}

impl Units {
    /// Metres per one file unit: the factor that converts a file coordinate to metres.
    ///
    /// ```
    /// use pointenv::io::Units;
    /// assert_eq!(Units::Foot.metres_per_unit(), 0.3048);
    /// assert_eq!(Units::UsSurveyFoot.metres_per_unit(), 1200.0 / 3937.0);
    /// ```
    pub fn metres_per_unit(self) -> f64 {
        match self {
            Units::Metre => 1.0,
            Units::Millimetre => 0.001,
            Units::Centimetre => 0.01,
            Units::Foot => 0.3048,
            Units::UsSurveyFoot => 1200.0 / 3937.0,
        }
    }
}

impl FromStr for Units {
    type Err = ParseOptionError;

    /// Accepts `m`, `mm`, `cm`, `ft`, `us-ft` (case-insensitive), and the long names
    /// `metre`/`meter`, `millimetre`, `centimetre`, `foot`/`feet`, `us-survey-foot`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        Ok(match t.as_str() {
            "m" | "metre" | "meter" | "metres" | "meters" => Units::Metre,
            "mm" | "millimetre" | "millimeter" | "millimetres" | "millimeters" => Units::Millimetre,
            "cm" | "centimetre" | "centimeter" | "centimetres" | "centimeters" => Units::Centimetre,
            "ft" | "foot" | "feet" => Units::Foot,
            "us-ft" | "usft" | "us-survey-foot" | "us-survey-feet" => Units::UsSurveyFoot,
            _ => {
                return Err(ParseOptionError {
                    what: "units",
                    given: s.to_owned(),
                    expected: "m, mm, cm, ft, us-ft",
                })
            }
        })
    }
}

/// Which of a file's axes points up. Readers rotate the cloud so that this axis becomes +Z.
///
/// The rotation is a proper rotation (orthonormal, determinant +1, so right-handed
/// coordinates stay right-handed): the smallest one that takes the file's up axis onto
/// +Z. Written as what happens to a file point `(x, y, z)`:
///
/// | up    | rotation            | result        |
/// |-------|---------------------|---------------|
/// | `Z`   | identity            | `( x,  y,  z)` |
/// | `Y`   | +90° about X        | `( x, -z,  y)` |
/// | `X`   | −90° about Y        | `(-z,  y,  x)` |
/// | `-Z`  | 180° about X        | `( x, -y, -z)` |
/// | `-Y`  | −90° about X        | `( x,  z, -y)` |
/// | `-X`  | +90° about Y        | `( z,  y, -x)` |
///
/// A mirrored (left-handed) file cannot be fixed by a rotation; flip one axis yourself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum UpAxis {
    /// +X is up.
    X,
    /// +Y is up (common in graphics and game-engine exports).
    Y,
    /// +Z is up (surveying, LAS, E57; the project's convention).
    #[default]
    Z,
    /// −X is up.
    NegX,
    /// −Y is up.
    NegY,
    /// −Z is up.
    NegZ,
}

impl UpAxis {
    /// Rotates a file vector into the Z-up frame (see the table on [`UpAxis`]).
    ///
    /// ```
    /// use glam::DVec3;
    /// use pointenv::io::UpAxis;
    /// assert_eq!(UpAxis::Y.to_z_up(DVec3::Y), DVec3::Z);
    /// assert_eq!(UpAxis::Y.to_z_up(DVec3::new(1.0, 2.0, 3.0)), DVec3::new(1.0, -3.0, 2.0));
    /// ```
    #[inline]
    pub fn to_z_up(self, v: DVec3) -> DVec3 {
        match self {
            UpAxis::Z => v,
            UpAxis::Y => DVec3::new(v.x, -v.z, v.y),
            UpAxis::X => DVec3::new(-v.z, v.y, v.x),
            UpAxis::NegZ => DVec3::new(v.x, -v.y, -v.z),
            UpAxis::NegY => DVec3::new(v.x, v.z, -v.y),
            UpAxis::NegX => DVec3::new(v.z, v.y, -v.x),
        }
    }

    /// The rotation matrix of [`UpAxis::to_z_up`] (orthonormal, determinant +1).
    pub fn rotation(self) -> DMat3 {
        DMat3::from_cols(self.to_z_up(DVec3::X), self.to_z_up(DVec3::Y), self.to_z_up(DVec3::Z))
    }
}

impl FromStr for UpAxis {
    type Err = ParseOptionError;

    /// Accepts `x`, `y`, `z`, `-x`, `-y`, `-z` (case-insensitive; `+x` etc. too).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        Ok(match t.as_str() {
            "x" | "+x" => UpAxis::X,
            "y" | "+y" => UpAxis::Y,
            "z" | "+z" => UpAxis::Z,
            "-x" => UpAxis::NegX,
            "-y" => UpAxis::NegY,
            "-z" => UpAxis::NegZ,
            _ => {
                return Err(ParseOptionError {
                    what: "up axis",
                    given: s.to_owned(),
                    expected: "x, y, z, -x, -y, -z",
                })
            }
        })
    }
}

/// A string that names no [`Units`], [`UpAxis`] or [`Format`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseOptionError {
    what: &'static str,
    given: String,
    expected: &'static str,
}

impl fmt::Display for ParseOptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} `{}` (expected one of {})", self.what, self.given, self.expected)
    }
}

impl std::error::Error for ParseOptionError {}

/// How to read a file: its units, up axis, an origin to subtract, and its format.
///
/// Every coordinate goes through, in this order:
/// 1. subtract [`origin`](Self::origin) (in file units, in f64, before anything is
///    narrowed, so georeferenced coordinates such as 500 000.0 m keep millimetre
///    precision);
/// 2. multiply by [`units`](Self::units)`.metres_per_unit()`;
/// 3. rotate with [`up`](Self::up)`.to_z_up()`.
///
/// Points that are not finite afterwards are dropped and counted in
/// [`ReadResult::points_dropped`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReadOptions {
    /// The file's length unit (default metres).
    pub units: Units,
    /// The file's up axis (default +Z).
    pub up: UpAxis,
    /// Subtracted from every coordinate, in file units and the file's own axes (default
    /// zero).
    pub origin: DVec3,
    /// The format; `None` (default) chooses by the file's extension.
    pub format: Option<Format>,
}

/// What a reader returns: the cloud and how many records it read and dropped.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReadResult {
    /// The cloud, in metres, Z up, origin subtracted.
    pub cloud: crate::PointCloud,
    /// Every point record in the file, kept or dropped.
    pub points_read: u64,
    /// Records dropped because a coordinate was not finite (NaN or ±∞, in the file or
    /// after the unit conversion). `points_read - points_dropped == cloud.len()`.
    pub points_dropped: u64,
}

/// The coordinate type a writer uses, where the format offers a choice (PLY, PCD).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Precision {
    /// f32 when every finite coordinate's magnitude is below 8192 m (f32 rounding error
    /// at most 0.25 mm there), f64 otherwise. The default.
    #[default]
    Auto,
    /// Always f32 (4 bytes a coordinate).
    F32,
    /// Always f64 (8 bytes a coordinate, exact).
    F64,
}

/// The encoding a writer uses, where the format offers a choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Encoding {
    /// Binary: little-endian PLY, `binary` PCD. The default. (LAS, LAZ and E57 have
    /// one encoding each, and text formats ignore this.)
    #[default]
    Binary,
    /// Big-endian binary PLY.
    BinaryBigEndian,
    /// Ascii PLY or ascii PCD.
    Ascii,
    /// `binary_compressed` PCD.
    Compressed,
}

/// Values of an extra per-point scalar field to write (PLY, PCD and text formats), one
/// value per point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ScalarValues<'a> {
    /// Unsigned bytes (PLY `uchar`, PCD `U 1`), e.g. a class label.
    U8(&'a [u8]),
    /// Signed 32-bit integers (PLY `int`, PCD `I 4`), e.g. a region index.
    I32(&'a [i32]),
    /// 32-bit floats (PLY `float`, PCD `F 4`).
    F32(&'a [f32]),
    /// 64-bit floats (PLY `double`, PCD `F 8`).
    F64(&'a [f64]),
}

impl ScalarValues<'_> {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            ScalarValues::U8(v) => v.len(),
            ScalarValues::I32(v) => v.len(),
            ScalarValues::F32(v) => v.len(),
            ScalarValues::F64(v) => v.len(),
        }
    }

    /// True when there is no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// An extra named per-point scalar field to write, e.g. `region` (int) and `class`
/// (uchar) for inspection in CloudCompare.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalarField<'a> {
    /// The field's name as written in the header; a PLY or PCD name must be a single
    /// word of letters, digits and `_`.
    pub name: &'a str,
    /// One value per point.
    pub values: ScalarValues<'a>,
}

/// How to write a file.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WriteOptions<'a> {
    /// The format; `None` (default) chooses by the file's extension.
    pub format: Option<Format>,
    /// Coordinate type for PLY and PCD (default [`Precision::Auto`]).
    pub precision: Precision,
    /// Encoding for PLY and PCD (default binary, little-endian).
    pub encoding: Encoding,
    /// Added to every position before writing (metres, Z up); the inverse of a read with
    /// the same [`ReadOptions::origin`] for a metre, Z-up file. Default zero.
    pub origin: DVec3,
    /// Extra per-point scalar fields, written after the positions, intensity and colours
    /// (PLY, PCD and text formats; LAS and E57 refuse them).
    pub extra_fields: &'a [ScalarField<'a>],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn up_axis_rotations_are_proper_and_take_up_to_z() {
        let all = [UpAxis::X, UpAxis::Y, UpAxis::Z, UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ];
        let ups = [DVec3::X, DVec3::Y, DVec3::Z, -DVec3::X, -DVec3::Y, -DVec3::Z];
        for (axis, up) in all.into_iter().zip(ups) {
            let r = axis.rotation();
            assert!((r.determinant() - 1.0).abs() < 1e-12, "{axis:?}");
            assert!((r * r.transpose()).abs_diff_eq(DMat3::IDENTITY, 1e-12), "{axis:?}");
            assert_eq!(axis.to_z_up(up), DVec3::Z, "{axis:?}");
        }
    }

    #[test]
    fn parse_options() {
        assert_eq!("us-ft".parse::<Units>(), Ok(Units::UsSurveyFoot));
        assert_eq!("MM".parse::<Units>(), Ok(Units::Millimetre));
        assert_eq!("-y".parse::<UpAxis>(), Ok(UpAxis::NegY));
        assert_eq!(".LAZ".parse::<Format>(), Ok(Format::Laz));
        let e = "yd".parse::<Units>().unwrap_err().to_string();
        assert!(e.contains("yd") && e.contains("us-ft"), "{e}");
        assert!("w".parse::<UpAxis>().is_err());
    }
}

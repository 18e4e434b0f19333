//! The Dumas, Chèze & Verriest (2007) body-segment parameter table, bundled as CSV
//! (`dhm/data/dumas2007_segments.csv`, see `dhm/data/README.md` for its attribution).
//!
//! Each row gives, for one segment and sex, the two landmarks defining the segment length,
//! the mean length (metres) of the reference sample, the mass relative to body mass, the
//! centre of mass relative to the length, and the radii of gyration relative to the length.
//! A trailing `j` marks a product of inertia that the source gives as imaginary: its relative
//! radius `r` stands for `r² < 0`, i.e. a **negative** tensor entry `−m (r L)²`.

use std::sync::OnceLock;

use glam::{DMat3, DVec3};

use crate::error::{Error, Result};

/// The bundled CSV text.
pub const DUMAS_2007_CSV: &str = include_str!("../data/dumas2007_segments.csv");

/// Sex of a body (selects the Dumas 2007 row).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Sex {
    /// Female (Dumas 2007 rows `F`; reference sample mean stature about 1.61 m).
    Female,
    /// Male (Dumas 2007 rows `M`; reference sample mean stature about 1.77 m).
    Male,
}

/// A body segment of the Dumas 2007 table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum SegmentKind {
    /// Head and neck, C7/T1 to the head vertex.
    HeadNeck,
    /// Thorax (whole trunk above the pelvis), L5/S1 to C7/T1.
    Thorax,
    /// Upper arm, glenohumeral to elbow joint centre.
    Arm,
    /// Forearm, elbow to wrist joint centre.
    Forearm,
    /// Hand, wrist joint centre to the 2nd–5th metacarpal heads.
    Hand,
    /// Pelvis, L5/S1 to the projected hip joint centre (alternative row: ASIS to ASIS).
    Pelvis,
    /// Thigh, hip to knee joint centre.
    Thigh,
    /// Leg (shank), knee to ankle joint centre.
    Leg,
    /// Foot, ankle joint centre to the 1st–5th metatarsal heads (alternative row: heel
    /// (calcaneum) to the tip of the big toe).
    Foot,
}

impl SegmentKind {
    fn parse(s: &str) -> Option<SegmentKind> {
        Some(match s {
            "HeadNeck" => SegmentKind::HeadNeck,
            "Thorax" => SegmentKind::Thorax,
            "Arm" => SegmentKind::Arm,
            "Forearm" => SegmentKind::Forearm,
            "Hand" => SegmentKind::Hand,
            "Pelvis" => SegmentKind::Pelvis,
            "Thigh" => SegmentKind::Thigh,
            "Leg" => SegmentKind::Leg,
            "Foot" => SegmentKind::Foot,
            _ => return None,
        })
    }
}

/// One relative radius of gyration (or of a product of inertia), as in the source table.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gyration {
    /// The relative radius `r` (fraction of the segment length).
    pub radius: f64,
    /// `true` where the source marks the value imaginary (`j`): the entry is `−r²`.
    pub imaginary: bool,
}

impl Gyration {
    /// `r²`, negated for an imaginary entry.
    pub fn signed_square(&self) -> f64 {
        let sq = self.radius * self.radius;
        if self.imaginary {
            -sq
        } else {
            sq
        }
    }
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SegmentRow {
    /// The segment.
    pub segment: SegmentKind,
    /// `false` for the primary `Dumas2007` definition, `true` for `Dumas2007Alt`.
    pub alternative: bool,
    /// Proximal landmark of the length.
    pub length_from: String,
    /// Distal landmark of the length.
    pub length_to: String,
    /// Landmark at the origin of the segment frame.
    pub origin: String,
    /// Sex of the row.
    pub sex: Sex,
    /// Mean segment length of the reference sample, metres.
    pub length_m: f64,
    /// Segment mass / body mass.
    pub relative_mass: f64,
    /// Centre of mass / length, in the source's segment frame (X anterior, Y superior /
    /// along the segment towards proximal, Z right-lateral).
    pub relative_com: DVec3,
    /// Relative radii of gyration `xx, yy, zz, xy, xz, yz`.
    pub gyration: [Gyration; 6],
}

impl SegmentRow {
    /// Inertia tensor about the centre of mass in the source's segment frame, kg·m², for a
    /// segment of mass `mass` (kg) and length `length` (m): entry `m (r L)²`, signed as in
    /// [`Gyration::signed_square`].
    ///
    /// ```
    /// let t = dhm::DumasTable::bundled();
    /// let thigh = t.row(dhm::SegmentKind::Thigh, dhm::Sex::Male, false).unwrap();
    /// let i = thigh.inertia_tensor(10.0, 0.43);
    /// assert!(i.x_axis.x > 0.0);
    /// ```
    pub fn inertia_tensor(&self, mass: f64, length: f64) -> DMat3 {
        let k = mass * length * length;
        let g = |i: usize| k * self.gyration[i].signed_square();
        let (xx, yy, zz, xy, xz, yz) = (g(0), g(1), g(2), g(3), g(4), g(5));
        DMat3::from_cols(DVec3::new(xx, xy, xz), DVec3::new(xy, yy, yz), DVec3::new(xz, yz, zz))
    }
}

/// The parsed table.
#[derive(Debug, Clone, PartialEq)]
pub struct DumasTable {
    rows: Vec<SegmentRow>,
}

const HEADER: &str = "Segment,Source,LengthPoint1,LengthPoint2,Origin,Gender,Length,RelMass,\
RelComX,RelComY,RelComZ,RelIXX,RelIYY,RelIZZ,RelIXY,RelIXZ,RelIYZ";

impl DumasTable {
    /// The bundled table, parsed once.
    ///
    /// ```
    /// let t = dhm::DumasTable::bundled();
    /// assert_eq!(t.rows().len(), 26);
    /// ```
    pub fn bundled() -> &'static DumasTable {
        static TABLE: OnceLock<DumasTable> = OnceLock::new();
        TABLE.get_or_init(|| match DumasTable::parse(DUMAS_2007_CSV) {
            Ok(t) => t,
            // The bundled text is checked by the crate's tests; an empty table only makes
            // `row` return None, never a panic.
            Err(_) => DumasTable { rows: Vec::new() },
        })
    }

    /// Parses CSV text with the header of the bundled file.
    ///
    /// # Errors
    /// [`Error::Anthropometry`] naming the line for a wrong header, a wrong number of
    /// columns, an unknown segment, source or sex, or a value that is not a finite number.
    ///
    /// ```
    /// let bad = "Segment,Source\nThigh,Dumas2007\n";
    /// assert!(dhm::DumasTable::parse(bad).is_err());
    /// ```
    pub fn parse(text: &str) -> Result<DumasTable> {
        let mut lines = text.lines().enumerate();
        let err = |line: usize, message: String| Error::Anthropometry { line, message };
        match lines.next() {
            Some((_, h)) if h.trim() == HEADER => {}
            _ => return Err(err(1, "unexpected header".into())),
        }
        let mut rows = Vec::new();
        for (i, line) in lines {
            let n = i + 1;
            if line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            if f.len() != 17 {
                return Err(err(n, format!("expected 17 columns, found {}", f.len())));
            }
            let segment = SegmentKind::parse(f[0])
                .ok_or_else(|| err(n, format!("unknown segment `{}`", f[0])))?;
            let alternative = match f[1] {
                "Dumas2007" => false,
                "Dumas2007Alt" => true,
                other => return Err(err(n, format!("unknown source `{other}`"))),
            };
            let sex = match f[5] {
                "F" => Sex::Female,
                "M" => Sex::Male,
                other => return Err(err(n, format!("unknown gender `{other}`"))),
            };
            let num = |col: usize| -> Result<f64> {
                let v: f64 =
                    f[col].parse().map_err(|_| err(n, format!("bad number `{}`", f[col])))?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(err(n, format!("non-finite number `{}`", f[col])))
                }
            };
            let gyr = |col: usize| -> Result<Gyration> {
                let s = f[col];
                let (body, imaginary) = match s.strip_suffix('j') {
                    Some(b) => (b, true),
                    None => (s, false),
                };
                let radius: f64 = body.parse().map_err(|_| err(n, format!("bad radius `{s}`")))?;
                if !radius.is_finite() || radius < 0.0 {
                    return Err(err(n, format!("bad radius `{s}`")));
                }
                Ok(Gyration { radius, imaginary })
            };
            let length = num(6)?;
            let relative_mass = num(7)?;
            if length <= 0.0 || !(0.0..=1.0).contains(&relative_mass) {
                return Err(err(n, "length must be > 0 and relative mass in [0, 1]".into()));
            }
            rows.push(SegmentRow {
                segment,
                alternative,
                length_from: f[2].to_string(),
                length_to: f[3].to_string(),
                origin: f[4].to_string(),
                sex,
                length_m: length,
                relative_mass,
                relative_com: DVec3::new(num(8)?, num(9)?, num(10)?),
                gyration: [gyr(11)?, gyr(12)?, gyr(13)?, gyr(14)?, gyr(15)?, gyr(16)?],
            });
        }
        Ok(DumasTable { rows })
    }

    /// All rows, in file order.
    pub fn rows(&self) -> &[SegmentRow] {
        &self.rows
    }

    /// The row of a segment and sex; `alternative` selects the `Dumas2007Alt` definition
    /// (present for Thorax, Hand, Pelvis and Foot).
    pub fn row(&self, segment: SegmentKind, sex: Sex, alternative: bool) -> Option<&SegmentRow> {
        self.rows
            .iter()
            .find(|r| r.segment == segment && r.sex == sex && r.alternative == alternative)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_table_parses_with_imaginary_products() {
        let t = DumasTable::parse(DUMAS_2007_CSV).unwrap();
        assert_eq!(t.rows().len(), 26);
        let head = t.row(SegmentKind::HeadNeck, Sex::Female, false).unwrap();
        assert_eq!(head.length_m, 0.253);
        assert!(head.gyration[3].imaginary);
        assert!((head.gyration[3].signed_square() + 0.04 * 0.04).abs() < 1e-15);
        assert!(!head.gyration[5].imaginary);
        let i = head.inertia_tensor(1.0, 1.0);
        assert!(i.y_axis.x < 0.0 && i.z_axis.x < 0.0);
        assert_eq!(i, i.transpose());
        // Relative masses add up to (about) one per sex.
        for sex in [Sex::Female, Sex::Male] {
            let m: f64 = [
                (SegmentKind::HeadNeck, 1.0),
                (SegmentKind::Thorax, 1.0),
                (SegmentKind::Pelvis, 1.0),
                (SegmentKind::Arm, 2.0),
                (SegmentKind::Forearm, 2.0),
                (SegmentKind::Hand, 2.0),
                (SegmentKind::Thigh, 2.0),
                (SegmentKind::Leg, 2.0),
                (SegmentKind::Foot, 2.0),
            ]
            .iter()
            .map(|(s, k)| k * t.row(*s, sex, false).unwrap().relative_mass)
            .sum();
            assert!((m - 1.0).abs() < 0.01, "{sex:?}: {m}");
        }
    }

    #[test]
    fn bad_rows_name_their_line() {
        let mut text = String::from(HEADER);
        text.push_str("\nThigh,Dumas2007,a,b,c,F,0.3,0.1,0,0,0,0.1,0.1,0.1,0.1,0.1,x1j\n");
        match DumasTable::parse(&text) {
            Err(Error::Anthropometry { line: 2, .. }) => {}
            other => panic!("{other:?}"),
        }
    }
}

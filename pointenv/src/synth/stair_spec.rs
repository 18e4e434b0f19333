//! The parameters of a stand-alone synthetic stair case, with validation.

use serde::{Deserialize, Serialize};

use super::spec::{check_range, invalid};
use crate::Result;

/// The plan shape of a stair case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StairShape {
    /// One straight flight.
    Straight,
    /// Two flights at a right angle with a square quarter landing between them.
    L,
    /// Two parallel flights side by side with a half landing between them (a 180° turn).
    U,
    /// A quarter turn made of tapered winder treads instead of a landing, between two
    /// straight flights.
    Winder,
}

impl StairShape {
    /// The shape's name as written in specs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            StairShape::Straight => "straight",
            StairShape::L => "l",
            StairShape::U => "u",
            StairShape::Winder => "winder",
        }
    }
}

/// Which way a turning stair turns, seen by someone walking up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Turn {
    /// Anticlockwise seen from above.
    Left,
    /// Clockwise seen from above.
    Right,
}

/// A side of a stair, seen by someone walking up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The left-hand side.
    Left,
    /// The right-hand side.
    Right,
}

/// Which sides of the stair have a wall (an open side has no wall and no rail).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Walls {
    /// Both sides open.
    None,
    /// A wall on the left-hand side only.
    Left,
    /// A wall on the right-hand side only.
    Right,
    /// Walls on both sides.
    Both,
}

impl Walls {
    /// Whether `side` has a wall.
    pub fn has(self, side: Side) -> bool {
        matches!(
            (self, side),
            (Walls::Both, _) | (Walls::Left, Side::Left) | (Walls::Right, Side::Right)
        )
    }
}

/// Riser count when neither [`StairSpec::risers`] nor [`StairSpec::total_rise_m`] is given:
/// a storey of about 2.1–2.8 m at usual risers.
pub const DEFAULT_RISERS: u32 = 14;

/// Parameters of a stand-alone stair case (see the [module docs](super) for the layout
/// and the place and direction conventions).
///
/// Lengths are metres, angles degrees. The `Default` is an L-shaped stair turning left,
/// 14 risers of 0.175 m and goings of 0.26 m, 1.0 m wide, walls on both sides, closed
/// risers. Missing fields in a serialized spec take their default values; unknown fields
/// are an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StairSpec {
    /// The plan shape.
    pub shape: StairShape,
    /// Which way an L, U or winder stair turns (ignored by a straight one).
    pub turn: Turn,
    /// Riser height (m), 0.05–0.30 (the range of the detector; building codes ask for
    /// 0.10–0.23). With [`total_rise_m`](Self::total_rise_m) it is the wanted riser: the
    /// count is `round(total_rise / riser)` and the actual riser `total_rise / count`.
    pub riser_m: f64,
    /// Number of risers, 2–60 (straight), 4–60 (L, U: two risers per flight at least),
    /// `winders + 3`–60 (winder: one straight tread per flight at least). Not together
    /// with [`total_rise_m`](Self::total_rise_m); with neither, [`DEFAULT_RISERS`].
    pub risers: Option<u32>,
    /// Height from the bottom floor to the top floor (m), 0.1–12.
    pub total_rise_m: Option<f64>,
    /// Going (tread depth, riser to riser, on the walking line) of the straight treads
    /// (m), 0.10–0.50.
    pub going_m: f64,
    /// Clear width of the flights (m), 0.4–3.0; landings are as deep as the flights are
    /// wide.
    pub width_m: f64,
    /// Which sides have walls.
    pub walls: Walls,
    /// Open risers: each tread is a slab [`tread_thickness_m`](Self::tread_thickness_m)
    /// thick with nothing between the slabs (the scanner sees through); otherwise each
    /// tread is a solid block down to the bottom floor.
    pub open_risers: bool,
    /// Thickness of an open-riser tread slab and of the landings of an open stair (m),
    /// 0.02–0.2 and less than the riser.
    pub tread_thickness_m: f64,
    /// Winder treads in the quarter turn of a winder stair, 2–6.
    pub winders: u32,
    /// Depth of the bottom and top floors in the direction of travel (m), 1.5–10.
    pub floor_depth_m: f64,
    /// Rotation of the whole stair about the vertical through [`origin`](Self::origin)
    /// (degrees, anticlockwise seen from above), −360–360; 0 makes the first flight rise
    /// along +x.
    pub rotation_deg: f64,
    /// Where the middle of the first riser meets the bottom floor (m); every coordinate
    /// within ±10 000.
    pub origin: [f64; 3],
}

impl Default for StairSpec {
    fn default() -> Self {
        Self {
            shape: StairShape::L,
            turn: Turn::Left,
            // A common domestic/public riser and going (2R + G = 0.61 m).
            riser_m: 0.175,
            risers: None,
            total_rise_m: None,
            going_m: 0.26,
            width_m: 1.0,
            walls: Walls::Both,
            open_risers: false,
            // A hardwood or steel-grating tread.
            tread_thickness_m: 0.04,
            // The usual kite-winder quarter turn: three treads of 30°.
            winders: 3,
            floor_depth_m: 3.0,
            rotation_deg: 0.0,
            origin: [0.0, 0.0, 0.0],
        }
    }
}

impl StairSpec {
    /// A stair of `shape` with the given riser, going and width (m), the other fields at
    /// their defaults.
    pub fn new(shape: StairShape, riser_m: f64, going_m: f64, width_m: f64) -> Self {
        Self { shape, riser_m, going_m, width_m, ..Self::default() }
    }

    /// Number of risers (given, derived from the total rise, or [`DEFAULT_RISERS`]).
    pub fn riser_count(&self) -> u32 {
        match (self.risers, self.total_rise_m) {
            (Some(n), _) => n,
            (None, Some(h)) => {
                let n = (h / self.riser_m).round();
                if n.is_finite() {
                    n.clamp(1.0, 1000.0) as u32
                } else {
                    1
                }
            }
            (None, None) => DEFAULT_RISERS,
        }
    }

    /// Actual riser height (m).
    pub fn riser_height(&self) -> f64 {
        match (self.risers, self.total_rise_m) {
            (None, Some(h)) => h / f64::from(self.riser_count().max(1)),
            _ => self.riser_m,
        }
    }

    /// Height of the top floor above the bottom floor (m).
    pub fn total_rise(&self) -> f64 {
        self.riser_height() * f64::from(self.riser_count())
    }

    /// The fewest risers the shape allows.
    pub fn min_risers(&self) -> u32 {
        match self.shape {
            StairShape::Straight => 2,
            StairShape::L | StairShape::U => 4,
            StairShape::Winder => self.winders + 3,
        }
    }

    /// Checks every field for finiteness and range, and the riser count against the
    /// shape.
    pub fn validate(&self) -> Result<()> {
        check_range("riser_m", self.riser_m, 0.05, 0.30)?;
        check_range("going_m", self.going_m, 0.10, 0.50)?;
        check_range("width_m", self.width_m, 0.4, 3.0)?;
        check_range("tread_thickness_m", self.tread_thickness_m, 0.02, 0.2)?;
        check_range("floor_depth_m", self.floor_depth_m, 1.5, 10.0)?;
        check_range("rotation_deg", self.rotation_deg, -360.0, 360.0)?;
        for (k, &c) in self.origin.iter().enumerate() {
            check_range(&format!("origin[{k}]"), c, -10_000.0, 10_000.0)?;
        }
        if !(2..=6).contains(&self.winders) {
            return Err(invalid("winders", self.winders, "must be between 2 and 6"));
        }
        if let (Some(n), Some(h)) = (self.risers, self.total_rise_m) {
            return Err(invalid(
                "total_rise_m",
                h,
                format!("give risers ({n}) or total_rise_m, not both"),
            ));
        }
        if let Some(h) = self.total_rise_m {
            check_range("total_rise_m", h, 0.1, 12.0)?;
        }
        let n = self.riser_count();
        let lo = self.min_risers();
        if !(lo..=60).contains(&n) {
            let field = if self.risers.is_some() { "risers" } else { "total_rise_m" };
            return Err(invalid(
                field,
                n,
                format!("gives {n} risers; a {} stair needs {lo}–60", self.shape.name()),
            ));
        }
        let riser = self.riser_height();
        if !(0.05..=0.30).contains(&riser) {
            return Err(invalid(
                "total_rise_m",
                self.total_rise(),
                format!("gives risers of {riser:.4} m; they must be 0.05–0.30 m"),
            ));
        }
        if self.open_risers && self.tread_thickness_m >= riser {
            return Err(invalid(
                "tread_thickness_m",
                self.tread_thickness_m,
                format!("an open-riser tread must be thinner than the riser ({riser:.4} m)"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;

    fn field_of(spec: &StairSpec) -> String {
        match spec.validate() {
            Err(Error::InvalidSpec { field, .. }) => field,
            other => panic!("expected InvalidSpec, got {other:?}"),
        }
    }

    #[test]
    fn default_is_valid_and_counts() {
        let s = StairSpec::default();
        s.validate().expect("default");
        assert_eq!(s.riser_count(), DEFAULT_RISERS);
        let s = StairSpec { total_rise_m: Some(2.8), riser_m: 0.18, ..StairSpec::default() };
        assert_eq!(s.riser_count(), 16);
        assert!((s.riser_height() - 0.175).abs() < 1e-12);
        assert!((s.total_rise() - 2.8).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_field() {
        let d = StairSpec::default;
        assert_eq!(field_of(&StairSpec { riser_m: 0.4, ..d() }), "riser_m");
        assert_eq!(field_of(&StairSpec { going_m: f64::NAN, ..d() }), "going_m");
        assert_eq!(field_of(&StairSpec { width_m: 0.1, ..d() }), "width_m");
        assert_eq!(field_of(&StairSpec { winders: 9, ..d() }), "winders");
        assert_eq!(field_of(&StairSpec { origin: [0.0, f64::INFINITY, 0.0], ..d() }), "origin[1]");
        assert_eq!(
            field_of(&StairSpec { risers: Some(10), total_rise_m: Some(2.0), ..d() }),
            "total_rise_m"
        );
        assert_eq!(field_of(&StairSpec { risers: Some(3), ..d() }), "risers");
        let winder = StairSpec { shape: StairShape::Winder, risers: Some(5), ..d() };
        assert_eq!(field_of(&winder), "risers");
        assert_eq!(
            field_of(&StairSpec { total_rise_m: Some(3.2), riser_m: 0.05, ..d() }),
            "total_rise_m"
        );
        let open = StairSpec { open_risers: true, riser_m: 0.1, tread_thickness_m: 0.12, ..d() };
        assert_eq!(field_of(&open), "tread_thickness_m");
    }

    #[test]
    fn serde_names_and_unknown_fields() {
        let s: StairSpec =
            serde_json::from_str(r#"{"shape": "u", "turn": "right", "walls": "left"}"#)
                .expect("parse");
        assert_eq!((s.shape, s.turn, s.walls), (StairShape::U, Turn::Right, Walls::Left));
        assert!(serde_json::from_str::<StairSpec>(r#"{"landing": 2}"#).is_err());
        assert!(Walls::Both.has(Side::Left) && !Walls::Right.has(Side::Left));
    }
}

//! Rule sets: the limits of a building standard, each with the clause it comes from.
//!
//! Lengths are metres and slopes rise over run (m/m) here, as everywhere inside the crate;
//! findings report slopes in degrees.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::rule_ids;

/// One limit of a rule set: its value, the rule's short name and the clause it comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// The number (m, or m/m for slopes).
    pub value: f64,
    /// Short rule name, `"<rule set>/<clause> <what>"`, e.g. `"ada2010/405.2 ramp running slope"`.
    pub rule: &'static str,
    /// The document and clause, as a reader would look it up.
    pub source: &'static str,
}

/// The 2010 ADA Standards for Accessible Design (US Department of Justice, 28 CFR 35/36),
/// one constant per number, each named after its section.
pub mod ada2010 {
    /// §403.5.1 Clear width of walking surfaces: 36 in = 915 mm.
    pub const CLEAR_WIDTH_M: f64 = 0.915;
    /// §403.5.1 Exception: 32 in (815 mm) for at most 24 in = 610 mm of length; the same
    /// length tells a door or a short passage from a corridor here.
    pub const SHORT_NARROWING_LENGTH_M: f64 = 0.610;
    /// §404.2.3 Clear width of doorways: 32 in = 815 mm.
    pub const DOOR_CLEAR_WIDTH_M: f64 = 0.815;
    /// §303.2 Vertical changes in level: at most 1/4 in = 6.4 mm.
    pub const LEVEL_CHANGE_VERTICAL_M: f64 = 0.0064;
    /// §303.3 Beveled changes in level (bevel not steeper than 1:2): at most 1/2 in = 13 mm;
    /// §303.4: higher changes shall be ramped.
    pub const LEVEL_CHANGE_BEVELLED_M: f64 = 0.013;
    /// §403.3 Running slope of walking surfaces: not steeper than 1:20 (steeper is a ramp,
    /// §402.2).
    pub const RUNNING_SLOPE: f64 = 1.0 / 20.0;
    /// §403.3 (walking surfaces) and §405.3 (ramps) Cross slope: not steeper than 1:48.
    pub const CROSS_SLOPE: f64 = 1.0 / 48.0;
    /// §405.2 Ramp running slope: not steeper than 1:12.
    pub const RAMP_SLOPE: f64 = 1.0 / 12.0;
    /// §405.6 Rise of a ramp run: at most 30 in = 760 mm.
    pub const RAMP_RISE_PER_RUN_M: f64 = 0.760;
    /// §405.7.3 Landing clear length: at least 60 in = 1525 mm.
    pub const LANDING_LENGTH_M: f64 = 1.525;
    /// §405.5 Ramp clear width: at least 36 in = 915 mm.
    pub const RAMP_WIDTH_M: f64 = 0.915;
    /// §504.2 Risers: 4 in = 100 mm minimum.
    pub const RISER_MIN_M: f64 = 0.100;
    /// §504.2 Risers: 7 in = 180 mm maximum.
    pub const RISER_MAX_M: f64 = 0.180;
    /// §504.2 Treads: 11 in = 280 mm minimum depth.
    pub const TREAD_MIN_M: f64 = 0.280;
    // §504.3 (open risers not permitted) is not judged: a scan cannot tell an open riser
    // from a riser face the scanner did not see.
    /// §304.3.1 Turning space, circular: 60 in = 1525 mm diameter.
    pub const TURNING_DIAMETER_M: f64 = 1.525;
}

/// The International Building Code 2018, for the stair figures the ADA leaves to it: ADA
/// 2010 §504 sets no stair width, landing or flight rise, and §207.1 sends accessible means
/// of egress to the IBC.
pub mod ibc2018 {
    /// §1011.2 Stairway width: at least 44 in = 1118 mm.
    pub const STAIR_WIDTH_M: f64 = 1.118;
    /// §1011.2 Exception 1: 36 in = 914 mm for an occupant load under 50.
    pub const STAIR_WIDTH_SMALL_LOAD_M: f64 = 0.914;
    /// §1011.6 Stairway landings: at least the stair's width in the direction of travel,
    /// but not more than 48 in = 1219 mm is required for a straight run.
    pub const LANDING_LENGTH_MAX_M: f64 = 1.219;
    /// §1011.8 Vertical rise: a flight rises at most 12 ft = 3658 mm between floors or
    /// landings.
    pub const FLIGHT_RISE_M: f64 = 3.658;
    /// §1011.5.4 Dimensional uniformity: 3/8 in = 9.5 mm between the largest and the
    /// smallest riser (and tread) of a flight.
    pub const UNIFORMITY_M: f64 = 0.0095;
}

/// Japan: the Barrier-Free Act (高齢者、障害者等の移動等の円滑化の促進に関する法律, 2006)
/// and its Enforcement Order's 建築物移動等円滑化基準 (施行令 第18条第2項, the accessible
/// route 移動等円滑化経路), the 建築物移動等円滑化誘導基準 (guidance standard, 国土交通省令
/// 2006 第114号) and the Building Standard Law Enforcement Order (建築基準法施行令 第23条,
/// stairs).
pub mod japan {
    /// 施行令 第18条第2項第三号イ: 廊下等の幅は 120 cm 以上.
    pub const CORRIDOR_WIDTH_M: f64 = 1.200;
    /// Length below which a narrowing is read as a doorway, not a corridor (the ADA §403.5.1
    /// exception's 610 mm; the Japanese text has no such number).
    pub const SHORT_NARROWING_LENGTH_M: f64 = 0.610;
    /// 施行令 第18条第2項第二号イ: 出入口の幅は 80 cm 以上.
    pub const DOORWAY_WIDTH_M: f64 = 0.800;
    /// 施行令 第18条第2項第一号: 移動等円滑化経路上に階段又は段を設けない: no level change
    /// is allowed; 5 mm is taken as the smallest change that counts as a 段 (the 住宅性能表示
    /// 高齢者等配慮対策等級's 段差のない構造: 5 mm 以下).
    pub const LEVEL_CHANGE_M: f64 = 0.005;
    /// 施行令 第18条第2項第四号ロ: 傾斜路の勾配は 1/12 を超えない.
    pub const RAMP_SLOPE: f64 = 1.0 / 12.0;
    /// 施行令 第18条第2項第四号ロ ただし書: 高さが 16 cm 以下のものは 1/8 を超えない.
    pub const SHORT_RAMP_SLOPE: f64 = 1.0 / 8.0;
    /// 施行令 第18条第2項第四号ロ: the rise up to which the 1/8 slope is allowed, 16 cm.
    pub const SHORT_RAMP_RISE_M: f64 = 0.160;
    /// 施行令 第18条第2項第四号ハ: 高さ 75 cm 以内ごとに踊場.
    pub const RAMP_RISE_PER_RUN_M: f64 = 0.750;
    /// 施行令 第18条第2項第四号ハ: 踏幅 150 cm 以上の踊場.
    pub const LANDING_LENGTH_M: f64 = 1.500;
    /// 施行令 第18条第2項第四号イ: 傾斜路の幅は 120 cm 以上 (階段に代わるもの).
    pub const RAMP_WIDTH_M: f64 = 1.200;
    /// 建築基準法施行令 第23条第1項 表 (四) (stairs of no other class): けあげ 22 cm 以下
    /// (the 23 cm of the same article's ただし書 is for a house's own stair only).
    pub const RISER_MAX_M: f64 = 0.220;
    /// 建築基準法施行令 第23条第1項 表 (四): 踏面 21 cm 以上 (15 cm: a house's own stair).
    pub const TREAD_MIN_M: f64 = 0.210;
    /// 建築基準法施行令 第23条第1項 表 (四): 階段及びその踊場の幅 75 cm 以上.
    pub const STAIR_WIDTH_M: f64 = 0.750;
    /// 建築基準法施行令 第24条第1項: a stair of 表 (四) rising more than 4 m has a 踊場
    /// within every 4 m of height.
    pub const FLIGHT_RISE_M: f64 = 4.0;
    /// 建築基準法施行令 第24条第2項: 直階段の踊場の踏幅は 1.2 m 以上.
    pub const STAIR_LANDING_LENGTH_M: f64 = 1.200;
    /// 建築物移動等円滑化誘導基準 第4条第一号 (階段): 幅 140 cm 以上 (guidance: a warning).
    pub const GUIDANCE_STAIR_WIDTH_M: f64 = 1.400;
    /// 建築物移動等円滑化誘導基準 第4条 (階段): けあげ 16 cm 以下 (guidance: a warning).
    pub const GUIDANCE_RISER_MAX_M: f64 = 0.160;
    /// 建築物移動等円滑化誘導基準 第4条 (階段): 踏面 30 cm 以上 (guidance: a warning).
    pub const GUIDANCE_TREAD_MIN_M: f64 = 0.300;
    /// 施行令 第18条第2項第三号ロ asks for 車いすの転回に支障がない場所 every 50 m; the
    /// 高齢者、障害者等の円滑な移動等に配慮した建築設計標準 (国土交通省) sizes it as a
    /// 150 cm circle.
    pub const TURNING_DIAMETER_M: f64 = 1.500;
}

/// Riser and tread uniformity within a flight: the ADA §504.2 asks for uniform risers and
/// treads without a number; the International Building Code (IBC 2018 §1011.5.4) allows
/// 3/8 in = 9.5 mm between the largest and smallest in a flight. Both rule sets use it.
pub const UNIFORMITY_M: f64 = ibc2018::UNIFORMITY_M;

/// The method's validated accuracy on a scan, as expanded uncertainties (`2u`):
/// [`pointenv::MeasureAccuracy::SCAN`], where each figure's source is given. The criteria
/// take the floors of their uncertainties from the environment
/// ([`SurfaceEvidence::accuracy`](pointenv::SurfaceEvidence::accuracy)); these constants
/// are the scan's, for the tolerances of rule limits and of what counts as a ramp.
pub mod tolerance {
    use pointenv::MeasureAccuracy;

    /// Widths from clearance cylinders.
    pub const WIDTH_M: f64 = MeasureAccuracy::SCAN.width_m;
    /// Heights of level changes and risers.
    pub const HEIGHT_M: f64 = MeasureAccuracy::SCAN.height_m;
    /// Lengths along the floor from region footprints (half a 5 cm voxel).
    pub const LENGTH_M: f64 = MeasureAccuracy::SCAN.length_m;
    /// Goings of a model stair, nosing line to nosing line. A 0.26 m going must fail ADA's
    /// 280 mm, which the footprint tolerance above would forgive.
    pub const GOING_M: f64 = MeasureAccuracy::SCAN.going_m;
    /// Slopes from plane fits, degrees.
    pub const SLOPE_DEG: f64 = MeasureAccuracy::SCAN.slope_deg;
}

/// Every limit a rule set gives, ready for the criteria. `None` where the standard has no
/// such rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Clear width of the route (corridors, passages longer than `short_narrowing_m`).
    pub clear_width: Limit,
    /// A narrowing at most this long is judged as a door or short passage.
    pub short_narrowing_m: f64,
    /// Clear width of doorways and short narrowings.
    pub door_width: Limit,
    /// Largest level change without a bevel or ramp.
    pub level_change: Limit,
    /// Largest bevelled level change (ADA only).
    pub level_change_bevelled: Option<Limit>,
    /// Steepest running slope of a walking surface before it is a ramp.
    pub running_slope: Option<Limit>,
    /// Steepest cross slope.
    pub cross_slope: Option<Limit>,
    /// Steepest ramp run.
    pub ramp_slope: Limit,
    /// A steeper slope allowed for a ramp of small total rise: (slope, largest rise m).
    pub short_ramp: Option<(Limit, f64)>,
    /// Largest rise of one ramp run.
    pub ramp_rise_per_run: Limit,
    /// Shortest landing.
    pub landing_length: Limit,
    /// Narrowest ramp.
    pub ramp_width: Limit,
    /// Lowest riser.
    pub riser_min: Option<Limit>,
    /// Highest riser.
    pub riser_max: Limit,
    /// Shallowest tread.
    pub tread_min: Limit,
    /// Guidance (advisory) riser maximum: a Warning.
    pub guidance_riser_max: Option<Limit>,
    /// Guidance (advisory) tread minimum: a Warning.
    pub guidance_tread_min: Option<Limit>,
    /// Largest difference between risers (and between treads) of one flight.
    pub uniformity: Limit,
    /// Narrowest stair (clear width between its sides).
    pub stair_width: Limit,
    /// A wider stair width whose miss is a warning: the IBC's general 44 in (its 36 in is
    /// for an occupant load under 50, which a scan does not tell), Japan's guidance 140 cm.
    pub guidance_stair_width: Option<Limit>,
    /// Largest rise of one flight between floors or landings.
    pub flight_rise: Limit,
    /// Shortest landing of a stair in the direction of travel; [`Limits::landing_of_stair`]
    /// gives the limit for a stair of a given width.
    pub stair_landing_length: Limit,
    /// The stair landing limit is the stair's width up to `stair_landing_length` (IBC
    /// §1011.6), not a fixed length (Japan).
    pub stair_landing_follows_width: bool,
    /// Diameter of the free turning circle.
    pub turning_diameter: Limit,
}

const IBC_UNIFORMITY: Limit = Limit {
    value: UNIFORMITY_M,
    rule: rule_ids::ibc2018::RISER_AND_TREAD_UNIFORMITY,
    source: "IBC 2018 §1011.5.4 (dimensional uniformity, 3/8 in = 9.5 mm); ADA 2010 §504.2 asks for uniform risers and treads",
};

/// The ADA 2010 limits.
pub const ADA2010: Limits = Limits {
    clear_width: Limit {
        value: ada2010::CLEAR_WIDTH_M,
        rule: rule_ids::ada2010::CLEAR_WIDTH,
        source: "2010 ADA Standards §403.5.1 (36 in = 915 mm)",
    },
    short_narrowing_m: ada2010::SHORT_NARROWING_LENGTH_M,
    door_width: Limit {
        value: ada2010::DOOR_CLEAR_WIDTH_M,
        rule: rule_ids::ada2010::DOOR_CLEAR_WIDTH,
        source:
            "2010 ADA Standards §404.2.3 (32 in = 815 mm); §403.5.1 exception for 24 in of length",
    },
    level_change: Limit {
        value: ada2010::LEVEL_CHANGE_VERTICAL_M,
        rule: rule_ids::ada2010::VERTICAL_LEVEL_CHANGE,
        source: "2010 ADA Standards §303.2 (1/4 in = 6.4 mm vertical)",
    },
    level_change_bevelled: Some(Limit {
        value: ada2010::LEVEL_CHANGE_BEVELLED_M,
        rule: rule_ids::ada2010::BEVELLED_LEVEL_CHANGE,
        source:
            "2010 ADA Standards §303.3 (1/2 in = 13 mm, bevel 1:2); §303.4 higher changes ramped",
    }),
    running_slope: Some(Limit {
        value: ada2010::RUNNING_SLOPE,
        rule: rule_ids::ada2010::RUNNING_SLOPE,
        source: "2010 ADA Standards §403.3 (1:20)",
    }),
    cross_slope: Some(Limit {
        value: ada2010::CROSS_SLOPE,
        rule: rule_ids::ada2010::CROSS_SLOPE,
        source: "2010 ADA Standards §403.3, §405.3 (1:48)",
    }),
    ramp_slope: Limit {
        value: ada2010::RAMP_SLOPE,
        rule: rule_ids::ada2010::RAMP_RUNNING_SLOPE,
        source: "2010 ADA Standards §405.2 (1:12)",
    },
    short_ramp: None,
    ramp_rise_per_run: Limit {
        value: ada2010::RAMP_RISE_PER_RUN_M,
        rule: rule_ids::ada2010::RAMP_RISE_PER_RUN,
        source: "2010 ADA Standards §405.6 (30 in = 760 mm)",
    },
    landing_length: Limit {
        value: ada2010::LANDING_LENGTH_M,
        rule: rule_ids::ada2010::LANDING_LENGTH,
        source: "2010 ADA Standards §405.7.3 (60 in = 1525 mm)",
    },
    ramp_width: Limit {
        value: ada2010::RAMP_WIDTH_M,
        rule: rule_ids::ada2010::RAMP_CLEAR_WIDTH,
        source: "2010 ADA Standards §405.5 (36 in = 915 mm)",
    },
    riser_min: Some(Limit {
        value: ada2010::RISER_MIN_M,
        rule: rule_ids::ada2010::RISER_HEIGHT,
        source: "2010 ADA Standards §504.2 (risers 4–7 in = 100–180 mm)",
    }),
    riser_max: Limit {
        value: ada2010::RISER_MAX_M,
        rule: rule_ids::ada2010::RISER_HEIGHT,
        source: "2010 ADA Standards §504.2 (risers 4–7 in = 100–180 mm)",
    },
    tread_min: Limit {
        value: ada2010::TREAD_MIN_M,
        rule: rule_ids::ada2010::TREAD_DEPTH,
        source: "2010 ADA Standards §504.2 (treads 11 in = 280 mm minimum)",
    },
    guidance_riser_max: None,
    guidance_tread_min: None,
    uniformity: IBC_UNIFORMITY,
    stair_width: Limit {
        value: ibc2018::STAIR_WIDTH_SMALL_LOAD_M,
        rule: rule_ids::ibc2018::STAIR_WIDTH,
        source: "IBC 2018 §1011.2 (44 in = 1118 mm; exception 1: 36 in = 914 mm for an occupant load under 50), ADA 2010 §504 has no stair width",
    },
    guidance_stair_width: Some(Limit {
        value: ibc2018::STAIR_WIDTH_M,
        rule: rule_ids::ibc2018::STAIR_WIDTH,
        source: "IBC 2018 §1011.2 (44 in = 1118 mm; 36 in = 914 mm only for an occupant load under 50: a warning, the load is not known from a scan)",
    }),
    flight_rise: Limit {
        value: ibc2018::FLIGHT_RISE_M,
        rule: rule_ids::ibc2018::FLIGHT_RISE,
        source: "IBC 2018 §1011.8 (12 ft = 3658 mm of rise between floors or landings)",
    },
    stair_landing_length: Limit {
        value: ibc2018::LANDING_LENGTH_MAX_M,
        rule: rule_ids::ibc2018::STAIR_LANDING_LENGTH,
        source: "IBC 2018 §1011.6 (landing depth at least the stair width, 48 in = 1219 mm enough for a straight run)",
    },
    stair_landing_follows_width: true,
    turning_diameter: Limit {
        value: ada2010::TURNING_DIAMETER_M,
        rule: rule_ids::ada2010::TURNING_SPACE,
        source: "2010 ADA Standards §304.3.1 (circle of 60 in = 1525 mm)",
    },
};

/// The Japanese barrier-free limits.
pub const JAPAN: Limits = Limits {
    clear_width: Limit {
        value: japan::CORRIDOR_WIDTH_M,
        rule: rule_ids::japan::CORRIDOR_WIDTH,
        source: "バリアフリー法施行令 第18条第2項第三号イ (移動等円滑化経路の廊下等 120 cm 以上)",
    },
    short_narrowing_m: japan::SHORT_NARROWING_LENGTH_M,
    door_width: Limit {
        value: japan::DOORWAY_WIDTH_M,
        rule: rule_ids::japan::DOORWAY_WIDTH,
        source: "バリアフリー法施行令 第18条第2項第二号イ (出入口 80 cm 以上)",
    },
    level_change: Limit {
        value: japan::LEVEL_CHANGE_M,
        rule: rule_ids::japan::LEVEL_CHANGE,
        source: "バリアフリー法施行令 第18条第2項第一号 (経路上に階段又は段を設けない); 5 mm counted as level",
    },
    level_change_bevelled: None,
    running_slope: None,
    cross_slope: None,
    ramp_slope: Limit {
        value: japan::RAMP_SLOPE,
        rule: rule_ids::japan::RAMP_SLOPE,
        source: "バリアフリー法施行令 第18条第2項第四号ロ (勾配 1/12 以下)",
    },
    short_ramp: Some((
        Limit {
            value: japan::SHORT_RAMP_SLOPE,
            rule: rule_ids::japan::RAMP_SLOPE,
            source: "バリアフリー法施行令 第18条第2項第四号ロ ただし書 (高さ 16 cm 以下は 1/8 以下)",
        },
        japan::SHORT_RAMP_RISE_M,
    )),
    ramp_rise_per_run: Limit {
        value: japan::RAMP_RISE_PER_RUN_M,
        rule: rule_ids::japan::RAMP_RISE_PER_RUN,
        source: "バリアフリー法施行令 第18条第2項第四号ハ (高さ 75 cm 以内ごとに踊場)",
    },
    landing_length: Limit {
        value: japan::LANDING_LENGTH_M,
        rule: rule_ids::japan::LANDING_LENGTH,
        source: "バリアフリー法施行令 第18条第2項第四号ハ (踏幅 150 cm 以上の踊場)",
    },
    ramp_width: Limit {
        value: japan::RAMP_WIDTH_M,
        rule: rule_ids::japan::RAMP_WIDTH,
        source: "バリアフリー法施行令 第18条第2項第四号イ (幅 120 cm 以上)",
    },
    riser_min: None,
    riser_max: Limit {
        value: japan::RISER_MAX_M,
        rule: rule_ids::japan::RISER_HEIGHT,
        source: "建築基準法施行令 第23条第1項 表(四) (けあげ 22 cm 以下)",
    },
    tread_min: Limit {
        value: japan::TREAD_MIN_M,
        rule: rule_ids::japan::TREAD_DEPTH,
        source: "建築基準法施行令 第23条第1項 表(四) (踏面 21 cm 以上)",
    },
    guidance_riser_max: Some(Limit {
        value: japan::GUIDANCE_RISER_MAX_M,
        rule: rule_ids::japan::GUIDANCE_RISER_HEIGHT,
        source: "建築物移動等円滑化誘導基準 第4条 (けあげ 16 cm 以下)",
    }),
    guidance_tread_min: Some(Limit {
        value: japan::GUIDANCE_TREAD_MIN_M,
        rule: rule_ids::japan::GUIDANCE_TREAD_DEPTH,
        source: "建築物移動等円滑化誘導基準 第4条 (踏面 30 cm 以上)",
    }),
    uniformity: IBC_UNIFORMITY,
    stair_width: Limit {
        value: japan::STAIR_WIDTH_M,
        rule: rule_ids::japan::STAIR_WIDTH,
        source: "建築基準法施行令 第23条第1項 表(四) (階段の幅 75 cm 以上)",
    },
    guidance_stair_width: Some(Limit {
        value: japan::GUIDANCE_STAIR_WIDTH_M,
        rule: rule_ids::japan::GUIDANCE_STAIR_WIDTH,
        source: "建築物移動等円滑化誘導基準 第4条第一号 (幅 140 cm 以上)",
    }),
    flight_rise: Limit {
        value: japan::FLIGHT_RISE_M,
        rule: rule_ids::japan::FLIGHT_RISE,
        source: "建築基準法施行令 第24条第1項 (高さ 4 m 以内ごとに踊場)",
    },
    stair_landing_length: Limit {
        value: japan::STAIR_LANDING_LENGTH_M,
        rule: rule_ids::japan::STAIR_LANDING_LENGTH,
        source: "建築基準法施行令 第24条第2項 (直階段の踊場の踏幅 1.2 m 以上)",
    },
    stair_landing_follows_width: false,
    turning_diameter: Limit {
        value: japan::TURNING_DIAMETER_M,
        rule: rule_ids::japan::TURNING_SPACE,
        source: "バリアフリー法施行令 第18条第2項第三号ロ; 建築設計標準 (150 cm circle)",
    },
};

/// A selectable rule set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RuleSet {
    /// The 2010 ADA Standards for Accessible Design.
    Ada2010,
    /// The Japanese barrier-free building standard (バリアフリー法 建築物移動等円滑化基準).
    Japan,
}

impl Limits {
    /// The landing length asked of a stair `width_m` wide: IBC §1011.6, the stair's width
    /// but at most 1219 mm; Japan 第24条第2項, 1.2 m whatever the width.
    pub fn landing_of_stair(&self, width_m: f64) -> f64 {
        if self.stair_landing_follows_width && width_m.is_finite() && width_m > 0.0 {
            width_m.min(self.stair_landing_length.value)
        } else {
            self.stair_landing_length.value
        }
    }
}

impl RuleSet {
    /// Both rule sets.
    pub const ALL: [RuleSet; 2] = [RuleSet::Ada2010, RuleSet::Japan];

    /// The name used on the command line and in reports: `ada2010`, `japan`.
    pub fn name(self) -> &'static str {
        match self {
            RuleSet::Ada2010 => "ada2010",
            RuleSet::Japan => "japan",
        }
    }

    /// Parses a name, case-insensitively: `ada2010` (also `ada`), `japan` (also `jp`,
    /// `barrier-free`).
    ///
    /// ```
    /// use accessibility::RuleSet;
    /// assert_eq!(RuleSet::from_name("ADA").unwrap(), RuleSet::Ada2010);
    /// assert!(RuleSet::from_name("din18040").is_err());
    /// ```
    ///
    /// # Errors
    /// [`Error::UnknownRuleSet`].
    pub fn from_name(name: &str) -> Result<RuleSet> {
        match name.trim().to_ascii_lowercase().replace(['-', '_', ' '], "").as_str() {
            "ada2010" | "ada" => Ok(RuleSet::Ada2010),
            "japan" | "jp" | "barrierfree" => Ok(RuleSet::Japan),
            _ => Err(Error::UnknownRuleSet(name.to_string())),
        }
    }

    /// Its limits.
    pub fn limits(self) -> &'static Limits {
        match self {
            RuleSet::Ada2010 => &ADA2010,
            RuleSet::Japan => &JAPAN,
        }
    }
}

//! The parameters of the synthetic office building, with validation.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// Names of the doorways whose clear width [`OfficeSpec::door_widths_m`] may set.
///
/// `entrance` is in the west exterior wall at the corridor; `room_*` doors lead from the
/// corridor into the rooms (`s` south, `n` north, `u` upper storey); `atrium_g` is the
/// wide opening from the ground-floor corridor into the atrium with the stair and ramp.
pub const DOOR_NAMES: [&str; 12] = [
    "entrance", "room_s1", "room_s2", "room_s3", "room_n1", "room_n2", "atrium_g", "room_us1",
    "room_us2", "room_us3", "room_un1", "room_un2",
];

/// Parameters of the two-storey office (see the [module docs](super) for the plan).
///
/// All lengths are metres, slopes are rise over run (m/m, `1.0 / 12.0` for 1:12). The
/// `Default` is the reference office: storey height 2.89 m, a straight stair of 17 risers
/// of 0.17 m and goings of 0.28 m, 1.2 m wide; a 1:12 switchback ramp of four runs with
/// 1.525 m landings; a 1:8 ramp of 0.3 m rise to a platform; doors of 0.75, 0.9 and 1.0 m;
/// a 12 mm threshold at `room_s3`. Missing fields in a serialized spec take their default
/// values; unknown fields are an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OfficeSpec {
    /// Floor-to-floor height of each storey (m), 2.4–4.0.
    pub storey_height_m: f64,
    /// Thickness of the floor slabs and the roof (m), 0.1–0.5.
    pub slab_thickness_m: f64,
    /// Thickness of the exterior walls (m), 0.1–0.6.
    pub exterior_wall_m: f64,
    /// Thickness of the interior walls (m), 0.05–0.3.
    pub interior_wall_m: f64,
    /// Clear height of every doorway (m), 1.8–2.5.
    pub door_height_m: f64,
    /// Clear width per doorway (m), 0.5–2.5 (4.5 for `atrium_g`); keys from
    /// [`DOOR_NAMES`]. Doors not listed keep their default width.
    pub door_widths_m: BTreeMap<String, f64>,
    /// Threshold height per doorway (m), 0–0.1; keys from [`DOOR_NAMES`].
    pub thresholds_m: BTreeMap<String, f64>,
    /// Wanted riser height of the stair (m), 0.05–0.30; the number of risers is
    /// `round(storey_height / stair_riser)` unless [`stair_risers`](Self::stair_risers)
    /// is given, and the actual riser is `storey_height / risers`.
    pub stair_riser_m: f64,
    /// Number of risers of the stair (2–60), overriding the one derived from
    /// [`stair_riser_m`](Self::stair_riser_m).
    pub stair_risers: Option<u32>,
    /// Going (tread depth, nosing to nosing) of the stair (m), 0.15–0.50.
    pub stair_going_m: f64,
    /// Clear width of the stair between its parapets (m), 0.6–2.4.
    pub stair_width_m: f64,
    /// Whether the long switchback ramp to the upper floor exists; `false` makes the stair
    /// the only way up.
    pub long_ramp: bool,
    /// Slope of the long ramp's runs (rise/run), 0.02–0.25.
    pub ramp_slope: f64,
    /// Clear width of each ramp run (m), 0.7–2.0.
    pub ramp_width_m: f64,
    /// Length of each ramp landing in the direction of travel (m), 0.8–3.0.
    pub ramp_landing_m: f64,
    /// Largest rise of one ramp run (m), 0.1–2.0; the number of runs is the smallest even
    /// number of runs that keeps each run's rise at or below it.
    pub ramp_max_rise_per_run_m: f64,
    /// Whether the short steep ramp to the platform in `room_s3` exists (the platform
    /// exists either way).
    pub steep_ramp: bool,
    /// Slope of the steep ramp (rise/run), 0.02–0.5.
    pub steep_ramp_slope: f64,
    /// Rise of the steep ramp, which is the platform's height (m), 0.05–1.0.
    pub steep_ramp_rise_m: f64,
    /// Width of the steep ramp (m), 0.7–2.0.
    pub steep_ramp_width_m: f64,
    /// Whether the rooms are furnished (desks, cabinets, tables).
    pub furniture: bool,
}

impl Default for OfficeSpec {
    fn default() -> Self {
        Self {
            storey_height_m: 2.89,
            slab_thickness_m: 0.25,
            exterior_wall_m: 0.3,
            interior_wall_m: 0.15,
            door_height_m: 2.1,
            door_widths_m: default_door_widths(),
            thresholds_m: BTreeMap::from([("room_s3".to_string(), 0.012)]),
            stair_riser_m: 0.17,
            stair_risers: None,
            stair_going_m: 0.28,
            stair_width_m: 1.2,
            long_ramp: true,
            ramp_slope: 1.0 / 12.0,
            ramp_width_m: 1.2,
            ramp_landing_m: 1.525,
            ramp_max_rise_per_run_m: 0.76,
            steep_ramp: true,
            steep_ramp_slope: 1.0 / 8.0,
            steep_ramp_rise_m: 0.3,
            steep_ramp_width_m: 1.2,
            furniture: true,
        }
    }
}

/// The default clear widths (m) of the doorways.
pub fn default_door_widths() -> BTreeMap<String, f64> {
    let widths = [
        ("entrance", 1.0),
        ("room_s1", 0.9),
        ("room_s2", 0.75),
        ("room_s3", 1.0),
        ("room_n1", 0.9),
        ("room_n2", 1.0),
        ("atrium_g", 4.0),
        ("room_us1", 0.9),
        ("room_us2", 1.0),
        ("room_us3", 0.9),
        ("room_un1", 0.75),
        ("room_un2", 1.0),
    ];
    widths.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

pub(crate) fn invalid(
    field: impl Into<String>,
    value: impl ToString,
    reason: impl Into<String>,
) -> Error {
    Error::InvalidSpec { field: field.into(), value: value.to_string(), reason: reason.into() }
}

pub(crate) fn check_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(invalid(field, v, "must be a finite number"));
    }
    if v < lo || v > hi {
        return Err(invalid(field, v, format!("must be between {lo} and {hi}")));
    }
    Ok(())
}

impl OfficeSpec {
    /// The reference office without the long ramp: the stair is the only way up.
    pub fn stair_only() -> Self {
        Self { long_ramp: false, ..Self::default() }
    }

    /// The reference office with a stair of the given riser and going (m), e.g. risers
    /// 0.10–0.22 m and goings 0.22–0.35 m. The riser count is derived from the storey
    /// height, so the actual riser is within half a riser's share of the one asked for.
    pub fn with_stair(riser_m: f64, going_m: f64) -> Self {
        Self { stair_riser_m: riser_m, stair_going_m: going_m, ..Self::default() }
    }

    /// An office with known faults on top of the default ones (0.75 m doors at `room_s2`
    /// and `room_un1`, a 12 mm threshold at `room_s3`): a storey height of 3.0 m climbed
    /// by 15 risers of exactly 0.20 m, and a 1:8 steep ramp of 0.5 m rise.
    pub fn with_faults() -> Self {
        Self {
            storey_height_m: 3.0,
            stair_riser_m: 0.2,
            stair_risers: Some(15),
            steep_ramp_rise_m: 0.5,
            ..Self::default()
        }
    }

    /// Number of stair risers (derived or given).
    pub fn stair_riser_count(&self) -> u32 {
        match self.stair_risers {
            Some(n) => n,
            None => {
                let n = (self.storey_height_m / self.stair_riser_m).round();
                if n.is_finite() {
                    n.clamp(1.0, 1000.0) as u32
                } else {
                    1
                }
            }
        }
    }

    /// Actual riser height (m): storey height over the riser count.
    pub fn stair_riser_height(&self) -> f64 {
        self.storey_height_m / f64::from(self.stair_riser_count().max(1))
    }

    /// Number of runs of the long ramp: the smallest even count whose rise per run is at
    /// most [`ramp_max_rise_per_run_m`](Self::ramp_max_rise_per_run_m).
    pub fn ramp_run_count(&self) -> u32 {
        let n = (self.storey_height_m / self.ramp_max_rise_per_run_m - 1e-9).ceil();
        let n = if n.is_finite() { n.clamp(1.0, 1000.0) as u32 } else { 2 };
        n + n % 2
    }

    /// Clear width (m) of door `name`: the spec's value or the default.
    pub fn door_width(&self, name: &str) -> Option<f64> {
        self.door_widths_m.get(name).copied().or_else(|| default_door_widths().get(name).copied())
    }

    /// Threshold height (m) at door `name` (0 when none).
    pub fn threshold(&self, name: &str) -> f64 {
        self.thresholds_m.get(name).copied().unwrap_or(0.0)
    }

    /// Checks every field for finiteness and range. Whether the stair, the ramps and the
    /// doors fit the plan is checked when the building is laid out
    /// ([`super::SyntheticBuilding::office`]).
    pub fn validate(&self) -> Result<()> {
        check_range("storey_height_m", self.storey_height_m, 2.4, 4.0)?;
        check_range("slab_thickness_m", self.slab_thickness_m, 0.1, 0.5)?;
        check_range("exterior_wall_m", self.exterior_wall_m, 0.1, 0.6)?;
        check_range("interior_wall_m", self.interior_wall_m, 0.05, 0.3)?;
        check_range("door_height_m", self.door_height_m, 1.8, 2.5)?;
        let clear = self.storey_height_m - self.slab_thickness_m;
        if clear < self.door_height_m + 0.1 {
            return Err(invalid(
                "door_height_m",
                self.door_height_m,
                format!(
                    "the clear storey height is only {clear:.3} m (storey height minus slab); \
                     doors need 0.1 m of lintel"
                ),
            ));
        }
        for (name, &w) in &self.door_widths_m {
            if !DOOR_NAMES.contains(&name.as_str()) {
                return Err(invalid(
                    format!("door_widths_m.{name}"),
                    w,
                    format!("no such door; doors are {}", DOOR_NAMES.join(", ")),
                ));
            }
            let hi = if name == "atrium_g" { 4.5 } else { 2.5 };
            check_range(&format!("door_widths_m.{name}"), w, 0.5, hi)?;
        }
        for (name, &h) in &self.thresholds_m {
            if !DOOR_NAMES.contains(&name.as_str()) {
                return Err(invalid(
                    format!("thresholds_m.{name}"),
                    h,
                    format!("no such door; doors are {}", DOOR_NAMES.join(", ")),
                ));
            }
            check_range(&format!("thresholds_m.{name}"), h, 0.0, 0.1)?;
        }
        check_range("stair_riser_m", self.stair_riser_m, 0.05, 0.30)?;
        if let Some(n) = self.stair_risers {
            if !(2..=60).contains(&n) {
                return Err(invalid("stair_risers", n, "must be between 2 and 60"));
            }
        }
        let riser = self.stair_riser_height();
        if !(0.05..=0.30).contains(&riser) || self.stair_riser_count() < 2 {
            return Err(invalid(
                "stair_risers",
                self.stair_riser_count(),
                format!("gives risers of {riser:.4} m; they must be 0.05–0.30 m"),
            ));
        }
        check_range("stair_going_m", self.stair_going_m, 0.15, 0.50)?;
        check_range("stair_width_m", self.stair_width_m, 0.6, 2.4)?;
        check_range("ramp_slope", self.ramp_slope, 0.02, 0.25)?;
        check_range("ramp_width_m", self.ramp_width_m, 0.7, 2.0)?;
        check_range("ramp_landing_m", self.ramp_landing_m, 0.8, 3.0)?;
        check_range("ramp_max_rise_per_run_m", self.ramp_max_rise_per_run_m, 0.1, 2.0)?;
        check_range("steep_ramp_slope", self.steep_ramp_slope, 0.02, 0.5)?;
        check_range("steep_ramp_rise_m", self.steep_ramp_rise_m, 0.05, 1.0)?;
        check_range("steep_ramp_width_m", self.steep_ramp_width_m, 0.7, 2.0)?;
        Ok(())
    }
}

//! Who walks (or rolls): the evaluation profiles.

use dhm::{AgeGroup, Body, BodyDimensions, Sex, StepCapacity};
pub use gait::StairPattern;
use gait::{Speed, SwingPath, WalkOptions, Walker};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Stature of the adult profile (m): about the mean of US adult men, 175.4 cm in NHANES
/// 2015–2018 (Fryar et al. 2021, National Health Statistics Reports), rounded.
pub const ADULT_STATURE_M: f64 = 1.75;
/// Stature of the elderly profile (m): about the mean of US women aged 60 and over,
/// 158–159 cm in NHANES 2015–2018 (Fryar et al. 2021), rounded.
pub const ELDERLY_STATURE_M: f64 = 1.58;
/// Stature of the child profile (m): the 50th percentile of stature-for-age at 7 years,
/// about 122 cm (CDC 2000 growth charts, boys and girls alike within 1 cm).
pub const CHILD_STATURE_M: f64 = 1.22;
/// θ_turn^max of the adult and child profiles: the paper's runs use 40° a step (SPEC B2).
pub const ADULT_MAX_TURN_DEG: f64 = 40.0;
/// θ_turn^max of the elderly profile: older adults turn in more, smaller steps (Thigpen et
/// al. 2000, "Turning difficulty characteristics of adults aged 65 years or older", Phys.
/// Ther. 80(12): more steps and a slower turn through 180°); 30° a step is this project's
/// reading of that, not a measured value.
pub const ELDERLY_MAX_TURN_DEG: f64 = 30.0;
/// The wheelchair's footprint, width × length (m): the 800 × 1300 mm of the issue, about
/// the ISO 7193 manual wheelchair envelope (max. 700 × 1200 mm) with room for the hands;
/// the route graph's `Profile::wheelchair()` uses the same 0.4 m half-width.
pub const WHEELCHAIR_FOOTPRINT_M: [f64; 2] = [0.8, 1.3];
/// Extra cost per metre of a walking profile's route at zero room beyond its half-width,
/// falling linearly to none at the half-width plus the trajectory's margin. Chosen: an edge
/// at the adult's bare half-width costs about a third more (0.15 / 0.425), enough to leave
/// an inside corner's nodes for ones a margin from the wall, too little to choose another
/// way through the building (the README main job's ways changed by at most 2 %).
pub const WALKER_NARROW_PENALTY: f64 = 1.0;
/// Half-width of the child profile for routing (m): shoulder breadth of a 7-year-old is
/// about 0.27 m (CDC/NHANES anthropometry, rounded), plus arm swing: 0.2 m.
pub const CHILD_HALF_WIDTH_M: f64 = 0.2;

/// The kinds of profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProfileKind {
    /// An adult walker.
    Adult,
    /// An older walker: slower, shorter steps, smaller turns.
    Elderly,
    /// A child of about 7 years.
    Child,
    /// A wheelchair user: no walk, route-level criteria only.
    Wheelchair,
}

/// A profile: the body, its gait and how it may route.
///
/// ```
/// use accessibility::Profile;
/// let p = Profile::from_name("elderly")?;
/// assert!(p.walks && p.max_turn_deg < Profile::adult().max_turn_deg);
/// let chair = Profile::wheelchair();
/// assert!(!chair.walks && chair.route_profile().max_step_m == 0.0);
/// # Ok::<(), accessibility::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// Name for reports.
    pub name: String,
    /// What kind.
    pub kind: ProfileKind,
    /// Stature (m), for the digital human.
    pub stature_m: f64,
    /// Sex, for the body's segment proportions.
    pub sex: Sex,
    /// Age group: with the body, it sets the largest riser walked ([`StepCapacity`]).
    pub age: AgeGroup,
    /// Body mass (kg); `None`: from the body mass index default.
    pub mass_kg: Option<f64>,
    /// Gait speed class of the keyframe database.
    pub speed: Speed,
    /// θ_turn^max, degrees a step.
    pub max_turn_deg: f64,
    /// How it climbs stairs.
    pub stair_pattern: StairPattern,
    /// Whether it walks (a digital human is simulated); `false`: route-level criteria only.
    pub walks: bool,
    /// Footprint width × length (m) for a wheeled profile, used for widths and turning.
    pub footprint_m: Option<[f64; 2]>,
    /// The route graph profile it routes with. For a walking profile its `max_step_m` is
    /// the body's step capacity ([`max_step_m`](Self::max_step_m)), never a rule set's
    /// limit: rules decide findings, not whether a route exists.
    pub route: routegraph::RouteProfile,
}

impl Profile {
    /// An adult: 1.75 m man, free speed, 40° turns.
    pub fn adult() -> Profile {
        Profile {
            name: "adult".into(),
            kind: ProfileKind::Adult,
            stature_m: ADULT_STATURE_M,
            sex: Sex::Male,
            age: AgeGroup::Adult,
            mass_kg: None,
            speed: Speed::Free,
            max_turn_deg: ADULT_MAX_TURN_DEG,
            stair_pattern: StairPattern::StepOver,
            walks: true,
            footprint_m: None,
            route: routegraph::RouteProfile::adult(),
        }
        .with_body_step()
    }

    /// An older person: 1.58 m woman, the database's older-adult subject (its cadence from
    /// the walk ratio of women aged 70–89, Hollman et al. 2011) at its slow speed (Schwartz
    /// et al. 2008's "slow" class: slower and shorter steps, less knee flexion in swing),
    /// 30° turns, risers up to 0.20 m
    /// ([`dhm::capacity`]), step-to on stairs: older people negotiate stairs more slowly
    /// and more cautiously than younger ones (Startzell et al. 2000, "Stair negotiation in
    /// older people: a review", J. Am. Geriatr. Soc. 48(5):567–580); both feet on each
    /// tread is this project's conservative reading of that, not a measured pattern.
    pub fn elderly() -> Profile {
        Profile {
            name: "elderly".into(),
            kind: ProfileKind::Elderly,
            stature_m: ELDERLY_STATURE_M,
            sex: Sex::Female,
            age: AgeGroup::Older,
            speed: Speed::Slow,
            max_turn_deg: ELDERLY_MAX_TURN_DEG,
            stair_pattern: StairPattern::StepTo,
            route: routegraph::RouteProfile {
                name: "elderly".into(),
                ..routegraph::RouteProfile::adult()
            },
            ..Profile::adult()
        }
        .with_body_step()
    }

    /// A child of about 7: 1.22 m, free speed, risers up to 0.30 × leg length (0.192 m,
    /// [`dhm::capacity`]), walked one foot a tread as children do from about four years.
    pub fn child() -> Profile {
        Profile {
            name: "child".into(),
            kind: ProfileKind::Child,
            stature_m: CHILD_STATURE_M,
            age: AgeGroup::Child,
            route: routegraph::RouteProfile {
                name: "child".into(),
                half_width_m: CHILD_HALF_WIDTH_M,
                ..routegraph::RouteProfile::adult()
            },
            ..Profile::adult()
        }
        .with_body_step()
    }

    /// A wheelchair user: 800 × 1300 mm, no steps, slopes up to 1:10 (the route graph's
    /// wheelchair profile); no walk is simulated.
    pub fn wheelchair() -> Profile {
        Profile {
            name: "wheelchair".into(),
            kind: ProfileKind::Wheelchair,
            walks: false,
            footprint_m: Some(WHEELCHAIR_FOOTPRINT_M),
            route: routegraph::RouteProfile::wheelchair(),
            ..Profile::adult()
        }
    }

    /// Names of the presets.
    pub const PRESETS: [&'static str; 4] = ["adult", "elderly", "child", "wheelchair"];

    /// The preset named `name`, case-insensitively.
    ///
    /// # Errors
    /// [`Error::UnknownProfile`].
    pub fn from_name(name: &str) -> Result<Profile> {
        match name.trim().to_ascii_lowercase().as_str() {
            "adult" | "walker" => Ok(Profile::adult()),
            "elderly" | "older" | "senior" => Ok(Profile::elderly()),
            "child" => Ok(Profile::child()),
            "wheelchair" | "wheelchair-user" => Ok(Profile::wheelchair()),
            _ => Err(Error::UnknownProfile(name.to_string())),
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`Error::InvalidProfile`] naming the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &'static str, value: f64, reason: &'static str| {
            Err(Error::InvalidProfile { profile: self.name.clone(), field, value, reason })
        };
        let (lo, hi) = dhm::body::STATURE_RANGE;
        if !(self.stature_m >= lo && self.stature_m <= hi) {
            return bad("stature_m", self.stature_m, "must be a finite stature of 0.5–2.8 m");
        }
        if let Some(m) = self.mass_kg {
            let (lo, hi) = dhm::body::MASS_RANGE;
            if !(m >= lo && m <= hi) {
                return bad("mass_kg", m, "must be a finite mass of 5–400 kg");
            }
        }
        if !(self.max_turn_deg > 0.0 && self.max_turn_deg <= 180.0) {
            return bad("max_turn_deg", self.max_turn_deg, "must be in (0, 180] degrees");
        }
        if let Some([w, l]) = self.footprint_m {
            if !(w > 0.0 && w < 5.0) {
                return bad("footprint_m[0]", w, "must be a positive width below 5 m");
            }
            if !(l > 0.0 && l < 10.0) {
                return bad("footprint_m[1]", l, "must be a positive length below 10 m");
            }
        }
        let r = &self.route;
        if !(r.half_width_m >= 0.0 && r.half_width_m < 5.0) {
            return bad("route.half_width_m", r.half_width_m, "must be in [0, 5) m");
        }
        if !(r.max_step_m >= 0.0 && r.max_step_m.is_finite()) {
            return bad("route.max_step_m", r.max_step_m, "must be finite and not negative");
        }
        if !(r.max_grade >= 0.0 && r.max_grade.is_finite()) {
            return bad("route.max_grade", r.max_grade, "must be finite and not negative");
        }
        Ok(())
    }

    /// The largest riser this profile walks (m), up and down: from its body and age group
    /// ([`dhm::capacity`]) for a walking profile; the route profile's `max_step_m` for one
    /// that does not walk (0 for a wheelchair).
    pub fn max_step_m(&self) -> f64 {
        if !self.walks {
            return self.route.max_step_m;
        }
        // `validate` rejects the statures the body cannot be built from.
        BodyDimensions::from_stature(self.stature_m, self.sex)
            .map_or(self.route.max_step_m, |d| StepCapacity::of(&d, self.age).max_riser_m)
    }

    /// This profile with its route profile's `max_step_m` set from the body, so that the
    /// field shows the figure the route uses.
    fn with_body_step(mut self) -> Profile {
        self.route.max_step_m = self.max_step_m();
        if self.walks {
            // People keep off walls where they can (the margin S^0 keeps, see
            // routegraph::DEFAULT_MARGIN_M): the route prefers nodes with that room, so
            // that it does not hug an inside corner S^0 then cannot leave.
            let comfort = self.route.half_width_m + routegraph::DEFAULT_MARGIN_M;
            self.route = self.route.with_narrow_penalty(comfort, WALKER_NARROW_PENALTY);
        }
        self
    }

    /// The route graph profile to route with: [`route`](Self::route) with the body's
    /// largest step ([`max_step_m`](Self::max_step_m)).
    pub fn route_profile(&self) -> routegraph::RouteProfile {
        routegraph::RouteProfile { max_step_m: self.max_step_m(), ..self.route.clone() }
    }

    /// The width the profile needs (m): the footprint's width, or twice the route
    /// half-width.
    pub fn width_m(&self) -> f64 {
        self.footprint_m.map_or(2.0 * self.route.half_width_m, |f| f[0])
    }

    /// The digital human's body.
    ///
    /// # Errors
    /// [`Error::InvalidProfile`]; [`Error::Body`].
    pub fn body(&self) -> Result<Body> {
        self.validate()?;
        Ok(Body::new(self.stature_m, self.sex, self.mass_kg)?)
    }

    /// The walk options: θ_turn^max from the profile; the largest step the route graph's
    /// own test allows (the body's [`max_step_m`](Self::max_step_m) plus the route
    /// profile's height tolerance for scan noise), so that the walker stops exactly where
    /// the route would have refused; every riser it can walk walked in the profile's stair
    /// pattern; the swing ankle advancing as in the keyframes ([`SwingPath::Keyframes`]:
    /// slow in pre-swing and late swing, as people's does: with the method's linear path
    /// the swing hip flexes from toe-off on and the knee is still bent at heel strike, the
    /// adult's hip correlating 0.84 with its normative curve instead of 0.99, see
    /// `gait/tests/gait_fidelity.rs`); the rest gait's defaults.
    pub fn walk_options(&self) -> WalkOptions {
        let max_step = self.max_step_m() + self.route.height_tolerance_m;
        WalkOptions {
            max_turn_rad: self.max_turn_deg.to_radians(),
            stair_pattern: self.stair_pattern,
            max_step_height_m: max_step,
            comfortable_riser_m: max_step,
            swing_path: SwingPath::Keyframes,
            ..WalkOptions::default()
        }
    }

    /// The walker: the bundled keyframe database's subject for the profile's age group
    /// ([`gait::KeyframeDatabase::bundled_for`]) at the profile's speed.
    ///
    /// # Errors
    /// As [`body`](Self::body); [`Error::Gait`].
    pub fn walker(&self) -> Result<Walker> {
        let source = gait::KeyframeDatabase::bundled_for(self.age)?;
        Ok(Walker::new(self.body()?, source, self.speed)?)
    }
}

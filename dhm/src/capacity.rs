//! What a body can climb: the largest riser it walks up and down, from its leg length and
//! age group, with the sources of the rule.
//!
//! The rule, one line: **a riser up to 0.30 × leg length is walked, up and down, without
//! hands; an older person's riser is also capped at 0.20 m**.
//!
//! - Warren, "Perceiving affordances: visual guidance of stair climbing", J. Exp. Psychol.
//!   Hum. Percept. Perform. 10(5):683–703, 1984, showed that people of every stature perceive and climb stairs as a ratio
//!   of riser to leg length: the energetically optimal riser is 0.26 L and the largest riser
//!   climbed bipedally, without hands, 0.88 L (the "critical" ratio, the same for short and
//!   tall climbers). A flight walked step after step sits between the two, near the
//!   optimum; this crate takes 0.30 L, so that the adult of 1.75 m (L ≈ 0.89 m: 0.27 m)
//!   walks every riser that codes permit in houses, which healthy adults climb every day:
//!   up to 0.23 m (Japan, Building Standard Law Enforcement Order Art. 23, dwellings) and
//!   0.22 m (England, Approved Document K, private stairs). The factor is this project's
//!   reading of those sources, not a measured threshold.
//! - Older adults: of 307 community-living women aged 75–93, 80 % climbed unsupported a step
//!   higher than 20 cm ("Health, balance, and walking as correlates of climbing steps",
//!   J. Aging Phys. Act. 16(1):42–52, 2008). The older body's limit is the smaller of
//!   0.30 L and 0.20 m: the riser four in five such women manage.
//! - Children: the leg ratio holds (a 7-year-old of 1.22 m: ≈ 0.19 m); children alternate
//!   their feet on risers of 17.8 cm by about four years of age ("Stair climbing in young
//!   boys: a longitudinal study", Pediatr. Exerc. Sci. 6:246–256, 1994: twins of 37–46
//!   months alternated on the highest of risers 3.8–17.8 cm from 41 and 46 months),
//!   so the office stairs' 0.17–0.18 m risers are within a 7-year-old's reach, as the rule
//!   gives.
//! - Down equals up: none of these sources gives a different limit for descent.
//!
//! ```
//! use dhm::{AgeGroup, BodyDimensions, Sex, StepCapacity};
//! let adult = BodyDimensions::from_stature(1.75, Sex::Male)?;
//! let cap = StepCapacity::of(&adult, AgeGroup::Adult);
//! assert!(cap.max_riser_m >= 0.25 && cap.max_riser_m < 0.3);
//! let older = BodyDimensions::from_stature(1.58, Sex::Female)?;
//! assert_eq!(StepCapacity::of(&older, AgeGroup::Older).max_riser_m, 0.20);
//! # Ok::<(), dhm::Error>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::body::BodyDimensions;

/// Largest riser walked, as a fraction of leg length (hip joint centre to sole): this
/// project's reading of Warren (1984), between the optimal 0.26 L and the critical 0.88 L
/// (see the [module docs](self)).
pub const WALKED_RISER_PER_LEG: f64 = 0.30;
/// Warren (1984): the energetically optimal riser, 0.26 × leg length.
pub const OPTIMAL_RISER_PER_LEG: f64 = 0.26;
/// Warren (1984): the largest riser climbed bipedally, without hands, 0.88 × leg length.
pub const CRITICAL_RISER_PER_LEG: f64 = 0.88;
/// An older person's largest riser (m): 80 % of women aged 75–93 climbed a step higher than
/// 20 cm without support (J. Aging Phys. Act. 16(1):42–52, 2008).
pub const OLDER_MAX_RISER_M: f64 = 0.20;

/// Age group of a body, for the limits that age sets beyond the body's size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AgeGroup {
    /// A child (the leg ratio holds; no further cap).
    Child,
    /// An adult.
    Adult,
    /// An older adult (about 65 and over).
    Older,
}

/// The largest riser a body walks (m), up and down alike (none of the sources gives
/// descent a limit of its own).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepCapacity {
    /// Largest riser walked up or down (m).
    pub max_riser_m: f64,
}

impl StepCapacity {
    /// The capacity of a body of `dimensions` in `age` group (the rule of the
    /// [module docs](self)).
    pub fn of(dimensions: &BodyDimensions, age: AgeGroup) -> StepCapacity {
        let by_leg = WALKED_RISER_PER_LEG * dimensions.leg_length();
        let riser = match age {
            AgeGroup::Older => by_leg.min(OLDER_MAX_RISER_M),
            AgeGroup::Child | AgeGroup::Adult => by_leg,
        };
        // Rounded to the millimetre: reports print it, and routes and walks compare with it.
        StepCapacity { max_riser_m: (riser * 1000.0).round() / 1000.0 }
    }

    /// Whether a riser of `rise_m` (up or down) is within this capacity.
    pub fn allows(&self, rise_m: f64) -> bool {
        rise_m.abs() <= self.max_riser_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Sex;

    fn cap(stature: f64, sex: Sex, age: AgeGroup) -> StepCapacity {
        StepCapacity::of(&BodyDimensions::from_stature(stature, sex).unwrap(), age)
    }

    #[test]
    fn adults_walk_house_stairs_and_older_people_twenty_centimetres() {
        // The issue's floor: an adult walks 0.25 m risers up and down.
        for sex in [Sex::Male, Sex::Female] {
            for stature in [1.65, 1.75, 1.85] {
                let c = cap(stature, sex, AgeGroup::Adult);
                assert!(c.max_riser_m >= 0.23, "{stature} {sex:?}: {c:?}");
            }
        }
        assert!(cap(1.75, Sex::Male, AgeGroup::Adult).max_riser_m >= 0.25);
        assert_eq!(cap(1.58, Sex::Female, AgeGroup::Older).max_riser_m, OLDER_MAX_RISER_M);
        let child = cap(1.22, Sex::Male, AgeGroup::Child);
        assert!((0.178..0.21).contains(&child.max_riser_m), "{child:?}");
    }

    #[test]
    fn taller_climbs_higher_up_and_down() {
        let mut last = 0.0;
        for k in 0..20 {
            let s = 1.0 + 0.05 * k as f64;
            let c = cap(s, Sex::Female, AgeGroup::Adult);
            assert!(c.max_riser_m >= last);
            assert!(c.allows(c.max_riser_m) && c.allows(-c.max_riser_m));
            assert!(!c.allows(c.max_riser_m + 0.001));
            last = c.max_riser_m;
        }
    }
}

//! The rule ids that findings carry ([`crate::Finding::rule`]), each defined once, grouped
//! by rule set or family: code that looks for a finding compares its rule with these.
//! A tool's own criteria may name their rules freely (`"tool/step count"`).

// A constant's value is its documentation.
#![allow(missing_docs)]

/// The 2010 ADA Standards ([`crate::RuleSet::Ada2010`]).
pub mod ada2010 {
    pub const VERTICAL_LEVEL_CHANGE: &str = "ada2010/303.2 vertical level change";
    pub const BEVELLED_LEVEL_CHANGE: &str = "ada2010/303.3 bevelled level change";
    pub const TURNING_SPACE: &str = "ada2010/304.3.1 turning space";
    pub const RUNNING_SLOPE: &str = "ada2010/403.3 running slope";
    pub const CROSS_SLOPE: &str = "ada2010/403.3 cross slope";
    pub const CLEAR_WIDTH: &str = "ada2010/403.5.1 clear width";
    pub const DOOR_CLEAR_WIDTH: &str = "ada2010/404.2.3 door clear width";
    pub const RAMP_RUNNING_SLOPE: &str = "ada2010/405.2 ramp running slope";
    pub const RAMP_CLEAR_WIDTH: &str = "ada2010/405.5 ramp clear width";
    pub const RAMP_RISE_PER_RUN: &str = "ada2010/405.6 ramp rise per run";
    pub const LANDING_LENGTH: &str = "ada2010/405.7.3 landing length";
    pub const RISER_HEIGHT: &str = "ada2010/504.2 riser height";
    pub const TREAD_DEPTH: &str = "ada2010/504.2 tread depth";
}

/// The International Building Code 2018, for the stair figures the ADA leaves to it.
pub mod ibc2018 {
    pub const STAIR_WIDTH: &str = "ibc2018/1011.2 stair width";
    pub const RISER_AND_TREAD_UNIFORMITY: &str = "ibc2018/1011.5.4 riser and tread uniformity";
    pub const STAIR_LANDING_LENGTH: &str = "ibc2018/1011.6 stair landing length";
    pub const FLIGHT_RISE: &str = "ibc2018/1011.8 flight rise";
}

/// Japan's Barrier-Free Act, Building Standard Law and guidance ([`crate::RuleSet::Japan`]).
pub mod japan {
    pub const LEVEL_CHANGE: &str = "japan/18-2-1 level change";
    pub const DOORWAY_WIDTH: &str = "japan/18-2-2 doorway width";
    pub const CORRIDOR_WIDTH: &str = "japan/18-2-3 corridor width";
    pub const TURNING_SPACE: &str = "japan/18-2-3 turning space";
    pub const RAMP_SLOPE: &str = "japan/18-2-4 ramp slope";
    pub const RAMP_RISE_PER_RUN: &str = "japan/18-2-4 ramp rise per run";
    pub const LANDING_LENGTH: &str = "japan/18-2-4 landing length";
    pub const RAMP_WIDTH: &str = "japan/18-2-4 ramp width";
    pub const RISER_HEIGHT: &str = "japan/bsl23 riser height";
    pub const TREAD_DEPTH: &str = "japan/bsl23 tread depth";
    pub const STAIR_WIDTH: &str = "japan/bsl23 stair width";
    pub const FLIGHT_RISE: &str = "japan/bsl24 flight rise";
    pub const STAIR_LANDING_LENGTH: &str = "japan/bsl24 stair landing length";
    pub const GUIDANCE_RISER_HEIGHT: &str = "japan/guidance-4 riser height";
    pub const GUIDANCE_TREAD_DEPTH: &str = "japan/guidance-4 tread depth";
    pub const GUIDANCE_STAIR_WIDTH: &str = "japan/guidance-4 stair width";
}

/// The route's figures and findings (the route graph's path).
pub mod route {
    pub const REACHABLE: &str = "route/reachable";
    pub const MIN_CLEAR_WIDTH: &str = "route/min clear width";
    pub const RUNNING_SLOPE: &str = "route/running slope";
    pub const RELIEF: &str = "route/relief";
    pub const LEVEL_CHANGE: &str = "route/level change";
    pub const LEVEL_CHANGE_RESOLUTION: &str = "route/level change resolution";
}

/// The walk's figures and findings (the digital human).
pub mod walk {
    pub const REACHED: &str = "walk/reached";
    pub const STEPS: &str = "walk/steps";
    pub const PATH_LENGTH: &str = "walk/path length";
    pub const WALKING_TIME: &str = "walk/walking time";
    pub const LARGEST_TURN: &str = "walk/largest turn";
    pub const TURNS_OVER_30_DEG: &str = "walk/turns over 30 deg";
    pub const TOE_CLEARANCE: &str = "walk/toe clearance";
    pub const TOE_CLEARANCE_OVER_NOSINGS: &str = "walk/toe clearance over nosings";
}

/// The body's clearance from walls and obstacles along the walk.
pub mod body {
    pub const CLEARANCE: &str = "body/clearance";
}

/// The profile's own needs (its width against the route's narrowest place).
pub mod profile {
    pub const WIDTH: &str = "profile/width";
}

/// The audit's figures of each stair.
pub mod stair {
    pub const RISERS: &str = "stair/risers";
}

/// The audit's figures of each ramp.
pub mod ramp {
    pub const FIGURES: &str = "ramp/figures";
}

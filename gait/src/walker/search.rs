//! B2, the foothold search: the turn, the probe, and the foothold under it (a stride, a
//! tread of a stair, beside the stance heel).

use glam::{DVec2, DVec3};
use pointenv::WalkSurface;
use serde::{Deserialize, Serialize};

use super::{ProbeRule, StairPattern, SteerFrom, WalkOptions, WalkState, Walker};
use crate::curves::wrap;
use crate::error::{Error, Result};
use crate::foothold::{Foothold, FootholdHit, FootholdProbe};
use crate::kinematics::{flat_foot_length, leg_points_of};
use crate::stairs::{
    heel_on_tread, riser_in_reach, slope_step_scale, toe_clear_of, Ahead, HEEL_MARGIN, LEVEL_GRADE,
    MIN_APPROACH_STEP, MIN_TREAD, REACH_SLACK, STAIR_RISE,
};
use crate::terrain::{self, RISER_MIN};

/// B2's result for one step length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootholdSearch {
    /// θ_turn, radians, left positive, within ±θ_turn^max.
    pub turn_rad: f64,
    /// The new walking direction, radians.
    pub heading_rad: f64,
    /// The step length w used (the swing heel's travel), m.
    pub stride_m: f64,
    /// The probe: p_f = w·v + x_hs, at the stance surface's height.
    pub probe: FootholdProbe,
    /// The foothold, if any.
    pub hit: Option<FootholdHit>,
    /// The step goes up or down a riser: how.
    pub stair: Option<StairStep>,
    /// A riser ahead the walker may not take (higher than the profile's step height).
    pub blocked: Option<BlockedRiser>,
    /// Grade (rise over run) of the ground at the landing along the heading; 0 on the level.
    pub landing_grade: f64,
}

/// A step up or down a riser, as B2 planned it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StairStep {
    /// Height of the landing tread above the tread the swing foot leaves (the riser the
    /// step crosses), m (negative down).
    pub rise_m: f64,
    /// Depth of the landing tread along the heading, m (`None`: a landing or floor deeper
    /// than the scan).
    pub tread_depth_m: Option<f64>,
    /// A step-to step: the swing foot joins the stance foot on its tread.
    pub join: bool,
}

/// A riser too high for the profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BlockedRiser {
    /// Its height, m (positive: up).
    pub riser_m: f64,
    /// The middle of its edge under the swing foot's line, m.
    pub at: DVec3,
}

impl Walker {
    /// B2 for one step length: the turn toward `reach_target` (clamped to θ_turn^max), the
    /// probe p_f = w·v + x_hs with w = `scale` × the stride, and the foothold there.
    ///
    /// # Errors
    /// [`Error::NonFiniteTrajectory`] for a non-finite reach target.
    pub fn foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        reach_target: DVec3,
        scale: f64,
        options: &WalkOptions,
    ) -> Result<FootholdSearch> {
        if !reach_target.is_finite() {
            return Err(Error::NonFiniteTrajectory { index: 0, point: reach_target });
        }
        let turn = self
            .wanted_turn(state, reach_target, options)
            .clamp(-options.max_turn_rad, options.max_turn_rad);
        self.foothold_turning(surface, foothold, state, turn, scale, options)
    }

    /// B2 for one step length and a given turn θ_turn (radians, left positive, within
    /// θ_turn^max): the probe p_f = w·v + x_hs and the foothold there.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for a turn beyond θ_turn^max or not finite.
    pub fn foothold_turning(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        turn: f64,
        scale: f64,
        options: &WalkOptions,
    ) -> Result<FootholdSearch> {
        self.stride_foothold(surface, foothold, state, turn, scale, options, false)
    }

    /// [`foothold_turning`](Self::foothold_turning), with `join`: a swing foot on another
    /// tread than the stance foot joins it beside the stance heel (step-to) whatever the
    /// stair pattern.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn stride_foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        turn: f64,
        scale: f64,
        options: &WalkOptions,
        join: bool,
    ) -> Result<FootholdSearch> {
        if !(turn.abs() <= options.max_turn_rad + 1e-12) {
            return Err(Error::InvalidOption { field: "turn", value: turn });
        }
        let sk = self.body.skeleton();
        let x_hs = leg_points_of(sk, &state.pose, state.swing).heel;
        let heading = state.heading_rad + turn;
        let v = DVec2::new(heading.cos(), heading.sin());
        let stance_z = state.stance_heel.z;
        let d = self.gait.landing(state.swing);
        let (fwd, left) = match options.probe {
            ProbeRule::SwingHeel => {
                let rel =
                    x_hs.truncate() + self.gait.stride() * scale * v - state.stance_heel.truncate();
                (rel.dot(v), rel.dot(v.perp()))
            }
            ProbeRule::StanceRelative => (d.x * scale, d.y),
        };
        let line = state.stance_heel.truncate() + left * v.perp();
        let at = |f: f64| line + f * v;
        let foot = flat_foot_length(sk, state.swing);
        let mut search = FootholdSearch {
            turn_rad: turn,
            heading_rad: heading,
            stride_m: self.gait.stride() * scale,
            probe: FootholdProbe {
                point: at(fwd).extend(stance_z),
                radius_m: options.foothold_radius_m,
                half_height_m: options.max_step_height_m,
            },
            hit: None,
            stair: None,
            blocked: None,
            landing_grade: 0.0,
        };
        // Step-to: a swing foot still on the tread below (or above) joins the stance foot.
        let swing_toe = leg_points_of(sk, &state.pose, state.swing).toe_tip;
        let dz = stance_z - swing_toe.z;
        let riser = riser_between_feet(state, swing_toe);
        let step_to = join
            || options.stair_pattern == StairPattern::StepTo
            || riser > options.comfortable_riser_m;
        if riser > STAIR_RISE && step_to {
            // Beside the stance heel, moved back if the next riser up is nearer on this
            // foot's line (a scanned tread's edge is ragged across the stair). Only the
            // forefoot's half is searched: behind it, going down, lies the nosing above.
            let reach_up = options.max_step_height_m + RISER_MIN;
            let from = at(0.0).extend(stance_z);
            let edge = terrain::first_higher(surface, from, v, 0.5 * foot, foot, reach_up);
            let heel = toe_clear_of(0.0, (edge < foot).then_some(edge), foot);
            search.stride_m = (at(heel) - x_hs.truncate()).length();
            let j = self.tread_foothold(
                surface,
                foothold,
                search,
                at(heel),
                stance_z,
                dz,
                None,
                true,
                foot,
            );
            return Ok(j);
        }
        let reach = d.x.max(fwd) * REACH_SLACK + foot + HEEL_MARGIN;
        // A stance heel overhanging the nosing behind (see `stairs::toe_clear_of`) stands over
        // the tread below: the scan starts where the stance foot is supported.
        let start = terrain::supported_from(surface, line.extend(stance_z), v, 0.5 * foot);
        let mut profile = terrain::scan(
            surface,
            (line + start * v).extend(stance_z),
            v,
            reach - start,
            options.max_step_height_m,
        );
        profile.shift(start);
        profile.drop_notches(MIN_TREAD);
        if riser_in_reach(&profile, fwd, foot).is_some() {
            let r = profile.risers[0];
            if r.rise().abs() > options.max_step_height_m {
                search.blocked = Some(BlockedRiser {
                    riser_m: r.rise(),
                    at: at(r.distance_m).extend(r.from_z_m.max(r.to_z_m)),
                });
                return Ok(search);
            }
            // The next riser: edges closer than a tread can be are a ragged scanned nosing.
            let next =
                profile.risers.iter().skip(1).find(|n| n.distance_m - r.distance_m >= MIN_TREAD);
            let depth = next.map(|n| n.distance_m - r.distance_m);
            let next_up = next.filter(|n| n.rise() > 0.0).map(|n| {
                let from = (line + r.distance_m * v).extend(n.from_z_m);
                // the highest surface within the riser plus the step threshold above the tread
                let (reach, depth) = (n.rise() + RISER_MIN, n.distance_m - r.distance_m);
                r.distance_m + terrain::first_higher(surface, from, v, 0.0, depth, reach)
            });
            let onto = toe_clear_of(heel_on_tread(r.distance_m, depth, foot, fwd), next_up, foot);
            let before = r.distance_m - foot - HEEL_MARGIN;
            let onto_ok = onto <= d.x * REACH_SLACK;
            let approach = before >= MIN_APPROACH_STEP
                && (!onto_ok || (before - fwd).abs() < (onto - fwd).abs());
            if !approach {
                search.stride_m = (at(onto) - x_hs.truncate()).length();
                let (z, rise) = (r.to_z_m, r.rise());
                let t = self.tread_foothold(
                    surface,
                    foothold,
                    search,
                    at(onto),
                    z,
                    rise,
                    depth,
                    false,
                    foot,
                );
                return Ok(t);
            }
            search.probe.point = at(before).extend(stance_z);
            search.stride_m = self.gait.stride() * before / d.x.max(1e-9);
        } else {
            // slopes: shorter steps on steep grades (see `slope_step_scale`)
            let g = level_or(terrain::grade(surface, at(fwd).extend(stance_z), v))
                .abs()
                .max(state.stance_slope_rad.tan().abs());
            let k = slope_step_scale(g);
            if k < 1.0 {
                search.probe.point = at(fwd * k).extend(stance_z);
                search.stride_m *= k;
            }
        }
        search.hit = foothold.find(surface, &search.probe);
        if let Some(h) = search.hit {
            search.landing_grade = level_or(terrain::grade(surface, h.target, v));
            // No riser ahead of the stance foot, but the swing foot comes from the tread below
            // (or above) it: onto a landing the stance foot reached first, it still crosses
            // that riser, and its swing must clear the nosing. (On a ramp the slope explains
            // the height between the feet.)
            let rise = h.target.z - swing_toe.z;
            let level = search.landing_grade.abs() <= LEVEL_GRADE
                && state.stance_slope_rad.tan().abs() <= LEVEL_GRADE
                && state.swing_slope_rad.tan().abs() <= LEVEL_GRADE;
            if level && rise.abs() > STAIR_RISE && (h.target.z - stance_z).abs() < STAIR_RISE {
                search.stair = Some(StairStep { rise_m: rise, tread_depth_m: None, join: false });
            }
        }
        Ok(search)
    }

    /// B2 for a pivot: the swing heel put down beside the stance heel (a step width to the
    /// side, no step forward), turned by `turn`, on the stance surface: how people turn on
    /// a landing too small for a turning step.
    pub(super) fn pivot_foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        turn: f64,
    ) -> FootholdSearch {
        let sk = self.body.skeleton();
        let x_hs = leg_points_of(sk, &state.pose, state.swing).heel;
        let heading = state.heading_rad + turn;
        let v = DVec2::from_angle(heading);
        let beside = state.stance_heel.truncate() + self.gait.landing(state.swing).y * v.perp();
        let probe = FootholdProbe {
            point: beside.extend(state.stance_heel.z),
            radius_m: self.gait.stride().min(0.1),
            half_height_m: RISER_MIN,
        };
        FootholdSearch {
            turn_rad: turn,
            heading_rad: heading,
            stride_m: (beside - x_hs.truncate()).length(),
            probe,
            hit: foothold.find(surface, &probe),
            stair: None,
            blocked: None,
            landing_grade: 0.0,
        }
    }

    /// B2 on a stair: the tread whose points fill C_F best at the tread's height (C_F put at
    /// the tread's middle, no taller than half the risers either side, so a neighbouring
    /// tread cannot win), the heel target at `heel` on it.
    #[allow(clippy::too_many_arguments)]
    fn tread_foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        mut search: FootholdSearch,
        heel: DVec2,
        tread_z: f64,
        rise: f64,
        depth: Option<f64>,
        join: bool,
        foot: f64,
    ) -> FootholdSearch {
        let half_depth = depth.map_or(0.15, |d| 0.5 * d);
        // C_F is centred under the foot's middle, not its heel: the heel lands near a tread's
        // edge (or overhangs it going up a short going), where a cylinder at the heel would
        // hold half as many of the tread's points, and a scanned tread has few to spare.
        let v = DVec2::new(search.heading_rad.cos(), search.heading_rad.sin());
        let mid = heel + 0.5 * foot * v;
        search.probe = FootholdProbe {
            point: mid.extend(tread_z),
            radius_m: search.probe.radius_m.min(0.45 * 2.0 * half_depth),
            half_height_m: (0.45 * rise.abs()).clamp(0.015, search.probe.half_height_m),
        };
        search.stair = Some(StairStep { rise_m: rise, tread_depth_m: depth, join });
        // A heel overhanging the nosing behind (a going shorter than the foot, going up:
        // see `stairs::toe_clear_of`) stands at the height of the tread under the midfoot.
        search.hit = foothold.find(surface, &search.probe).map(|mut h| {
            let on_tread = surface.support(heel, tread_z, RISER_MIN);
            let under_foot = on_tread.or_else(|| {
                surface
                    .support(mid, tread_z, RISER_MIN)
                    .map(|s| pointenv::Support { region: s.region, ..s })
            });
            if let Some(s) = under_foot {
                h.target = heel.extend(s.z);
                h.region = s.region;
            }
            h
        });
        search
    }

    /// [`stairs::flight_ahead`] from the stance foot's middle along the heading.
    pub(super) fn flight_ahead(
        &self,
        surface: &dyn WalkSurface,
        state: &WalkState,
        options: &WalkOptions,
    ) -> Ahead {
        let dir = DVec2::from_angle(state.heading_rad);
        let foot = flat_foot_length(self.body.skeleton(), state.swing);
        let origin = state.stance_heel + (0.5 * foot * dir).extend(0.0);
        let reach = self.gait.landing(state.swing).x * REACH_SLACK;
        crate::stairs::flight_ahead(surface, origin, dir, reach, options.max_step_height_m)
    }

    /// The turn toward `reach_target` before clamping to θ_turn^max (radians, + left),
    /// measured from where [`WalkOptions::steer_from`] says.
    pub(super) fn wanted_turn(
        &self,
        state: &WalkState,
        reach_target: DVec3,
        options: &WalkOptions,
    ) -> f64 {
        let x_hs = leg_points_of(self.body.skeleton(), &state.pose, state.swing).heel;
        let origin = match options.steer_from {
            SteerFrom::FeetMidpoint => 0.5 * (x_hs + state.stance_heel),
            SteerFrom::Pelvis => state.pose.root_position,
        };
        let to_target = (reach_target - origin).truncate();
        let desired = if to_target.length() > 1e-9 {
            to_target.y.atan2(to_target.x)
        } else {
            state.heading_rad
        };
        wrap(desired - state.heading_rad)
    }
}

/// How far the stance heel stands above or below the swing foot's toe tip (m, unsigned)
/// more than the slope under either foot explains: a riser between the feet (one foot a
/// tread below the other), not a ramp's rise over a stride.
pub(super) fn riser_between_feet(state: &WalkState, swing_toe: DVec3) -> f64 {
    let run = (state.stance_heel - swing_toe).truncate().length();
    let dz = (state.stance_heel.z - swing_toe.z).abs();
    let grade = state.stance_slope_rad.tan().abs().max(state.swing_slope_rad.tan().abs());
    (dz - grade * run).max(0.0)
}

/// `grade`, or 0 if it is below [`LEVEL_GRADE`] (scan noise on a level floor).
pub(super) fn level_or(grade: f64) -> f64 {
    if grade.abs() < LEVEL_GRADE {
        0.0
    } else {
        grade
    }
}

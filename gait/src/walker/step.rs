//! One step, B2–B5: the tries (turns, step lengths, joins, pivots) in order, the sole's fit,
//! B3's target posture, B4 and B5, and the state after the step.

use std::time::Instant;

use dhm::{Pose, Side};
use glam::{DVec2, DVec3};
use pointenv::WalkSurface;

use super::search::riser_between_feet;
use super::{
    BlockedRiser, FootholdSearch, StageTimings, Step, StepOutcome, StopReason, WalkOptions,
    WalkState, Walker,
};
use crate::body_gait::FRAMES_PER_STEP;
use crate::curves::{step_curves, StepInput};
use crate::error::{Error, Result};
use crate::foothold::Foothold;
use crate::footing::{fitting_heel, sole_count, Footing, Sole, FOOT_BREADTH_PER_STATURE};
use crate::kinematics::{flat_foot_length, leg_points_of, toe_contact_on_slope, StanceContact};
use crate::motion::step_frames;
use crate::posture::{target_posture, PostureHints, PostureIk, TargetPosture};
use crate::posture::{STAIR_KNEE_SLACK, STAIR_STANCE_KNEE_STEPS};
use crate::stair_posture::stair_posture;
use crate::stairs::{clearance, swing_ground, Ahead, STAIR_RISE};

/// One way [`Walker::step`] tries to put the swing foot down.
#[derive(Debug, Clone, Copy)]
enum Try {
    /// A stride of this fraction of the gait's step length.
    Stride(f64),
    /// Beside the stance heel on the stance foot's tread (step-to).
    Join,
    /// Beside the stance heel, turning on the spot.
    Pivot,
}

/// A try of [`Walker::step`]: its turn, its kind, and whether the foot may overhang a
/// nosing.
#[derive(Debug, Clone, Copy)]
struct Choice {
    turn: f64,
    kind: Try,
    overhang: bool,
}

/// What one try of [`Walker::step`] came to; each refusal keeps its probe point.
enum Attempt {
    Stepped(Box<Step>),
    /// No foothold under the probe.
    NoHit(DVec3),
    /// A riser too high this way.
    Blocked(DVec3, BlockedRiser),
    /// The sole does not fit at the target; `true` if it would, overhanging a nosing.
    OffEdge(DVec3, DVec3, bool),
    /// The heel cannot reach the target: the target and the IK error.
    Unreachable(DVec3, DVec3, f64),
}

/// Step lengths (shares of the stride) tried last in a corner sharper than θ_turn^max: a
/// turn nearly on the spot, as people turn on a half landing (a 180° turn at 40° a step
/// takes five steps; a 1.2 m landing holds no five full steps).
const PIVOT_SCALES: [f64; 2] = [0.25, 0.1];

/// A landing foot whose toe tip lies this far below its tread (m) is lifted to stand on its
/// forefoot: 3 mm, below the scans' noise but above the solver's 5 mm heel tolerance's
/// share at the toe.
const FOREFOOT_SINK_M: f64 = 0.003;

/// Turns smaller than this (radians, 5°) have no fallback turns: straight on is as good.
const FALLBACK_TURN_MIN: f64 = 0.087;

impl Walker {
    /// B3: the target posture F_t for a foothold found by [`foothold`](Self::foothold)
    /// (the heel target is `search.hit`; without a hit, the probe point).
    ///
    /// # Errors
    /// Errors of the IK solver (non-finite input).
    pub fn target_posture(
        &self,
        state: &WalkState,
        search: &FootholdSearch,
        options: &WalkOptions,
    ) -> Result<TargetPosture> {
        Ok(self.posture_and_contact(state, search, options)?.0)
    }

    fn posture_and_contact(
        &self,
        state: &WalkState,
        search: &FootholdSearch,
        options: &WalkOptions,
    ) -> Result<(TargetPosture, StanceContact)> {
        let sk = self.body.skeleton();
        let swing = state.swing;
        let stance = swing.opposite();
        let heel = state.stance_heel;
        let yaw = leg_points_of(sk, &state.pose, stance).yaw();
        let slope = state.stance_slope_rad;
        let toe = toe_contact_on_slope(sk, stance, heel, yaw, slope);
        let contact = StanceContact { slope, ..StanceContact::new(heel, toe) };
        let target = search.hit.map_or(search.probe.point, |h| h.target);
        let hints = match search.stair {
            Some(_) => PostureHints {
                knee_slack: STAIR_KNEE_SLACK,
                stance_knee_steps: &STAIR_STANCE_KNEE_STEPS,
                min_pitch: 0.0,
            },
            None => PostureHints { min_pitch: search.landing_grade.atan(), ..PostureHints::LEVEL },
        };
        let key = self.gait.keyframe(swing, FRAMES_PER_STEP);
        // Over a riser the pelvis height is set first and the legs solved in closed form
        // (module `stair_posture`); the CCD search stays as the fallback.
        let direct = search.stair.and_then(|_| {
            let (leg, tol) = (&*self.leg_solver, options.heel_tolerance_m);
            stair_posture(
                sk,
                leg,
                key,
                search.heading_rad,
                search.turn_rad,
                swing,
                &contact,
                yaw,
                target,
                tol,
            )
        });
        if let Some(posture) = direct.filter(|p| p.converged) {
            let contact = contact.with_toe_bias_for(sk, &posture.pose, stance);
            return Ok((posture, contact));
        }
        let ik = PostureIk {
            solver: &*self.posture_solver,
            leg: &*self.leg_solver,
            tolerance: options.heel_tolerance_m,
        };
        let posture = target_posture(
            sk,
            &ik,
            key,
            search.heading_rad,
            search.turn_rad,
            swing,
            &contact,
            yaw,
            target,
            &hints,
        )?;
        let contact = contact.with_toe_bias_for(sk, &posture.pose, stance);
        Ok((posture, contact))
    }

    /// The sole of the `side` foot (see [`crate::footing`]).
    fn sole(&self, side: Side) -> Sole {
        let sk = self.body.skeleton();
        let breadth = FOOT_BREADTH_PER_STATURE * self.body.dimensions().stature_m;
        Sole { length_m: flat_foot_length(sk, side), half_width_m: 0.5 * breadth }
    }

    /// One step (B2–B5) toward `reach_target` (B1 is the caller's: see
    /// [`walk`](Self::walk)). Tries the step lengths of `options.step_scales` in turn until
    /// one has a foothold the heel reaches; otherwise the walker stops, with the reason.
    ///
    /// # Errors
    /// [`Error::NonFiniteTrajectory`] for a non-finite target; solver errors.
    pub fn step(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        reach_target: DVec3,
        options: &WalkOptions,
    ) -> Result<StepOutcome> {
        if !reach_target.is_finite() {
            return Err(Error::NonFiniteTrajectory { index: 0, point: reach_target });
        }
        let sk = self.body.skeleton();
        let mut timings = StageTimings::default();
        // On a flight the feet stay square to the treads; the turn toward the target waits
        // for the landing (or, on winders, comes with the risers' bearing).
        let ahead = self.flight_ahead(surface, state, options);
        let square = ahead.square_turn();
        let wanted_turn = self.wanted_turn(state, reach_target, options);
        // A corner sharper than θ_turn^max cannot be turned in one step: the walker shortens
        // the step by θ_turn^max / θ_wanted (never below the shortest step scale), so the
        // next steps turn on a smaller radius (r = stride / (2 sin(θ/2))) instead of
        // overshooting the corner: on a switchback landing a full stride lands off it.
        let wanted = if square.is_some() { 0.0 } else { wanted_turn.abs() };
        let shortest = options.step_scales.iter().copied().fold(f64::INFINITY, f64::min);
        let corner_cap = if wanted > options.max_turn_rad {
            (options.max_turn_rad / wanted).max(shortest)
        } else {
            f64::INFINITY
        };
        let mut scales: Vec<f64> = options.step_scales.iter().map(|&s| s.min(corner_cap)).collect();
        if corner_cap.is_finite() {
            // turning on the spot, as on a half landing: the shortest steps last
            scales.extend(PIVOT_SCALES.iter().filter(|&&p| p < shortest));
        }
        scales.dedup();
        // The turn toward the reach target (squared to the flight) first; where no step
        // length of it finds ground (a landing that turns, winders, a narrow stair's open
        // side), half that turn, then straight on: the next step turns the rest.
        let toward = wanted_turn.clamp(-options.max_turn_rad, options.max_turn_rad);
        let turn = square.map_or(toward, |t| t.clamp(-options.max_turn_rad, options.max_turn_rad));
        let mut turns = vec![turn];
        if turn.abs() > FALLBACK_TURN_MIN {
            turns.extend([0.5 * turn, 0.0]);
        }
        if square.is_some() && (toward - turn).abs() > FALLBACK_TURN_MIN {
            turns.push(toward);
        }
        let first_turn = turns[0];
        // A foot turned off a flight's bearing as it steps up (onto a landing, or across a
        // square riser) rests wholly on its tread at first; its heel over the nosing behind
        // (made for goings shorter than the foot, walked square to them) only if nothing
        // else fits: a foot turned onto a landing with its heel over the nosing leaves the
        // other foot no room beside it. Along the risers' bearing, on winders whose risers
        // show none, and going down (toes over the nosing ahead), overhanging is how people
        // walk stairs.
        let may_overhang = |t: f64| {
            t.abs() <= FALLBACK_TURN_MIN
                || ahead == Ahead::Flight(None)
                || (square.is_some() && t == turn)
        };
        // A swing foot a tread below (or above) the stance foot: where no stride fits (a
        // landing too small to step across while it turns), it joins the stance foot.
        let swing_toe = leg_points_of(sk, &state.pose, state.swing).toe_tip;
        let apart = riser_between_feet(state, swing_toe) > STAIR_RISE;
        // each turn at each step length; then, feet on two treads, each turn as a join; last,
        // in a sharp corner, each turn as a pivot (the feet side by side)
        let tries: Vec<(f64, Try)> = turns
            .iter()
            .flat_map(|&t| scales.iter().map(move |&s| (t, Try::Stride(s))))
            .chain(turns.iter().filter(|_| apart).map(|&t| (t, Try::Join)))
            .chain(turns.iter().filter(|_| corner_cap.is_finite()).map(|&t| (t, Try::Pivot)))
            .collect();
        let mut blocked = None;
        let mut unreachable: Option<(DVec3, f64)> = None;
        // the first foothold refused because the sole does not fit there
        let mut off_edge: Option<DVec3> = None;
        let mut first_probe = None;
        // first every try as `may_overhang` says; then, again, those refused only because
        // the foot may not overhang, now allowed to
        let mut deferred = Vec::new();
        let mut pass: Vec<(f64, Try, bool)> =
            tries.iter().map(|&(t, kind)| (t, kind, may_overhang(t))).collect();
        for round in 0..2 {
            for &(turn, kind, overhang) in &pass {
                let attempt = self.attempt(
                    surface,
                    foothold,
                    state,
                    Choice { turn, kind, overhang },
                    options,
                    &mut timings,
                )?;
                match attempt {
                    Attempt::Stepped(step) => return Ok(StepOutcome::Stepped(step)),
                    Attempt::NoHit(probe) => {
                        first_probe.get_or_insert(probe);
                    }
                    Attempt::Blocked(probe, b) => {
                        first_probe.get_or_insert(probe);
                        if turn == first_turn {
                            blocked.get_or_insert(b);
                        }
                    }
                    Attempt::OffEdge(probe, target, fits_overhanging) => {
                        first_probe.get_or_insert(probe);
                        off_edge.get_or_insert(target);
                        if fits_overhanging && round == 0 {
                            deferred.push((turn, kind));
                        }
                    }
                    Attempt::Unreachable(probe, target, error) => {
                        first_probe.get_or_insert(probe);
                        unreachable = Some((target, error));
                    }
                }
            }
            pass = deferred.drain(..).map(|(t, kind)| (t, kind, true)).collect();
        }
        let position = state.pose.root_position;
        if let Some(b) = blocked {
            return Ok(StepOutcome::Stopped(StopReason::StepTooHigh {
                step: state.steps,
                riser_m: b.riser_m,
                at: b.at,
                limit_m: options.max_step_height_m,
            }));
        }
        Ok(StepOutcome::Stopped(match unreachable {
            Some((target, error)) => {
                StopReason::Unreachable { step: state.steps, position, target, error_m: error }
            }
            None => StopReason::NoFoothold {
                step: state.steps,
                position,
                probe: off_edge.or(first_probe).unwrap_or(position),
            },
        }))
    }

    /// One way of putting the swing foot down (B2, the sole's fit, B3, B4–B5).
    #[allow(clippy::too_many_arguments)]
    fn attempt(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        choice: Choice,
        options: &WalkOptions,
        timings: &mut StageTimings,
    ) -> Result<Attempt> {
        let sk = self.body.skeleton();
        let Choice { turn, kind, overhang } = choice;
        let t = Instant::now();
        let mut search = match kind {
            Try::Stride(scale) => {
                self.foothold_turning(surface, foothold, state, turn, scale, options)?
            }
            Try::Join => {
                self.stride_foothold(surface, foothold, state, turn, 1.0, options, true)?
            }
            Try::Pivot => self.pivot_foothold(surface, foothold, state, turn),
        };
        timings.b2 += t.elapsed().as_secs_f64();
        let probe = search.probe.point;
        // A riser too high this way: another turn or length may avoid it (an open side
        // seen while turning on a landing); if none does, the walk stops at it.
        if let Some(b) = search.blocked {
            return Ok(Attempt::Blocked(probe, b));
        }
        let Some(mut hit) = search.hit else { return Ok(Attempt::NoHit(probe)) };
        // Never straight back down the riser just climbed (or up the one just descended): a
        // turn that finds the tread behind is no way on. (A heel strike a few centimetres
        // off its tread's height, a forefoot landing, is no riser climbed.)
        let (dz, last) = (hit.target.z - state.stance_heel.z, state.last_rise_m);
        if dz * last < 0.0 && dz.abs() > STAIR_RISE && last.abs() > 0.5 * dz.abs() {
            return Ok(Attempt::NoHit(probe));
        }
        // The whole sole on the tread it aims for, never in a riser or over an edge.
        let sole = self.sole(state.swing);
        let rise = search.stair.map_or(0.0, |s| s.rise_m);
        let footing = Footing {
            target_z_m: hit.target.z,
            rise_m: rise,
            max_step_m: options.max_step_height_m,
            grade: search.landing_grade,
            overhang: overhang || rise < 0.0,
        };
        let refused = |target: DVec3, dir: DVec2| {
            let lenient = Footing { overhang: true, ..footing };
            let would =
                !footing.overhang && fitting_heel(surface, target, dir, sole, &lenient).is_some();
            Ok(Attempt::OffEdge(probe, target, would))
        };
        let dir = DVec2::from_angle(search.heading_rad);
        match fitting_heel(surface, hit.target, dir, sole, &footing) {
            Some(heel) => hit.target = heel,
            None => return refused(hit.target, dir),
        }
        search.hit = Some(hit);
        let t = Instant::now();
        let (mut posture, mut contact) = self.posture_and_contact(state, &search, options)?;
        // The foot lands turned by the keyframes' toe-out, not along the heading: check
        // the sole where F_t puts it, and if it no longer fits, fit it along the foot
        // and solve once more.
        let landed = |pose: &Pose| {
            let p = leg_points_of(sk, pose, state.swing);
            (p.heel, DVec2::from_angle(p.yaw()))
        };
        let (heel, along) = landed(&posture.pose);
        if posture.converged && !sole_count(surface, heel.truncate(), along, sole, &footing).fits()
        {
            let Some(moved) = fitting_heel(surface, hit.target, along, sole, &footing) else {
                return refused(hit.target, along);
            };
            hit.target = moved;
            search.hit = Some(hit);
            (posture, contact) = self.posture_and_contact(state, &search, options)?;
            let (heel, along) = landed(&posture.pose);
            if !sole_count(surface, heel.truncate(), along, sole, &footing).fits() {
                return refused(hit.target, along);
            }
        }
        // A foot the ankle cannot level on a steep short going lands toes down: put its
        // forefoot on the tread and lift the heel over the nosing instead, as people do.
        if posture.converged && search.stair.is_some() {
            let tip = leg_points_of(sk, &posture.pose, state.swing).toe_tip;
            let sinks = hit.target.z - tip.z;
            if sinks > FOREFOOT_SINK_M {
                hit.target.z += sinks;
                search.hit = Some(hit);
                (posture, contact) = self.posture_and_contact(state, &search, options)?;
                let (heel, along) = landed(&posture.pose);
                if !sole_count(surface, heel.truncate(), along, sole, &footing).fits() {
                    return refused(hit.target, along);
                }
            }
        }
        timings.b3 += t.elapsed().as_secs_f64();
        if !posture.converged {
            return Ok(Attempt::Unreachable(probe, hit.target, posture.error_m));
        }
        let (frames, toe_clearance) = self.swing(
            surface,
            state,
            &search,
            &posture.pose,
            &contact,
            hit.target.z,
            options,
            timings,
        )?;
        let last = frames.last().copied().unwrap_or(posture.pose);
        let heel_strike = leg_points_of(sk, &last, state.swing).heel;
        Ok(Attempt::Stepped(Box::new(Step {
            side: state.swing,
            frames,
            heel_strike,
            heel_target: hit.target,
            region: hit.region,
            bridged: hit.bridged,
            turn_rad: search.turn_rad,
            stride_m: search.stride_m,
            timings: *timings,
            stair: search.stair,
            toe_clearance_m: toe_clearance,
            landing_slope_rad: search.landing_grade.atan(),
        })))
    }

    /// B4 and B5 of a step whose target posture is `target`, and the toe clearance the swing
    /// kept. Over a stair the swing ankle's keys are lifted over the ground under the foot
    /// plus the stair clearance; if the swing still comes closer to a nosing than half that
    /// clearance, the keys are raised by the shortfall and the swing is made again (once).
    #[allow(clippy::too_many_arguments)]
    fn swing(
        &self,
        surface: &dyn WalkSurface,
        state: &WalkState,
        search: &FootholdSearch,
        target: &Pose,
        contact: &StanceContact,
        target_floor: f64,
        options: &WalkOptions,
        timings: &mut StageTimings,
    ) -> Result<(Vec<Pose>, f64)> {
        let sk = self.body.skeleton();
        let sw = state.swing;
        let g0 = contact.heel.z;
        // the highest tread of the step: a step-to join down starts above both supports
        let start = leg_points_of(sk, &state.pose, sw);
        let top = g0.max(target_floor).max(start.toe_tip.z.min(start.heel.z));
        let mut ground = search.stair.map(|_| {
            let a0 = leg_points_of(sk, &state.pose, sw).ankle.truncate();
            let a1 = leg_points_of(sk, target, sw).ankle.truncate();
            let d = a1 - a0;
            let dir = if d.length() > 0.05 {
                d.normalize()
            } else {
                DVec2::new(search.heading_rad.cos(), search.heading_rad.sin())
            };
            let back = (-sk.heel_offset(sw).x).max(0.0);
            let front = flat_foot_length(sk, sw) - back;
            swing_ground(surface, a0, a1, dir, back, front, top, options.stair_clearance_m)
        });
        let mut tries = 0;
        loop {
            let t = Instant::now();
            let input = StepInput {
                skeleton: sk,
                gait: &self.gait,
                swing: sw,
                start: &state.pose,
                target,
                heading: state.heading_rad,
                turn: search.turn_rad,
                contact,
                target_floor,
                swing_path: options.swing_path,
                ground: ground.as_ref(),
            };
            let curves = step_curves(&input)?;
            timings.b4 += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let frames = step_frames(sk, &self.gait, sw, &curves, &*self.leg_solver);
            let exact = ground.is_some();
            let (from, to) = if exact { STAIR_CLEARANCE_FRAMES } else { LEVEL_CLEARANCE_FRAMES };
            let toes =
                frames.iter().enumerate().skip(from - 1).take(to + 1 - from).flat_map(|(i, f)| {
                    let p = leg_points_of(sk, f, sw);
                    [(i, p.toe_tip), (i, p.toe_joint)]
                });
            let floor = |i: usize| curves.swing_floor[i];
            let c = clearance(surface, toes, exact, options.max_step_height_m, floor);
            timings.b5 += t.elapsed().as_secs_f64();
            let short = 0.5 * options.stair_clearance_m - c;
            match ground.as_mut() {
                Some(g) if short > 0.0 && tries == 0 && c.is_finite() => {
                    g.lift += short + 0.5 * options.stair_clearance_m;
                    tries += 1;
                }
                _ => return Ok((frames, c)),
            }
        }
    }

    /// The state after `step` was taken from `state`.
    pub fn advance(&self, state: &WalkState, step: &Step) -> WalkState {
        let pose = step.frames.last().copied().unwrap_or(state.pose);
        WalkState {
            pose,
            swing: state.swing.opposite(),
            heading_rad: state.heading_rad + step.turn_rad,
            stance_heel: step.heel_strike,
            steps: state.steps + 1,
            stance_slope_rad: step.landing_slope_rad,
            swing_slope_rad: state.stance_slope_rad,
            last_rise_m: step.heel_strike.z - state.stance_heel.z,
        }
    }
}

/// Frames (1-based, inclusive) over which a stair step's toe clearance is measured: from
/// after toe-off (≈ 60–62 % of the gait cycle, φ ≈ 0.2–0.24 of the step, Perry & Burnfield
/// 2010) to the frame before heel strike: every nosing the foot passes.
const STAIR_CLEARANCE_FRAMES: (usize, usize) = (25, 99);

/// Frames over which a level step's minimum toe clearance (MTC) is measured: mid-swing, where
/// MTC occurs (≈ 75–87 % of the gait cycle, Begg et al. 2007, *Gait & Posture* 25:191–198),
/// φ ≈ 0.5–0.74 of the step; the model's foot grazes the floor at toe-off and just before
/// heel strike (it is kept on, not through, the floor there), which is contact, not
/// clearance.
const LEVEL_CLEARANCE_FRAMES: (usize, usize) = (50, 74);

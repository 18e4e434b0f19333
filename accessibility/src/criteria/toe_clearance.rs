//! The smallest toe clearance of the swing foot over floors, treads and nosings.

use dhm::WorldTransforms;
use glam::DVec3;

use super::Criterion;
use crate::context::Context;
use crate::finding::{Finding, Severity};
use crate::rule_ids;

/// The swing phase window searched (step phase φ, SPEC B5): after toe-off and before the
/// heel comes down at φ = 1; minimum toe clearance falls in mid-swing (Winter 1992, "Foot
/// trajectory in human gait", Phys. Ther. 72(1)). gait keeps the swing toes on the floor
/// in early swing (they may slide there until about φ = 0.35), so the window starts at 0.4.
const SWING_WINDOW: (f64, f64) = (0.4, 0.9);
/// Column heights carry a few millimetres of scan noise: a toe this little below the
/// surface is on it, not into it (m).
const CONTACT_TOLERANCE_M: f64 = 0.005;
/// A surface up to this far above the toe still counts as under it (m): a toe dipping
/// into a tread or a nosing gives a negative clearance.
const PENETRATION_M: f64 = 0.05;

/// The smallest vertical distance between the swing toe tip and the walk surface under it,
/// over the walk's mid-swing frames: (clearance m, location, step index).
///
/// When gait reports its own toe clearance figures, prefer them; this reads the frames.
pub fn min_toe_clearance(ctx: &Context) -> Option<(f64, DVec3, usize)> {
    let (walk, body) = (ctx.walk?, ctx.body?);
    let sk = body.skeleton();
    let per = gait::FRAMES_PER_STEP;
    let lo = (SWING_WINDOW.0 * per as f64) as usize;
    let hi = (SWING_WINDOW.1 * per as f64) as usize;
    let mut world = WorldTransforms::default();
    let mut best: Option<(f64, DVec3, usize)> = None;
    for (k, step) in walk.steps.iter().enumerate() {
        for i in lo..=hi {
            let Some(pose) = walk.motion.poses.get(1 + k * per + i - 1) else { break };
            sk.forward_kinematics(pose, &mut world);
            let toe = world.toe_tip(step.side);
            if !toe.is_finite() {
                continue;
            }
            let Some(s) = ctx.model.support_below(toe, PENETRATION_M) else { continue };
            let clear = toe.z - s.z;
            if best.is_none_or(|b| clear < b.0) {
                best = Some((clear, toe, k));
            }
        }
    }
    best
}

/// The smallest toe clearance (info), a warning where the toe would touch a surface.
#[derive(Debug, Clone, Copy, Default)]
pub struct ToeClearance;

impl Criterion for ToeClearance {
    fn name(&self) -> &'static str {
        "toe clearance"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        nosing_clearance(ctx, out);
        let Some((clear, at, step)) = min_toe_clearance(ctx) else { return };
        let mut f = Finding::info(
            rule_ids::walk::TOE_CLEARANCE,
            "swing toe tip above the walk surface in mid-swing (φ 0.4–0.9); healthy adults' \
             minimum toe clearance is about 1.3 cm (Winter 1992)",
            clear,
            "m",
            at,
            format!("smallest toe clearance {:.0} mm (step {step})", clear * 1000.0),
        )
        .with_element(format!("step {step}"))
        // The surface under the toe as the scan resolves it; the toe itself is simulated.
        .with_uncertainty(ctx.place().height(at, ctx.model.accuracy().height_m));
        if clear < -CONTACT_TOLERANCE_M {
            f.severity = Severity::Warning;
            f.limit = Some(0.0);
            f.message = format!(
                "the swing toe touches the surface by {:.0} mm (step {step}): a trip",
                -clear * 1000.0
            );
        }
        out.push(f);
    }
}

/// Over stair nosings, gait's own figure: per stair step, the least height of the swing
/// toe tip and ball above the surface under them while they pass over the nosing.
fn nosing_clearance(ctx: &Context, out: &mut Vec<Finding>) {
    let Some(walk) = ctx.walk else { return };
    let worst = walk
        .steps
        .iter()
        .enumerate()
        .filter(|(_, s)| s.stair.is_some() && s.toe_clearance_m.is_finite())
        .min_by(|a, b| a.1.toe_clearance_m.total_cmp(&b.1.toe_clearance_m));
    let Some((k, step)) = worst else { return };
    let clear = step.toe_clearance_m;
    let mut f = Finding::info(
        rule_ids::walk::TOE_CLEARANCE_OVER_NOSINGS,
        "gait: swing toe tip and ball above the surface under them over each nosing passed; \
         people keep about 3–5 cm on stairs (Hamel et al. 2005)",
        clear,
        "m",
        step.heel_strike,
        format!("smallest toe clearance over a nosing {:.0} mm (step {k})", clear * 1000.0),
    )
    .with_element(format!("step {k}"));
    if clear <= 0.0 {
        f.severity = Severity::Warning;
        f.limit = Some(0.0);
        f.message =
            format!("the swing toe catches a nosing by {:.0} mm (step {k})", -clear * 1000.0);
    }
    out.push(f);
}

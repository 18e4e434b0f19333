//! B3: from the keyframe F(φ = 1), CCD-IK with symmetric hips puts the swing heel within
//! d_h = 5 mm of its target, for targets around the landing spot of a step of 70–100 % of
//! the stride and turns up to the maximum. (A longer step, or a heel strike much higher or
//! lower at the full stride, is out of the legs' reach: the walker then shortens the step.)

use dhm::{Body, Sex, Side};
use gait::{FootholdHit, FootholdSearch, MostPoints, WalkOptions, WalkState, Walker};
use glam::DVec3;
use proptest::prelude::*;
use std::sync::OnceLock;

use gait::testing::GridFloor;

fn setup() -> &'static (Walker, WalkState) {
    static S: OnceLock<(Walker, WalkState)> = OnceLock::new();
    S.get_or_init(|| {
        let w =
            Walker::with_bundled(Body::new(1.60, Sex::Female, None).unwrap(), gait::Speed::Slow)
                .unwrap();
        let floor = GridFloor::open(0.0);
        let o = WalkOptions::default();
        let mut st = w.start(&floor, DVec3::ZERO, 0.0, Side::Right, &o).unwrap();
        for _ in 0..3 {
            let t = st.pose.root_position + DVec3::new(3.0, 0.0, 0.0);
            match w.step(&floor, &MostPoints::default(), &st, t, &o).unwrap() {
                gait::StepOutcome::Stepped(s) => st = w.advance(&st, &s),
                gait::StepOutcome::Stopped(r) => panic!("{r:?}"),
            }
        }
        (w, st)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn the_heel_reaches_its_target_within_5_mm(
        turn_deg in -40.0f64..40.0,
        scale in 0.7f64..1.0,
        forward in -0.02f64..0.0,
        lateral in -0.03f64..0.03,
        dz in -0.008f64..0.008,
    ) {
        let (w, st) = setup();
        let o = WalkOptions::default();
        let floor = GridFloor::open(0.0);
        let a = st.heading_rad + turn_deg.to_radians();
        let far = st.pose.root_position + 5.0 * DVec3::new(a.cos(), a.sin(), 0.0);
        let search = w.foothold(&floor, &MostPoints::default(), st, far, scale, &o).unwrap();
        let hit = search.hit.unwrap();
        let (f, l) = (DVec3::new(a.cos(), a.sin(), 0.0), DVec3::new(-a.sin(), a.cos(), 0.0));
        let target = hit.target + forward * f + lateral * l + DVec3::new(0.0, 0.0, dz);
        let moved = FootholdSearch { hit: Some(FootholdHit { target, ..hit }), ..search };
        let posture = w.target_posture(st, &moved, &o).unwrap();
        prop_assert!(posture.converged, "turn {turn_deg:.1}°, scale {scale:.2}, offset ({forward:.3}, {lateral:.3}, {dz:.3}): error {:.4}", posture.error_m);
        prop_assert!(posture.error_m < 0.005);
        prop_assert!(posture.pose.angles.iter().all(|a| a.is_finite()));
        let sk = w.body().skeleton();
        let mut wt = dhm::WorldTransforms::default();
        sk.forward_kinematics(&posture.pose, &mut wt);
        prop_assert!((wt.heel(Side::Left) - target).length() < 0.005);
        prop_assert!(sk.first_limit_violation(&posture.pose).is_none());
    }
}

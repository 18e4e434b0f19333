//! Body dimensions: degenerate bodies are rejected naming the field; valid ones give
//! consistent skeletons whose bones never change length.

mod common;

use common::*;
use dhm::{Body, BodyDimensions, Error, Sex, Side, WorldTransforms};
use proptest::prelude::*;

type Setter = fn(&mut BodyDimensions, f64);

fn fields() -> Vec<(&'static str, Setter)> {
    vec![
        ("stature_m", |d, v| d.stature_m = v),
        ("mass_kg", |d, v| d.mass_kg = v),
        ("pelvis_height_m", |d, v| d.pelvis_height_m = v),
        ("lumbar_length_m", |d, v| d.lumbar_length_m = v),
        ("thoracic_length_m", |d, v| d.thoracic_length_m = v),
        ("neck_length_m", |d, v| d.neck_length_m = v),
        ("head_length_m", |d, v| d.head_length_m = v),
        ("shoulder_width_m", |d, v| d.shoulder_width_m = v),
        ("upper_arm_length_m", |d, v| d.upper_arm_length_m = v),
        ("forearm_length_m", |d, v| d.forearm_length_m = v),
        ("hand_length_m", |d, v| d.hand_length_m = v),
        ("hip_width_m", |d, v| d.hip_width_m = v),
        ("thigh_length_m", |d, v| d.thigh_length_m = v),
        ("shank_length_m", |d, v| d.shank_length_m = v),
        ("ankle_height_m", |d, v| d.ankle_height_m = v),
        ("toe_joint_forward_m", |d, v| d.toe_joint_forward_m = v),
        ("toe_length_m", |d, v| d.toe_length_m = v),
    ]
}

fn bad_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        -1e6f64..-1e-12,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Zero, negative or non-finite stature is rejected, naming `stature`.
    #[test]
    fn bad_stature_is_rejected(v in bad_value(), male in prop::bool::ANY, mass in prop::option::of(40.0f64..120.0)) {
        let sex = if male { Sex::Male } else { Sex::Female };
        match Body::new(v, sex, mass) {
            Err(Error::InvalidDimension { field, .. }) => prop_assert_eq!(field, "stature"),
            other => prop_assert!(false, "{:?}", other.map(|_| ())),
        }
    }

    /// Any explicit dimension that is zero, negative or not finite is rejected, naming it.
    #[test]
    fn bad_dimension_is_rejected(h in 1.4f64..2.0, which in 0usize..17, v in bad_value()) {
        let mut d = BodyDimensions::from_stature(h, Sex::Female).expect("valid");
        let (name, set) = fields()[which];
        set(&mut d, v);
        match Body::from_dimensions(d) {
            Err(Error::InvalidDimension { field, .. }) => prop_assert_eq!(field, name),
            other => prop_assert!(false, "{name}: {:?}", other.map(|_| ())),
        }
    }

    /// Bodies scale with stature: the rest pose is exactly as tall as the stature, stands
    /// on z = 0, and has positive segment masses that add up to the body mass.
    #[test]
    fn bodies_scale_with_stature(body in body()) {
        let d = body.dimensions();
        let s = body.skeleton();
        let mut w = WorldTransforms::default();
        s.forward_kinematics(&s.rest_pose(), &mut w);
        prop_assert!((w.head_top().z - d.stature_m).abs() < 1e-12);
        for side in [Side::Left, Side::Right] {
            prop_assert!(w.heel(side).z.abs() < 1e-12 && w.toe_tip(side).z.abs() < 1e-12);
            prop_assert!(w.heel(side).x < w.ankle(side).x && w.ankle(side).x < w.toe_tip(side).x);
        }
        prop_assert!(body.segments().iter().all(|g| g.mass_kg > 0.0));
        prop_assert!((body.total_mass() - d.mass_kg).abs() < 0.005 * d.mass_kg);
        assert_lengths_kept(s, &s.rest_pose());
    }
}

#[test]
fn two_reference_bodies() {
    let woman = Body::new(1.50, Sex::Female, None).unwrap();
    let man = Body::new(1.85, Sex::Male, None).unwrap();
    let (dw, dm) = (woman.dimensions(), man.dimensions());
    assert!(dm.thigh_length_m > dw.thigh_length_m && dm.hip_width_m < dm.shoulder_width_m);
    // close to the Dumas means scaled by stature
    assert!((dw.thigh_length_m - 0.379 * 1.50 / 1.61).abs() < 0.01);
    assert!((dm.shank_length_m - 0.433 * 1.85 / 1.77).abs() < 0.01);
    assert!((dw.mass_kg - 22.0 * 1.5 * 1.5).abs() < 1e-9);
}

//! BVH export round trips: through this crate's reader and through the independent
//! `bvh_anim` parser.

mod common;

use common::*;
use dhm::bvh::{self, BvhChannel, BvhDocument, BvhJoint, BvhOptions, BvhUnits};
use dhm::{Dof, Joint, Motion, Pose, Skeleton};
use glam::{DQuat, DVec3};
use proptest::prelude::*;

fn pose_strategy() -> impl Strategy<Value = (Vec<f64>, [f64; 3], [f64; 3])> {
    (
        prop::collection::vec(0.0f64..1.0, dhm::JOINT_DOF_COUNT),
        prop::array::uniform3(-20.0f64..20.0),
        prop::array::uniform3(-1.0f64..1.0),
    )
}

fn make_pose(s: &Skeleton, (u, pos, rot): &(Vec<f64>, [f64; 3], [f64; 3])) -> Pose {
    let mut p = s.rest_pose();
    for d in Dof::ALL {
        p.set_angle(d, angle_in(s, d, u[d.index()], None));
    }
    p.root_position = DVec3::from_array(*pos);
    p.set_root_euler_zyx(rot[0] * std::f64::consts::PI, rot[1] * 1.2, rot[2] * 0.8);
    p
}

fn assert_same_motion(
    a: &Motion,
    b: &Motion,
    angle_tol: f64,
    pos_tol: f64,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.poses.len(), b.poses.len());
    prop_assert!((a.frame_time_s - b.frame_time_s).abs() < 1e-9);
    for (p, q) in a.poses.iter().zip(&b.poses) {
        for d in Dof::ALL {
            prop_assert!(
                (p.angle(d) - q.angle(d)).abs() < angle_tol,
                "{}: {} vs {}",
                d.name(),
                p.angle(d),
                q.angle(d)
            );
        }
        prop_assert!((p.root_position - q.root_position).length() < pos_tol);
        let dq = p.root_orientation.dot(q.root_orientation).abs();
        prop_assert!(dq > 1.0 - angle_tol * angle_tol, "orientation {dq}");
    }
    Ok(())
}

/// The hierarchy and motion values as `bvh_anim` reads them, as a `BvhDocument`.
fn via_bvh_anim(text: &str) -> BvhDocument {
    let parsed = bvh_anim::from_bytes(text.as_bytes()).expect("bvh_anim parses the export");
    let joints: Vec<BvhJoint> = parsed
        .joints()
        .map(|j| {
            let d = j.data();
            let o = d.offset();
            BvhJoint {
                name: String::from_utf8_lossy(d.name().as_bytes()).into_owned(),
                parent: d.parent_index(),
                offset: DVec3::new(o.x as f64, o.y as f64, o.z as f64),
                channels: d
                    .channels()
                    .iter()
                    .map(|c| match c.channel_type() {
                        bvh_anim::ChannelType::PositionX => BvhChannel::XPosition,
                        bvh_anim::ChannelType::PositionY => BvhChannel::YPosition,
                        bvh_anim::ChannelType::PositionZ => BvhChannel::ZPosition,
                        bvh_anim::ChannelType::RotationX => BvhChannel::XRotation,
                        bvh_anim::ChannelType::RotationY => BvhChannel::YRotation,
                        bvh_anim::ChannelType::RotationZ => BvhChannel::ZRotation,
                    })
                    .collect(),
                end_site: d.end_site().map(|e| DVec3::new(e.x as f64, e.y as f64, e.z as f64)),
            }
        })
        .collect();
    let frames =
        parsed.frames().map(|f| f.as_slice().iter().map(|v| *v as f64).collect()).collect();
    BvhDocument { joints, frame_time_s: parsed.frame_time().as_secs_f64(), frames }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Write → read gives back every joint angle (1e-7 rad: 6 decimals of degrees), the
    /// root position and orientation, in both units.
    #[test]
    fn round_trip_own_reader(body in body(), poses in prop::collection::vec(pose_strategy(), 1..4), cm in prop::bool::ANY) {
        let s = body.skeleton();
        let units = if cm { BvhUnits::Centimetres } else { BvhUnits::Metres };
        let motion = Motion { frame_time_s: 1.0 / 30.0, poses: poses.iter().map(|p| make_pose(s, p)).collect() };
        let text = bvh::to_bvh_string(s, &motion, &BvhOptions { units, decimals: 6 }).expect("valid motion");
        let back = bvh::motion_from_bvh(&text, units).expect("reads back");
        assert_same_motion(&motion, &back, 1e-7, 1e-5)?;
    }

    /// `bvh_anim` (an independent parser, f32 values) reads the same hierarchy, offsets and
    /// channels, and its values give back the joint angles within 1e-6 rad.
    #[test]
    fn round_trip_bvh_anim(body in body(), poses in prop::collection::vec(pose_strategy(), 1..3)) {
        let s = body.skeleton();
        let motion = Motion { frame_time_s: 0.01, poses: poses.iter().map(|p| make_pose(s, p)).collect() };
        let text = bvh::to_bvh_string(s, &motion, &BvhOptions::default()).expect("valid motion");
        let ours = bvh::read_bvh(&text).expect("parses");
        let theirs = via_bvh_anim(&text);
        prop_assert_eq!(ours.joints.len(), theirs.joints.len());
        for (a, b) in ours.joints.iter().zip(&theirs.joints) {
            prop_assert_eq!(&a.name, &b.name);
            prop_assert_eq!(a.parent, b.parent);
            prop_assert_eq!(&a.channels, &b.channels);
            prop_assert!((a.offset - b.offset).length() < 1e-6);
            prop_assert_eq!(a.end_site.is_some(), b.end_site.is_some());
        }
        prop_assert_eq!(theirs.frames.len(), motion.poses.len());
        let back = bvh::motion_from_document(&theirs, BvhUnits::Metres).expect("our hierarchy");
        assert_same_motion(&motion, &back, 1e-6, 1e-5)?;
    }
}

#[test]
fn hierarchy_is_what_blender_needs() {
    let body = dhm::Body::new(1.85, dhm::Sex::Male, None).unwrap();
    let s = body.skeleton();
    let motion = Motion { frame_time_s: 0.01, poses: vec![s.rest_pose()] };
    let text = bvh::to_bvh_string(s, &motion, &BvhOptions::default()).unwrap();
    let doc = bvh::read_bvh(&text).unwrap();
    assert_eq!(doc.joints.len(), dhm::JOINT_COUNT);
    assert_eq!(doc.joints[0].channels.len(), 6);
    for j in &doc.joints[1..] {
        // Blender reads all three rotation channels as soon as one is present.
        let mut rot: Vec<_> = j.channels.iter().map(|c| c.keyword()).collect();
        rot.sort();
        assert_eq!(rot, ["Xrotation", "Yrotation", "Zrotation"], "{}", j.name);
    }
    // Y up, metres: the head vertex is 1.85 m above the soles, along BVH +Y.
    let mut pos = vec![DVec3::ZERO; doc.joints.len()];
    let mut top: f64 = 0.0;
    let mut bottom: f64 = 0.0;
    for (i, j) in doc.joints.iter().enumerate() {
        pos[i] = j.offset
            + j.parent.map(|p| pos[p]).unwrap_or(DVec3::new(
                doc.frames[0][0],
                doc.frames[0][1],
                doc.frames[0][2],
            ));
        if let Some(e) = j.end_site {
            top = top.max((pos[i] + e).y);
            bottom = bottom.min((pos[i] + e).y);
        }
    }
    assert!((top - 1.85).abs() < 1e-6, "top {top}");
    assert!(bottom.abs() < 1e-6, "bottom {bottom}");
    // the left hip is at BVH −Z (left is +Y here, Y → −Z there)
    let hip_l = doc.joints.iter().position(|j| j.name == Joint::LeftHip.name()).unwrap();
    assert!(doc.joints[hip_l].offset.z < 0.0);
    // centimetres scale every length by 100
    let cm =
        bvh::to_bvh_string(s, &motion, &BvhOptions { units: BvhUnits::Centimetres, decimals: 4 })
            .unwrap();
    let cm = bvh::read_bvh(&cm).unwrap();
    assert!((cm.joints[hip_l].offset * 0.01 - doc.joints[hip_l].offset).length() < 1e-6);
}

#[test]
fn bad_motions_and_files_are_errors() {
    let body = dhm::Body::new(1.6, dhm::Sex::Female, None).unwrap();
    let s = body.skeleton();
    let opts = BvhOptions::default();
    let empty = Motion { frame_time_s: 0.01, poses: vec![] };
    assert!(matches!(
        bvh::to_bvh_string(s, &empty, &opts),
        Err(dhm::Error::InvalidMotion { field: "poses", .. })
    ));
    let zero = Motion { frame_time_s: 0.0, poses: vec![s.rest_pose()] };
    assert!(matches!(
        bvh::to_bvh_string(s, &zero, &opts),
        Err(dhm::Error::InvalidMotion { field: "frame_time_s", .. })
    ));
    let mut p = s.rest_pose();
    p.root_orientation = DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0);
    let nan = Motion { frame_time_s: 0.01, poses: vec![p] };
    assert!(bvh::to_bvh_string(s, &nan, &opts).is_err());
    let good =
        bvh::to_bvh_string(s, &Motion { frame_time_s: 0.01, poses: vec![s.rest_pose(); 2] }, &opts)
            .unwrap();
    // truncated: one frame missing
    let cut: String = good.lines().take(good.lines().count() - 1).collect::<Vec<_>>().join("\n");
    assert!(matches!(bvh::read_bvh(&cut), Err(dhm::Error::BvhParse { .. })));
    // a number that is not one, with its line
    let broken = good.replacen("OFFSET 0.000000", "OFFSET zero", 1);
    match bvh::read_bvh(&broken) {
        Err(dhm::Error::BvhParse { line, .. }) => assert_eq!(line, 4),
        other => panic!("{other:?}"),
    }
    // another hierarchy
    let other = good.replace("knee_l", "shin_l");
    assert!(matches!(
        bvh::motion_from_bvh(&other, BvhUnits::Metres),
        Err(dhm::Error::BvhMismatch { .. })
    ));
    // garbage never panics
    for junk in ["", "HIERARCHY", "HIERARCHY\nROOT x\n{\n}\nMOTION\nFrames: -1\n", "MOTION\n}}}"] {
        assert!(bvh::read_bvh(junk).is_err());
    }
}

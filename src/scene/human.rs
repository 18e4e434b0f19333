//! The digital human in the scene: one node per joint of the `dhm` skeleton (the joint's
//! offset as translation, its local rotation from the pose), a box per body segment
//! hung on the joint it moves with, and the walk as a node animation.
//!
//! The rotations are those the BVH export writes: each joint's local rotation is
//! [`dhm::fk::joint_rotation`] (the product of its DOF rotations), the root's is the
//! pose's pelvis orientation; glTF's node transform `T · R · S` is the skeleton's
//! `translate(offset) · R(joint)` (`dhm::Skeleton::forward_kinematics`).

use glam::{DQuat, DVec3, Quat};
use gltf_json as json;
use json::animation::{Channel, Interpolation, Property, Sampler, Target};
use json::validation::Checked;
use json::{mesh, Index};

use dhm::{Body, Joint, Motion, Pose, Side, WorldTransforms, JOINT_COUNT};

use super::builder::{GltfBuilder, Use};

/// A segment's box: the joint it hangs on, where it ends in that joint's frame, and its
/// thickness across and along the body's sideways axis, as fractions of stature.
struct Segment {
    joint: Joint,
    end: DVec3,
    depth: f64,
    width: f64,
}

/// The boxes of a body, sized from its skeleton: limb thicknesses are rough fractions of
/// stature (a figure that reads as a person, not an anthropometric model).
fn segments(body: &Body) -> Vec<Segment> {
    let sk = body.skeleton();
    let mut world = WorldTransforms::default();
    sk.forward_kinematics(&sk.rest_pose(), &mut world);
    let stature = world.head_top().z - world.heel(Side::Right).z;
    let s = if stature.is_finite() && stature > 0.5 { stature } else { 1.7 };
    let seg = |joint: Joint, end: DVec3, depth: f64, width: f64| Segment {
        joint,
        end,
        depth: depth * s,
        width: width * s,
    };
    let mut out = vec![
        seg(Joint::Pelvis, sk.offset(Joint::Lumbar), 0.11, 0.19),
        seg(Joint::Lumbar, sk.offset(Joint::Thoracic), 0.10, 0.17),
        seg(Joint::Thoracic, sk.offset(Joint::Neck), 0.12, 0.19),
        seg(Joint::Neck, sk.offset(Joint::Head), 0.05, 0.05),
        seg(Joint::Head, sk.head_top_offset(), 0.11, 0.09),
    ];
    for side in [Side::Right, Side::Left] {
        let (shoulder, elbow, wrist) = match side {
            Side::Right => (Joint::RightShoulder, Joint::RightElbow, Joint::RightWrist),
            Side::Left => (Joint::LeftShoulder, Joint::LeftElbow, Joint::LeftWrist),
        };
        let (hip, knee, ankle, toe) = match side {
            Side::Right => (Joint::RightHip, Joint::RightKnee, Joint::RightAnkle, Joint::RightToe),
            Side::Left => (Joint::LeftHip, Joint::LeftKnee, Joint::LeftAnkle, Joint::LeftToe),
        };
        out.extend([
            seg(shoulder, sk.offset(elbow), 0.05, 0.05),
            seg(elbow, sk.offset(wrist), 0.04, 0.04),
            seg(wrist, sk.hand_tip_offset(side), 0.02, 0.045),
            seg(hip, sk.offset(knee), 0.075, 0.075),
            seg(knee, sk.offset(ankle), 0.055, 0.055),
            seg(ankle, sk.offset(toe), 0.035, 0.055),
            seg(toe, sk.toe_tip_offset(side), 0.025, 0.055),
        ]);
    }
    out
}

/// A unit cube centred on the origin: positions, normals, indices (24 vertices so each
/// face has its own normal).
fn unit_cube() -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u32>) {
    let mut pos = Vec::with_capacity(24);
    let mut nor = Vec::with_capacity(24);
    let mut idx = Vec::with_capacity(36);
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = [0.0f32; 3];
            n[axis] = sign;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = pos.len() as u32;
            for (a, b) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                let mut p = [0.0f32; 3];
                p[axis] = 0.5 * sign;
                p[u] = a;
                p[v] = b;
                pos.push(p);
                nor.push(n);
            }
            // Counter-clockwise seen from outside.
            if sign > 0.0 {
                idx.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            } else {
                idx.extend([base, base + 2, base + 1, base, base + 3, base + 2]);
            }
        }
    }
    (pos, nor, idx)
}

/// The mesh of a unit cube in `material`, for boxes scaled per node.
pub(crate) fn cube_mesh(
    b: &mut GltfBuilder,
    name: &str,
    material: Index<json::Material>,
) -> Option<Index<json::Mesh>> {
    let (pos, nor, idx) = unit_cube();
    let p = b.floats(&pos, Use::Vertices)?;
    let n = b.floats(&nor, Use::Vertices)?;
    let i = b.indices(&idx)?;
    Some(b.mesh(
        name,
        mesh::Mode::Triangles,
        &[(mesh::Semantic::Positions, p), (mesh::Semantic::Normals, n)],
        Some(i),
        Some(material),
    ))
}

fn quat(q: DQuat) -> json::scene::UnitQuaternion {
    let q = q.normalize();
    let q = if q.is_finite() { q } else { DQuat::IDENTITY };
    json::scene::UnitQuaternion(q.as_quat().to_array())
}

fn vec(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// The rotation of every joint in `pose` (the pelvis's is the root orientation).
fn rotations(pose: &Pose) -> [DQuat; JOINT_COUNT] {
    let mut out = [DQuat::IDENTITY; JOINT_COUNT];
    out[0] = pose.root_orientation.normalize();
    for j in &Joint::ALL[1..] {
        out[j.index()] = DQuat::from_mat3(&dhm::fk::joint_rotation(*j, pose)).normalize();
    }
    out
}

/// The body's joint nodes, posed as `pose`, with a box per segment; returns the joint
/// nodes, the pelvis first (the human's root).
pub(crate) fn add_human(
    b: &mut GltfBuilder,
    name: &str,
    body: &Body,
    pose: &Pose,
    cube: Index<json::Mesh>,
) -> [Index<json::Node>; JOINT_COUNT] {
    let sk = body.skeleton();
    let rot = rotations(pose);
    let nodes: [Index<json::Node>; JOINT_COUNT] = std::array::from_fn(|i| {
        let joint = Joint::ALL[i];
        let translation = if i == 0 { pose.root_position } else { sk.offset(joint) };
        b.root.push(json::Node {
            name: Some(format!("{name}-{}", joint.name())),
            translation: Some(vec(translation)),
            rotation: Some(quat(rot[i])),
            ..Default::default()
        })
    });
    for j in &Joint::ALL[1..] {
        if let Some(p) = j.parent() {
            b.adopt(nodes[p.index()], nodes[j.index()]);
        }
    }
    for (k, s) in segments(body).iter().enumerate() {
        let length = s.end.length();
        if !(length > 1e-4) {
            continue;
        }
        // The cube's Z along the bone; its X (depth) stays as close to the joint frame's
        // forward axis as the arc allows.
        let along = DQuat::from_rotation_arc(DVec3::Z, s.end / length);
        let node = b.root.push(json::Node {
            name: Some(format!("{name}-body{k}")),
            mesh: Some(cube),
            translation: Some(vec(s.end * 0.5)),
            rotation: Some(quat(along)),
            scale: Some([s.depth as f32, s.width as f32, length as f32]),
            ..Default::default()
        });
        b.adopt(nodes[s.joint.index()], node);
    }
    nodes
}

/// The walk as one animation named `name`: per frame, every joint's rotation and the
/// pelvis's translation, keyed at `i × frame_time` (so the keys are the motion's frames and
/// the last is at its duration less one frame), linearly interpolated (slerp for
/// rotations). Quaternion signs are kept continuous so no interpolation takes the long way
/// round. Nothing is added for a motion without frames or with a bad frame time.
pub(crate) fn add_walk_animation(
    b: &mut GltfBuilder,
    name: &str,
    nodes: &[Index<json::Node>; JOINT_COUNT],
    motion: &Motion,
) -> bool {
    let dt = motion.frame_time_s;
    if motion.poses.is_empty() || !(dt.is_finite() && dt > 0.0) {
        return false;
    }
    let n = motion.poses.len();
    let times: Vec<[f32; 1]> = (0..n).map(|i| [(i as f64 * dt) as f32]).collect();
    let mut per_joint: Vec<Vec<[f32; 4]>> =
        (0..JOINT_COUNT).map(|_| Vec::with_capacity(n)).collect();
    let mut root: Vec<[f32; 3]> = Vec::with_capacity(n);
    let mut last = [Quat::IDENTITY; JOINT_COUNT];
    for (f, pose) in motion.poses.iter().enumerate() {
        let r = rotations(pose);
        for j in 0..JOINT_COUNT {
            let q = r[j].as_quat();
            let mut q = if q.is_finite() { q } else { last[j] };
            if f > 0 && q.dot(last[j]) < 0.0 {
                q = -q;
            }
            last[j] = q;
            per_joint[j].push(q.to_array());
        }
        let p = pose.root_position;
        root.push(if p.is_finite() { vec(p) } else { root.last().copied().unwrap_or_default() });
    }
    let Some(input) = b.floats(&times, Use::Animation) else { return false };
    let mut outputs = vec![(b.floats(&root, Use::Animation), nodes[0], Property::Translation)];
    for j in 0..JOINT_COUNT {
        outputs.push((b.floats(&per_joint[j], Use::Animation), nodes[j], Property::Rotation));
    }
    let mut samplers = Vec::with_capacity(outputs.len());
    let mut channels = Vec::with_capacity(outputs.len());
    for (output, node, path) in outputs {
        let Some(output) = output else { continue };
        channels.push(Channel {
            sampler: Index::new(samplers.len() as u32),
            target: Target {
                node,
                path: Checked::Valid(path),
                extensions: None,
                extras: Default::default(),
            },
            extensions: None,
            extras: Default::default(),
        });
        samplers.push(Sampler {
            input,
            interpolation: Checked::Valid(Interpolation::Linear),
            output,
            extensions: None,
            extras: Default::default(),
        });
    }
    b.root.push(json::Animation {
        name: Some(name.to_string()),
        channels,
        samplers,
        extensions: None,
        extras: Default::default(),
    });
    true
}

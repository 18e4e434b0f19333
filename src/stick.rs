//! Stick pictures: side views of the digital human over the walk surface, for findings
//! about the body (a toe close to a nosing, a shoulder brushing a wall).

use std::path::Path;

use glam::{DVec2, DVec3};

use dhm::{Body, Joint, Pose, Side, WorldTransforms};
use pointenv::WalkSurface;

use crate::plan::{Plan, PlanError};

/// Half the width of the window around the chosen frame (m).
const HALF_WIDTH_M: f64 = 1.2;
/// Metres a pixel: 5 mm shows a few centimetres of toe clearance.
const PIXEL_M: f64 = 0.005;

/// A side view of `poses` (drawn light to dark, the last darkest), seen across `heading`
/// (a horizontal unit vector: the picture's +x), centred on the last pose's pelvis, with
/// the walk surface's profile under it.
pub fn side_view(
    body: &Body,
    poses: &[&Pose],
    heading: DVec2,
    surface: &dyn WalkSurface,
) -> Result<Plan, PlanError> {
    let mut world = WorldTransforms::default();
    let Some(last) = poses.last() else {
        return Plan::canvas(DVec2::ZERO, DVec2::ONE, PIXEL_M);
    };
    let centre = last.root_position;
    let axis = if heading.length() > 1e-9 { heading.normalize() } else { DVec2::X };
    let side_of = |p: DVec3| DVec2::new((p.truncate() - centre.truncate()).dot(axis), p.z);
    let floor = surface.support_below(centre, 0.0).map_or(centre.z - 1.0, |s| s.z);
    let lo = DVec2::new(-HALF_WIDTH_M, floor - 0.3);
    let hi = DVec2::new(HALF_WIDTH_M, floor + body.dimensions().stature_m + 0.3);
    let mut pic = Plan::canvas(lo, hi, PIXEL_M)?;

    // The surface under the line of the view, sampled every pixel.
    let n = (2.0 * HALF_WIDTH_M / PIXEL_M) as usize;
    for k in 0..=n {
        let u = -HALF_WIDTH_M + k as f64 * PIXEL_M;
        let xy = centre.truncate() + axis * u;
        if let Some(s) = surface.support_below(xy.extend(centre.z), 0.0) {
            pic.thick_line(DVec2::new(u, s.z), DVec2::new(u, lo.y), 1.0, [200, 200, 200]);
            pic.disc(DVec2::new(u, s.z), PIXEL_M, [90, 90, 90]);
        }
    }
    for (i, pose) in poses.iter().enumerate() {
        body.skeleton().forward_kinematics(pose, &mut world);
        let shade = (170.0 * (1.0 - (i + 1) as f64 / poses.len() as f64)) as u8;
        let colour = |side: Option<Side>| match side {
            Some(Side::Left) => [shade, shade, 220],
            Some(Side::Right) => [220, shade, shade],
            None => [shade, shade, shade],
        };
        for joint in Joint::ALL {
            if let Some(parent) = joint.parent() {
                let (a, b) = (world.position(parent), world.position(joint));
                pic.thick_line(side_of(a), side_of(b), 3.0, colour(joint.side()));
            }
        }
        for side in [Side::Left, Side::Right] {
            let (heel, ankle) = (world.heel(side), world.ankle(side));
            let (toe, tip) = (world.toe_joint(side), world.toe_tip(side));
            for (a, b) in [(ankle, heel), (heel, toe), (ankle, toe), (toe, tip)] {
                pic.thick_line(side_of(a), side_of(b), 2.0, colour(Some(side)));
            }
        }
        let head = world.head_top();
        pic.disc(side_of(head), 0.06, colour(None));
    }
    Ok(pic)
}

/// [`side_view`] written as PNG.
pub fn write_side_view(
    path: &Path,
    body: &Body,
    poses: &[&Pose],
    heading: DVec2,
    surface: &dyn WalkSurface,
) -> Result<(), PlanError> {
    side_view(body, poses, heading, surface)?.write_png(path)
}

//! Tutorial: the digital human model (`dhm`).
//!
//! Builds two bodies from stature and sex (a 1.50 m elderly woman and a 1.85 m man, Dumas
//! 2007 segment lengths), places a foot with both IK solvers, walks each body a few steps
//! with the closed-form leg solver, and writes the walks as BVH files that Blender imports
//! (File → Import → Motion Capture (.bvh), default settings).
//!
//! Run: `cargo run --example digital_human -- [--out DIR]` (default `target/digital_human`).

use std::path::PathBuf;

use dhm::bvh::{self, BvhOptions};
use dhm::{
    Body, CcdIk, Dof, IkGoal, IkSolver, LegDofs, Motion, Pose, Sex, Side, TwoLinkLegIk,
    WorldTransforms,
};
use glam::DVec3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut out_dir = PathBuf::from("target/digital_human");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out_dir = PathBuf::from(args.next().ok_or("--out needs a directory")?),
            "-h" | "--help" => {
                println!("usage: digital_human [--out DIR]");
                return Ok(());
            }
            other => return Err(format!("unknown argument `{other}`").into()),
        }
    }
    std::fs::create_dir_all(&out_dir)?;

    let bodies = [
        ("woman_150", Body::new(1.50, Sex::Female, None)?),
        ("man_185", Body::new(1.85, Sex::Male, Some(85.0))?),
    ];
    for (name, body) in &bodies {
        let d = body.dimensions();
        println!(
            "{name}: stature {:.2} m, mass {:.1} kg, thigh {:.3} m, shank {:.3} m, hip width {:.3} m",
            d.stature_m, d.mass_kg, d.thigh_length_m, d.shank_length_m, d.hip_width_m
        );
        foot_placement(body)?;
        let motion = walk(body, 6)?;
        let path = out_dir.join(format!("{name}.bvh"));
        bvh::write_bvh_file(body.skeleton(), &motion, &BvhOptions::default(), &path)?;
        println!(
            "  walk: {} frames at {:.0} Hz ({:.2} s) written to {}",
            motion.poses.len(),
            1.0 / motion.frame_time_s,
            motion.duration(),
            path.display()
        );
    }
    Ok(())
}

/// One foot placement (SPEC B3): from a heel-strike posture, put the right heel on a target
/// 5 cm further and 3 cm higher (the edge of a low step), with both solvers.
fn foot_placement(body: &Body) -> Result<(), dhm::Error> {
    let s = body.skeleton();
    let start = Pose::gait_heel_strike(s, Side::Right);
    let mut world = WorldTransforms::default();
    s.forward_kinematics(&start, &mut world);
    let target = world.heel(Side::Right) + DVec3::new(0.05, 0.0, 0.03);
    let goal = IkGoal::heel(Side::Right, target);
    let solvers: [(&str, &dyn IkSolver); 3] = [
        ("CCD, method (symmetric hips, stance toe planted)", &CcdIk::method()),
        ("CCD, pelvis fixed", &CcdIk::default()),
        ("two-link, pelvis fixed", &TwoLinkLegIk::default()),
    ];
    for (label, solver) in solvers {
        let sol = solver.solve(s, &start, &goal)?;
        let o = sol.outcome;
        let leg = LegDofs::of(Side::Right);
        println!(
            "  {label}: converged {}, error {:.2} mm, {} iterations; hip {:.1}°, knee {:.1}°, ankle {:.1}°",
            o.converged,
            o.error_m * 1e3,
            o.iterations,
            sol.pose.angle(leg.hip_flexion).to_degrees(),
            sol.pose.angle(leg.knee_flexion).to_degrees(),
            sol.pose.angle(leg.ankle_dorsiflexion).to_degrees(),
        );
    }
    Ok(())
}

/// A simple straight walk: footprints `step` apart, the pelvis moving at constant speed with
/// a small vertical bob, the swing ankle on an arc; both legs solved every frame by the
/// closed-form leg IK in the pelvis frame (SPEC B5's per-frame solve), arms swinging.
fn walk(body: &Body, steps: usize) -> Result<Motion, dhm::Error> {
    let s = body.skeleton();
    let d = body.dimensions();
    let step = 0.36 * d.stature_m; // ≈ 0.54 m for 1.50 m, 0.67 m for 1.85 m
    let frames_per_step = 33; // 0.55 s a step at 60 Hz
    let leg = s.thigh_length(Side::Left) + s.shank_length(Side::Left);
    let pelvis_z = d.ankle_height_m + (leg * leg - (step / 2.0) * (step / 2.0)).sqrt() - 0.01;
    let solver = TwoLinkLegIk::default();
    let mut motion = Motion::with_frame_rate(60.0);
    let footprint = |k: i64, side: Side| {
        DVec3::new(k as f64 * step, side.lateral_sign() * d.hip_width_m / 2.0, d.ankle_height_m)
    };
    for k in 0..steps as i64 {
        // Step k: the stance foot stands on footprint k; the swing foot travels from
        // footprint k − 1 to k + 1. Right foot on even footprints.
        let stance = if k % 2 == 0 { Side::Right } else { Side::Left };
        let swing = stance.opposite();
        for f in 0..frames_per_step {
            let phi = f as f64 / frames_per_step as f64;
            let mut pose = s.rest_pose();
            pose.root_position = DVec3::new(
                (k as f64 - 0.5 + phi) * step,
                0.0,
                pelvis_z + 0.008 * (1.0 - (2.0 * std::f64::consts::PI * phi).cos()),
            );
            let smooth = phi * phi * (3.0 - 2.0 * phi);
            let from = footprint(k - 1, swing);
            let to = footprint(k + 1, swing);
            let mut swing_ankle = from.lerp(to, smooth);
            swing_ankle.z += 0.06 * (std::f64::consts::PI * phi).sin();
            let inv = pose.root_frame().inverse();
            solver.solve_ankle_in_pelvis(
                s,
                &mut pose,
                stance,
                inv.transform_point3(footprint(k, stance)),
            );
            solver.solve_ankle_in_pelvis(s, &mut pose, swing, inv.transform_point3(swing_ankle));
            // arms swing opposite to the legs; elbows slightly bent
            let swing_fwd = (smooth - 0.5) * 2.0; // −1 → +1 over the step
            let (arm_with_swing, arm_with_stance) = match swing {
                Side::Right => (Dof::LeftShoulderFlexion, Dof::RightShoulderFlexion),
                Side::Left => (Dof::RightShoulderFlexion, Dof::LeftShoulderFlexion),
            };
            pose.set_angle(arm_with_swing, (15.0 * swing_fwd).to_radians());
            pose.set_angle(arm_with_stance, (-15.0 * swing_fwd).to_radians());
            pose.set_angle(Dof::RightElbowFlexion, 20f64.to_radians());
            pose.set_angle(Dof::LeftElbowFlexion, 20f64.to_radians());
            s.clamp_to_limits(&mut pose);
            motion.poses.push(pose);
        }
    }
    Ok(motion)
}

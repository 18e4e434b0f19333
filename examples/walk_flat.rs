//! Tutorial: the digital human walks, step by step (SPEC B1–B5), across the floor of a
//! synthetic scanned office: from the entrance along the corridor and through a door to the
//! centre of a room — an L-shaped target trajectory built from the building's ground truth.
//!
//! 1. Scan the reference office (`pointenv::synth::office`) and build the environment model.
//! 2. Build a body (stature, sex) and a walker with the bundled gait keyframes (Schwartz et
//!    al. 2008 legs and pelvis, motion-captured trunk and arms) at a walking speed.
//! 3. Walk: every step searches a foothold on the scanned walk surfaces, solves the heel-
//!    strike posture by CCD-IK, builds the spline curves and the 100 frames of the step.
//! 4. Write the motion as BVH (Blender: File → Import → Motion Capture, default settings)
//!    and print the walk's summary as JSON.
//!
//! Run: `cargo run --release --example walk_flat -- [--points N] [--stature M] [--sex f|m]
//! [--speed free|slow|…] [--out DIR]` (defaults: 1 500 000 points, 1.70 m, female, free,
//! `out/`).

use std::path::PathBuf;
use std::time::Instant;

use dhm::bvh::{self, BvhOptions};
use dhm::{Body, Sex};
use gait::{Speed, WalkOptions, Walker};
use glam::DVec3;
use pointenv::EnvironmentBuilder;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut points = 1_500_000usize;
    let mut stature = 1.70;
    let mut sex = Sex::Female;
    let mut speed = Speed::Free;
    let mut out_dir = PathBuf::from("out");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--points" => points = value()?.parse()?,
            "--stature" => stature = value()?.parse()?,
            "--sex" => {
                sex = match value()?.as_str() {
                    "f" | "female" => Sex::Female,
                    "m" | "male" => Sex::Male,
                    other => return Err(format!("unknown sex `{other}`").into()),
                }
            }
            "--speed" => {
                let v = value()?;
                speed = Speed::from_name(&v).ok_or(format!("unknown speed `{v}`"))?;
            }
            "--out" => out_dir = PathBuf::from(value()?),
            "-h" | "--help" => {
                println!(
                    "usage: walk_flat [--points N] [--stature M] [--sex f|m] [--speed S] [--out DIR]"
                );
                return Ok(());
            }
            other => return Err(format!("unknown argument `{other}`").into()),
        }
    }

    // 1. The scanned office and its environment model.
    let t = Instant::now();
    let (cloud, truth) = pointenv::synth::office(points, 7)?;
    let model = EnvironmentBuilder::default().build(&cloud)?;
    println!(
        "office: {} points scanned, {} walk regions, model in {:.2} s",
        cloud.len(),
        model.regions().len(),
        t.elapsed().as_secs_f64()
    );

    // The target trajectory S^0: entrance → along the corridor → the door of room_s1 → the
    // room's centre: an L, a right turn of 90° into the door, its corner cut by 0.8 m as a
    // person would (the walker turns at most 40° a step).
    let place = |name: &str| {
        truth
            .places
            .get(name)
            .map(|p| DVec3::from_array(*p))
            .ok_or(format!("the office has no place `{name}`"))
    };
    let door = truth
        .doors
        .iter()
        .find(|d| d.name == "room_s1")
        .map(|d| DVec3::from_array(d.centre))
        .ok_or("the office has no door `room_s1`")?;
    let (entrance, corridor_y, room) =
        (place("entrance")?, place("corridor_g")?.y, place("room_s1")?);
    let trajectory = [
        entrance,
        DVec3::new(door.x - 0.8, corridor_y, entrance.z),
        DVec3::new(door.x, corridor_y - 0.6, entrance.z),
        door,
        room,
    ];

    // 2. The body and its walker.
    let body = Body::new(stature, sex, None)?;
    let walker = Walker::with_bundled(body, speed)?;
    let p = walker.gait();
    println!(
        "walker: {stature:.2} m {sex:?}, {speed:?}: step {:.2} m, {:.2} s a step, {:.2} m/s",
        p.step_length(),
        p.step_duration(),
        p.walking_speed()
    );

    // 3. The walk.
    let walk = walker.walk(&model, &trajectory, &WalkOptions::default())?;
    let summary = walk.summary();
    println!(
        "walk: reached {}, {} steps, {:.2} m in {:.1} s simulated, max turn {:.1}°; {:.2} ms a step",
        summary.reached,
        summary.steps,
        summary.path_length_m,
        summary.walk_time_s,
        summary.max_turn_deg,
        1e3 * walk.step_time_s / summary.steps.max(1) as f64
    );
    if let Some(stop) = &summary.stop {
        println!("stopped: {stop:?}");
    }

    // 4. BVH and the summary.
    std::fs::create_dir_all(&out_dir)?;
    let bvh_path = out_dir.join("walk_flat.bvh");
    bvh::write_bvh_file(walker.body().skeleton(), &walk.motion, &BvhOptions::default(), &bvh_path)?;
    let json_path = out_dir.join("walk_flat.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&summary)?)?;
    println!(
        "wrote {} ({} frames at {:.1} fps) and {}",
        bvh_path.display(),
        walk.motion.poses.len(),
        1.0 / walk.motion.frame_time_s,
        json_path.display()
    );
    println!("{}", serde_json::to_string(&summary.seconds)?);
    Ok(())
}

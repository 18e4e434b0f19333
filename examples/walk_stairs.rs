//! Tutorial: the digital human walks up and down the stair of a synthetic scanned office,
//! and up its long ramp (issue 7: stairs and slopes), each walk written as a BVH and as stick
//! pictures (side views of the body over the scanned surface's profile).
//!
//! 1. Scan the reference office (`pointenv::synth::office`) and build the environment model.
//! 2. Build the route graph G_N with the model's stairs and plan each route with the adult
//!    profile: `stair_bottom` → `stair_top`, back down, and `ramp_bottom` → `ramp_top`.
//! 3. Walk each target trajectory S^0 with a 1.70 m man at free speed; print the steps, the
//!    stair steps, whether the goal was reached and the smallest toe clearance over the
//!    nosings.
//! 4. Write `out/walk_stairs/<walk>.bvh`, `<walk>_NN.png` (one picture every few steps: five
//!    poses of one step over the surface) and `<walk>.json` (the walk's summary).
//!
//! Run: `cargo run --release --example walk_stairs -- [--points N] [--seed S] [--out DIR]`
//! (defaults: 3 000 000 points, seed 7, `out/walk_stairs`). Fewer points leave the scan's
//! treads sparse, and the route may then go by the ramp instead of the stair: the example
//! says so when it does.

use std::path::{Path, PathBuf};
use std::time::Instant;

use dhm::{Body, Pose, Sex};
use gait::{Speed, Walk, WalkOptions, Walker};
use glam::{DVec2, DVec3};
use pointenv::{EnvironmentBuilder, EnvironmentModel};
use routegraph::{plan_route, GraphParams, PlanOptions, RouteGraph, RouteProfile};

/// A stick picture every this many steps.
const STEPS_PER_PICTURE: usize = 3;
/// Frames of a step drawn in its picture (of 100): early, mid and late swing, heel strike.
const PICTURE_FRAMES: [usize; 5] = [20, 40, 60, 80, 100];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut points = 3_000_000usize;
    let mut seed = 7u64;
    let mut out_dir = PathBuf::from("out/walk_stairs");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--points" => points = value()?.parse()?,
            "--seed" => seed = value()?.parse()?,
            "--out" => out_dir = PathBuf::from(value()?),
            "-h" | "--help" => {
                println!("usage: walk_stairs [--points N] [--seed S] [--out DIR]");
                return Ok(());
            }
            other => return Err(format!("unknown argument `{other}`").into()),
        }
    }
    std::fs::create_dir_all(&out_dir)?;

    // 1. The scanned office and its environment model.
    let t = Instant::now();
    let (cloud, truth) = pointenv::synth::office(points, seed)?;
    let model = EnvironmentBuilder::default().build(&cloud)?;
    println!(
        "office: {} points, {} walk regions, {} stairs, model in {:.2} s",
        cloud.len(),
        model.regions().len(),
        model.stairs().len(),
        t.elapsed().as_secs_f64()
    );

    // 2. The route graph, with the stairs the model found.
    let t = Instant::now();
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build(&model, &params)?;
    println!("route graph in {:.2} s", t.elapsed().as_secs_f64());
    let place = |name: &str| {
        truth
            .places
            .get(name)
            .map(|p| DVec3::from_array(*p))
            .ok_or(format!("the office has no place `{name}`"))
    };

    // 3. The walker: a 1.70 m man at free speed, the bundled keyframes.
    let walker = Walker::with_bundled(Body::new(1.70, Sex::Male, None)?, Speed::Free)?;
    let options =
        WalkOptions { step_scales: vec![1.0, 0.8, 0.6, 0.4, 0.25, 0.15], ..WalkOptions::default() };
    // Up the ramp the walker avoids steps (the stair beside it is shorter).
    let step_free =
        RouteProfile { name: "adult, no steps".into(), max_step_m: 0.0, ..RouteProfile::adult() };
    let walks = [
        ("stair_up", "stair_bottom", "stair_top", RouteProfile::adult()),
        ("stair_down", "stair_top", "stair_bottom", RouteProfile::adult()),
        ("ramp_up", "ramp_bottom", "ramp_top", step_free),
    ];
    for (name, from, to, route_profile) in walks {
        let planned = plan_route(
            &model,
            &graph,
            place(from)?,
            place(to)?,
            &route_profile,
            &PlanOptions::default(),
        );
        // a route the model cannot give (a place off its surfaces) is reported, not fatal
        let plan = match planned {
            Ok(plan) => plan,
            Err(e) => {
                println!("{name}: no route {from} → {to}: {e}");
                continue;
            }
        };
        let r = &plan.route;
        let by = if r.steps_up + r.steps_down > 0 { "the stair" } else { "no step (a ramp?)" };
        println!(
            "{name}: route {from} → {to}: {:.1} m, rise {:+.2} m, {} steps up, {} down: by {by}",
            r.length_m, r.rise_m, r.steps_up, r.steps_down
        );
        let t = Instant::now();
        let walk = walker.walk(&model, &plan.trajectory.points, &options)?;
        report(name, &walk, t.elapsed().as_secs_f64());
        // 4. BVH, stick pictures, summary.
        let bvh = out_dir.join(format!("{name}.bvh"));
        dhm::bvh::write_bvh_file(
            walker.body().skeleton(),
            &walk.motion,
            &Default::default(),
            &bvh,
        )?;
        let pictures = write_pictures(&out_dir, name, walker.body(), &walk, &model)?;
        let json = out_dir.join(format!("{name}.json"));
        std::fs::write(&json, serde_json::to_string_pretty(&walk.summary())?)?;
        println!("  wrote {} , {} pictures, {}", bvh.display(), pictures, json.display());
    }
    Ok(())
}

/// Prints a walk's figures.
fn report(name: &str, walk: &Walk, seconds: f64) {
    let stair_steps = walk.steps.iter().filter(|s| s.stair.is_some()).count();
    let toe = |c: Option<f64>| c.map_or("—".to_string(), |c| format!("{:.1} cm", 100.0 * c));
    println!(
        "  {name}: {} steps ({} on the stair), reached: {}, min toe clearance over nosings {}, \
         over the floor {}, {:.1} ms to compute",
        walk.steps.len(),
        stair_steps,
        walk.reached,
        toe(walk.min_toe_clearance_stair()),
        toe(walk.min_toe_clearance_level()),
        1e3 * seconds
    );
    if let Some(stop) = &walk.stop {
        println!("  stopped: {stop:?}");
    }
}

/// One side view every [`STEPS_PER_PICTURE`] steps: [`PICTURE_FRAMES`] of that step, seen
/// across its walking direction. Returns how many were written.
fn write_pictures(
    dir: &Path,
    name: &str,
    body: &Body,
    walk: &Walk,
    model: &EnvironmentModel,
) -> Result<usize, Box<dyn std::error::Error>> {
    let mut written = 0;
    for k in (0..walk.steps.len()).step_by(STEPS_PER_PICTURE) {
        // frames of step k: motion.poses[1 + 100 k ..= 100 (k + 1)]
        let poses: Vec<&Pose> =
            PICTURE_FRAMES.iter().map(|&i| &walk.motion.poses[100 * k + i]).collect();
        let (a, b) = (poses[0].root_position, poses[poses.len() - 1].root_position);
        let heading = (b - a).truncate();
        let heading = if heading.length() > 1e-6 { heading } else { DVec2::X };
        let path = dir.join(format!("{name}_{written:02}.png"));
        scanwalk::stick::write_side_view(&path, body, &poses, heading, model)?;
        written += 1;
    }
    Ok(written)
}

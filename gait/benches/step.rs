//! Speed of one step (SPEC: the paper took 160 ms for a step of 100 frames; the target here
//! is 2 ms): the whole step B2–B5, and B2 (turn, probe, foothold search) and B3 (the target
//! posture by CCD-IK) alone, in steady straight walking and in a 30° turn, on a floor of
//! points on a 2 cm grid and on an environment model built from a scanned-like flat floor.
//!
//! Run: `CARGO_TARGET_DIR=/work/target-b cargo bench -p gait --bench step`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use dhm::{Body, Sex, Side};
use gait::testing::{GridFloor, PlanSurface, ProfileSurface, StairShape, Turn};
use gait::{MostPoints, StepOutcome, WalkOptions, WalkState, Walker};
use glam::DVec3;
use pointenv::{EnvironmentBuilder, PointCloud, WalkSurface};

/// A walker after a few straight steps along +X, and the state it is in.
fn steady(walker: &Walker, surface: &dyn WalkSurface, opts: &WalkOptions) -> WalkState {
    let mut state = walker.start(surface, DVec3::ZERO, 0.0, Side::Right, opts).expect("start");
    for _ in 0..4 {
        let target = state.pose.root_position + DVec3::new(3.0, 0.0, 0.0);
        match walker.step(surface, &MostPoints::default(), &state, target, opts).expect("step") {
            StepOutcome::Stepped(s) => state = walker.advance(&state, &s),
            StepOutcome::Stopped(r) => panic!("stopped: {r:?}"),
        }
    }
    state
}

fn bench(c: &mut Criterion) {
    let body = Body::new(1.70, Sex::Female, None).expect("body");
    let walker = Walker::with_bundled(body, gait::Speed::Free).expect("walker");
    let opts = WalkOptions::default();
    let rule = MostPoints::default();

    // A scanned-like flat floor, 12 × 4 m at 2 cm, as an environment model.
    let mut pts = Vec::new();
    for i in 0..=600 {
        for j in 0..=200 {
            pts.push(DVec3::new(-2.0 + i as f64 * 0.02, -2.0 + j as f64 * 0.02, 0.0));
        }
    }
    let model =
        EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).expect("model");

    // an endless floor of points every 2 cm at z = 0, queried exactly
    let grid = GridFloor::open(0.0);
    let surfaces: [(&str, &dyn WalkSurface); 2] = [("grid", &grid), ("model", &model)];
    for (name, surface) in surfaces {
        let state = steady(&walker, surface, &opts);
        let ahead = state.pose.root_position + DVec3::new(3.0, 0.0, 0.0);
        let left = {
            let a = state.heading_rad + 30f64.to_radians();
            state.pose.root_position + 3.0 * DVec3::new(a.cos(), a.sin(), 0.0)
        };
        let mut g = c.benchmark_group(format!("step/{name}"));
        for (case, target) in [("straight", ahead), ("turn30", left)] {
            g.bench_function(format!("b2_b5_100_frames/{case}"), |b| {
                b.iter(|| walker.step(surface, &rule, black_box(&state), target, &opts))
            });
            g.bench_function(format!("b2_foothold/{case}"), |b| {
                b.iter(|| walker.foothold(surface, &rule, black_box(&state), target, 1.0, &opts))
            });
            let search =
                walker.foothold(surface, &rule, &state, target, 1.0, &opts).expect("search");
            g.bench_function(format!("b3_target_posture/{case}"), |b| {
                b.iter(|| walker.target_posture(black_box(&state), &search, &opts))
            });
        }
        g.finish();
    }

    // Issue 7: a stair step (up and down, 0.17 m risers, 0.28 m goings) against a flat step,
    // all on the exact analytic surfaces of `gait::testing`, in one group.
    // Issue 11: a steep short stair (0.23 m risers, 0.15 m goings: shorter than the foot) up
    // and down, with the adult's own step (0.275 m plus the 1 cm tolerance).
    let mut g = c.benchmark_group("step/stair_vs_flat");
    let flat = ProfileSurface::flat();
    let stair = ProfileSurface::stair(0.17, 0.28, 8);
    let (top_x, top_z) = stair.top();
    let steep = ProfileSurface::stair(0.23, 0.15, 8);
    let (steep_x, steep_z) = steep.top();
    let back = std::f64::consts::PI;
    let cases: [(&str, &ProfileSurface, DVec3, DVec3, f64); 5] = [
        ("flat", &flat, DVec3::new(-2.0, 0.0, 0.0), DVec3::new(6.0, 0.0, 0.0), 0.0),
        ("stair_up", &stair, DVec3::new(-1.5, 0.0, 0.0), DVec3::new(top_x + 1.5, 0.0, top_z), 0.0),
        (
            "stair_down",
            &stair,
            DVec3::new(top_x + 1.5, 0.0, top_z),
            DVec3::new(-1.5, 0.0, 0.0),
            back,
        ),
        (
            "steep_up",
            &steep,
            DVec3::new(-1.5, 0.0, 0.0),
            DVec3::new(steep_x + 1.5, 0.0, steep_z),
            0.0,
        ),
        (
            "steep_down",
            &steep,
            DVec3::new(steep_x + 1.5, 0.0, steep_z),
            DVec3::new(-1.5, 0.0, 0.0),
            back,
        ),
    ];
    let adult_opts =
        WalkOptions { max_step_height_m: 0.285, comfortable_riser_m: 0.285, ..opts.clone() };
    for (name, surface, from, to, heading) in cases {
        let opts = if name.starts_with("steep") { adult_opts.clone() } else { opts.clone() };
        // walk until the next step is a stair step (or 4 steps on the flat)
        let mut state = walker.start(surface, from, heading, Side::Right, &opts).expect("start");
        for _ in 0..12 {
            let search = walker.foothold(surface, &rule, &state, to, 1.0, &opts).expect("b2");
            if name != "flat" && search.stair.is_some() && state.steps >= 2 {
                break;
            }
            if name == "flat" && state.steps >= 4 {
                break;
            }
            match walker.step(surface, &rule, &state, to, &opts).expect("step") {
                StepOutcome::Stepped(s) => state = walker.advance(&state, &s),
                StepOutcome::Stopped(r) => panic!("{name}: stopped: {r:?}"),
            }
        }
        g.bench_function(format!("b2_b5_100_frames/{name}"), |b| {
            b.iter(|| walker.step(surface, &rule, black_box(&state), to, &opts))
        });
    }
    // The turn on an L stair's quarter landing (0.17 m risers, 0.28 m goings, 0.9 m wide):
    // the first step from the landing onto the second flight.
    let l = PlanSurface::stair(StairShape::L, 0.17, 0.28, [5, 5], 0.9, Turn::Left);
    let line = l.walking_line(0.45);
    let landing_z = 5.0 * 0.17;
    let mut state = walker.start(&l, line[0], 0.0, Side::Right, &adult_opts).expect("start");
    for _ in 0..20 {
        if (state.stance_heel.z - landing_z).abs() < 0.01 {
            break;
        }
        match walker.step(&l, &rule, &state, line[1], &adult_opts).expect("step") {
            StepOutcome::Stepped(s) => state = walker.advance(&state, &s),
            StepOutcome::Stopped(r) => panic!("l landing: stopped: {r:?}"),
        }
    }
    g.bench_function("b2_b5_100_frames/l_landing_turn", |b| {
        b.iter(|| walker.step(&l, &rule, black_box(&state), line[2], &adult_opts))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

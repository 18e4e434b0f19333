//! Speed of the hot paths: whole-body FK, two-link leg IK, CCD-IK from a heel-strike
//! keyframe to a typical next-heel target.
//!
//! Run: `CARGO_TARGET_DIR=/work/target-dhm cargo bench -p dhm` (goals: CCD ≤ 20 µs median,
//! two-link < 100 ns, FK < 2 µs).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use dhm::{
    Body, CcdIk, FootPoint, IkGoal, IkSolver, Pose, Sex, Side, TwoLinkLegIk, WorldTransforms,
};
use glam::DVec3;

fn body() -> Body {
    Body::new(1.77, Sex::Male, None).expect("valid body")
}

fn fk(c: &mut Criterion) {
    let body = body();
    let s = body.skeleton();
    let pose = Pose::gait_heel_strike(s, Side::Right);
    let mut world = WorldTransforms::default();
    c.bench_function("fk/whole_body", |b| {
        b.iter(|| {
            s.forward_kinematics(black_box(&pose), &mut world);
            black_box(world.heel(Side::Right))
        })
    });
}

fn two_link(c: &mut Criterion) {
    let body = body();
    let s = body.skeleton();
    let mut pose = Pose::gait_heel_strike(s, Side::Right);
    let mut world = WorldTransforms::default();
    s.forward_kinematics(&pose, &mut world);
    let pelvis = pose.root_frame().inverse();
    // the swing ankle 6 cm forward and 4 cm up of the keyframe's, pelvis frame
    let target = pelvis.transform_point3(world.ankle(Side::Right)) + DVec3::new(-0.06, 0.0, 0.04);
    let solver = TwoLinkLegIk::default();
    let out = solver.solve_ankle_in_pelvis(s, &mut pose, Side::Right, target);
    assert!(out.reachable && out.error_m < 1e-9, "{out:?}");
    c.bench_function("two_link/ankle_in_pelvis", |b| {
        b.iter(|| {
            black_box(solver.solve_ankle_in_pelvis(s, &mut pose, Side::Right, black_box(target)))
        })
    });
    c.bench_function("two_link/heel_in_pelvis", |b| {
        b.iter(|| {
            black_box(solver.solve_in_pelvis(
                s,
                &mut pose,
                Side::Right,
                FootPoint::Heel,
                black_box(target),
            ))
        })
    });
}

fn ccd(c: &mut Criterion) {
    let body = body();
    let s = body.skeleton();
    let start = Pose::gait_heel_strike(s, Side::Right);
    let mut world = WorldTransforms::default();
    s.forward_kinematics(&start, &mut world);
    let heel = world.heel(Side::Right);
    // Typical next-heel targets on the floor, 3–8 cm from where the keyframe puts the heel.
    let floor = |dx: f64, dy: f64| DVec3::new(heel.x + dx, heel.y + dy, 0.0);
    let method_targets = [
        ("5cm_longer", floor(0.05, 0.0)),
        ("8cm_longer_2cm_out", floor(0.08, -0.02)),
        ("4cm_shorter_2cm_in", floor(-0.04, 0.02)),
        ("3cm_out", floor(0.0, -0.03)),
    ];
    let method = CcdIk::method();
    let mut group = c.benchmark_group("ccd");
    group.measurement_time(Duration::from_secs(4)).sample_size(60);
    for (name, target) in method_targets {
        let goal = IkGoal::heel(Side::Right, target);
        let sol = method.solve(s, &start, &goal).expect("valid");
        assert!(sol.outcome.converged, "{name}: {:?}", sol.outcome);
        group.bench_function(format!("method/{name}"), |b| {
            b.iter(|| black_box(method.solve(s, black_box(&start), black_box(&goal))))
        });
    }
    // The price of an unreachable target (every restart runs): 1 m beyond the keyframe heel.
    let far = IkGoal::heel(Side::Right, heel + DVec3::new(1.0, 0.0, 0.0));
    group.bench_function("method/unreachable_1m", |b| {
        b.iter(|| black_box(method.solve(s, black_box(&start), black_box(&far))))
    });
    // Pelvis fixed, no symmetry: the swing heel 5 cm forward and 3 cm up (a step over a
    // small obstacle), and 4 cm up and 3 cm out.
    let free = CcdIk::default();
    for (name, off) in [
        ("5cm_fwd_3cm_up", DVec3::new(0.05, 0.0, 0.03)),
        ("4cm_up_3cm_out", DVec3::new(0.0, -0.03, 0.04)),
    ] {
        let goal = IkGoal::heel(Side::Right, heel + off);
        let sol = free.solve(s, &start, &goal).expect("valid");
        assert!(sol.outcome.converged, "{name}: {:?}", sol.outcome);
        group.bench_function(format!("pelvis_fixed/{name}"), |b| {
            b.iter(|| black_box(free.solve(s, black_box(&start), black_box(&goal))))
        });
    }
    group.finish();
}

criterion_group!(benches, fk, two_link, ccd);
criterion_main!(benches);

//! Routes on maps of exactly known geometry, against their true shortest walkable paths,
//! free widths, doors, stairs and ramps.

mod common;

use common::{corridor, l_corridor, stair_hall, stair_top_x, two_rooms, BoxWorld, Floor};
use glam::{DVec2, DVec3};
use pointenv::WalkSurface;
use routegraph::{
    plan_route, EdgeKind, Error, GraphParams, Plan, PlanOptions, RouteGraph, RouteProfile,
};

fn graph(w: &BoxWorld) -> RouteGraph {
    RouteGraph::build(w, &GraphParams::default()).expect("graph")
}

fn plan(w: &BoxWorld, g: &RouteGraph, a: DVec3, b: DVec3, p: &RouteProfile) -> Result<Plan, Error> {
    plan_route(w, g, a, b, p, &PlanOptions::default())
}

/// Length of the shortest path from `s` to `t` for a body of half-width `r` around one
/// convex corner `c` that the path turns left around (counter-clockwise about `c`).
fn around_corner(s: DVec2, c: DVec2, t: DVec2, r: f64) -> f64 {
    let ang = |v: DVec2| v.y.atan2(v.x);
    let (ds, dt) = (s.distance(c), t.distance(c));
    let (bs, bt) = ((r / ds).acos(), (r / dt).acos());
    let phi_s = ang(s - c) + bs;
    let phi_t = ang(t - c) - bt;
    let mut arc = phi_t - phi_s;
    while arc < 0.0 {
        arc += std::f64::consts::TAU;
    }
    (ds * ds - r * r).sqrt() + (dt * dt - r * r).sqrt() + r * arc
}

#[test]
fn a_straight_corridor_is_walked_straight_along_its_middle() {
    for width in [2.0, 1.2, 0.9] {
        let w = corridor(20.0, width);
        let g = graph(&w);
        let (a, b) = (DVec3::new(1.0, width / 2.0, 0.0), DVec3::new(19.0, width / 2.0, 0.0));
        let p = plan(&w, &g, a, b, &RouteProfile::adult()).expect("route");
        let truth = 18.0;
        assert!((p.route.length_m - truth).abs() / truth < 0.03, "{width}: {}", p.route.length_m);
        let s = p.summary();
        let len = s.length_m.unwrap();
        assert!((len - truth).abs() / truth < 0.01, "{width}: trajectory {len}");
        // Free half-width: the corridor's, to 2 cm, along the trajectory; along the nodes
        // too where the corridor is narrow (nodes move to the middle of narrow places).
        let half = (width / 2.0).min(g.params().max_radius_m);
        let m = s.min_clearance_m.unwrap();
        assert!((m - half).abs() <= 0.02, "{width}: trajectory clearance {m} vs {half}");
        if half < g.params().wide_m {
            let r = p.route.min_clearance_m;
            assert!((r - half).abs() <= 0.02, "{width}: route clearance {r} vs {half}");
        }
        assert_eq!((p.route.steps_up, p.route.steps_down), (0, 0));
    }
}

#[test]
fn an_l_corridor_route_is_within_a_few_percent_of_the_true_shortest_path() {
    let width = 1.2;
    let w = l_corridor(10.0, 10.0, width);
    let g = graph(&w);
    let (s, t) = (DVec2::new(1.0, 0.6), DVec2::new(9.4, 9.0));
    let corner = DVec2::new(10.0 - width, width);
    for profile in [RouteProfile::adult(), RouteProfile::wheelchair()] {
        let r = profile.half_width_m;
        let truth = around_corner(s, corner, t, r);
        let p = plan(&w, &g, s.extend(0.0), t.extend(0.0), &profile).expect("route");
        let route = p.route.length_m;
        let traj = p.trajectory.length_m();
        assert!(
            route >= truth - 0.02 && route <= truth * 1.05,
            "{}: route {route} vs {truth}",
            profile.name
        );
        assert!(
            traj >= truth - 0.05 && traj <= truth * 1.03,
            "{}: trajectory {traj} vs {truth}",
            profile.name
        );
        // The body never comes nearer the walls than its half-width.
        let m = p.trajectory.min_clearance_m();
        assert!(m >= r - 0.01, "{}: clearance {m}", profile.name);
    }
}

#[test]
fn the_trajectory_keeps_its_margin_off_the_walls_where_the_way_allows() {
    // L corridors from just wider than the body to wide: S^0 keeps the half-width plus the
    // margin where there is room, and where there is not, half the slack (the middle half
    // of the way); never less than the half-width.
    let margin = routegraph::DEFAULT_MARGIN_M;
    for width in [0.7, 0.9, 1.2, 1.6, 2.4] {
        let w = l_corridor(8.0, 8.0, width);
        let g = graph(&w);
        let (s, t) = (DVec2::new(0.6, width / 2.0), DVec2::new(8.0 - width / 2.0, 7.4));
        for profile in [RouteProfile::adult(), RouteProfile::wheelchair()] {
            let r = profile.half_width_m;
            if width / 2.0 < r + 0.02 {
                continue;
            }
            let p = plan(&w, &g, s.extend(0.0), t.extend(0.0), &profile).expect("route");
            let slack = width / 2.0 - r;
            let want = r + margin.min(0.5 * slack);
            // the lattice and the discs' polygon approximation cost up to ~3 cm
            // Along the legs, away from the inner corner: the route's nodes there have the
            // corridor's clearance, and the line keeps its margin. (At the corner the route
            // itself hugs it, nodes just wider than the body, and the line keeps half
            // their slack.)
            let corner = DVec2::new(8.0 - width, width);
            for (q, &c) in p.trajectory.points.iter().zip(&p.trajectory.clearance_m) {
                let (q, far) = (q.truncate(), 1.0 + width);
                let on_leg = q.distance(corner) > far && q.distance(s) > 0.5 && q.distance(t) > 0.5;
                assert!(
                    !on_leg || c >= want - 0.03,
                    "{} in {width} m: clearance {c} at {q}, want {want}",
                    profile.name
                );
            }
            let m = p.trajectory.min_clearance_m();
            assert!(m >= r - 0.01, "{} in {width} m: clearance {m} < half-width", profile.name);
        }
    }
}

#[test]
fn disc_radius_keeps_the_margin_or_the_middle_half() {
    use routegraph::disc_radius;
    for &w in &[0.2, 0.275, 0.4] {
        for &margin in &[0.0, 0.1, 0.15, 0.3] {
            for k in 0..100 {
                let radius = k as f64 * 0.02;
                let rho = disc_radius(radius, w, margin);
                let slack = (radius - w).max(0.0);
                assert!(rho >= 0.0 && rho <= slack + 1e-12, "{radius} {w} {margin}: {rho}");
                assert!(rho >= 0.5 * slack - 1e-12, "{radius} {w} {margin}: {rho}");
                if radius >= w && slack >= 2.0 * margin {
                    assert!((rho - (radius - w - margin)).abs() < 1e-12);
                }
            }
        }
    }
}

#[test]
fn a_door_narrower_than_the_body_blocks_it_and_a_wider_one_does_not() {
    let (a, b) = (DVec3::new(1.5, 1.5, 0.0), DVec3::new(6.5, 1.5, 0.0));
    // 0.75 m: the adult passes, the wheelchair (0.8 m) does not.
    let w = two_rooms(0.75);
    let g = graph(&w);
    let walker = plan(&w, &g, a, b, &RouteProfile::adult()).expect("adult through 0.75 m");
    assert!(
        (walker.route.min_clearance_m - 0.375).abs() <= 0.02,
        "{}",
        walker.route.min_clearance_m
    );
    match plan(&w, &g, a, b, &RouteProfile::wheelchair()) {
        Err(Error::NoRoute { start, goal, barrier, .. }) => {
            assert_ne!(start.id, goal.id);
            let barrier = barrier.expect("says what blocks");
            assert!(barrier.contains("narrower"), "{barrier}");
        }
        other => panic!("wheelchair through a 0.75 m door: {other:?}"),
    }
    // 0.85 m: both pass, whatever the lattice's offset from the door.
    for door in [0.85, 0.9] {
        let w = two_rooms(door);
        let g = graph(&w);
        let chair = plan(&w, &g, a, b, &RouteProfile::wheelchair()).expect("wheelchair through");
        assert!((chair.route.min_clearance_m - door / 2.0).abs() <= 0.02);
        assert!(chair.trajectory.min_clearance_m() >= 0.4 - 0.01);
    }
}

#[test]
fn a_walker_climbs_the_stair_tread_by_tread_and_a_wheelchair_takes_the_ramp() {
    let (risers, riser) = (5, 0.15);
    let w = stair_hall(risers, riser, Some(12.0));
    let g = graph(&w);
    let top = risers as f64 * riser;
    let (a, b) = (DVec3::new(8.0, 0.6, 0.0), DVec3::new(stair_top_x(risers) + 1.0, 0.6, top));
    let walker = plan(&w, &g, a, b, &RouteProfile::adult()).expect("walker");
    assert_eq!(walker.route.steps_up, risers, "a step edge per riser");
    assert!(walker.route.max_step_m <= 0.2 + 0.01);
    assert!((walker.route.rise_m - top).abs() < 1e-9);
    // Tread by tread: each step edge rises one riser.
    for &e in &walker.route.edges {
        let e = &g.edges()[e as usize];
        if e.kind == EdgeKind::Step {
            assert!((e.step_m - riser).abs() < 0.01, "step {}", e.step_m);
        }
    }
    let chair = plan(&w, &g, a, b, &RouteProfile::wheelchair()).expect("wheelchair");
    assert_eq!((chair.route.steps_up, chair.route.steps_down), (0, 0));
    assert!(chair.route.edges.iter().all(|&e| g.edges()[e as usize].kind != EdgeKind::Step));
    assert!(chair.route.max_grade <= 0.1);
    assert!(chair.route.length_m > walker.route.length_m + 5.0, "the long way round");
    // The walker's trajectory points are on the treads.
    for p in &walker.trajectory.points {
        let s = w.support(p.truncate(), p.z, 1e-6).expect("on a surface");
        assert!((s.z - p.z).abs() < 1e-9);
    }
}

#[test]
fn without_a_ramp_the_wheelchair_has_no_route_and_is_told_why() {
    let w = stair_hall(5, 0.15, None);
    let g = graph(&w);
    let (a, b) = (DVec3::new(8.0, 0.6, 0.0), DVec3::new(12.0, 3.0, 0.75));
    match plan(&w, &g, a, b, &RouteProfile::wheelchair()) {
        Err(e @ Error::NoRoute { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("5 steps"), "{msg}");
            assert!(msg.contains("component #"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    // Risers over the walker's step (0.27 m, plus the 1 cm tolerance) stop it too; the
    // graph keeps them (up to 0.3 m), for taller bodies.
    let w = stair_hall(3, 0.29, None);
    let g = graph(&w);
    assert!(g.edges().iter().any(|e| e.is_step() && e.step_m > 0.28));
    let b = DVec3::new(12.0, 3.0, 0.87);
    assert!(matches!(plan(&w, &g, a, b, &RouteProfile::adult()), Err(Error::NoRoute { .. })));
}

#[test]
fn a_ramp_too_steep_for_the_profile_is_refused() {
    // 1:8 is too steep for the wheelchair profile (1:10), not for a walker. The stair's
    // 0.35 m risers, beyond any body's step, are not in the graph at all.
    let w = stair_hall(2, 0.35, Some(8.0));
    let g = graph(&w);
    let (a, b) = (DVec3::new(1.0, 5.1, 0.0), DVec3::new(13.0, 5.1, 0.7));
    let walker = plan(&w, &g, a, b, &RouteProfile::adult()).expect("walker");
    assert!(walker.route.max_grade > 0.11 && walker.route.steps_up == 0);
    match plan(&w, &g, a, b, &RouteProfile::wheelchair()) {
        Err(Error::NoRoute { barrier: Some(b), .. }) => assert!(b.contains("too steep"), "{b}"),
        other => panic!("{other:?}"),
    }
    // With a stair of 0.15 m risers beside the ramp, a walker who minds slopes takes it.
    let w = stair_hall(4, 0.15, Some(8.0));
    let g = graph(&w);
    let gentle = plan(&w, &g, a, b, &RouteProfile::adult().with_max_grade(0.1));
    assert!(gentle.is_ok_and(|p| p.route.steps_up == 4), "took the stair instead");
}

#[test]
fn a_narrowness_penalty_prefers_the_wide_way() {
    // Two ways between the rooms: a 0.62 m gap straight ahead and a 0.75 m door further
    // round. The plain walker takes the gap; the one who minds narrowness goes round.
    let mut w = two_rooms(0.75);
    w.blocks.retain(|b| !(b.min.x == 4.0 && b.min.y == 0.0)); // open the south part...
    w.blocks.push(common::Block::new((4.0, 0.0, 0.0), (4.15, 0.19, 2.5)));
    w.blocks.push(common::Block::new((4.0, 0.81, 0.0), (4.15, 1.125, 2.5)));
    // ... leaving a 0.62 m gap (y 0.19–0.81) that the adult fits through.
    let g = graph(&w);
    let (a, b) = (DVec3::new(3.0, 0.5, 0.0), DVec3::new(5.0, 0.5, 0.0));
    let plain = plan(&w, &g, a, b, &RouteProfile::adult()).expect("plain");
    let careful = plan(&w, &g, a, b, &RouteProfile::adult().with_narrow_penalty(0.45, 20.0))
        .expect("careful");
    assert!(plain.route.min_clearance_m < careful.route.min_clearance_m);
    assert!(careful.route.length_m > plain.route.length_m);
}

/// A hall whose east part is a platform `rise` high, reached by a 1:8 ramp 1.2 m wide
/// with open sides (no wall, no kerb): the floor beside the ramp lies its full height below
/// its side.
fn open_ramp_hall(rise: f64) -> BoxWorld {
    let (x_ramp, x_top) = (10.0 - rise * 8.0, 10.0);
    let mut w = BoxWorld::default();
    w.floors.push(Floor::flat((0.0, 0.0), (x_ramp, 6.0), 0.0));
    w.floors.push(Floor::flat((x_ramp, 0.0), (x_top, 2.0), 0.0));
    w.floors.push(Floor::flat((x_ramp, 3.2), (x_top, 6.0), 0.0));
    w.floors.push(Floor::sloped((x_ramp, 2.0), (x_top, 3.2), 0.0, (1.0 / 8.0, 0.0)));
    w.floors.push(Floor::flat((x_top, 0.0), (14.0, 6.0), rise));
    w.walls_around((0.0, 0.0), (14.0, 6.0), 0.0, 0.2, rise + 2.5);
    w
}

#[test]
fn no_route_steps_off_a_ramps_open_side() {
    // Off a ramp's side the drop is no riser: it grows along the side, so no walk could be
    // held to one height. Whatever the profile steps, the way from the platform to the
    // floor beside the ramp goes down the ramp to its foot.
    for rise in [0.2, 0.3, 0.4] {
        let w = open_ramp_hall(rise);
        let g = graph(&w);
        let x_foot = 10.0 - rise * 8.0;
        let on_ramp = |p: DVec3| (2.0..=3.2).contains(&p.y) && p.x > x_foot && p.x < 10.0;
        let beside = |p: DVec3| p.x > x_foot && p.x < 10.0 && !(2.0..=3.2).contains(&p.y);
        for e in g.edges() {
            let (pa, pb) = (g.node(e.a).unwrap().position, g.node(e.b).unwrap().position);
            let across = (on_ramp(pa) && beside(pb)) || (on_ramp(pb) && beside(pa));
            assert!(
                !(across && e.is_step()),
                "{rise}: a step off the side: {e:?} {:?} {:?}",
                g.node(e.a),
                g.node(e.b)
            );
        }
        for max_step in [0.1, 0.21, 0.27] {
            let (a, b) = (DVec3::new(12.0, 4.5, rise), DVec3::new(9.5, 4.5, 0.0));
            let p = RouteProfile { max_step_m: max_step, ..RouteProfile::adult() };
            let plan = plan(&w, &g, a, b, &p).expect("route");
            if rise <= max_step {
                // straight down the platform's edge: a step, the way people take it
                assert_eq!(plan.route.steps_down, 1, "{rise} {max_step}");
                continue;
            }
            assert_eq!((plan.route.steps_up, plan.route.steps_down), (0, 0), "{rise} {max_step}");
            let lowest = plan.route.nodes.iter().map(|&n| g.node(n).unwrap().position.x);
            let lowest = lowest.fold(f64::INFINITY, f64::min);
            assert!(lowest < x_foot + 0.3, "{rise} {max_step}: left the ramp at x {lowest:.2}");
        }
    }
}

#[test]
fn the_trajectory_keeps_off_a_ramps_open_side_where_the_route_does() {
    // From the floor beside a ramp up to the platform it leads to: the route turns onto the
    // ramp at its foot; the taut line through the discs would cut that corner across the
    // ramp's side, where it stands a few centimetres above the floor.
    for (rise, y_from) in [(0.3, 4.5), (0.4, 4.0), (0.3, 0.8), (0.25, 1.2)] {
        let w = open_ramp_hall(rise);
        let g = graph(&w);
        let x_foot = 10.0 - rise * 8.0;
        let (a, b) = (DVec3::new(x_foot + 1.2, y_from, 0.0), DVec3::new(12.0, 2.6, rise));
        let p = RouteProfile { max_step_m: 0.0, ..RouteProfile::adult() };
        let plan = plan(&w, &g, a, b, &p).expect("route");
        let s0 = &plan.trajectory.points;
        for pair in s0.windows(2) {
            // the level change under the straight way between two points of S^0
            let heights: Vec<f64> = (0..=40)
                .filter_map(|i| {
                    let q = pair[0].lerp(pair[1], i as f64 / 40.0);
                    w.support(q.truncate(), q.z, 0.5).map(|s| s.z)
                })
                .collect();
            let jump = heights.windows(2).map(|h| (h[1] - h[0]).abs()).fold(0.0, f64::max);
            assert!(
                jump < 0.02,
                "{rise} {y_from}: {:.3} → {:.3} crosses {jump:.3}; route {:.3?}",
                pair[0],
                pair[1],
                plan.route.nodes.iter().map(|&n| g.node(n).unwrap().position).collect::<Vec<_>>()
            );
        }
    }
}

/// An open walled room `size` metres square.
fn open_room(size: f64) -> BoxWorld {
    let mut w =
        BoxWorld { floors: vec![Floor::flat((0.0, 0.0), (size, size), 0.0)], blocks: vec![] };
    w.walls_around((0.0, 0.0), (size, size), 0.0, 0.2, 2.5);
    w.blocks.push(common::Block::new((size, -0.2, 0.0), (size + 0.2, size + 0.2, 2.5)));
    w
}

/// The angle (degrees) between `a` and `b`.
fn angle_deg(a: DVec2, b: DVec2) -> f64 {
    a.angle_to(b).abs().to_degrees()
}

mod forwards {
    use super::*;
    use proptest::prelude::*;

    /// The walker's largest turn per step (`gait::WalkOptions::max_turn_rad`'s default, 40°):
    /// S^0's first segment must not ask for more to set off along the way.
    const TURN_DEG: f64 = 40.0;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// From any start between lattice nodes to any goal on an open floor, S^0 sets off
        /// towards the goal, not back to a node behind the start (issue 15's bug: from
        /// (0.5, 1.0) the second point was behind the start), and is about the straight
        /// line's length.
        #[test]
        fn s0_from_any_start_on_an_open_floor_goes_forwards(
            sx in 0.45f64..5.55, sy in 0.45f64..5.55,
            gx in 0.45f64..5.55, gy in 0.45f64..5.55,
            wheelchair in any::<bool>(),
        ) {
            let (s, t) = (DVec2::new(sx, sy), DVec2::new(gx, gy));
            prop_assume!(s.distance(t) > 1.5);
            let w = open_room(6.0);
            let g = graph(&w);
            let profile = if wheelchair { RouteProfile::wheelchair() } else { RouteProfile::adult() };
            let p = plan(&w, &g, s.extend(0.0), t.extend(0.0), &profile).expect("route");
            let pts: Vec<DVec2> = p.trajectory.points.iter().map(|q| q.truncate()).collect();
            prop_assert!(pts.len() >= 2);
            // Over the first and last 0.3 m (about a step: a few centimetres' hook onto an
            // end nearer a wall than the margin is the margin's, not a wrong way).
            let ahead = |along: &[DVec2], from: DVec2| {
                along.iter().find(|q| q.distance(from) >= 0.3).map_or(DVec2::ZERO, |&q| q - from)
            };
            let first = ahead(&pts, pts[0]);
            let off = angle_deg(first, t - s);
            prop_assert!(off <= TURN_DEG, "S^0 sets off {off:.0}° off the way from {s} to {t}: {:?}", &pts[..pts.len().min(4)]);
            let reversed: Vec<DVec2> = pts.iter().rev().copied().collect();
            let last = -ahead(&reversed, reversed[0]);
            let off = angle_deg(last, t - s);
            prop_assert!(off <= TURN_DEG, "S^0 arrives {off:.0}° off the way from {s} to {t}: {:?}", &pts[pts.len().saturating_sub(4)..]);
            // About the straight line: S^0 bends only to keep its margin off the walls
            // where an end is near one (at most 0.15 m out and back at each such end; a
            // wheelchair's start 0.71 m from one wall and goal 0.72 m from another took
            // 0.26 m for both). Away from the walls it is the straight line.
            let len = p.trajectory.length_m();
            let near_wall = |q: DVec2| q.min_element().min(6.0 - q.max_element()) < 0.9;
            let ends_near = f64::from(u8::from(near_wall(s)) + u8::from(near_wall(t)));
            let slack = 0.02 + 0.15 * ends_near;
            prop_assert!(len <= s.distance(t) * 1.02 + slack, "S^0 {len} m for {} m", s.distance(t));
        }
    }
}

//! The synthetic stair cases' ground truth is self-consistent and matches their geometry:
//! risers and goings as specified, treads tiling the walking line, places on the floors,
//! nothing depending on the +x direction; and their spec is validated.

use std::path::Path;

use glam::{DVec2, DVec3};
use pointenv::synth::{
    BuildingSpec, BuildingTruth, ScanOptions, Side, StairShape, StairSpec, SyntheticBuilding, Turn,
    Walls,
};
use pointenv::Error;

const SHAPES: [StairShape; 4] =
    [StairShape::Straight, StairShape::L, StairShape::U, StairShape::Winder];

fn building(spec: StairSpec) -> SyntheticBuilding {
    match SyntheticBuilding::stair_case(spec.clone()) {
        Ok(b) => b,
        Err(e) => panic!("{spec:?}: {e}"),
    }
}

/// The length of the polyline `line` inside the convex counter-clockwise `poly`.
fn length_inside(line: &[[f64; 2]], poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let mut total = 0.0;
    for w in line.windows(2) {
        let (a, b) = (DVec2::from(w[0]), DVec2::from(w[1]));
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for i in 0..n {
            let (p, q) = (DVec2::from(poly[i]), DVec2::from(poly[(i + 1) % n]));
            let out = DVec2::new(q.y - p.y, p.x - q.x);
            // out·(a + t (b − a) − p) ≤ 0
            let f0 = out.dot(a - p);
            let df = out.dot(b - a);
            if df.abs() < 1e-15 {
                if f0 > 1e-12 {
                    t1 = -1.0;
                }
                continue;
            }
            let t = -f0 / df;
            if df > 0.0 {
                t1 = t1.min(t);
            } else {
                t0 = t0.max(t);
            }
        }
        if t1 > t0 {
            total += (t1 - t0) * a.distance(b);
        }
    }
    total
}

fn line_length(line: &[[f64; 2]]) -> f64 {
    line.windows(2).map(|w| DVec2::from(w[0]).distance(DVec2::from(w[1]))).sum()
}

fn check_truth(b: &SyntheticBuilding, case: &str) {
    let t = b.truth();
    let s = &t.stair;
    let spec = t.spec.stair_case().expect("a stair case");
    let r = spec.riser_height();
    // Risers: as specified, summing to the rise.
    assert_eq!(s.riser_heights.len(), spec.riser_count() as usize, "{case}");
    assert!(s.riser_heights.iter().all(|h| (h - r).abs() < 1e-12), "{case}");
    let sum: f64 = s.riser_heights.iter().sum();
    assert!((sum - (s.top_z - s.bottom_z)).abs() < 1e-9, "{case}");
    // Treads and landings: one per riser but the last, at the heights the risers reach.
    assert_eq!(s.treads.len() + s.landings.len() + 1, s.riser_heights.len(), "{case}");
    let flight_risers: usize = s.flights.iter().map(|f| f.riser_heights.len()).sum();
    let winders = s.treads.iter().filter(|t| t.winder).count();
    assert_eq!(flight_risers + winders.saturating_sub(1), s.riser_heights.len(), "{case}");
    for f in &s.flights {
        assert_eq!(f.goings.len() + 1, f.riser_heights.len(), "{case}");
        for (j, &k) in f.treads.iter().enumerate() {
            let z = s.bottom_z + (f.first_riser + j + 1) as f64 * r;
            assert!((s.treads[k].z - z).abs() < 1e-9, "{case}: tread {k}");
            assert!(!s.treads[k].winder);
        }
        // Goings as specified, on the walking line.
        assert!(f.goings.iter().all(|g| (g - spec.going_m).abs() < 1e-9), "{case}: {f:?}");
        // Start and end: the flight's run, one going per tread.
        let run = DVec2::from([f.end[0], f.end[1]]) - DVec2::from([f.start[0], f.start[1]]);
        assert!((run.length() - f.goings.len() as f64 * spec.going_m).abs() < 1e-9, "{case}");
        assert!(f.goings.is_empty() || run.normalize().dot(DVec2::from(f.direction)) > 1.0 - 1e-12);
    }
    // Winders: the quarter turn's arc, shared equally.
    let offset = s.walking_line_offset.expect("offset");
    for tr in s.treads.iter().filter(|t| t.winder) {
        let g = offset * std::f64::consts::FRAC_PI_2 / f64::from(spec.winders);
        assert!((tr.going.expect("going") - g).abs() < 1e-9, "{case}: winder going");
    }
    // The treads and landings tile the walking line: each tread's share of it is its
    // going, and together with the landings they cover all of it. (The line follows arcs
    // by chords 1° apart, 3 µm short of a 0.26 m winder's going.)
    let line = &s.walking_line;
    let total = line_length(line);
    let mut covered = 0.0;
    for (k, tr) in s.treads.iter().enumerate() {
        let inside = length_inside(line, &tr.corners());
        let going = tr.going.expect("going");
        assert!((inside - going).abs() < 2e-5, "{case}: tread {k}: {inside} vs {going}");
        covered += inside;
    }
    for l in &s.landings {
        covered += length_inside(line, &l.polygon);
    }
    assert!((covered - total).abs() < 1e-6, "{case}: {covered} of {total} covered");
    // Every tread is a walk surface at its height, at its centroid.
    for (k, tr) in s.treads.iter().enumerate() {
        let c = tr.corners().iter().fold(DVec2::ZERO, |a, p| a + DVec2::from(*p))
            / tr.corners().len() as f64;
        let h = b.walk_surface_height(c.x, c.y, tr.z).expect("tread surface");
        assert!((h - tr.z).abs() < 1e-9, "{case}: tread {k}: {h} vs {}", tr.z);
    }
    // Places stand on the floors (and the landing).
    let bottom = t.place("bottom").expect("bottom");
    let top = t.place("top").expect("top");
    assert!((bottom[2] - s.bottom_z).abs() < 1e-12 && (top[2] - s.top_z).abs() < 1e-12);
    for (name, p) in &t.places {
        let h = b.walk_surface_height(p[0], p[1], p[2]).expect("a place on a surface");
        assert!((h - p[2]).abs() < 1e-9, "{case}: place {name}: {h} vs {}", p[2]);
        // Clear of every solid but the one it stands on.
        assert!(b.distance_to_surface(DVec3::new(p[0], p[1], p[2] + 0.5)) > 0.1, "{case}: {name}");
    }
    assert_eq!(t.place("landing").is_some(), !s.landings.is_empty(), "{case}");
    // Sides: left then right, walls as asked.
    assert_eq!(s.sides.len(), 2);
    assert_eq!((s.sides[0].side, s.sides[1].side), (Side::Left, Side::Right));
    assert_eq!(s.sides[0].wall, spec.walls.has(Side::Left), "{case}");
    assert_eq!(s.sides[1].wall, spec.walls.has(Side::Right), "{case}");
    // Stations stand above walk surfaces, clear of solids.
    for st in &t.stations {
        let [x, y, _] = st.position;
        let h = b.walk_surface_height(x, y, st.floor_z).expect("station floor");
        assert!((h - st.floor_z).abs() < 1e-9, "{case}: station {}", st.name);
        assert!(b.distance_to_surface(DVec3::from(st.position)) > 0.1, "{case}: {}", st.name);
    }
}

#[test]
fn every_shape_turn_and_wall_choice_is_consistent() {
    for shape in SHAPES {
        for turn in [Turn::Left, Turn::Right] {
            for walls in [Walls::None, Walls::Left, Walls::Right, Walls::Both] {
                for open_risers in [false, true] {
                    let spec = StairSpec {
                        shape,
                        turn,
                        walls,
                        open_risers,
                        risers: Some(13),
                        ..StairSpec::new(shape, 0.17, 0.28, 1.1)
                    };
                    let case = format!("{shape:?} {turn:?} {walls:?} open {open_risers}");
                    check_truth(&building(spec), &case);
                }
            }
        }
    }
}

#[test]
fn extreme_risers_goings_and_widths() {
    for shape in SHAPES {
        for (riser, going, width) in
            [(0.10, 0.15, 0.6), (0.23, 0.35, 1.6), (0.05, 0.5, 0.4), (0.3, 0.1, 3.0)]
        {
            let min = StairSpec { shape, ..StairSpec::default() }.min_risers();
            for risers in [min, 20] {
                let spec = StairSpec {
                    risers: Some(risers),
                    ..StairSpec::new(shape, riser, going, width)
                };
                check_truth(
                    &building(spec),
                    &format!("{shape:?} {riser} {going} {width} {risers}"),
                );
            }
        }
    }
}

#[test]
fn total_rise_gives_the_riser_count() {
    let spec = StairSpec { total_rise_m: Some(2.8), riser_m: 0.18, ..StairSpec::default() };
    let b = building(spec);
    let s = &b.truth().stair;
    assert_eq!(s.riser_heights.len(), 16);
    assert!((s.top_z - s.bottom_z - 2.8).abs() < 1e-12);
    check_truth(&b, "total rise 2.8");
}

#[test]
fn turned_and_moved_stairs_are_the_same_stair() {
    for shape in SHAPES {
        let base = StairSpec { shape, turn: Turn::Right, ..StairSpec::default() };
        let a = building(base.clone());
        for (deg, origin) in
            [(90.0, [3.0, -2.0, 1.5]), (-37.0, [100.0, 50.0, -4.0]), (180.0, [0.0; 3])]
        {
            let spec = StairSpec { rotation_deg: deg, origin, ..base.clone() };
            let b = building(spec);
            check_truth(&b, &format!("{shape:?} turned {deg}"));
            let (ta, tb) = (&a.truth().stair, &b.truth().stair);
            let (sin, cos) = f64::to_radians(deg).sin_cos();
            let map = |p: [f64; 3]| {
                [
                    cos * p[0] - sin * p[1] + origin[0],
                    sin * p[0] + cos * p[1] + origin[1],
                    p[2] + origin[2],
                ]
            };
            for name in a.truth().places.keys() {
                let (pa, pb) = (map(a.truth().places[name]), b.truth().places[name]);
                assert!(
                    DVec3::from(pa).distance(DVec3::from(pb)) < 1e-9,
                    "{shape:?} {deg}: {name}"
                );
            }
            assert_eq!(ta.treads.len(), tb.treads.len());
            for (x, y) in ta.treads.iter().zip(&tb.treads) {
                assert!((x.going.unwrap_or(0.0) - y.going.unwrap_or(0.0)).abs() < 1e-9);
                assert!((x.z + origin[2] - y.z).abs() < 1e-9);
            }
            for (fa, fb) in ta.flights.iter().zip(&tb.flights) {
                let d = DVec2::new(
                    cos * fa.direction[0] - sin * fa.direction[1],
                    sin * fa.direction[0] + cos * fa.direction[1],
                );
                assert!(d.dot(DVec2::from(fb.direction)) > 1.0 - 1e-12);
            }
        }
    }
}

#[test]
fn right_turns_mirror_left_turns() {
    for shape in [StairShape::L, StairShape::U, StairShape::Winder] {
        let left = building(StairSpec { shape, turn: Turn::Left, ..StairSpec::default() });
        let right = building(StairSpec { shape, turn: Turn::Right, ..StairSpec::default() });
        let (l, r) =
            (left.truth().place("top").expect("top"), right.truth().place("top").expect("top"));
        assert!((l[0] - r[0]).abs() < 1e-9 && (l[1] + r[1]).abs() < 1e-9, "{shape:?}: {l:?} {r:?}");
        // Flight 2 turns towards +y on a left turn, −y on a right one.
        let d = |b: &SyntheticBuilding| b.truth().stair.flights[1].direction;
        if shape == StairShape::U {
            assert!(d(&left)[0] < -0.99 && d(&right)[0] < -0.99);
        } else {
            assert!(d(&left)[1] > 0.99 && d(&right)[1] < -0.99, "{shape:?}");
        }
    }
}

#[test]
fn open_risers_let_rays_through_and_closed_ones_do_not() {
    for open_risers in [false, true] {
        let spec = StairSpec { shape: StairShape::Straight, open_risers, ..StairSpec::default() };
        let b = building(spec);
        let s = &b.truth().stair;
        // A level ray at mid-riser height between treads 3 and 4, along the flight from
        // the bottom floor.
        let z = s.bottom_z + 3.5 * s.riser_heights[0];
        let ray = pointenv::synth::Ray::new(DVec3::new(-1.0, 0.0, z), DVec3::X);
        let x = b.cast_ray(&ray, 100.0).map_or(f64::INFINITY, |hit| ray.at(hit.t).x);
        let riser_4 = 3.0 * s.going;
        if open_risers {
            assert!(x > riser_4 + 0.5, "open: stopped at {x}");
        } else {
            assert!(x < riser_4 + 1e-9, "closed: went through to {x}");
        }
    }
}

#[test]
fn truth_json_round_trips_and_tells_the_specs_apart() {
    let b = building(StairSpec { shape: StairShape::Winder, ..StairSpec::default() });
    let t = b.truth();
    let back = BuildingTruth::from_json(&t.to_json(), Path::new("mem.truth.json")).expect("parse");
    assert_eq!(&back, t);
    assert!(matches!(back.spec, BuildingSpec::StairCase(_)));
    let (_, office) = pointenv::synth::office(2_000, 1).expect("office");
    let back =
        BuildingTruth::from_json(&office.to_json(), Path::new("o.truth.json")).expect("parse");
    assert!(matches!(back.spec, BuildingSpec::Office(_)));
    // The office's truth has none of the stair case's fields.
    assert!(!office.to_json().contains("walking_line"));
}

#[test]
fn bad_specs_name_the_field() {
    let cases = [
        (StairSpec { riser_m: 0.31, ..StairSpec::default() }, "riser_m"),
        (StairSpec { going_m: 0.05, ..StairSpec::default() }, "going_m"),
        (StairSpec { width_m: f64::NAN, ..StairSpec::default() }, "width_m"),
        (StairSpec { shape: StairShape::U, risers: Some(3), ..StairSpec::default() }, "risers"),
        (StairSpec { rotation_deg: 1e9, ..StairSpec::default() }, "rotation_deg"),
    ];
    for (spec, field_part) in cases {
        match SyntheticBuilding::stair_case(spec) {
            Err(Error::InvalidSpec { field, .. }) => assert!(field.contains(field_part), "{field}"),
            Err(e) => panic!("expected InvalidSpec naming {field_part}, got {e}"),
            Ok(_) => panic!("expected InvalidSpec naming {field_part}"),
        }
    }
}

#[test]
fn a_scan_sees_every_tread() {
    for shape in SHAPES {
        let b = building(StairSpec { shape, ..StairSpec::default() });
        let cloud = b
            .scan(&ScanOptions { target_points: 100_000, seed: 3, ..ScanOptions::default() })
            .expect("scan");
        assert!((cloud.len() as f64 / 100_000.0 - 1.0).abs() < 0.05, "{shape:?}: {}", cloud.len());
        for (k, tr) in b.truth().stair.treads.iter().enumerate() {
            let poly: Vec<DVec2> = tr.corners().iter().map(|p| DVec2::from(*p)).collect();
            let n = poly.len();
            let on = cloud
                .positions
                .iter()
                .filter(|p| (p.z - tr.z).abs() < 0.01)
                .filter(|p| {
                    (0..n).all(|i| {
                        (poly[(i + 1) % n] - poly[i]).perp_dot(p.truncate() - poly[i]) > 0.0
                    })
                })
                .count();
            assert!(on >= 20, "{shape:?}: tread {k} has {on} points");
        }
    }
}

//! The synthetic office's ground truth is self-consistent and matches its geometry, and
//! its spec is validated.

use std::path::Path;

use glam::DVec3;
use pointenv::synth::{BuildingTruth, OfficeSpec, Ray, SolidKind, SyntheticBuilding};
use pointenv::Error;

fn office(spec: OfficeSpec) -> SyntheticBuilding {
    match SyntheticBuilding::office(spec) {
        Ok(b) => b,
        Err(e) => panic!("office: {e}"),
    }
}

fn assert_invalid(spec: OfficeSpec, field_part: &str) {
    match SyntheticBuilding::office(spec) {
        Err(Error::InvalidSpec { field, reason, .. }) => {
            assert!(
                field.contains(field_part),
                "field `{field}` ({reason}) should name `{field_part}`"
            )
        }
        Err(e) => panic!("expected InvalidSpec naming {field_part}, got {e}"),
        Ok(_) => panic!("expected InvalidSpec naming {field_part}, got a building"),
    }
}

#[test]
fn stair_risers_sum_to_storey_height() {
    let b = office(OfficeSpec::default());
    let s = &b.truth().stair;
    assert_eq!(s.riser_heights.len(), 17);
    assert_eq!(s.treads.len(), 16);
    let sum: f64 = s.riser_heights.iter().sum();
    assert!((sum - (s.top_z - s.bottom_z)).abs() < 1e-9);
    assert!((s.top_z - 2.89).abs() < 1e-12);
    for r in &s.riser_heights {
        assert!((r - 0.17).abs() < 1e-9);
    }
    assert!((s.going - 0.28).abs() < 1e-12);
    assert!(s.width >= 1.0);
    let mut z = s.bottom_z;
    for (i, t) in s.treads.iter().enumerate() {
        z += s.riser_heights[i];
        assert!((t.z - z).abs() < 1e-9);
        assert!((t.max[0] - t.min[0] - s.going).abs() < 1e-9);
        assert!((t.max[1] - t.min[1] - s.width).abs() < 1e-9);
        // The tread is a walk surface at its height, in its middle.
        let (cx, cy) = ((t.min[0] + t.max[0]) / 2.0, (t.min[1] + t.max[1]) / 2.0);
        let h = b.walk_surface_height(cx, cy, t.z).expect("tread surface");
        assert!((h - t.z).abs() < 1e-9, "tread {i}: {h} vs {}", t.z);
    }
    assert!((s.pitch_deg - (0.17f64 / 0.28).atan().to_degrees()).abs() < 1e-9);
}

#[test]
fn ramps_slope_is_rise_over_run() {
    let b = office(OfficeSpec::default());
    let t = b.truth();
    let ramp = t.ramp("ramp").expect("long ramp");
    assert!((ramp.slope_ratio - ramp.rise / ramp.run_length).abs() < 1e-12);
    assert!((ramp.slope_ratio - 1.0 / 12.0).abs() < 1e-12);
    assert!((ramp.slope_deg - ramp.slope_ratio.atan().to_degrees()).abs() < 1e-12);
    assert!((ramp.rise - 2.89).abs() < 1e-12);
    assert_eq!(ramp.runs.len(), 4);
    assert_eq!(ramp.landings.len(), 3);
    assert!(ramp.width >= 0.915);
    let mut z = 0.0;
    for (i, run) in ramp.runs.iter().enumerate() {
        let rise = run.end[2] - run.start[2];
        let horiz =
            ((run.end[0] - run.start[0]).powi(2) + (run.end[1] - run.start[1]).powi(2)).sqrt();
        assert!(rise > 0.0 && rise <= 0.76 + 1e-12, "run {i} rise {rise}");
        assert!((rise / horiz - ramp.slope_ratio).abs() < 1e-12);
        assert!((run.start[2] - z).abs() < 1e-9);
        z = run.end[2];
        // Start, end and middle lie on the ramp's surface.
        let mid =
            [(run.start[0] + run.end[0]) / 2.0, run.start[1], (run.start[2] + run.end[2]) / 2.0];
        for p in [run.start, run.end, mid] {
            let h = b.walk_surface_height(p[0], p[1], p[2]).expect("ramp surface");
            assert!((h - p[2]).abs() < 1e-9, "run {i} at {p:?}: {h}");
        }
        if let Some(l) = ramp.landings.get(i) {
            assert!((l.z - run.end[2]).abs() < 1e-9);
            let along = l.max[0] - l.min[0];
            assert!(along >= 1.525 - 1e-9, "landing {} is {along} m long", l.name);
        }
    }
    assert!((z - 2.89).abs() < 1e-9);
    assert_eq!(ramp.start, ramp.runs[0].start);
    assert_eq!(ramp.end, ramp.runs[3].end);

    let steep = t.ramp("steep_ramp").expect("steep ramp");
    assert!((steep.slope_ratio - 0.125).abs() < 1e-12);
    assert!((steep.rise - 0.3).abs() < 1e-12);
    assert!((steep.run_length - 2.4).abs() < 1e-9);
    assert!((t.platform[1][2] - 0.3).abs() < 1e-12);
}

#[test]
fn places_lie_on_walk_surfaces() {
    let b = office(OfficeSpec::default());
    let t = b.truth();
    for name in [
        "entrance",
        "top",
        "stair_bottom",
        "stair_top",
        "ramp_bottom",
        "ramp_top",
        "steep_ramp_bottom",
        "steep_ramp_top",
        "platform",
        "room_s1",
        "room_n2",
        "room_us3",
        "corridor_g",
        "corridor_u",
    ] {
        assert!(t.places.contains_key(name), "missing place {name}");
    }
    for (name, p) in &t.places {
        let h = t.walk_surface_height(p[0], p[1], p[2]);
        assert!(h.is_some_and(|h| (h - p[2]).abs() < 1e-9), "{name} {p:?}: surface {h:?}");
        // Free above: a person's volume (0.05–1.8 m above the surface, 0.2 m around) is
        // clear of every solid.
        for dz in [0.05, 0.9, 1.8] {
            for (dx, dy) in [(0.0, 0.0), (0.2, 0.0), (-0.2, 0.0), (0.0, 0.2), (0.0, -0.2)] {
                let q = DVec3::new(p[0] + dx, p[1] + dy, p[2] + dz);
                assert!(!b.solids().iter().any(|s| s.contains(q)), "{name}: blocked at {q}");
            }
        }
    }
    assert!(t.places["entrance"][2].abs() < 1e-12);
    assert!(t.places["entrance"][0] < 2.0);
    assert!((t.places["top"][2] - 2.89).abs() < 1e-12);
    assert!(t.places["top"][0] > 25.0);
    // Ground floor under the upper slab is found by asking near z = 0.
    let p = t.places["corridor_g"];
    assert_eq!(t.walk_surface_height(p[0], p[1], 0.1), Some(0.0));
    assert_eq!(t.walk_surface_height(p[0], p[1], 2.5), Some(2.89));
    // Nothing outside the building or inside a wall.
    assert_eq!(t.walk_surface_height(-1.0, 5.0, 0.0), None);
    assert_eq!(t.walk_surface_height(0.15, 5.0, 0.0), None);
}

#[test]
fn stations_stand_free_above_floors() {
    let b = office(OfficeSpec::default());
    assert!(b.stations().len() >= 25);
    for st in b.stations() {
        let p = st.position;
        assert!(!b.solids().iter().any(|s| s.contains(p)), "station {} inside a solid", st.name);
        let floor = b.walk_surface_height(p.x, p.y, p.z - 1.5).expect("floor under station");
        assert!((p.z - floor - 1.5).abs() < 1e-9, "station {}", st.name);
        // The blind cone below the scanner is clear down to the floor.
        let down = b.cast_ray(&Ray::new(p, -DVec3::Z), 10.0).expect("floor hit");
        assert!((down.t - 1.5).abs() < 1e-9, "station {}: floor at {}", st.name, down.t);
    }
    assert_eq!(b.truth().stations.len(), b.stations().len());
}

#[test]
fn doors_have_the_specified_clear_widths() {
    let mut spec = OfficeSpec::default();
    spec.door_widths_m.insert("room_s1".into(), 0.82);
    let b = office(spec);
    let t = b.truth();
    let expect = [
        ("entrance", 1.0),
        ("room_s1", 0.82),
        ("room_s2", 0.75),
        ("room_s3", 1.0),
        ("room_n1", 0.9),
        ("room_un1", 0.75),
        ("atrium_g", 4.0),
    ];
    for (name, w) in expect {
        let d = t.door(name).unwrap_or_else(|| panic!("door {name}"));
        assert!((d.clear_width - w).abs() < 1e-12, "{name}");
    }
    let widths: Vec<f64> = t.doors.iter().map(|d| d.clear_width).collect();
    assert!(widths.iter().any(|&w| w < 0.8));
    assert!(widths.iter().any(|&w| (w - 0.9).abs() < 1e-12));
    for d in &t.doors {
        // Free inside the opening's edges, wall just beyond them, at waist height.
        let (c, n) = (DVec3::from_array(d.centre), d.normal);
        let along = DVec3::new(n[1], n[0], 0.0);
        let z = DVec3::new(0.0, 0.0, 1.0);
        let inside = |q: DVec3| b.solids().iter().any(|s| s.contains(q));
        let half = d.clear_width / 2.0;
        assert!(!inside(c + z + along * (half - 0.01)), "door {} blocked", d.name);
        assert!(!inside(c + z - along * (half - 0.01)), "door {} blocked", d.name);
        assert!(inside(c + z + along * (half + 0.01)), "door {} wider than said", d.name);
        assert!(inside(c + z - along * (half + 0.01)), "door {} wider than said", d.name);
        assert!(inside(c + DVec3::Z * (d.height + 0.01)), "door {} has no lintel", d.name);
        let floor = b.walk_surface_height(c.x, c.y, c.z).expect("door floor");
        assert!((floor - c.z - d.threshold_height).abs() < 1e-9, "door {}", d.name);
    }
    assert!((t.door("room_s3").map(|d| d.threshold_height).unwrap_or(0.0) - 0.012).abs() < 1e-12);
}

#[test]
fn furniture_stands_on_floors() {
    let b = office(OfficeSpec::default());
    let t = b.truth();
    assert!(t.furniture.iter().filter(|f| f.kind == "desk").count() >= 8);
    assert!(t.furniture.iter().any(|f| f.kind == "cabinet"));
    assert!(t.furniture.iter().any(|f| f.kind == "table"));
    for f in &t.furniture {
        let floor = t.floors.iter().any(|fl| (fl.z - f.min[2]).abs() < 1e-12);
        assert!(floor, "{f:?} does not stand on a floor");
        assert!(t.rooms.iter().any(|r| r.name == f.room
            && f.min[0] >= r.min[0] - 1e-9
            && f.max[0] <= r.max[0] + 1e-9
            && f.min[1] >= r.min[1] - 1e-9
            && f.max[1] <= r.max[1] + 1e-9));
    }
    let bare = office(OfficeSpec { furniture: false, ..OfficeSpec::default() });
    assert!(bare.truth().furniture.is_empty());
    assert!(!bare.solids().iter().any(|s| s.kind == SolidKind::Furniture));
}

#[test]
fn building_fits_its_footprint() {
    let t = office(OfficeSpec::default()).truth().clone();
    for s in &t.solids {
        for a in 0..3 {
            assert!(
                s.min[a] >= t.bounds_min[a] - 1e-9 && s.max[a] <= t.bounds_max[a] + 1e-9,
                "{s:?}"
            );
        }
    }
    assert!((t.bounds_max[0] - t.bounds_min[0] - 30.0).abs() < 1e-9);
    assert!((t.bounds_max[1] - t.bounds_min[1] - 20.0).abs() < 1e-9);
    assert_eq!(t.floors.len(), 2);
    assert!((t.floors[1].z - 2.89).abs() < 1e-12);
}

#[test]
fn truth_round_trips_through_json() {
    let t = office(OfficeSpec::default()).truth().clone();
    let text = t.to_json();
    let back = BuildingTruth::from_json(&text, Path::new("mem.truth.json")).expect("parse");
    assert_eq!(back, t);
    let dir = std::env::temp_dir().join(format!("synth_truth_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("office.ply.truth.json");
    t.write_json(&path).expect("write");
    assert_eq!(BuildingTruth::read_json(&path).expect("read"), t);
    std::fs::remove_dir_all(&dir).ok();
    assert!(matches!(
        BuildingTruth::from_json("{\"floors\": 3}", Path::new("bad.json")),
        Err(Error::Malformed { .. })
    ));
}

#[test]
fn stair_only_variant_has_no_long_ramp() {
    let b = office(OfficeSpec::stair_only());
    let t = b.truth();
    assert!(t.ramp("ramp").is_none());
    assert!(t.ramp("steep_ramp").is_some());
    assert!(!t.places.contains_key("ramp_bottom"));
    assert!(!t.places.contains_key("ramp_top"));
    for (name, p) in &t.places {
        let h = t.walk_surface_height(p[0], p[1], p[2]);
        assert!(h.is_some_and(|h| (h - p[2]).abs() < 1e-9), "{name}: {h:?}");
    }
    // No ramp solid reaches the upper floor.
    assert!(!b.solids().iter().any(|s| s.kind == SolidKind::Ramp && s.max.z > 1.0));
}

#[test]
fn stair_variants_over_the_riser_and_going_ranges() {
    for riser in [0.10, 0.13, 0.16, 0.19, 0.22] {
        for going in [0.22, 0.28, 0.35] {
            let b = office(OfficeSpec::with_stair(riser, going));
            let s = &b.truth().stair;
            let actual = s.riser_heights[0];
            assert!((actual - riser).abs() <= riser * riser / 2.89 + 1e-9, "{riser} → {actual}");
            assert!((s.riser_heights.iter().sum::<f64>() - 2.89).abs() < 1e-9);
            assert!((s.going - going).abs() < 1e-12);
            for p in ["stair_bottom", "stair_top"] {
                let q = b.truth().places[p];
                assert_eq!(
                    b.walk_surface_height(q[0], q[1], q[2]),
                    Some(q[2]),
                    "{riser}/{going} {p}"
                );
            }
        }
    }
}

#[test]
fn faults_variant() {
    let b = office(OfficeSpec::with_faults());
    let t = b.truth();
    assert_eq!(t.stair.riser_heights.len(), 15);
    assert!(t.stair.riser_heights.iter().all(|r| (r - 0.2).abs() < 1e-12));
    let steep = t.ramp("steep_ramp").expect("steep ramp");
    assert!((steep.rise - 0.5).abs() < 1e-12 && (steep.slope_ratio - 0.125).abs() < 1e-12);
    assert!(t.doors.iter().any(|d| (d.clear_width - 0.75).abs() < 1e-12));
    assert!(t.doors.iter().any(|d| (d.threshold_height - 0.012).abs() < 1e-12));
    let ramp = t.ramp("ramp").expect("long ramp");
    assert!((ramp.rise - 3.0).abs() < 1e-12);
}

#[test]
fn spec_validation_names_the_field() {
    let d = OfficeSpec::default;
    assert_invalid(OfficeSpec { storey_height_m: -2.89, ..d() }, "storey_height_m");
    assert_invalid(OfficeSpec { storey_height_m: f64::NAN, ..d() }, "storey_height_m");
    assert_invalid(OfficeSpec { stair_going_m: f64::NAN, ..d() }, "stair_going_m");
    assert_invalid(OfficeSpec { stair_width_m: 0.0, ..d() }, "stair_width_m");
    assert_invalid(OfficeSpec { stair_riser_m: 0.5, ..d() }, "stair_riser_m");
    assert_invalid(OfficeSpec { stair_risers: Some(1), ..d() }, "stair_risers");
    assert_invalid(OfficeSpec { ramp_slope: f64::INFINITY, ..d() }, "ramp_slope");
    assert_invalid(OfficeSpec { ramp_width_m: -1.2, ..d() }, "ramp_width_m");
    assert_invalid(
        OfficeSpec { slab_thickness_m: 0.5, storey_height_m: 2.5, ..d() },
        "door_height_m",
    );
    assert_invalid(OfficeSpec { steep_ramp_rise_m: 0.0, ..d() }, "steep_ramp_rise_m");
    let mut s = d();
    s.door_widths_m.insert("room_s9".into(), 0.9);
    assert_invalid(s, "door_widths_m.room_s9");
    let mut s = d();
    s.door_widths_m.insert("room_s2".into(), 0.3);
    assert_invalid(s, "door_widths_m.room_s2");
    let mut s = d();
    s.thresholds_m.insert("entrance".into(), -0.01);
    assert_invalid(s, "thresholds_m.entrance");
    // Valid ranges that do not fit the plan.
    assert_invalid(OfficeSpec { ramp_slope: 0.05, ..d() }, "ramp_slope");
    assert_invalid(
        OfficeSpec { stair_riser_m: 0.06, stair_going_m: 0.5, long_ramp: false, ..d() },
        "stair_going_m",
    );
    assert_invalid(OfficeSpec { ramp_width_m: 2.0, ..d() }, "ramp_width_m");
    assert_invalid(
        OfficeSpec { steep_ramp_slope: 0.05, steep_ramp_rise_m: 0.5, ..d() },
        "steep_ramp_slope",
    );
}

#[test]
fn spec_from_partial_json() {
    let spec: OfficeSpec =
        serde_json::from_str(r#"{"long_ramp": false, "door_widths_m": {"room_s1": 0.8}}"#)
            .expect("spec");
    assert!(!spec.long_ramp);
    assert_eq!(spec.door_width("room_s1"), Some(0.8));
    assert_eq!(spec.door_width("room_s2"), Some(0.75));
    assert!((spec.storey_height_m - 2.89).abs() < 1e-12);
    assert!(serde_json::from_str::<OfficeSpec>(r#"{"storey_heigth_m": 3.0}"#).is_err());
    let b = office(spec);
    assert!((b.truth().door("room_s1").map_or(0.0, |d| d.clear_width) - 0.8).abs() < 1e-12);
}

//! The environment model against the ground truth of a synthetic scanned building, and
//! against the bundled real scan.

use pointenv::io::{read_cloud, ReadOptions};
use pointenv::synth;
use pointenv::{EnvironmentBuilder, EnvironmentModel, WalkSurface};

fn office() -> (EnvironmentModel, synth::BuildingTruth) {
    let (cloud, truth) = synth::office(1_500_000, 3).expect("synthetic office");
    (EnvironmentBuilder::default().build(&cloud).expect("model"), truth)
}

#[test]
fn synthetic_office_matches_its_truth() {
    let (m, truth) = office();
    // Both storeys' floors, at their heights.
    for floor in &truth.floors {
        let found =
            m.regions().iter().find(|r| (r.height_m - floor.z).abs() < 0.01 && r.area_m2 > 100.0);
        assert!(found.is_some(), "floor `{}` at {} m not found", floor.name, floor.z);
    }
    // Every tread is its own region, its height within 1 cm of the truth.
    let mut regions = Vec::new();
    for (k, tread) in truth.stair.treads.iter().enumerate() {
        let c = [(tread.min[0] + tread.max[0]) / 2.0, (tread.min[1] + tread.max[1]) / 2.0];
        let s = m
            .support(glam::DVec2::new(c[0], c[1]), tread.z, 0.05)
            .unwrap_or_else(|| panic!("tread {k} at {} m has no walk surface", tread.z));
        assert!((s.z - tread.z).abs() < 0.01, "tread {k}: {} vs {}", s.z, tread.z);
        let r = m.region(s.region).expect("region");
        assert!(r.area_m2 < 1.5, "tread {k} merged into a larger region ({} m²)", r.area_m2);
        assert!((r.height_m - tread.z).abs() < 0.01, "tread {k} region at {}", r.height_m);
        regions.push(s.region);
    }
    regions.dedup();
    assert_eq!(regions.len(), truth.stair.treads.len(), "two treads share a region");
    // Ramps found with their slope within 1°.
    for ramp in &truth.ramps {
        let runs: Vec<_> = m
            .regions()
            .iter()
            .filter(|r| r.area_m2 > 1.0 && (r.slope_deg - ramp.slope_deg).abs() < 1.0)
            .collect();
        assert!(!runs.is_empty(), "ramp `{}` ({}°) not found", ramp.name, ramp.slope_deg);
    }
    // No ceiling is taken for a floor.
    for floor in &truth.floors {
        let ceiling = m
            .regions()
            .iter()
            .find(|r| (r.height_m - floor.ceiling_z).abs() < 0.05 && r.area_m2 > 5.0);
        assert!(ceiling.is_none(), "ceiling of `{}` taken for a walk surface", floor.name);
    }
    // No walk surface hangs under a storey's floor deeper than a slab and with less than 1 m
    // of room (the soffits of the ground floor's door lintels, seen from below): nobody
    // stands there, and the floor over one would count as an obstacle to it, so that a
    // foot on the floor "reached into" its own floor. (KNOWN GAP: a fragment of the slab's
    // underside itself, 0.25 m down, can remain where the upper floor covers less than 70 %
    // of it.)
    for r in m.regions() {
        let xy = r.centroid.truncate();
        let over = truth.floors.iter().find(|f| {
            let gap = f.z - r.height_m;
            gap > 0.3 && gap < 1.0 && m.support(xy, f.z, 0.02).is_some()
        });
        assert!(
            over.is_none(),
            "region {} at {:.2} m lies under a floor: {:?}",
            r.id,
            r.height_m,
            r.centroid
        );
    }
    // The entrance and the top stand on a walk surface at their height, and most other
    // places do (KNOWN GAP: a few on ramp seams and in furnished rooms are missed).
    let on_surface = |p: &[f64; 3]| {
        (0..9).any(|k| {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            let r = if k == 0 { 0.0 } else { 0.1 };
            let xy = glam::DVec2::new(p[0] + r * a.cos(), p[1] + r * a.sin());
            m.support(xy, p[2], 0.05).is_some_and(|s| (s.z - p[2]).abs() < 0.02)
        })
    };
    for name in ["entrance", "top"] {
        assert!(on_surface(&truth.places[name]), "place `{name}` is on no walk surface");
    }
    let hits = truth.places.values().filter(|p| on_surface(p)).count();
    assert!(
        hits * 10 >= truth.places.len() * 8,
        "{hits} of {} places on a surface",
        truth.places.len()
    );
}

#[test]
fn real_scan_floor_is_one_region_with_its_blind_spot_bridged() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/scans/indoor_room_lidar.pcd");
    let read = read_cloud(path.as_ref(), &ReadOptions::default()).expect("bundled scan");
    let m = EnvironmentBuilder::default().build(&read.cloud).expect("model");
    let floor = &m.regions()[0];
    assert!((floor.height_m + 1.29).abs() < 0.05, "floor at {}", floor.height_m);
    // The room is about 5.6 × 4.6 m, with an opening into a larger area.
    assert!(floor.area_m2 > 20.0 && floor.area_m2 < 60.0, "floor area {}", floor.area_m2);
    // The blind spot around the scanner is bridged, on the same region, where the column is
    // free (the vehicle carrying the scanner stands at the origin: an obstacle, not floor).
    let s = m.support(glam::DVec2::new(-0.5, 0.5), -1.3, 0.1).expect("support in the blind spot");
    assert_eq!(s.region, floor.id);
    assert!(s.bridged);
    // No other region of the room's floor level: it is one piece.
    let pieces = m
        .regions()
        .iter()
        .filter(|r| (r.height_m - floor.height_m).abs() < 0.05 && r.area_m2 > 1.0)
        .count();
    assert_eq!(pieces, 1);
}

//! A walk that finds no foothold is told by what lies where the foot would have landed: an
//! area the scan did not see, a drop, or a surface too small for the foot. (The building is
//! to blame for the second and third only; the first asks for a rescan.)

use accessibility::criteria::describe_stop;
use glam::DVec3;
use pointenv::{EnvironmentBuilder, PointCloud};

/// A floor at z = 0 for x 0–2 m, nothing (no point at any height) for x 2–4 m, a 0.4 m
/// platform for x 4–5 m and the floor again at z = 0 for x 5–7 m, 2 m wide, every 2 cm.
fn cloud() -> PointCloud {
    let mut pts = Vec::new();
    for i in 0..=350 {
        let x = i as f64 * 0.02;
        let z = match x {
            x if x <= 2.0 => 0.0,
            x if x < 4.0 => continue,
            x if x <= 5.0 => 0.4,
            _ => 0.0,
        };
        for j in 0..=100 {
            pts.push(DVec3::new(x, j as f64 * 0.02, z));
        }
    }
    // the platform's east face, down to the floor
    for k in 1..20 {
        for j in 0..=100 {
            pts.push(DVec3::new(5.0, j as f64 * 0.02, k as f64 * 0.02));
        }
    }
    PointCloud::from_positions(pts)
}

#[test]
fn a_stop_without_foothold_says_whether_the_scan_saw_the_place() {
    let model = EnvironmentBuilder::default().build(&cloud()).expect("model");
    let stop = |probe: DVec3| {
        let s = gait::StopReason::NoFoothold { step: 7, position: probe + DVec3::Z, probe };
        describe_stop(&s, &model)
    };
    let unseen = stop(DVec3::new(3.0, 1.0, 0.0));
    assert!(unseen.message.contains("no walk surface"), "{}", unseen.message);
    assert!(unseen.message.contains("before step 7"), "{}", unseen.message);
    let drop = stop(DVec3::new(5.5, 1.0, 0.4));
    assert!(drop.message.contains("a drop of 400 mm"), "{}", drop.message);
    let cramped = stop(DVec3::new(1.0, 1.0, 0.0));
    assert!(cramped.message.contains("no room for the foot"), "{}", cramped.message);
    // located where the foot would have landed, on its floor
    assert!(cramped.at.is_some_and(|a| a.z.abs() < 0.02), "{:?}", cramped.at);
}

//! A walk on the floor of a synthetic scanned office (scanner-like sampling, noise,
//! occlusion): along the corridor and into a room; every heel strike on a walk surface
//! within 5 mm of its support height.

use dhm::{Body, Sex};
use gait::{Speed, WalkOptions, Walker};
use glam::DVec3;
use pointenv::{EnvironmentBuilder, WalkSurface};

#[test]
fn heel_strikes_land_on_the_scanned_office_floor() {
    let (cloud, truth) = pointenv::synth::office(600_000, 11).expect("office");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let place = |n: &str| DVec3::from_array(truth.places[n]);
    let door = truth.doors.iter().find(|d| d.name == "room_s2").expect("door");
    let door = DVec3::from_array(door.centre);
    let (entrance, corridor) = (place("entrance"), place("corridor_g"));
    let path = [
        entrance,
        DVec3::new(door.x - 0.8, corridor.y, 0.0),
        DVec3::new(door.x, corridor.y - 0.6, 0.0),
        door,
        place("room_s2"),
    ];
    let walker =
        Walker::with_bundled(Body::new(1.75, Sex::Male, None).unwrap(), Speed::Free).unwrap();
    let walk = walker.walk(&model, &path, &WalkOptions::default()).unwrap();
    assert!(walk.reached, "stopped: {:?} after {} steps", walk.stop, walk.steps.len());
    assert!(walk.steps.len() > 15);
    for (k, s) in walk.steps.iter().enumerate() {
        let h = s.heel_strike;
        let sup = model
            .support(h.truncate(), h.z, 0.1)
            .unwrap_or_else(|| panic!("step {k}: {h} off the floor"));
        assert!((h.z - sup.z).abs() < 0.005, "step {k}: heel {:.4} vs support {:.4}", h.z, sup.z);
        assert!((h - s.heel_target).length() < 0.005, "step {k}");
    }
}

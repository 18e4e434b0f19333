//! A 1:12 ramp (ISO 21542's steepest) on the exact analytic surface: the walker reaches the
//! top, every heel on the surface within 5 mm, none in the air or below it; steps shorten on
//! a steeper 1:8 ramp.

use dhm::{Body, Sex};
use gait::testing::ProfileSurface;
use gait::{Speed, WalkOptions, Walker};
use glam::DVec3;

fn walker() -> Walker {
    Walker::with_bundled(Body::new(1.65, Sex::Female, None).unwrap(), Speed::Free).unwrap()
}

#[test]
fn walks_up_and_down_a_1_in_12_ramp() {
    let ramp = ProfileSurface::ramp(1.0 / 12.0, 0.5);
    let (x, z) = ramp.top();
    let (bottom, top) = (DVec3::new(-1.5, 0.0, 0.0), DVec3::new(x + 1.5, 0.0, z));
    for path in [[bottom, top], [top, bottom]] {
        let walk = walker().walk(&ramp, &path, &WalkOptions::default()).unwrap();
        assert!(walk.reached, "{:?}", walk.stop);
        for (k, s) in walk.steps.iter().enumerate() {
            let h = s.heel_strike;
            let g = ramp.height(h.x).unwrap();
            assert!((h.z - g).abs() < 0.005, "step {k}: heel {:.4} vs surface {:.4}", h.z, g);
        }
        assert!(walk.steps.iter().all(|s| s.stair.is_none()));
    }
}

#[test]
fn steps_shorten_on_a_steep_ramp() {
    assert_eq!(gait::stairs::slope_step_scale(0.04), 1.0);
    assert!((gait::stairs::slope_step_scale(1.0 / 12.0) - 0.95).abs() < 0.001);
    assert!(gait::stairs::slope_step_scale(0.125) < 0.9);
    let ramp = ProfileSurface::ramp(1.0 / 8.0, 0.5);
    let (x, z) = ramp.top();
    let path = [DVec3::new(-1.5, 0.0, 0.0), DVec3::new(x + 1.5, 0.0, z)];
    let walk = walker().walk(&ramp, &path, &WalkOptions::default()).unwrap();
    assert!(walk.reached, "{:?}", walk.stop);
    let on_ramp: Vec<f64> = walk
        .steps
        .iter()
        .filter(|s| s.heel_strike.x > 0.5 && s.heel_strike.x < x - 0.5)
        .map(|s| s.stride)
        .collect();
    let level = walk.steps[1].stride;
    assert!(!on_ramp.is_empty() && on_ramp.iter().all(|w| *w < level), "{on_ramp:?} vs {level}");
}

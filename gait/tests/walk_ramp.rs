//! A 1:12 ramp (ISO 21542's steepest) on the exact analytic surface: the walker reaches the
//! top, every heel on the surface within 5 mm, none in the air or below it; steps shorten on
//! a steeper 1:8 ramp.

use dhm::{Body, Sex};
use gait::testing::ProfileSurface;
use gait::{Speed, StairPattern, Walk, WalkOptions, Walker};
use glam::DVec3;

fn walker() -> Walker {
    Walker::with_bundled(Body::new(1.65, Sex::Female, None).unwrap(), Speed::Free).unwrap()
}

/// Every heel strike of `walk` on the ramp's surface within 5 mm (`what` names the case).
fn assert_heels_on(ramp: &ProfileSurface, walk: &Walk, what: &str) {
    for (k, s) in walk.steps.iter().enumerate() {
        let h = s.heel_strike;
        let g = ramp.height(h.x).unwrap();
        assert!((h.z - g).abs() < 0.005, "{what}step {k}: heel {:.4} vs surface {:.4}", h.z, g);
    }
}

/// The strides of the steps of `walk` whose heel strikes at x between `from` and `to`.
fn strides_between(walk: &Walk, from: f64, to: f64) -> Vec<f64> {
    let on = |s: &&gait::StepRecord| s.heel_strike.x > from && s.heel_strike.x < to;
    walk.steps.iter().filter(on).map(|s| s.stride_m).collect()
}

#[test]
fn walks_up_and_down_a_1_in_12_ramp() {
    let ramp = ProfileSurface::ramp(1.0 / 12.0, 0.5);
    let (x, z) = ramp.top();
    let (bottom, top) = (DVec3::new(-1.5, 0.0, 0.0), DVec3::new(x + 1.5, 0.0, z));
    for path in [[bottom, top], [top, bottom]] {
        let walk = walker().walk(&ramp, &path, &WalkOptions::default()).unwrap();
        assert!(walk.reached, "{:?}", walk.stop);
        assert_heels_on(&ramp, &walk, "");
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
    let on_ramp = strides_between(&walk, 0.5, x - 0.5);
    let level = walk.steps[1].stride_m;
    assert!(!on_ramp.is_empty() && on_ramp.iter().all(|w| *w < level), "{on_ramp:?} vs {level}");
}

#[test]
fn a_step_to_walker_strides_up_and_down_ramps_without_joining_its_feet() {
    // Step-to (many older people's stair pattern) joins the feet on each tread; on a ramp
    // the feet stand at different heights only by the slope, which is no tread: the walk is
    // ordinary steps, each on the ramp's surface.
    let cases = [
        (12.0, 1.55, Speed::Slow),
        (10.0, 1.75, Speed::Slow),
        (10.0, 1.3, Speed::Slow),
        (8.0, 1.65, Speed::Free),
        (8.0, 1.85, Speed::Free),
    ];
    for (run, stature, speed) in cases {
        let ramp = ProfileSurface::ramp(1.0 / run, 0.4);
        let (x, z) = ramp.top();
        let (bottom, top) = (DVec3::new(-1.5, 0.0, 0.0), DVec3::new(x + 1.5, 0.0, z));
        let body = Body::new(stature, Sex::Female, None).unwrap();
        let walker = Walker::with_bundled(body, speed).unwrap();
        let options = WalkOptions { stair_pattern: StairPattern::StepTo, ..WalkOptions::default() };
        for path in [[bottom, top], [top, bottom]] {
            let walk = walker.walk(&ramp, &path, &options).unwrap();
            assert!(walk.reached, "1:{run} {stature}: {:?}", walk.stop);
            let what = format!("1:{run} {stature}: ");
            for (k, s) in walk.steps.iter().enumerate() {
                assert!(s.stair.is_none(), "{what}step {k} is a stair step");
            }
            assert_heels_on(&ramp, &walk, &what);
            // strides, not feet joined: on average more than half the level stride
            let on_ramp = strides_between(&walk, 0.3, x - 0.3);
            let mean = on_ramp.iter().sum::<f64>() / on_ramp.len().max(1) as f64;
            assert!(mean > 0.5 * walk.steps[1].stride_m, "1:{run} {stature}: {on_ramp:?}");
        }
    }
}

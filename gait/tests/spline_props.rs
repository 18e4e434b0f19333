//! C2 cubic splines: through every key, continuous first and second derivatives at the
//! interior keys (and across the period), typed errors for bad keys.

use gait::spline::CubicSpline;
use gait::Error;
use proptest::prelude::*;

/// Strictly increasing, unevenly spaced key times with values.
fn keys(n: std::ops::Range<usize>) -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    prop::collection::vec((0.01f64..1.0, -5.0f64..5.0), n).prop_map(|v| {
        let mut t = 0.0;
        let (mut ts, mut ys) = (Vec::new(), Vec::new());
        for (dt, y) in v {
            ts.push(t);
            ys.push(y);
            t += dt;
        }
        (ts, ys)
    })
}

/// Jumps of the first and second derivative across key time `t` (one-sided limits by
/// evaluating just left and right of it).
fn jumps(s: &CubicSpline, t: f64) -> (f64, f64) {
    let e = 1e-7;
    let (l, r) = (s.evaluate(t - e), s.evaluate(t + e));
    ((l.1 - r.1).abs(), (l.2 - r.2).abs())
}

fn scale(ys: &[f64], ts: &[f64]) -> f64 {
    let h = ts.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    let range = ys.iter().fold(0.0f64, |m, y| m.max(y.abs())).max(1.0);
    range / (h * h)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn natural_passes_through_keys_and_is_c2((ts, ys) in keys(2..12)) {
        let s = CubicSpline::natural(&ts, &ys).unwrap();
        for (t, y) in ts.iter().zip(&ys) {
            prop_assert!((s.value(*t) - y).abs() < 1e-9, "at {t}: {} vs {y}", s.value(*t));
        }
        let k = scale(&ys, &ts);
        for t in &ts[1..ts.len() - 1] {
            let (d1, d2) = jumps(&s, *t);
            prop_assert!(d1 < 1e-5 * k, "slope jump {d1} at {t}");
            prop_assert!(d2 < 1e-4 * k, "curvature jump {d2} at {t}");
        }
        // natural ends
        prop_assert!(s.evaluate(ts[0] + 1e-12).2.abs() < 1e-6 * k);
    }

    #[test]
    fn clamped_has_its_end_slopes((ts, ys) in keys(2..10), d0 in -3.0f64..3.0, d1 in -3.0f64..3.0) {
        let s = CubicSpline::clamped(&ts, &ys, d0, d1).unwrap();
        for (t, y) in ts.iter().zip(&ys) {
            prop_assert!((s.value(*t) - y).abs() < 1e-9);
        }
        let (a, b) = (ts[0], ts[ts.len() - 1]);
        prop_assert!((s.evaluate(a + 1e-9).1 - d0).abs() < 1e-5 * scale(&ys, &ts).max(1.0));
        prop_assert!((s.evaluate(b - 1e-9).1 - d1).abs() < 1e-5 * scale(&ys, &ts).max(1.0));
        let k = scale(&ys, &ts);
        for t in &ts[1..ts.len() - 1] {
            let (j1, j2) = jumps(&s, *t);
            prop_assert!(j1 < 1e-5 * k && j2 < 1e-4 * k, "jumps {j1} {j2} at {t}");
        }
    }

    #[test]
    fn periodic_is_c2_everywhere_including_the_seam((ts, ys) in keys(3..12), gap in 0.01f64..1.0) {
        let period = ts[ts.len() - 1] + gap;
        let s = CubicSpline::periodic(&ts, &ys, period).unwrap();
        for (t, y) in ts.iter().zip(&ys) {
            prop_assert!((s.value(*t) - y).abs() < 1e-9);
            prop_assert!((s.value(*t + period) - y).abs() < 1e-8);
        }
        let mut all = ts.clone();
        all.push(period); // the seam
        let k = scale(&ys, &all);
        for t in &all {
            let (j1, j2) = jumps(&s, *t);
            prop_assert!(j1 < 1e-5 * k && j2 < 1e-4 * k, "jumps {j1} {j2} at {t}");
        }
    }

    #[test]
    fn nan_or_unsorted_keys_are_typed_errors((ts, ys) in keys(3..8), i in 0usize..3) {
        let mut bad = ts.clone();
        bad[i] = f64::NAN;
        let r = CubicSpline::natural(&bad, &ys);
        prop_assert!(matches!(r, Err(Error::NonFiniteKey { index }) if index == i), "{:?}", r);
        let mut bad_y = ys.clone();
        bad_y[i] = f64::NAN;
        let r = CubicSpline::periodic(&ts, &bad_y, 100.0);
        prop_assert!(matches!(r, Err(Error::NonFiniteKey { .. })), "{:?}", r);
        let mut unsorted = ts.clone();
        let j = i.min(ts.len() - 2);
        unsorted.swap(j, j + 1);
        let r = CubicSpline::natural(&unsorted, &ys);
        prop_assert!(matches!(r, Err(Error::UnsortedKeys { .. })), "{:?}", r);
        let r = CubicSpline::clamped(&ts, &ys, f64::NAN, 0.0);
        prop_assert!(matches!(r, Err(Error::InvalidSplineParameter { .. })), "{:?}", r);
    }
}

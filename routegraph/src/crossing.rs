//! The level changes along a straight way over the walk surfaces: where a way leaves a
//! slope, or crosses a riser, and how high the change is there.

use glam::DVec3;
use pointenv::WalkSurface;

/// Samples along a way for [`crossing`], at most this far apart (m): a fifth of a
/// 0.25 m spacing, so a ramp's own rise between two samples (6 mm at 1:8) stays well
/// below [`GraphParams::step_min_m`](crate::GraphParams::step_min_m).
const CROSSING_SAMPLE_M: f64 = 0.05;

/// Where the straight way from `a` to `b` changes level most: the largest jump between
/// consecutive surface heights under it (less what the steeper end's slope explains over
/// that distance), narrowed down by bisection to within a millimetre of where it is.
pub(crate) struct Crossing {
    /// The jump, m (0 when the way has no surface under it but its ends).
    pub step: f64,
    /// The surface points either side of it, from `a`'s side to `b`'s.
    pub sides: [DVec3; 2],
}

/// The [`Crossing`] of the way from `a` to `b`. Between a sloped surface and another, the
/// level change at the ends (less the slope over the whole edge) says little about where
/// the way leaves the slope: off a ramp's side it meets the ramp's full height there in
/// one drop, at its foot none. Gaps in the scan (no surface under a sample) are bridged to
/// the next sample that has one.
pub(crate) fn crossing<W: WalkSurface + ?Sized>(
    env: &W,
    a: DVec3,
    b: DVec3,
    grade: f64,
) -> Crossing {
    let (d, run) = (b - a, (b - a).truncate().length());
    let reach = d.z.abs() + CROSSING_SAMPLE_M;
    let at = |t: f64, z: f64| a.lerp(b, t).truncate().extend(z);
    let height = |t: f64| {
        let p = a.lerp(b, t);
        env.support(p.truncate(), p.z, reach).map(|s| s.z).filter(|z| z.is_finite())
    };
    let n = (run / CROSSING_SAMPLE_M).ceil().max(1.0) as usize;
    let samples: Vec<(f64, f64)> = (0..=n)
        .filter_map(|k| {
            let t = k as f64 / n as f64;
            let z = if k == 0 {
                Some(a.z)
            } else if k == n {
                Some(b.z)
            } else {
                height(t)
            };
            z.map(|z| (t, z))
        })
        .collect();
    let jump =
        |(t0, z0): (f64, f64), (t1, z1): (f64, f64)| (z1 - z0).abs() - grade * (t1 - t0) * run;
    let mut pair = samples
        .windows(2)
        .map(|w| (w[0], w[1]))
        .max_by(|x, y| jump(x.0, x.1).total_cmp(&jump(y.0, y.1)))
        .unwrap_or(((0.0, a.z), (1.0, b.z)));
    // Halvings until the jump is within 1 mm of the edge: the slope's share goes with it.
    while (pair.1 .0 - pair.0 .0) * run > 1e-3 {
        let ((t0, z0), (t1, z1)) = pair;
        let t = 0.5 * (t0 + t1);
        let Some(z) = height(t) else { break };
        pair = if (z - z0).abs() < (z - z1).abs() { ((t, z), pair.1) } else { (pair.0, (t, z)) };
    }
    let ((t0, z0), (t1, z1)) = pair;
    Crossing { step: jump(pair.0, pair.1).max(0.0), sides: [at(t0, z0), at(t1, z1)] }
}

/// The least level change counted where a way leaves a surface sideways (m): half the
/// least step. A ramp's side is an open edge from its foot up; a foot put across it at a
/// lower drop stands, as on a threshold.
pub(crate) fn least_drop(p: &crate::GraphParams) -> f64 {
    0.5 * p.step_min_m
}

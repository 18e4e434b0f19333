//! A track of keyframes over one step, φ ∈ [0, 1], sampled at any phase.
//!
//! Between two keyframes each channel is the quintic Hermite curve matching angle, velocity
//! and acceleration at both ends: C2 everywhere, and exactly the C2 cubic spline the keys
//! were taken from wherever the keys are that spline's own knots (a cubic is its own quintic
//! Hermite interpolant).

use crate::error::{Error, Result};
use crate::source::{check_phase, Keyframe, CHANNEL_COUNT};

/// Keyframes F(φ) of one side at one speed, sorted by phase from 0 to 1.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyframeTrack {
    keys: Vec<Keyframe>,
}

impl KeyframeTrack {
    /// A track from keyframes sorted by strictly increasing phase, the first at φ = 0 and the
    /// last at φ = 1, every value finite.
    ///
    /// # Errors
    /// [`Error::TooFewKeys`], [`Error::UnsortedKeys`], [`Error::NonFiniteKey`], or
    /// [`Error::InvalidPhase`] when the track does not span [0, 1].
    ///
    /// ```
    /// use gait::{Keyframe, KeyframeTrack};
    /// let mut a = Keyframe::zero(0.0);
    /// let mut b = Keyframe::zero(1.0);
    /// b.angle[0] = 1.0;
    /// b.velocity[0] = 1.0;
    /// a.velocity[0] = 1.0;
    /// let track = KeyframeTrack::new(vec![a, b])?;
    /// assert!((track.sample(0.5)?.angle[0] - 0.5).abs() < 1e-12);
    /// # Ok::<(), gait::Error>(())
    /// ```
    pub fn new(keys: Vec<Keyframe>) -> Result<KeyframeTrack> {
        if keys.len() < 2 {
            return Err(Error::TooFewKeys { kind: "keyframe track", needed: 2, got: keys.len() });
        }
        for (i, k) in keys.iter().enumerate() {
            let finite = k.phase.is_finite()
                && k.angle.iter().chain(&k.velocity).chain(&k.acceleration).all(|v| v.is_finite());
            if !finite {
                return Err(Error::NonFiniteKey { index: i });
            }
            if i > 0 && !(k.phase > keys[i - 1].phase) {
                return Err(Error::UnsortedKeys { index: i });
            }
        }
        let (first, last) = (keys[0].phase, keys[keys.len() - 1].phase);
        if first != 0.0 {
            return Err(Error::InvalidPhase { phase: first });
        }
        if last != 1.0 {
            return Err(Error::InvalidPhase { phase: last });
        }
        Ok(KeyframeTrack { keys })
    }

    /// The keyframes.
    pub fn keys(&self) -> &[Keyframe] {
        &self.keys
    }

    /// The keyframe at `phase`, interpolated.
    ///
    /// # Errors
    /// [`Error::InvalidPhase`] outside [0, 1] or NaN.
    pub fn sample(&self, phase: f64) -> Result<Keyframe> {
        check_phase(phase)?;
        let n = self.keys.len();
        let k = self.keys.partition_point(|key| key.phase <= phase);
        let i = k.saturating_sub(1).min(n - 2);
        let (a, b) = (&self.keys[i], &self.keys[i + 1]);
        let h = b.phase - a.phase;
        let s = (phase - a.phase) / h;
        let w = QuinticWeights::at(s);
        let mut out = Keyframe::zero(phase);
        let (h2, ih, ih2) = (h * h, 1.0 / h, 1.0 / (h * h));
        for c in 0..CHANNEL_COUNT {
            let (p0, v0, a0) = (a.angle[c], a.velocity[c] * h, a.acceleration[c] * h2);
            let (p1, v1, a1) = (b.angle[c], b.velocity[c] * h, b.acceleration[c] * h2);
            let q = [p0, v0, a0, a1, v1, p1];
            out.angle[c] = dot(&w.value, &q);
            out.velocity[c] = dot(&w.first, &q) * ih;
            out.acceleration[c] = dot(&w.second, &q) * ih2;
        }
        Ok(out)
    }
}

fn dot(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Quintic Hermite basis at `s` ∈ [0, 1] and its first and second derivatives, in the order
/// (p0, v0, a0, a1, v1, p1).
struct QuinticWeights {
    value: [f64; 6],
    first: [f64; 6],
    second: [f64; 6],
}

impl QuinticWeights {
    fn at(s: f64) -> QuinticWeights {
        let (s2, s3) = (s * s, s * s * s);
        let (s4, s5) = (s3 * s, s3 * s2);
        QuinticWeights {
            value: [
                1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
                s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
                0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
                0.5 * (s3 - 2.0 * s4 + s5),
                -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
                10.0 * s3 - 15.0 * s4 + 6.0 * s5,
            ],
            first: [
                -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
                1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
                0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
                0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
                -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
                30.0 * s2 - 60.0 * s3 + 30.0 * s4,
            ],
            second: [
                -60.0 * s + 180.0 * s2 - 120.0 * s3,
                -36.0 * s + 96.0 * s2 - 60.0 * s3,
                0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3),
                0.5 * (6.0 * s - 24.0 * s2 + 20.0 * s3),
                -24.0 * s + 84.0 * s2 - 60.0 * s3,
                60.0 * s - 180.0 * s2 + 120.0 * s3,
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_exactly() {
        let f = |t: f64| {
            (2.0 * t * t * t - t * t + 0.3 * t - 0.1, 6.0 * t * t - 2.0 * t + 0.3, 12.0 * t - 2.0)
        };
        let keys: Vec<Keyframe> = [0.0, 0.3, 0.7, 1.0]
            .iter()
            .map(|&p| {
                let mut k = Keyframe::zero(p);
                let (v, d, dd) = f(p);
                k.angle[5] = v;
                k.velocity[5] = d;
                k.acceleration[5] = dd;
                k
            })
            .collect();
        let track = KeyframeTrack::new(keys).unwrap();
        for i in 0..=50 {
            let p = i as f64 / 50.0;
            let k = track.sample(p).unwrap();
            let (v, d, dd) = f(p);
            assert!((k.angle[5] - v).abs() < 1e-12);
            assert!((k.velocity[5] - d).abs() < 1e-10);
            assert!((k.acceleration[5] - dd).abs() < 1e-8);
        }
        assert!(track.sample(1.01).is_err() && track.sample(f64::NAN).is_err());
    }
}

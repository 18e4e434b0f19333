//! C2 cubic splines through unevenly spaced keys: natural, clamped (given end slopes) and
//! periodic (a whole gait cycle), with value, first and second derivative.
//!
//! The spline is stored in second-derivative form: on each interval `[t_i, t_{i+1}]` of
//! width `h`, with `M_i` the second derivative at key `i`,
//!
//! ```text
//! S(t) = M_i (t_{i+1} − t)³ / 6h + M_{i+1} (t − t_i)³ / 6h
//!      + (y_i / h − M_i h / 6)(t_{i+1} − t) + (y_{i+1} / h − M_{i+1} h / 6)(t − t_i)
//! ```
//!
//! which passes through every key and has a continuous second derivative by construction;
//! requiring a continuous first derivative at the interior keys gives one tridiagonal
//! equation per key (Thomas algorithm), cyclic for the periodic spline (Sherman–Morrison).
//!
//! ```
//! use gait::spline::CubicSpline;
//! let s = CubicSpline::natural(&[0.0, 0.4, 0.5, 0.6, 1.0], &[0.1, 0.3, 0.2, 0.25, 0.0])?;
//! assert!((s.value(0.5) - 0.2).abs() < 1e-12);
//! let cycle = CubicSpline::periodic(&[0.0, 0.3, 0.7], &[1.0, -1.0, 0.5], 1.0)?;
//! assert!((cycle.value(1.3) - cycle.value(0.3)).abs() < 1e-12);
//! assert!((cycle.derivative(0.0) - cycle.derivative(1.0)).abs() < 1e-9);
//! # Ok::<(), gait::Error>(())
//! ```

use crate::error::{Error, Result};

/// How the ends of a spline are closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EndCondition {
    /// Zero second derivative at both ends.
    Natural,
    /// Given first derivatives at the first and the last key.
    Clamped {
        /// Slope at the first key.
        start: f64,
        /// Slope at the last key.
        end: f64,
    },
    /// The curve repeats with this period: the value at `t_0 + period` is the first key's,
    /// and the first and second derivatives are continuous there too.
    Periodic {
        /// Period, greater than `t_last − t_0`.
        period: f64,
    },
}

/// A C2 cubic spline through keys `(t_i, y_i)` with strictly increasing `t_i`.
///
/// Outside `[t_0, t_last]` a non-periodic spline holds its end values (the time is clamped
/// into the domain); a periodic spline repeats. A NaN time gives NaN, never a panic.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
    period: Option<f64>,
}

impl CubicSpline {
    /// A natural spline (zero curvature at the ends); at least 2 keys.
    ///
    /// # Errors
    /// [`Error::NonFiniteKey`], [`Error::UnsortedKeys`], [`Error::TooFewKeys`],
    /// [`Error::KeyLengthMismatch`].
    pub fn natural(times: &[f64], values: &[f64]) -> Result<CubicSpline> {
        CubicSpline::new(times, values, EndCondition::Natural)
    }

    /// A spline with the given end slopes; at least 2 keys.
    ///
    /// # Errors
    /// As [`natural`](Self::natural), and [`Error::InvalidSplineParameter`] for a
    /// non-finite slope.
    ///
    /// ```
    /// let s = gait::spline::CubicSpline::clamped(&[0.0, 1.0], &[0.0, 1.0], 0.0, 0.0)?;
    /// assert!(s.derivative(0.0).abs() < 1e-12 && (s.value(0.5) - 0.5).abs() < 1e-12);
    /// # Ok::<(), gait::Error>(())
    /// ```
    pub fn clamped(times: &[f64], values: &[f64], start: f64, end: f64) -> Result<CubicSpline> {
        CubicSpline::new(times, values, EndCondition::Clamped { start, end })
    }

    /// A periodic spline: keys `t_0 < … < t_{n−1} < t_0 + period`, the curve repeating with
    /// `period` (do not repeat the first key at the end); at least 3 keys.
    ///
    /// # Errors
    /// As [`natural`](Self::natural), and [`Error::InvalidSplineParameter`] for a period not
    /// longer than the keys' span.
    pub fn periodic(times: &[f64], values: &[f64], period: f64) -> Result<CubicSpline> {
        CubicSpline::new(times, values, EndCondition::Periodic { period })
    }

    /// A spline with any [`EndCondition`].
    ///
    /// # Errors
    /// See the constructors above.
    pub fn new(times: &[f64], values: &[f64], end: EndCondition) -> Result<CubicSpline> {
        if times.len() != values.len() {
            return Err(Error::KeyLengthMismatch { times: times.len(), values: values.len() });
        }
        let (kind, needed) = match end {
            EndCondition::Natural => ("natural", 2),
            EndCondition::Clamped { .. } => ("clamped", 2),
            EndCondition::Periodic { .. } => ("periodic", 3),
        };
        if times.len() < needed {
            return Err(Error::TooFewKeys { kind, needed, got: times.len() });
        }
        for (i, (t, y)) in times.iter().zip(values).enumerate() {
            if !t.is_finite() || !y.is_finite() {
                return Err(Error::NonFiniteKey { index: i });
            }
            if i > 0 && !(*t > times[i - 1]) {
                return Err(Error::UnsortedKeys { index: i });
            }
        }
        let (t, y) = (times.to_vec(), values.to_vec());
        let (m, period) = match end {
            EndCondition::Natural => (solve_open(&t, &y, None), None),
            EndCondition::Clamped { start, end } => {
                if !start.is_finite() {
                    return Err(Error::InvalidSplineParameter {
                        field: "start_slope",
                        value: start,
                    });
                }
                if !end.is_finite() {
                    return Err(Error::InvalidSplineParameter { field: "end_slope", value: end });
                }
                (solve_open(&t, &y, Some((start, end))), None)
            }
            EndCondition::Periodic { period } => {
                let span = t[t.len() - 1] - t[0];
                if !(period.is_finite() && period > span) {
                    return Err(Error::InvalidSplineParameter { field: "period", value: period });
                }
                (solve_periodic(&t, &y, period), Some(period))
            }
        };
        Ok(CubicSpline { t, y, m, period })
    }

    /// Key times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// Key values.
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// Second derivatives at the keys (the solved unknowns).
    pub fn second_derivatives(&self) -> &[f64] {
        &self.m
    }

    /// The period, for a periodic spline.
    pub fn period(&self) -> Option<f64> {
        self.period
    }

    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.evaluate(t).0
    }

    /// First derivative at `t`.
    pub fn derivative(&self, t: f64) -> f64 {
        self.evaluate(t).1
    }

    /// Second derivative at `t`.
    pub fn second_derivative(&self, t: f64) -> f64 {
        self.evaluate(t).2
    }

    /// Value, first and second derivative at `t`. Outside the domain of a non-periodic
    /// spline: the end value with zero derivatives (at the end keys themselves, the end
    /// pieces' one-sided derivatives).
    pub fn evaluate(&self, t: f64) -> (f64, f64, f64) {
        if t.is_nan() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        let n = self.t.len();
        let (t0, tl) = (self.t[0], self.t[n - 1]);
        let (x, x0, x1, y0, y1, m0, m1) = match self.period {
            Some(p) => {
                if !t.is_finite() {
                    return (f64::NAN, f64::NAN, f64::NAN);
                }
                let x = t0 + (t - t0).rem_euclid(p);
                if x >= tl {
                    // the closing interval, from the last key back to the first
                    (x, tl, t0 + p, self.y[n - 1], self.y[0], self.m[n - 1], self.m[0])
                } else {
                    let i = self.interval(x);
                    (
                        x,
                        self.t[i],
                        self.t[i + 1],
                        self.y[i],
                        self.y[i + 1],
                        self.m[i],
                        self.m[i + 1],
                    )
                }
            }
            None => {
                if t < t0 {
                    return (self.y[0], 0.0, 0.0);
                }
                if t > tl {
                    return (self.y[n - 1], 0.0, 0.0);
                }
                let i = self.interval(t);
                (t, self.t[i], self.t[i + 1], self.y[i], self.y[i + 1], self.m[i], self.m[i + 1])
            }
        };
        let h = x1 - x0;
        let (a, b) = (x1 - x, x - x0);
        let c0 = y0 / h - m0 * h / 6.0;
        let c1 = y1 / h - m1 * h / 6.0;
        let v = (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b;
        let d = (-m0 * a * a + m1 * b * b) / (2.0 * h) - c0 + c1;
        let dd = (m0 * a + m1 * b) / h;
        (v, d, dd)
    }

    /// Index `i` with `t_i <= x < t_{i+1}` for `t_0 <= x < t_last`.
    fn interval(&self, x: f64) -> usize {
        let k = self.t.partition_point(|&ti| ti <= x);
        k.saturating_sub(1).min(self.t.len() - 2)
    }
}

/// Second derivatives of a natural (`ends == None`) or clamped spline: tridiagonal system,
/// Thomas algorithm.
fn solve_open(t: &[f64], y: &[f64], ends: Option<(f64, f64)>) -> Vec<f64> {
    let n = t.len();
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    // rows: sub[i] M_{i-1} + diag[i] M_i + sup[i] M_{i+1} = rhs[i]
    let mut sub = vec![0.0; n];
    let mut diag = vec![1.0; n];
    let mut sup = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 1..n - 1 {
        sub[i] = h[i - 1];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        sup[i] = h[i];
        rhs[i] = 6.0 * (slope[i] - slope[i - 1]);
    }
    if let Some((d0, d1)) = ends {
        diag[0] = 2.0 * h[0];
        sup[0] = h[0];
        rhs[0] = 6.0 * (slope[0] - d0);
        sub[n - 1] = h[n - 2];
        diag[n - 1] = 2.0 * h[n - 2];
        rhs[n - 1] = 6.0 * (d1 - slope[n - 2]);
    }
    thomas(&sub, &mut diag, &sup, &mut rhs);
    rhs
}

/// Solves a tridiagonal system in place (diagonally dominant here, no pivoting needed);
/// the solution is left in `rhs`.
fn thomas(sub: &[f64], diag: &mut [f64], sup: &[f64], rhs: &mut [f64]) {
    let n = diag.len();
    for i in 1..n {
        let w = sub[i] / diag[i - 1];
        diag[i] -= w * sup[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    rhs[n - 1] /= diag[n - 1];
    for i in (0..n - 1).rev() {
        rhs[i] = (rhs[i] - sup[i] * rhs[i + 1]) / diag[i];
    }
}

/// Second derivatives of a periodic spline: cyclic tridiagonal system (Sherman–Morrison).
fn solve_periodic(t: &[f64], y: &[f64], period: f64) -> Vec<f64> {
    let n = t.len();
    // interval i goes from key i to key i+1 (mod n); the last closes the period
    let h: Vec<f64> = (0..n)
        .map(|i| if i + 1 < n { t[i + 1] - t[i] } else { t[0] + period - t[n - 1] })
        .collect();
    let slope: Vec<f64> = (0..n).map(|i| (y[(i + 1) % n] - y[i]) / h[i]).collect();
    // row i: h[i-1] M_{i-1} + 2(h[i-1] + h[i]) M_i + h[i] M_{i+1} = 6(slope[i] − slope[i-1])
    let prev = |i: usize| (i + n - 1) % n;
    let a: Vec<f64> = (0..n).map(|i| h[prev(i)]).collect(); // coefficient of M_{i-1}
    let b: Vec<f64> = (0..n).map(|i| 2.0 * (h[prev(i)] + h[i])).collect();
    let c: Vec<f64> = h.clone(); // coefficient of M_{i+1}
    let d: Vec<f64> = (0..n).map(|i| 6.0 * (slope[i] - slope[prev(i)])).collect();
    // Corners: a[0] multiplies M_{n-1}, c[n-1] multiplies M_0. Sherman–Morrison with
    // u = (γ, 0, …, 0, c[n-1]), v = (1, 0, …, 0, a[0]/γ).
    let gamma = -b[0];
    let mut diag = b.clone();
    diag[0] -= gamma;
    diag[n - 1] -= c[n - 1] * a[0] / gamma;
    let mut sub = a.clone();
    sub[0] = 0.0;
    let mut sup = c.clone();
    sup[n - 1] = 0.0;
    let mut x = d;
    let mut dg = diag.clone();
    thomas(&sub, &mut dg, &sup, &mut x);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = c[n - 1];
    let mut dg2 = diag;
    thomas(&sub, &mut dg2, &sup, &mut u);
    let vx = x[0] + a[0] / gamma * x[n - 1];
    let vz = u[0] + a[0] / gamma * u[n - 1];
    let f = vx / (1.0 + vz);
    x.iter().zip(&u).map(|(xi, zi)| xi - f * zi).collect()
}

/// `3s² − 2s³` of `(x − a)/(b − a)` clamped to [0, 1]: 0 before `a`, 1 after `b`, C1.
pub fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let s = ((x - a) / (b - a)).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_are_typed() {
        assert!(matches!(CubicSpline::natural(&[0.0], &[1.0]), Err(Error::TooFewKeys { .. })));
        assert!(matches!(
            CubicSpline::natural(&[0.0, f64::NAN], &[1.0, 2.0]),
            Err(Error::NonFiniteKey { index: 1 })
        ));
        assert!(matches!(
            CubicSpline::natural(&[0.0, 1.0], &[1.0, f64::INFINITY]),
            Err(Error::NonFiniteKey { index: 1 })
        ));
        assert!(matches!(
            CubicSpline::natural(&[0.0, 1.0, 1.0], &[1.0, 2.0, 3.0]),
            Err(Error::UnsortedKeys { index: 2 })
        ));
        assert!(matches!(
            CubicSpline::natural(&[0.0, 1.0], &[1.0]),
            Err(Error::KeyLengthMismatch { .. })
        ));
        assert!(matches!(
            CubicSpline::periodic(&[0.0, 0.5, 0.9], &[1.0, 2.0, 3.0], 0.9),
            Err(Error::InvalidSplineParameter { field: "period", .. })
        ));
        assert!(CubicSpline::natural(&[0.0, 1.0], &[0.0, 1.0]).unwrap().value(f64::NAN).is_nan());
    }

    #[test]
    fn reproduces_a_cubic_when_clamped() {
        let f = |t: f64| 0.3 * t * t * t - t * t + 0.5 * t + 2.0;
        let df = |t: f64| 0.9 * t * t - 2.0 * t + 0.5;
        let ts = [0.0, 0.3, 0.35, 1.1, 2.0];
        let ys: Vec<f64> = ts.iter().map(|&t| f(t)).collect();
        let s = CubicSpline::clamped(&ts, &ys, df(0.0), df(2.0)).unwrap();
        for k in 0..=40 {
            let t = k as f64 * 0.05;
            assert!((s.value(t) - f(t)).abs() < 1e-10, "t {t}");
            assert!((s.derivative(t) - df(t)).abs() < 1e-9, "t {t}");
        }
    }

    #[test]
    fn periodic_reproduces_a_sine_closely() {
        let n = 40;
        let ts: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let ys: Vec<f64> = ts.iter().map(|t| (std::f64::consts::TAU * t).sin()).collect();
        let s = CubicSpline::periodic(&ts, &ys, 1.0).unwrap();
        for k in 0..200 {
            let t = k as f64 / 137.0;
            let w = std::f64::consts::TAU;
            assert!((s.value(t) - (w * t).sin()).abs() < 1e-4);
            assert!((s.derivative(t) - w * (w * t).cos()).abs() < 2e-2);
        }
    }

    #[test]
    fn smoothstep_ends() {
        assert_eq!(smoothstep(0.2, 0.4, 0.1), 0.0);
        assert_eq!(smoothstep(0.2, 0.4, 0.5), 1.0);
        assert!((smoothstep(0.2, 0.4, 0.3) - 0.5).abs() < 1e-12);
    }
}

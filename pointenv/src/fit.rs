//! Local least-squares height planes with their standard errors: how well a patch of
//! surface is measured.
//!
//! A [`LocalPlane`] is fitted to surface heights `z` at horizontal offsets `(u, v)` from a
//! chosen origin, `z = a + g_u·u + g_v·v`, by ordinary least squares, once with every sample
//! and once more without those beyond [`TRIM_SIGMAS`] robust standard deviations of the
//! first fit (a shoe, a cable, a wall's foot in the patch). Its residual RMS is the local
//! surface noise; the variance of `a` (the height at the origin) follows from the normal
//! equations, `σ² (XᵀX)⁻¹₀₀` (any linear-regression text, e.g. Draper & Smith, *Applied
//! Regression Analysis*, 3rd ed., §2.6 and §5.2).
//!
//! ```
//! use glam::DVec2;
//! use pointenv::fit::LocalPlane;
//!
//! let samples: Vec<(DVec2, f64)> = (0..100)
//!     .map(|i| (DVec2::new((i % 10) as f64 * 0.05, (i / 10) as f64 * 0.05), 1.0 + 0.01 * (i % 10) as f64 * 0.05))
//!     .collect();
//! let p = LocalPlane::fit(&samples).unwrap();
//! assert!((p.a - 1.0).abs() < 1e-9 && (p.gradient.x - 0.01).abs() < 1e-9);
//! assert!(p.rms_m < 1e-9);
//! ```

use glam::{DMat3, DVec2, DVec3};

/// Samples beyond this many robust standard deviations of the first fit are left out of the
/// second. Chosen: 3σ keeps 99.7 % of Gaussian noise and drops objects a few noise levels
/// high (Tukey's and Huber's usual cut-offs are 2.5–4.7σ).
pub const TRIM_SIGMAS: f64 = 3.0;

/// Fewest samples for a fit: three parameters and enough left to estimate the noise.
/// Chosen: with 8 samples the residual variance has 5 degrees of freedom.
pub const MIN_SAMPLES: usize = 8;

/// MAD to standard deviation for Gaussian noise (1/Φ⁻¹(3/4), Rousseeuw & Croux 1993).
const MAD_TO_SIGMA: f64 = 1.4826;

/// A height plane `z = a + gradient · (u, v)` fitted around an origin, with its quality.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalPlane {
    /// Height at the origin (m).
    pub a: f64,
    /// dz/du, dz/dv.
    pub gradient: DVec2,
    /// Root mean square of the residuals of the kept samples, with the three fitted
    /// parameters' degrees of freedom taken out (m).
    pub rms_m: f64,
    /// Samples kept in the second fit.
    pub kept: usize,
    /// Samples left out as outliers.
    pub trimmed: usize,
    /// Standard error of `a` (m): `rms · sqrt((XᵀX)⁻¹₀₀)`.
    pub se_a_m: f64,
    /// Standard errors of the two gradient components.
    pub se_gradient: DVec2,
}

impl LocalPlane {
    /// Height of the plane at offset `uv`.
    pub fn z_at(&self, uv: DVec2) -> f64 {
        self.a + self.gradient.dot(uv)
    }

    /// Standard error of the plane's height at offset `uv` (the parameters' covariance is
    /// approximated as diagonal there, which holds near the samples' centroid and errs on
    /// the large side away from it only by the omitted correlation).
    pub fn se_at(&self, uv: DVec2) -> f64 {
        (self.se_a_m.powi(2)
            + (self.se_gradient.x * uv.x).powi(2)
            + (self.se_gradient.y * uv.y).powi(2))
        .sqrt()
    }

    /// Fits `samples` (offset from the origin, height). `None` with fewer than
    /// [`MIN_SAMPLES`] finite samples or when they do not span a plane (all on a line).
    pub fn fit(samples: &[(DVec2, f64)]) -> Option<LocalPlane> {
        let finite: Vec<(DVec2, f64)> =
            samples.iter().copied().filter(|(uv, z)| uv.is_finite() && z.is_finite()).collect();
        let first = solve(&finite)?;
        let mut dev: Vec<f64> = finite.iter().map(|&(uv, z)| (z - first.z_at(uv)).abs()).collect();
        dev.sort_by(f64::total_cmp);
        let robust = MAD_TO_SIGMA * dev[dev.len() / 2];
        if !(robust > 0.0) {
            return Some(first);
        }
        let cut = TRIM_SIGMAS * robust.max(first.rms_m * 0.5);
        let kept: Vec<(DVec2, f64)> =
            finite.iter().copied().filter(|&(uv, z)| (z - first.z_at(uv)).abs() <= cut).collect();
        if kept.len() == finite.len() {
            return Some(first);
        }
        let mut second = solve(&kept)?;
        second.trimmed = finite.len() - kept.len();
        Some(second)
    }
}

fn solve(s: &[(DVec2, f64)]) -> Option<LocalPlane> {
    if s.len() < MIN_SAMPLES {
        return None;
    }
    // Normal equations in the columns (1, u, v).
    let mut m = [[0.0f64; 3]; 3];
    let mut rhs = DVec3::ZERO;
    for &(uv, z) in s {
        let x = [1.0, uv.x, uv.y];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += x[i] * x[j];
            }
        }
        rhs += DVec3::new(x[0], x[1], x[2]) * z;
    }
    let xtx = DMat3::from_cols_array_2d(&m);
    let det = xtx.determinant();
    // Chosen: a relative determinant below 1e-12 means the samples lie on a line (no
    // plane), whatever the units.
    let scale = m[0][0] * m[1][1].max(1e-300) * m[2][2].max(1e-300);
    if !(det.abs() > 1e-12 * scale) {
        return None;
    }
    let inv = xtx.inverse();
    let p = inv * rhs;
    let (a, gradient) = (p.x, DVec2::new(p.y, p.z));
    let ssr: f64 = s.iter().map(|&(uv, z)| (z - a - gradient.dot(uv)).powi(2)).sum();
    let rms = (ssr / (s.len() - 3) as f64).sqrt();
    let diag = |i: usize| inv.col(i)[i].max(0.0).sqrt() * rms;
    Some(LocalPlane {
        a,
        gradient,
        rms_m: rms,
        kept: s.len(),
        trimmed: 0,
        se_a_m: diag(0),
        se_gradient: DVec2::new(diag(1), diag(2)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::prng::{key, std_normal};

    fn floor(noise: f64, seed: u64, tilt: f64) -> Vec<(DVec2, f64)> {
        let mut out = Vec::new();
        for i in 0..20 {
            for j in 0..10 {
                let uv = DVec2::new(i as f64 * 0.05, j as f64 * 0.05 - 0.25);
                let e = std_normal(key(seed, i, j, 0));
                out.push((uv, 0.5 + tilt * uv.x + noise * e));
            }
        }
        out
    }

    #[test]
    fn rms_estimates_the_noise_and_se_covers_the_height() {
        let mut covered = 0;
        for seed in 0..200 {
            let p = LocalPlane::fit(&floor(0.004, seed, 0.02)).unwrap();
            assert!((p.rms_m - 0.004).abs() < 0.0012, "{}", p.rms_m);
            if (p.a - 0.5).abs() <= 2.0 * p.se_a_m {
                covered += 1;
            }
        }
        // Two standard errors cover about 95 %.
        assert!(covered >= 180, "{covered}");
    }

    #[test]
    fn an_object_on_the_patch_is_trimmed() {
        let mut s = floor(0.002, 1, 0.0);
        for k in 0..4 {
            s[50 + k].1 += 0.03;
        }
        let p = LocalPlane::fit(&s).unwrap();
        assert_eq!(p.trimmed, 4);
        assert!((p.a - 0.5).abs() < 0.002 && p.rms_m < 0.003, "{p:?}");
    }

    #[test]
    fn too_few_or_collinear_samples_give_none() {
        assert!(LocalPlane::fit(&floor(0.0, 1, 0.0)[..5]).is_none());
        let line: Vec<_> = (0..20).map(|i| (DVec2::new(i as f64, 0.0), 1.0)).collect();
        assert!(LocalPlane::fit(&line).is_none());
        let nan = vec![(DVec2::new(f64::NAN, 0.0), 1.0); 20];
        assert!(LocalPlane::fit(&nan).is_none());
    }
}

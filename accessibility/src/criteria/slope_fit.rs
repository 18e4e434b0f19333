//! A region's running and cross slope from a least-squares plane over its points, with the
//! standard uncertainties of both.

use glam::DVec2;
use pointenv::BuildingFeatures;

/// Fewest points left after trimming for a fit. Chosen: 20, so that the residual's
/// variance rests on 17 degrees of freedom.
const MIN_POINTS: usize = 20;

/// Slopes of a surface along a direction and across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopeFit {
    /// Running slope, degrees from horizontal (unsigned).
    pub running_deg: f64,
    /// Cross slope, degrees (unsigned).
    pub cross_deg: f64,
    /// Standard uncertainty of `running_deg` from the fit's residuals (degrees).
    pub u_running_deg: f64,
    /// Standard uncertainty of `cross_deg` (degrees).
    pub u_cross_deg: f64,
}

impl SlopeFit {
    /// Fits z = a + b·t + c·u over region `region`'s points, t along `along` and u across
    /// it, after trimming `trim_ends` of the length at each end and `trim_sides` of the
    /// width at each side. The uncertainties are the normal equations' standard errors
    /// (`σ² (XᵀX)⁻¹`, σ² the residual variance over n − 3) carried through the arctangent;
    /// they take the residuals as independent, so a waviness correlated over the region is
    /// left to the method's floor ([`tolerance::SLOPE_DEG`](crate::rules::tolerance)).
    /// `None` for a zero direction or fewer than 20 points left.
    pub fn of_region(
        model: &(impl BuildingFeatures + ?Sized),
        region: u32,
        along: DVec2,
        trim_ends: f64,
        trim_sides: f64,
    ) -> Option<SlopeFit> {
        let dir = along.normalize_or_zero();
        if dir == DVec2::ZERO {
            return None;
        }
        let mut points = Vec::new();
        model.region_points(region, &mut points);
        let pts: Vec<(f64, f64, f64)> = points
            .iter()
            .map(|p| (p.truncate().dot(dir), dir.perp_dot(p.truncate()), p.z))
            .collect();
        let range = |f: fn(&(f64, f64, f64)) -> f64| {
            pts.iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)))
        };
        let (t0, t1) = range(|p| p.0);
        let (u0, u1) = range(|p| p.1);
        let (ta, tb) = (t0 + trim_ends * (t1 - t0), t1 - trim_ends * (t1 - t0));
        let (ua, ub) = (u0 + trim_sides * (u1 - u0), u1 - trim_sides * (u1 - u0));
        let mid: Vec<&(f64, f64, f64)> =
            pts.iter().filter(|p| p.0 >= ta && p.0 <= tb && p.1 >= ua && p.1 <= ub).collect();
        if mid.len() < MIN_POINTS {
            return None;
        }
        let n = mid.len() as f64;
        let (mt, mu, mz) =
            mid.iter().fold((0.0, 0.0, 0.0), |s, p| (s.0 + p.0 / n, s.1 + p.1 / n, s.2 + p.2 / n));
        let (mut stt, mut suu, mut stu, mut stz, mut suz) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for p in &mid {
            let (t, u, z) = (p.0 - mt, p.1 - mu, p.2 - mz);
            stt += t * t;
            suu += u * u;
            stu += t * u;
            stz += t * z;
            suz += u * z;
        }
        let det = stt * suu - stu * stu;
        if !(det.abs() > 1e-12) {
            return None;
        }
        let b = (stz * suu - suz * stu) / det;
        let c = (suz * stt - stz * stu) / det;
        let sse: f64 = mid
            .iter()
            .map(|p| {
                let r = (p.2 - mz) - b * (p.0 - mt) - c * (p.1 - mu);
                r * r
            })
            .sum();
        let sigma2 = sse / (n - 3.0);
        let (se_b, se_c) = ((sigma2 * suu / det).sqrt(), (sigma2 * stt / det).sqrt());
        // d atan(g) / dg = 1 / (1 + g²)
        let deg = |g: f64, se: f64| (se / (1.0 + g * g)).to_degrees();
        Some(SlopeFit {
            running_deg: b.abs().atan().to_degrees(),
            cross_deg: c.abs().atan().to_degrees(),
            u_running_deg: deg(b, se_b),
            u_cross_deg: deg(c, se_c),
        })
    }
}

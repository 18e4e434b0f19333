//! Least-squares height planes `z = a·x + b·y + c`, accumulated point by point.

use glam::{DVec2, DVec3};

/// Running sums for a height-plane fit, centred on a reference point for precision.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlaneFit {
    origin: DVec3,
    n: f64,
    sx: f64,
    sy: f64,
    sz: f64,
    sxx: f64,
    sxy: f64,
    syy: f64,
    sxz: f64,
    syz: f64,
}

/// A fitted height plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HeightPlane {
    pub origin: DVec3,
    /// dz/dx and dz/dy.
    pub gradient: DVec2,
    /// Height at `origin.xy`.
    pub z0: f64,
}

impl HeightPlane {
    /// A level plane at height `z`.
    pub fn level(origin: DVec3) -> Self {
        Self { origin, gradient: DVec2::ZERO, z0: origin.z }
    }

    /// Height of the plane at `(x, y)`.
    #[inline]
    pub fn z_at(&self, x: f64, y: f64) -> f64 {
        self.z0 + self.gradient.x * (x - self.origin.x) + self.gradient.y * (y - self.origin.y)
    }

    /// Upward unit normal.
    pub fn normal(&self) -> DVec3 {
        DVec3::new(-self.gradient.x, -self.gradient.y, 1.0).normalize()
    }

    /// Slope angle from horizontal, radians.
    pub fn slope(&self) -> f64 {
        self.gradient.length().atan()
    }
}

impl PlaneFit {
    pub fn new(origin: DVec3) -> Self {
        Self {
            origin,
            n: 0.0,
            sx: 0.0,
            sy: 0.0,
            sz: 0.0,
            sxx: 0.0,
            sxy: 0.0,
            syy: 0.0,
            sxz: 0.0,
            syz: 0.0,
        }
    }

    pub fn add(&mut self, p: DVec3) {
        let d = p - self.origin;
        self.n += 1.0;
        self.sx += d.x;
        self.sy += d.y;
        self.sz += d.z;
        self.sxx += d.x * d.x;
        self.sxy += d.x * d.y;
        self.syy += d.y * d.y;
        self.sxz += d.x * d.z;
        self.syz += d.y * d.z;
    }

    pub fn merge(&mut self, other: &PlaneFit) {
        // Re-centre `other`'s sums on our origin: shifting by t adds cross terms.
        let t = other.origin - self.origin;
        let o = other;
        self.n += o.n;
        self.sx += o.sx + o.n * t.x;
        self.sy += o.sy + o.n * t.y;
        self.sz += o.sz + o.n * t.z;
        self.sxx += o.sxx + 2.0 * t.x * o.sx + o.n * t.x * t.x;
        self.sxy += o.sxy + t.x * o.sy + t.y * o.sx + o.n * t.x * t.y;
        self.syy += o.syy + 2.0 * t.y * o.sy + o.n * t.y * t.y;
        self.sxz += o.sxz + t.x * o.sz + t.z * o.sx + o.n * t.x * t.z;
        self.syz += o.syz + t.y * o.sz + t.z * o.sy + o.n * t.y * t.z;
    }

    pub fn count(&self) -> f64 {
        self.n
    }

    pub fn mean(&self) -> DVec3 {
        if self.n == 0.0 {
            return self.origin;
        }
        self.origin + DVec3::new(self.sx, self.sy, self.sz) / self.n
    }

    /// The best height plane; level through the mean when the points are too few or too
    /// close to a line to fix a tilt.
    pub fn plane(&self) -> HeightPlane {
        let m = self.mean();
        if self.n < 3.0 {
            return HeightPlane::level(m);
        }
        let n = self.n;
        let (mx, my, mz) = (self.sx / n, self.sy / n, self.sz / n);
        let cxx = self.sxx / n - mx * mx;
        let cxy = self.sxy / n - mx * my;
        let cyy = self.syy / n - my * my;
        let cxz = self.sxz / n - mx * mz;
        let cyz = self.syz / n - my * mz;
        let det = cxx * cyy - cxy * cxy;
        let spread = cxx + cyy;
        if !(det > 1e-6 * spread * spread) || spread < 1e-8 {
            return HeightPlane::level(m);
        }
        let a = (cxz * cyy - cyz * cxy) / det;
        let b = (cyz * cxx - cxz * cxy) / det;
        HeightPlane { origin: m, gradient: DVec2::new(a, b), z0: m.z }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_ramp_and_merges_exactly() {
        let pts: Vec<DVec3> = (0..100)
            .map(|i| {
                let x = (i % 10) as f64 * 0.1;
                let y = (i / 10) as f64 * 0.1;
                DVec3::new(x, y, 1.0 + x / 12.0)
            })
            .collect();
        let mut whole = PlaneFit::new(pts[0]);
        pts.iter().for_each(|p| whole.add(*p));
        let mut a = PlaneFit::new(pts[0]);
        let mut b = PlaneFit::new(pts[99]);
        pts[..40].iter().for_each(|p| a.add(*p));
        pts[40..].iter().for_each(|p| b.add(*p));
        a.merge(&b);
        for fit in [whole, a] {
            let pl = fit.plane();
            assert!((pl.gradient.x - 1.0 / 12.0).abs() < 1e-9);
            assert!(pl.gradient.y.abs() < 1e-9);
            assert!((pl.z_at(0.6, 0.3) - 1.05).abs() < 1e-9);
        }
    }
}

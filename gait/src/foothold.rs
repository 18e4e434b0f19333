//! SPEC B2's search for the swing-heel target: a vertical cylinder C_F at the probe point
//! p_f; among the walk-surface regions W_k with points inside, the one with the most points
//! wins and the centroid of its points there is the target x_ht.

use glam::DVec3;
use pointenv::{Cylinder, RegionId, WalkSurface};
use serde::{Deserialize, Serialize};

/// Where to look for a foothold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootholdProbe {
    /// The probe point p_f; its z is the height of the surface the body stands on.
    pub point: DVec3,
    /// Radius of the search cylinder C_F, m.
    pub radius_m: f64,
    /// Half the cylinder's height: it reaches this far above and below `point.z`, m (the
    /// profile's maximum step height).
    pub half_height_m: f64,
}

impl FootholdProbe {
    /// The search cylinder C_F.
    pub fn cylinder(&self) -> Cylinder {
        Cylinder::around(self.point, self.radius_m, self.half_height_m)
    }
}

/// A foothold found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootholdHit {
    /// The swing-heel target x_ht, m.
    pub target: DVec3,
    /// The walk-surface region it lies on.
    pub region: RegionId,
    /// How many of the region's points lie in the cylinder (0 for a bridged foothold).
    pub count: usize,
    /// The foothold is on a bridged part of the surface: a blind spot of the scan that the
    /// environment model continued the surface over, with no scanned point in C_F.
    pub bridged: bool,
}

/// A foothold search over a walk surface (the seam for other landing rules).
pub trait Foothold {
    /// The foothold for `probe` on `surface`, or `None` where the foot cannot land.
    fn find(&self, surface: &dyn WalkSurface, probe: &FootholdProbe) -> Option<FootholdHit>;
}

/// The method's rule: the region with the most points inside C_F, at the centroid of those
/// points (its height taken from the region's surface there, when the surface reports one),
/// if it has at least `min_points` there. Where C_F holds no such points but the
/// surface model reports a *bridged* support at the probe (a scanner's blind spot the model
/// continued the surface over), that support is the foothold if `use_bridged` (real scans
/// have such shadows on every floor); a gap with no surface at all is never a foothold.
///
/// ```
/// use gait::{Foothold, FootholdProbe, MostPoints};
/// use pointenv::{Cylinder, RegionHit, Support, SurfaceSample, WalkSurface};
/// use glam::{DVec2, DVec3};
///
/// /// A floor at z = 0 for x < 1 m, nothing beyond.
/// struct HalfFloor;
/// impl WalkSurface for HalfFloor {
///     fn regions_in_cylinder(&self, c: &Cylinder) -> Vec<RegionHit> {
///         if c.centre.x + c.radius_m < 1.0 && c.z_min <= 0.0 && c.z_max >= 0.0 {
///             vec![RegionHit { region: 0, count: 50, centroid: c.centre.extend(0.0) }]
///         } else {
///             vec![]
///         }
///     }
///     fn support(&self, xy: DVec2, _: f64, _: f64) -> Option<Support> {
///         (xy.x < 1.0).then_some(Support { z: 0.0, region: 0, bridged: false })
///     }
///     fn support_below(&self, p: DVec3, t: f64) -> Option<Support> { self.support(p.truncate(), p.z, t) }
///     fn region_count(&self) -> usize { 1 }
///     fn surface_samples(&self, _: f64) -> Vec<SurfaceSample> { vec![] }
/// }
///
/// let rule = MostPoints::default();
/// let probe = |x| FootholdProbe { point: DVec3::new(x, 0.0, 0.0), radius_m: 0.1, half_height_m: 0.2 };
/// assert!(rule.find(&HalfFloor, &probe(0.5)).is_some());
/// assert!(rule.find(&HalfFloor, &probe(1.5)).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct MostPoints {
    /// Fewest points of the winning region inside C_F for a foothold (≥ 1).
    pub min_points: usize,
    /// Accept a bridged support (a blind spot of the scan) where C_F has too few points.
    pub use_bridged: bool,
}

impl Default for MostPoints {
    /// At least 3 points; bridged blind spots accepted.
    fn default() -> MostPoints {
        MostPoints { min_points: 3, use_bridged: true }
    }
}

impl Foothold for MostPoints {
    fn find(&self, surface: &dyn WalkSurface, probe: &FootholdProbe) -> Option<FootholdHit> {
        let cyl = probe.cylinder();
        let best = surface.regions_in_cylinder(&cyl).into_iter().max_by(|a, b| {
            // most points first; ties by the lower region id (the trait's own order)
            a.count.cmp(&b.count).then(b.region.cmp(&a.region))
        });
        if let Some(b) = best {
            if b.count >= self.min_points.max(1) && b.centroid.is_finite() {
                // The centroid's height is the mean of noisy scan points; the region's
                // surface height there (the model's fit), where it has one, is the better
                // estimate of where the heel will stand.
                let mut target = b.centroid;
                if let Some(s) = surface.support(target.truncate(), target.z, probe.half_height_m) {
                    if s.region == b.region && s.z.is_finite() {
                        target.z = s.z;
                    }
                }
                return Some(FootholdHit {
                    target,
                    region: b.region,
                    count: b.count,
                    bridged: false,
                });
            }
        }
        if !self.use_bridged {
            return None;
        }
        let p = probe.point;
        let s = surface.support(p.truncate(), p.z, probe.half_height_m)?;
        (s.bridged && s.z.is_finite()).then_some(FootholdHit {
            target: DVec3::new(p.x, p.y, s.z),
            region: s.region,
            count: 0,
            bridged: true,
        })
    }
}

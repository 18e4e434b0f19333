//! Level changes on the route that are not part of a stair: single steps, and thresholds
//! too low for the route graph to see.

use glam::DVec3;
use pointenv::WalkSurface;

use super::stairs::route_flights;
use super::Criterion;
use crate::context::Context;
use crate::finding::{judge, Bound, Finding};
use crate::rules::tolerance;

/// One sample of the surface under the route.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileSample {
    /// Distance along the trajectory (m, horizontal).
    pub along_m: f64,
    /// The point on the surface.
    pub point: DVec3,
    /// The surface is level there (its region slopes less than 1°). Bridged columns are
    /// left out of the profile.
    pub level: bool,
}

/// The walk surface under the target trajectory every half voxel (m): the column heights
/// of the model, not the regions' planes, so a threshold of a centimetre shows.
pub fn threshold_profile(ctx: &Context) -> Vec<ProfileSample> {
    let Some(plan) = ctx.plan else { return Vec::new() };
    let pts = &plan.trajectory.points;
    let step = ctx.model.voxel_size() * 0.5;
    let mut out = Vec::new();
    let mut along = 0.0;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).truncate().length();
        let n = (len / step).ceil().max(1.0) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            let p = a.lerp(b, t);
            // Bridged columns take the region's plane, not a measured height: left out.
            if let Some(s) = ctx.model.support(p.truncate(), p.z, 0.05).filter(|s| !s.bridged) {
                let level = ctx.model.region(s.region).is_some_and(|r| r.slope_deg < 1.0);
                out.push(ProfileSample {
                    along_m: along + t * len,
                    point: DVec3::new(p.x, p.y, s.z),
                    level,
                });
            }
        }
        along += len;
    }
    out
}

/// A level change found on the surface profile.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bump {
    height_m: f64,
    at: DVec3,
    ridge: bool,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Ridges (thresholds) and small steps on the profile: each sample against the median
/// height 0.2–0.6 m before and after it, all on level surfaces.
fn bumps(
    profile: &[ProfileSample],
    detect_m: f64,
    detect_step_m: f64,
    max_step_m: f64,
) -> Vec<Bump> {
    const NEAR: f64 = 0.2;
    const FAR: f64 = 0.6;
    const MAX_RIDGE_M: f64 = 0.5;
    let n = profile.len();
    let mut ridge = vec![f64::NAN; n];
    let mut step = vec![f64::NAN; n];
    let (mut lo, mut hi) = (0usize, 0usize);
    for i in 0..n {
        let d = profile[i].along_m;
        while lo < n && profile[lo].along_m < d - FAR {
            lo += 1;
        }
        while hi < n && profile[hi].along_m <= d + FAR {
            hi += 1;
        }
        if !profile[i].level {
            continue;
        }
        let win = &profile[lo..hi];
        if win.iter().any(|s| !s.level) {
            continue;
        }
        let mut left: Vec<f64> =
            win.iter().filter(|s| s.along_m < d - NEAR).map(|s| s.point.z).collect();
        let mut right: Vec<f64> =
            win.iter().filter(|s| s.along_m > d + NEAR).map(|s| s.point.z).collect();
        if left.len() < 4 || right.len() < 4 {
            continue;
        }
        let (bl, br) = (median(&mut left), median(&mut right));
        ridge[i] = profile[i].point.z - bl.max(br);
        step[i] = (br - bl).abs();
    }
    let mut out = Vec::new();
    // Ridges: runs of samples above both sides, at most 0.5 m long, two samples or more.
    let mut i = 0;
    while i < n {
        if !(ridge[i] > detect_m) {
            i += 1;
            continue;
        }
        let s = i;
        while i < n && ridge[i] > detect_m * 0.5 {
            i += 1;
        }
        let run = s..i;
        let len = profile[i - 1].along_m - profile[s].along_m;
        if run.len() >= 2 && len <= MAX_RIDGE_M {
            let top = run.clone().map(|k| ridge[k]).fold(0.0, f64::max);
            let (sum, cnt, at) = run.clone().filter(|&k| ridge[k] >= 0.5 * top).fold(
                (0.0, 0usize, profile[s].point),
                |(sm, c, at), k| {
                    let at = if ridge[k] >= top { profile[k].point } else { at };
                    (sm + ridge[k], c + 1, at)
                },
            );
            out.push(Bump { height_m: sum / cnt.max(1) as f64, at, ridge: true });
        }
    }
    // Small steps (below the graph's step threshold): the largest difference of a run.
    let mut i = 0;
    while i < n {
        if !(step[i] > detect_step_m && step[i] < max_step_m) || ridge[i] > detect_m * 0.5 {
            i += 1;
            continue;
        }
        let s = i;
        while i < n && step[i] > detect_step_m && !(ridge[i] > detect_m * 0.5) {
            i += 1;
        }
        if i - s >= 3 {
            let (k, h) =
                (s..i).map(|k| (k, step[k])).fold((s, 0.0), |b, x| if x.1 > b.1 { x } else { b });
            out.push(Bump { height_m: h, at: profile[k].point, ridge: false });
        }
    }
    merge(out)
}

/// Bumps closer than this (m) are one place: a threshold's two edges, or a threshold and
/// the dip of the windows around it.
const MERGE_M: f64 = 0.5;

/// One bump per place, the highest; ridges first.
fn merge(mut v: Vec<Bump>) -> Vec<Bump> {
    v.sort_by(|a, b| b.ridge.cmp(&a.ridge).then(b.height_m.total_cmp(&a.height_m)));
    let mut out: Vec<Bump> = Vec::new();
    for b in v {
        if out.iter().all(|o| o.at.truncate().distance(b.at.truncate()) > MERGE_M) {
            out.push(b);
        }
    }
    out
}

/// Level changes off the stairs: the route's step edges that no flight owns (single steps,
/// kerbs), and thresholds and small steps read from the surface profile under the route
/// (the route graph joins surfaces less than 3 cm apart without a step edge, and the model
/// keeps a 12 mm threshold in the floor's region: only the column heights show it).
#[derive(Debug, Clone, Copy)]
pub struct LevelChanges {
    /// Ridges on the surface profile lower than this are noise (m). 7 mm: on the scanned
    /// synthetic office (3 mm range noise, 5 cm voxels) level floors show ridges of up to
    /// 6.5 mm. ADA's 6.4 mm and Japan's 5 mm changes are therefore below what a scan of
    /// this quality resolves; only a step edge of the graph shows them.
    pub detect_m: f64,
    /// Small steps (one level to another, below the graph's step threshold) on the
    /// profile lower than this are noise (m): the medians either side differ by up to
    /// 6 mm on level floors near a threshold.
    pub detect_step_m: f64,
}

impl Default for LevelChanges {
    fn default() -> Self {
        LevelChanges { detect_m: 0.007, detect_step_m: 0.01 }
    }
}

impl LevelChanges {
    fn judge(&self, ctx: &Context, h: f64, at: DVec3, what: &str, out: &mut Vec<Finding>) {
        let lim = ctx.limits();
        let l = &lim.level_change;
        let bevel = lim
            .level_change_bevelled
            .map(|b| {
                if h <= b.value {
                    format!(" (allowed up to {:.0} mm only if bevelled 1:2, §303.3; the scan cannot resolve a bevel)", b.value * 1000.0)
                } else {
                    format!(" (over {:.0} mm: must be ramped, §303.4)", b.value * 1000.0)
                }
            })
            .unwrap_or_default();
        match judge(h, l.value, Bound::AtMost, tolerance::HEIGHT_M) {
            Some(sev) => out.push(
                Finding::against(
                    l,
                    sev,
                    h,
                    l.value,
                    "m",
                    at,
                    format!("{what} of {:.1} mm{bevel}", h * 1000.0),
                )
                .with_element(what.to_string()),
            ),
            None => out.push(
                Finding::info(
                    "route/level change",
                    "surface profile under the route",
                    h,
                    "m",
                    at,
                    format!("{what} of {:.1} mm: within {}", h * 1000.0, l.rule),
                )
                .with_element(what.to_string()),
            ),
        }
    }
}

impl Criterion for LevelChanges {
    fn name(&self) -> &'static str {
        "level changes"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        if ctx.plan.is_none() {
            return;
        }
        let owned: Vec<u32> = route_flights(ctx).into_iter().flat_map(|f| f.edges).collect();
        let ids = ctx.plan.map(|p| p.route.edges.as_slice()).unwrap_or_default();
        for &eid in ids {
            let Some(e) = ctx.graph.edge(eid) else { continue };
            if !e.is_step() || owned.contains(&eid) {
                continue;
            }
            // Between two level regions their mean heights are the most accurate; where one
            // slopes (the side of a ramp) only the graph's step height at the edge is.
            let h = match (ctx.model.region(e.regions[0]), ctx.model.region(e.regions[1])) {
                (Some(a), Some(b)) if a.slope_deg < 1.0 && b.slope_deg < 1.0 => {
                    (a.height_m - b.height_m).abs()
                }
                _ => e.step_m,
            };
            let at = match (ctx.graph.node(e.a), ctx.graph.node(e.b)) {
                (Some(a), Some(b)) => (a.position + b.position) * 0.5,
                _ => ctx.from,
            };
            self.judge(ctx, h, at, "single step", out);
        }
        let max_step = ctx.graph.params().step_min_m;
        for b in bumps(&threshold_profile(ctx), self.detect_m, self.detect_step_m, max_step) {
            let what = if b.ridge { "threshold" } else { "level change" };
            self.judge(ctx, b.height_m, b.at, what, out);
        }
    }
}

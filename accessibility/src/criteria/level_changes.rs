//! Level changes on the route that are not part of a stair: single steps, small steps and
//! thresholds too low for the route graph to see, each measured as an edge between two
//! fitted surfaces with its uncertainty ([`edges`](super::edges)), and objects on the floor
//! told apart from changes of level.

use glam::{DVec2, DVec3};
use pointenv::SurfaceEvidence;

use super::edges::{fit_edge, fit_lip, EdgeFit};
use super::stairs::route_flights;
use super::Criterion;
use crate::context::Context;
use crate::finding::{Bound, Finding, Severity};
use crate::rule_ids;
use crate::uncertainty::{needed_uncertainty, verdict, Verdict, COVERAGE_K};

/// A sample of the route for [`surface_changes`]: a place on the walk surface and the
/// walking direction there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteSample {
    /// Distance along the route (m, horizontal).
    pub along_m: f64,
    /// The place, on the surface.
    pub at: DVec3,
    /// The walking direction (unit, horizontal).
    pub dir: DVec2,
}

/// What a change of the surface is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChangeKind {
    /// One level to another across the walking direction.
    Step,
    /// A raised strip across the whole width (a threshold).
    Threshold,
    /// Something standing on part of the width: an object on the floor, not a level change.
    Relief,
}

/// A change of the walk surface found on the route.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceChange {
    /// What it is.
    pub kind: ChangeKind,
    /// Its height (m): the step's offset (absolute), the threshold's mean height, the
    /// object's highest column.
    pub height_m: f64,
    /// Standard uncertainty of the height (m).
    pub uncertainty_m: f64,
    /// Where.
    pub at: DVec3,
    /// For relief: its length along and width across the walking direction (m).
    pub size_m: (f64, f64),
    /// The measurement it rests on (for pictures).
    pub fit: EdgeFit,
}

/// What [`surface_changes`] finds along a route.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RouteSurface {
    /// The changes, highest first, one per place.
    pub changes: Vec<SurfaceChange>,
    /// The largest expanded uncertainty (`COVERAGE_K · u`, m) of a step measured on the
    /// route, and where: a level change smaller than it could go unseen there.
    pub worst_resolution: Option<(f64, DVec3)>,
}

/// Changes closer than this (m) are one place: a threshold's two edges, or a change and
/// the fits around it whose far ends reach over it. Chosen: one side's reach plus the gap
/// (0.7 m), the farthest a fit can see an edge from.
const MERGE_M: f64 = super::edges::REACH_M + super::edges::STEP_GAP_M;

/// A ridge must stand this many standard uncertainties above the floor to be there.
/// Chosen: 3, not `COVERAGE_K`: the ridge is the highest of ~12 bins, and the highest of
/// 12 noise means passes 2σ about a quarter of the time, 3σ about 2 % of it.
const RIDGE_SIGMAS: f64 = 3.0;

/// Changes lower than this are not reported, however well measured (m). Chosen: 1 mm, a
/// fifth of the smallest limit (Japan's 5 mm) and the report's rounding (0.1 mm) ten
/// times over; an exact surface has float noise far below it.
pub const MIN_CHANGE_M: f64 = 0.001;

/// Changes of the surface along `samples` (in route order, about one column apart), in the
/// height band `±band_m` around each sample: steps lower than `max_step_m` (higher ones are
/// the route graph's step edges), thresholds and objects. A change is kept only when it is
/// there beyond its noise (more than `COVERAGE_K` standard uncertainties).
pub fn surface_changes<E: SurfaceEvidence + ?Sized>(
    env: &E,
    samples: &[RouteSample],
    band_m: f64,
    max_step_m: f64,
) -> RouteSurface {
    let mut buf = Vec::new();
    let fits: Vec<Option<EdgeFit>> =
        samples.iter().map(|s| fit_edge(env, s.at, s.dir, band_m, &mut buf)).collect();
    let mut worst: Option<(f64, DVec3)> = None;
    for f in fits.iter().flatten() {
        if let Some(s) = f.step {
            let r = COVERAGE_K * s.uncertainty_m;
            if worst.is_none_or(|w| r > w.0) {
                worst = Some((r, f.at));
            }
        }
    }
    let ridge_at = |f: &EdgeFit| {
        f.ridge.filter(|r| {
            r.height_m > RIDGE_SIGMAS * r.uncertainty_m
                && r.height_m >= MIN_CHANGE_M
                && r.height_m < max_step_m
        })
    };
    let step_at = |f: &EdgeFit| {
        f.step.filter(|s| {
            s.offset_m.abs() > COVERAGE_K * s.uncertainty_m
                && s.offset_m.abs() >= MIN_CHANGE_M
                && s.offset_m.abs() < max_step_m
                && s.consistent
        })
    };
    let mut found: Vec<SurfaceChange> = Vec::new();
    // Ridges: per run of samples that see one, the sample where it stands highest.
    for run in runs(samples, &fits, |f| ridge_at(f).is_some()) {
        let best = run
            .iter()
            .filter_map(|&i| fits[i].as_ref().and_then(|f| ridge_at(f).map(|r| (i, r))))
            .max_by(|a, b| a.1.height_m.total_cmp(&b.1.height_m));
        let Some((i, r)) = best else { continue };
        let Some(fit) = fits[i].clone() else { continue };
        let at = fit.at + (fit.dir * r.at_u_m).extend(0.0);
        let change = if r.across_whole_width {
            SurfaceChange {
                kind: ChangeKind::Threshold,
                height_m: r.height_m,
                uncertainty_m: r.uncertainty_m,
                at,
                size_m: (r.length_m, r.width_m),
                fit,
            }
        } else {
            SurfaceChange {
                kind: ChangeKind::Relief,
                height_m: r.top_m,
                uncertainty_m: r.uncertainty_m,
                at,
                size_m: (r.length_m, r.width_m),
                fit,
            }
        };
        found.push(change);
    }
    // Steps: per run of one sign, the sample whose two fits are cleanest (the edge within
    // the gap; a fit whose side reaches over the edge sees a tilted plane and an offset of
    // the other sign beyond it, a run of its own).
    let up = runs(samples, &fits, |f| step_at(f).is_some_and(|s| s.offset_m > 0.0));
    let down = runs(samples, &fits, |f| step_at(f).is_some_and(|s| s.offset_m < 0.0));
    for run in up.into_iter().chain(down) {
        let best = run
            .iter()
            .filter_map(|&i| fits[i].as_ref().and_then(|f| step_at(f).map(|s| (i, s))))
            .min_by(|a, b| a.1.rms_m.total_cmp(&b.1.rms_m));
        let Some((i, s)) = best else { continue };
        let Some(fit) = fits[i].clone() else { continue };
        // The cleanest sample's noise is the lowest of the run by choice: its uncertainty
        // is scaled up to the run's median noise, so that the choice does not shrink it.
        let mut rms: Vec<f64> = run
            .iter()
            .filter_map(|&k| fits[k].as_ref().and_then(|f| f.step).map(|s| s.rms_m))
            .collect();
        rms.sort_by(f64::total_cmp);
        let median = rms.get(rms.len() / 2).copied().unwrap_or(s.rms_m);
        let scale = if s.rms_m > 0.0 { (median / s.rms_m).max(1.0) } else { 1.0 };
        found.push(SurfaceChange {
            kind: ChangeKind::Step,
            height_m: s.offset_m.abs(),
            uncertainty_m: s.uncertainty_m * scale,
            at: fit.at,
            size_m: (0.0, 0.0),
            fit,
        });
    }
    RouteSurface { changes: merge(found), worst_resolution: worst }
}

/// Runs of consecutive samples (no more than 1.5 sample spacings apart) where `pred` holds.
fn runs(
    samples: &[RouteSample],
    fits: &[Option<EdgeFit>],
    pred: impl Fn(&EdgeFit) -> bool,
) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut last: Option<(usize, f64)> = None;
    let spacing = samples
        .windows(2)
        .map(|w| w[1].along_m - w[0].along_m)
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    for (i, f) in fits.iter().enumerate() {
        if !f.as_ref().is_some_and(&pred) {
            continue;
        }
        let d = samples[i].along_m;
        match last {
            Some((_, ld)) if d - ld <= 1.5 * spacing.min(1.0) + 1e-9 => {
                if let Some(r) = out.last_mut() {
                    r.push(i);
                }
            }
            _ => out.push(vec![i]),
        }
        last = Some((i, d));
    }
    out
}

/// One change per place: the highest first (a threshold's edges seen as steps are lower
/// than the threshold; the fits that reach over a step see less than the step), and of
/// equal ones thresholds, then objects, then steps.
fn merge(mut v: Vec<SurfaceChange>) -> Vec<SurfaceChange> {
    let rank = |k: ChangeKind| match k {
        ChangeKind::Threshold => 0,
        ChangeKind::Relief => 1,
        ChangeKind::Step => 2,
    };
    v.sort_by(|a, b| b.height_m.total_cmp(&a.height_m).then(rank(a.kind).cmp(&rank(b.kind))));
    let mut out: Vec<SurfaceChange> = Vec::new();
    for c in v {
        if out.iter().all(|o| o.at.truncate().distance(c.at.truncate()) > MERGE_M) {
            out.push(c);
        }
    }
    out
}

/// The route's samples for [`surface_changes`]: the target trajectory every two columns
/// (a step's clean fits span ±(gap − half a column), 15 cm, so one sample always falls
/// there), on the measured surface. Left out: bridged columns (no measured height), and
/// places whose fits would reach onto a stair tread or a surface steeper than 1:20 (ADA
/// 405.1: a ramp), whose junctions with the floor are kinks, not level changes, and are
/// judged by the stair and ramp criteria.
pub fn route_samples(ctx: &Context) -> Vec<RouteSample> {
    let Some(plan) = ctx.plan else { return Vec::new() };
    let pts = &plan.trajectory.points;
    // Every two columns; an exact surface that reports no column size is sampled every
    // 5 cm (chosen: the model's default column), never in zero steps.
    let column = ctx.model.column_size();
    let step = 2.0 * if column > 0.0 && column.is_finite() { column } else { 0.05 };
    let treads: Vec<u32> = ctx.model.stairs().iter().flat_map(|s| s.treads.clone()).collect();
    let ramp_deg = crate::finding::ramp_threshold_deg();
    let excluded = |r: u32| {
        treads.contains(&r) || ctx.model.region_plane(r).is_some_and(|g| g.slope_deg > ramp_deg)
    };
    let reach = super::edges::REACH_M;
    let mut out = Vec::new();
    let mut along = 0.0;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).truncate().length();
        let Some(dir) = (b - a).truncate().try_normalize() else { continue };
        let n = (len / step).ceil().max(1.0) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            let p = a.lerp(b, t);
            // Chosen: 5 cm, the height a trajectory point may sit off the surface.
            let Some(s) = ctx.model.support(p.truncate(), p.z, 0.05).filter(|s| !s.bridged) else {
                continue;
            };
            // The surface under the window's ends and middles, ahead and behind.
            let near_excluded = [-reach, -reach / 2.0, 0.0, reach / 2.0, reach].iter().any(|&u| {
                ctx.model
                    .support(p.truncate() + dir * u, s.z, 0.1)
                    .is_some_and(|q| excluded(q.region))
            });
            if near_excluded {
                continue;
            }
            out.push(RouteSample { along_m: along + t * len, at: DVec3::new(p.x, p.y, s.z), dir });
        }
        along += len;
    }
    out
}

/// Level changes off the stairs: the route's step edges that no flight owns (single steps,
/// kerbs), and thresholds and small steps measured on the surface under the route (the
/// route graph joins surfaces less than 3 cm apart without a step edge). Each is judged
/// with its uncertainty: a violation only beyond the limit by more than `COVERAGE_K`
/// standard uncertainties, "cannot tell" within them.
#[derive(Debug, Clone, Copy, Default)]
pub struct LevelChanges;

/// The height band around the route read for small changes (m): the route graph's step
/// threshold plus 2 cm (chosen: room for the noise of the higher side).
fn band(max_step_m: f64) -> f64 {
    max_step_m + 0.02
}

impl LevelChanges {
    #[allow(clippy::too_many_arguments)]
    fn judge(&self, ctx: &Context, h: f64, u: f64, at: DVec3, what: &str, out: &mut Vec<Finding>) {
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
        let pm = Finding::plus_minus(h, u, 1000.0, "mm", 1);
        let f = match verdict(h, u, l.value, Bound::AtMost) {
            Verdict::Violation => Finding::against(
                l,
                Severity::Violation,
                h,
                l.value,
                "m",
                at,
                format!("{what} of {pm}{bevel}"),
            ),
            Verdict::CannotTell => {
                let need = needed_uncertainty(h, l.value);
                let mut f = Finding::against(
                    l,
                    Severity::CannotTell,
                    h,
                    l.value,
                    "m",
                    at,
                    format!(
                        "{what} of {pm}: cannot tell at this scan quality against {:.1} mm; \
                         deciding needs a height uncertainty of {:.1} mm or less (denser or \
                         less noisy points here)",
                        l.value * 1000.0,
                        need * 1000.0
                    ),
                );
                f.needed_uncertainty = Some(need);
                f
            }
            Verdict::Complies => {
                // Chosen: a change under half the limit is not worth a line of the report.
                if h < 0.5 * l.value {
                    return;
                }
                Finding::info(
                    rule_ids::route::LEVEL_CHANGE,
                    "surface fits either side of the edge",
                    h,
                    "m",
                    at,
                    format!("{what} of {pm}: within {}", l.rule),
                )
            }
        };
        out.push(f.with_uncertainty(u).with_element(what.to_string()));
    }
}

impl LevelChanges {
    /// The lips at both ends of every run of the model's ramps that the route walks: a
    /// ramp run must meet its landings without a change of level (ADA 2010 §405.4: "changes
    /// in level other than the running slope and cross slope are not permitted on ramp
    /// runs"), which the fits along the route leave to the ramps because a ramp's kink
    /// with its landing is no step ([`fit_lip`] tells the two apart).
    fn ramp_lips(
        &self,
        ctx: &Context,
        buf: &mut Vec<pointenv::SurfaceColumn>,
        out: &mut Vec<Finding>,
    ) {
        let used: Vec<u32> = ctx.route_nodes().map(|n| n.region).collect();
        for ramp in ctx.model.ramps() {
            for (k, run) in ramp.runs.iter().enumerate() {
                if !run.regions.iter().chain([&run.region]).any(|r| used.contains(r)) {
                    continue;
                }
                // The band holds the ramp's rise over the fit's reach, with room for noise.
                let band = run.slope_deg.to_radians().tan() * super::edges::REACH_M + 0.05;
                for (end, e) in [("foot", &run.low_end), ("head", &run.high_end)] {
                    let at = (e.a + e.b) * 0.5;
                    let Some(lip) = fit_lip(ctx.model, at, run.direction, band, buf) else {
                        continue;
                    };
                    let place = at + (run.direction * lip.junction_m).extend(0.0);
                    let what = format!("ramp {} run {k} {end} lip", ramp.id);
                    self.judge(ctx, lip.offset_m.abs(), lip.uncertainty_m, place, &what, out);
                }
            }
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
        let mut buf = Vec::new();
        for &eid in ids {
            let Some(e) = ctx.graph.edge(eid) else { continue };
            if !e.is_step() || owned.contains(&eid) {
                continue;
            }
            let (Some(a), Some(b)) = (ctx.graph.node(e.a), ctx.graph.node(e.b)) else {
                continue;
            };
            let at = (a.position + b.position) * 0.5;
            // The step measured across its edge: two planes fitted either side. Where that
            // fails (too few columns either side), the regions' heights, with the scan's
            // resolution of the two surfaces there and the method's validated accuracy.
            let dir = (b.position - a.position).truncate();
            let measured = fit_edge(ctx.model, at, dir, e.step_m * 0.5 + 0.05, &mut buf)
                .and_then(|f| f.step)
                .filter(|s| s.consistent && s.offset_m.abs() > 0.5 * e.step_m);
            let (h, u) = match measured {
                Some(s) => (s.offset_m.abs(), s.uncertainty_m),
                None => {
                    let h = match (
                        ctx.model.region_plane(e.regions[0]),
                        ctx.model.region_plane(e.regions[1]),
                    ) {
                        (Some(a), Some(b)) if a.slope_deg < 1.0 && b.slope_deg < 1.0 => {
                            (a.height_m - b.height_m).abs()
                        }
                        _ => e.step_m,
                    };
                    (h, ctx.place().rise(a.position, b.position, ctx.model.accuracy().height_m))
                }
            };
            self.judge(ctx, h, u, at, "single step", out);
        }
        self.ramp_lips(ctx, &mut buf, out);
        let max_step = ctx.graph.params().step_min_m;
        let found = surface_changes(ctx.model, &route_samples(ctx), band(max_step), max_step);
        let l = &ctx.limits().level_change;
        if let Some((r, at)) = found.worst_resolution {
            let f = if r >= l.value {
                // the uncertainty whose k·u is half the limit
                let need = l.value / COVERAGE_K / 2.0;
                let mut f = Finding::against(
                    l,
                    Severity::CannotTell,
                    r,
                    l.value,
                    "m",
                    at,
                    format!(
                        "level changes up to {:.1} mm could go unseen here: the scan's noise \
                         hides a change at the {:.1} mm limit; deciding needs a height \
                         uncertainty of {:.1} mm or less",
                        r * 1000.0,
                        l.value * 1000.0,
                        need * 1000.0
                    ),
                );
                f.needed_uncertainty = Some(need);
                f
            } else {
                Finding::info(
                    rule_ids::route::LEVEL_CHANGE_RESOLUTION,
                    "largest expanded uncertainty of the step fits along the route",
                    r,
                    "m",
                    at,
                    format!(
                        "the scan resolves level changes of {:.1} mm or more along the route",
                        r * 1000.0
                    ),
                )
            };
            out.push(f.with_uncertainty(r / COVERAGE_K));
        }
        for c in found.changes {
            match c.kind {
                ChangeKind::Threshold => {
                    self.judge(ctx, c.height_m, c.uncertainty_m, c.at, "threshold", out)
                }
                ChangeKind::Step => {
                    self.judge(ctx, c.height_m, c.uncertainty_m, c.at, "level change", out)
                }
                ChangeKind::Relief => out.push(
                    Finding::info(
                        rule_ids::route::RELIEF,
                        "column heights above the fitted floor, on part of the width",
                        c.height_m,
                        "m",
                        c.at,
                        format!(
                            "object or relief on the floor, {:.2} m along × {:.2} m across, \
                             {} high: not a change of level",
                            c.size_m.0,
                            c.size_m.1,
                            Finding::plus_minus(c.height_m, c.uncertainty_m, 1000.0, "mm", 0)
                        ),
                    )
                    .with_uncertainty(c.uncertainty_m)
                    .with_element("relief"),
                ),
            }
        }
    }
}

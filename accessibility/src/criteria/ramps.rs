//! Ramps: running slope, rise per run, landings, width, cross slope.

use glam::DVec3;
use pointenv::Ramp;

use super::Criterion;
use crate::context::Context;
use crate::finding::{judge, ramp_threshold_deg, ratio, slope_deg, Bound, Finding};
use crate::rules::{tolerance, Limit, Limits};
use crate::uncertainty::{combine, COVERAGE_K};

use super::slope_fit::SlopeFit;
use crate::rule_ids;

/// One sloped run as the criteria judge it, each measure with its standard uncertainty.
#[derive(Debug, Clone, PartialEq)]
struct Run {
    element: String,
    slope_deg: f64,
    u_slope_deg: f64,
    cross_slope_deg: Option<(f64, f64)>,
    rise_m: Option<(f64, f64)>,
    width_m: Option<(f64, f64)>,
    location: DVec3,
}

/// Standard uncertainty of a fitted slope (degrees): the fit's own, with the environment's
/// validated accuracy `floor_2u_deg`.
fn slope_u(fit_u_deg: Option<f64>, floor_2u_deg: f64) -> f64 {
    combine(&[floor_2u_deg / COVERAGE_K, fit_u_deg.unwrap_or(0.0)])
}

/// The slope limit for a ramp of total rise `rise` (Japan allows 1:8 up to 16 cm).
fn slope_limit(lim: &'static Limits, rise: Option<f64>) -> &'static Limit {
    match (&lim.short_ramp, rise) {
        (Some((l, max_rise)), Some(r)) if r <= *max_rise + tolerance::HEIGHT_M => l,
        _ => &lim.ramp_slope,
    }
}

fn judge_run(ctx: &Context, run: &Run, total_rise: Option<f64>, out: &mut Vec<Finding>) {
    let lim = ctx.limits();
    let sl = slope_limit(lim, total_rise);
    let limit_deg = slope_deg(sl.value);
    let el = &run.element;
    if let Some(sev) = judge(run.slope_deg, limit_deg, Bound::AtMost, COVERAGE_K * run.u_slope_deg)
    {
        out.push(
            Finding::against(
                sl,
                sev,
                run.slope_deg,
                limit_deg,
                "deg",
                run.location,
                format!(
                    "{el}: running slope {:.2}° ({}), steeper than {}",
                    run.slope_deg,
                    ratio(run.slope_deg.to_radians().tan()),
                    ratio(sl.value)
                ),
            )
            .with_uncertainty(run.u_slope_deg)
            .with_element(el.clone()),
        );
    }
    if let Some((rise, u)) = run.rise_m {
        let l = &lim.ramp_rise_per_run;
        if let Some(sev) = judge(rise, l.value, Bound::AtMost, COVERAGE_K * u) {
            out.push(
                Finding::against(
                    l,
                    sev,
                    rise,
                    l.value,
                    "m",
                    run.location,
                    format!("{el}: rises {:.0} mm in one run", rise * 1000.0),
                )
                .with_uncertainty(u)
                .with_element(el.clone()),
            );
        }
    }
    if let Some((w, u)) = run.width_m {
        let l = &lim.ramp_width;
        if let Some(sev) = judge(w, l.value, Bound::AtLeast, COVERAGE_K * u) {
            out.push(
                Finding::against(
                    l,
                    sev,
                    w,
                    l.value,
                    "m",
                    run.location,
                    format!("{el}: {:.0} mm wide", w * 1000.0),
                )
                .with_uncertainty(u)
                .with_element(el.clone()),
            );
        }
    }
    if let (Some((cs, u)), Some(l)) = (run.cross_slope_deg, &lim.cross_slope) {
        let limit_deg = slope_deg(l.value);
        if let Some(sev) = judge(cs.abs(), limit_deg, Bound::AtMost, COVERAGE_K * u) {
            out.push(
                Finding::against(
                    l,
                    sev,
                    cs.abs(),
                    limit_deg,
                    "deg",
                    run.location,
                    format!("{el}: cross slope {:.2}°", cs.abs()),
                )
                .with_uncertainty(u)
                .with_element(el.clone()),
            );
        }
    }
}

fn judge_model_ramp(ctx: &Context, ramp: &Ramp, out: &mut Vec<Finding>) {
    let acc = ctx.model.accuracy();
    let rise = ramp.rise_m();
    let at = ramp
        .runs
        .first()
        .and_then(|r| ctx.model.region_plane(r.region))
        .map_or(DVec3::ZERO, |r| r.centroid);
    out.push(
        Finding::info(
            rule_ids::ramp::FIGURES,
            "the environment model's ramp (pointenv)",
            ramp.slope_deg(),
            "deg",
            at,
            format!(
                "ramp {}: {} runs, {:.2} m rise over {:.2} m, steepest {:.2}°",
                ramp.id,
                ramp.runs.len(),
                rise,
                ramp.length_m(),
                ramp.slope_deg()
            ),
        )
        .with_element(format!("ramp {}", ramp.id)),
    );
    for (k, r) in ramp.runs.iter().enumerate() {
        let location = ctx.model.region_plane(r.region).map_or_else(
            || (r.low_end.a + r.low_end.b + r.high_end.a + r.high_end.b) * 0.25,
            |g| g.centroid,
        );
        // The slopes are measured here again, over the run's points with its ends trimmed
        // (see `trimmed_slopes`); the model's own figures when that is not possible.
        let fit = trimmed_slopes(ctx.model, r.region);
        let (slope, cross) =
            fit.map_or((r.slope_deg, r.cross_slope_deg), |f| (f.running_deg, f.cross_deg));
        let mid = |e: &pointenv::Segment| (e.a + e.b) * 0.5;
        let place = ctx.place();
        let run = Run {
            element: format!("ramp {} run {k}", ramp.id),
            slope_deg: slope,
            u_slope_deg: slope_u(fit.map(|f| f.u_running_deg), acc.slope_deg),
            cross_slope_deg: Some((cross, slope_u(fit.map(|f| f.u_cross_deg), acc.slope_deg))),
            rise_m: Some((r.rise_m, place.rise(mid(&r.low_end), mid(&r.high_end), acc.height_m))),
            width_m: Some((r.width_m, place.width(location, acc.width_m))),
            location,
        };
        judge_run(ctx, &run, Some(rise), out);
    }
    let l = &ctx.limits().landing_length;
    for (k, landing) in ramp.landings.iter().enumerate() {
        let at = ctx.model.region_plane(landing.region).map_or(at, |g| g.centroid);
        // Read where the landing is: a landing round a corner has its centroid off it.
        let u = ctx.place().width(on_region(ctx.model, landing.region, at), acc.length_m);
        if let Some(sev) = judge(landing.length_m, l.value, Bound::AtLeast, COVERAGE_K * u) {
            out.push(
                Finding::against(
                    l,
                    sev,
                    landing.length_m,
                    l.value,
                    "m",
                    at,
                    format!(
                        "ramp {} landing {k}: {:.0} mm long",
                        ramp.id,
                        landing.length_m * 1000.0
                    ),
                )
                .with_uncertainty(u)
                .with_element(format!("ramp {} landing {k}", ramp.id)),
            );
        }
    }
}

/// The column of region `region` nearest `at`, at the region's height (`at` when the
/// region has none).
fn on_region(model: &dyn pointenv::Environment, region: u32, at: DVec3) -> DVec3 {
    let z = model.region_plane(region).map_or(at.z, |g| g.height_m);
    let mut cells = Vec::new();
    model.region_footprint(region, &mut cells);
    cells
        .into_iter()
        .min_by(|a, b| {
            a.distance_squared(at.truncate()).total_cmp(&b.distance_squared(at.truncate()))
        })
        .map_or(at, |c| c.extend(z))
}

/// Share of a sloped region's length trimmed at each end before the slope fit: a run's
/// foot and head blend into the landings (points within the plane tolerance of both).
const TRIM: f64 = 0.2;

/// Share of a sloped region's width trimmed at each side before the fit (parapet feet,
/// ragged scan edges).
const TRIM_SIDE: f64 = 0.1;

/// Running and cross slope of a sloped region (degrees), as [`trimmed_slopes`] measures
/// them.
pub fn trimmed_slopes_deg(model: &dyn pointenv::Environment, region: u32) -> Option<(f64, f64)> {
    trimmed_slopes(model, region).map(|f| (f.running_deg, f.cross_deg))
}

/// Running and cross slope of a sloped region with their standard uncertainties: a
/// least-squares plane over its points along the region's gradient, with the ends (20 %)
/// and sides (10 %) trimmed. The whole-region plane reads a short run flatter than it is
/// (the 1:8 ramp of the synthetic office: 6.5° against 7.1°), as the blend into the
/// landings at its ends weighs much on a short run.
pub fn trimmed_slopes(model: &dyn pointenv::Environment, region: u32) -> Option<SlopeFit> {
    let g = model.region_plane(region)?;
    SlopeFit::of_region(model, region, g.gradient, TRIM, TRIM_SIDE)
}

/// Sloped stretches of the audited way (the route, or the way it was refused on) on regions no model ramp owns: consecutive route nodes on
/// regions steeper than 1:20 (ADA §402.2: steeper walking surfaces are ramps), one run
/// per region; slope from the region's plane, rise from the level surfaces before and
/// after the stretch.
fn route_runs(ctx: &Context) -> Vec<(Run, Option<f64>)> {
    let nodes: Vec<_> = ctx.audited_nodes().collect();
    let ramp_deg = ramp_threshold_deg();
    let acc = ctx.model.accuracy();
    let owned = |r: u32| ctx.model.ramps().iter().any(|m| m.runs.iter().any(|x| x.region == r));
    let sloped =
        |r: u32| ctx.model.region_plane(r).is_some_and(|g| g.slope_deg > ramp_deg) && !owned(r);
    let level_z = |i: usize| {
        let n = nodes[i];
        ctx.model.region_plane(n.region).map_or(n.position.z, |g| {
            if g.slope_deg <= ramp_deg {
                g.plane_z(n.position.x, n.position.y)
            } else {
                n.position.z
            }
        })
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < nodes.len() {
        if !sloped(nodes[i].region) {
            i += 1;
            continue;
        }
        let start = i;
        let region = nodes[i].region;
        while i < nodes.len() && nodes[i].region == region {
            i += 1;
        }
        let Some(g) = ctx.model.region_plane(region) else { continue };
        let rise = (start > 0 && i < nodes.len()).then(|| (level_z(i) - level_z(start - 1)).abs());
        let fit = trimmed_slopes(ctx.model, region);
        let rise_u = |r: f64| {
            let (a, b) = (nodes[start - 1].position, nodes[i].position);
            (r, ctx.place().rise(a, b, ctx.model.accuracy().height_m))
        };
        let run = Run {
            element: format!("sloped region {region}"),
            slope_deg: fit.map_or(g.slope_deg, |f| f.running_deg),
            u_slope_deg: slope_u(fit.map(|f| f.u_running_deg), acc.slope_deg),
            cross_slope_deg: fit
                .map(|f| (f.cross_deg, slope_u(Some(f.u_cross_deg), acc.slope_deg))),
            rise_m: rise.map(rise_u),
            width_m: None,
            location: g.centroid,
        };
        out.push((run, rise));
    }
    out.dedup_by(|a, b| a.0.element == b.0.element);
    out
}

/// The ramps the [audited way](Context::audited_way) uses, whether the walk arrives, stops
/// or the route is refused (or, with `all`, every ramp of the model): each run's slope
/// (1:12; Japan 1:8 up to 16 cm of rise), rise per run, width and cross slope, and each
/// landing's length. Sloped parts of the route that the model does not name as a ramp are
/// judged as ramp runs from the route graph and the regions.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ramps {
    /// Judge every ramp of the model (whole-building mode).
    pub all: bool,
}

impl Criterion for Ramps {
    fn name(&self) -> &'static str {
        "ramps"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let used: Vec<u32> = ctx.audited_nodes().map(|n| n.region).collect();
        for ramp in ctx.model.ramps() {
            let on_way = ramp
                .runs
                .iter()
                .any(|r| used.contains(&r.region) || r.regions.iter().any(|x| used.contains(x)));
            if self.all || on_way {
                judge_model_ramp(ctx, ramp, out);
            }
        }
        for (run, rise) in route_runs(ctx) {
            out.push(
                Finding::info(
                    rule_ids::ramp::FIGURES,
                    "route graph nodes on a sloped walk-surface region (plane fit)",
                    run.slope_deg,
                    "deg",
                    run.location,
                    format!(
                        "{}: slope {:.2}°{}",
                        run.element,
                        run.slope_deg,
                        rise.map(|r| format!(", rise {:.0} mm", r * 1000.0)).unwrap_or_default()
                    ),
                )
                .with_element(run.element.clone()),
            );
            judge_run(ctx, &run, rise, out);
        }
    }
}

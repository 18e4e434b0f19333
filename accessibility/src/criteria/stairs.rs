//! Stairs: riser heights, tread depths and their uniformity, and for the model's stairs
//! the clear width, the rise of the flight and the landings at its ends.

use glam::{DVec2, DVec3};
use pointenv::Stair;

use super::Criterion;
use crate::context::Context;
use crate::finding::{judge, Bound, Finding, Severity};
use crate::rules::{tolerance, Limit};
use crate::uncertainty::COVERAGE_K;

/// Step edges closer than this (m, horizontally) belong to one flight when no stair is in
/// the model (two goings: a flight's nosings are a going apart).
const FLIGHT_LINK_M: f64 = 0.75;

/// A flight of steps the route climbs or descends.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// The model's stair, when the model names one.
    pub stair: Option<usize>,
    /// Riser heights (m) bottom to top, each with its location (the nosing's middle).
    pub risers: Vec<(f64, DVec3)>,
    /// Tread goings (m) bottom to top, each with its location.
    pub goings: Vec<(f64, DVec3)>,
    /// The route's step edges on it.
    pub edges: Vec<u32>,
}

impl Flight {
    /// How it is named in findings: `"stair 0"`, or `"steps"` when the model has none.
    pub fn name(&self) -> String {
        self.stair.map_or_else(|| "steps".to_string(), |s| format!("stair {s}"))
    }
}

fn flight_of_stair(s: &Stair, ctx: &Context) -> Flight {
    let risers = s
        .riser_heights_m
        .iter()
        .enumerate()
        .map(|(i, &h)| {
            let at = s.nosings.get(i).map_or(DVec3::ZERO, |n| (n.a + n.b) * 0.5);
            (h, at)
        })
        .collect();
    let goings = s
        .goings_m
        .iter()
        .enumerate()
        .map(|(i, &g)| {
            let at = s
                .treads
                .get(i)
                .and_then(|&t| ctx.model.region(t))
                .map_or(DVec3::ZERO, |r| r.centroid);
            (g, at)
        })
        .collect();
    Flight { stair: Some(s.id), risers, goings, edges: Vec::new() }
}

/// Where region `r` is in stair `s`'s sequence of surfaces: 0 its bottom, `k` its tread
/// `k - 1`, `risers()` its top.
fn level_of(s: &Stair, r: u32) -> Option<usize> {
    if r == s.bottom {
        return Some(0);
    }
    if r == s.top {
        return Some(s.treads.len() + 1);
    }
    s.treads.iter().position(|&t| t == r).map(|k| k + 1)
}

/// The riser (counted from 0 at the bottom) of stair `s` that a step edge between regions
/// `r` climbs: the lower of the two surfaces' levels. `None` when either surface is not
/// the stair's.
pub fn riser_index(s: &Stair, r: [u32; 2]) -> Option<usize> {
    let (a, b) = (level_of(s, r[0])?, level_of(s, r[1])?);
    (a != b).then_some(a.min(b))
}

/// True when the step edge with regions `r` is a riser of stair `s`.
fn is_riser_of(s: &Stair, r: [u32; 2]) -> bool {
    riser_index(s, r).is_some()
}

/// The flights of the [audited way](Context::audited_way) (the route, or the way the
/// profile was refused on): the model's stairs whose risers it crosses, and, for step edges
/// no model stair owns, chains of at least two steps (risers from the regions' heights,
/// goings from the tread regions' extent along the flight).
pub fn route_flights(ctx: &Context) -> Vec<Flight> {
    let edges: Vec<(u32, &routegraph::Edge)> =
        ctx.audited_edges().into_iter().map(|(id, e, _)| (id, e)).collect();
    let mut flights: Vec<Flight> = Vec::new();
    let mut loose: Vec<(u32, &routegraph::Edge)> = Vec::new();
    for &(id, e) in edges.iter().filter(|(_, e)| e.is_step()) {
        match ctx.model.stairs().iter().find(|s| is_riser_of(s, e.regions)) {
            Some(s) => match flights.iter_mut().find(|f| f.stair == Some(s.id)) {
                Some(f) => f.edges.push(id),
                None => {
                    let mut f = flight_of_stair(s, ctx);
                    f.edges.push(id);
                    flights.push(f);
                }
            },
            None => loose.push((id, e)),
        }
    }
    // Chains of loose step edges.
    let mid = |e: &routegraph::Edge| {
        let (a, b) = (ctx.graph.node(e.a), ctx.graph.node(e.b));
        match (a, b) {
            (Some(a), Some(b)) => (a.position + b.position) * 0.5,
            _ => DVec3::ZERO,
        }
    };
    let mut chain: Vec<(u32, &routegraph::Edge)> = Vec::new();
    let flush = |chain: &mut Vec<(u32, &routegraph::Edge)>, flights: &mut Vec<Flight>| {
        if chain.len() >= 2 {
            flights.push(flight_of_chain(ctx, chain, &mid));
        }
        chain.clear();
    };
    for (id, e) in loose {
        if let Some(&(_, last)) = chain.last() {
            if mid(last).truncate().distance(mid(e).truncate()) > FLIGHT_LINK_M {
                flush(&mut chain, &mut flights);
            }
        }
        chain.push((id, e));
    }
    flush(&mut chain, &mut flights);
    flights
}

fn flight_of_chain(
    ctx: &Context,
    chain: &[(u32, &routegraph::Edge)],
    mid: &dyn Fn(&routegraph::Edge) -> DVec3,
) -> Flight {
    let height = |r: u32| ctx.model.region(r).map(|r| r.height_m);
    let dir = (mid(chain[chain.len() - 1].1) - mid(chain[0].1)).truncate().normalize_or_zero();
    let risers = chain
        .iter()
        .map(|(_, e)| {
            let h = match (height(e.regions[0]), height(e.regions[1])) {
                (Some(a), Some(b)) => (a - b).abs(),
                _ => e.step_m,
            };
            (h, mid(e))
        })
        .collect();
    // Treads: the regions between consecutive risers.
    let voxel = ctx.model.voxel_size();
    let mut goings = Vec::new();
    for w in chain.windows(2) {
        let shared = w[0].1.regions.iter().find(|r| w[1].1.regions.contains(r));
        if let (Some(&t), true) = (shared, dir != DVec2::ZERO) {
            let (lo, hi) = ctx
                .model
                .region_footprint(t)
                .map(|c| c.dot(dir))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
            if lo.is_finite() {
                let at = ctx.model.region(t).map_or(mid(w[0].1), |r| r.centroid);
                goings.push((hi - lo + voxel, at));
            }
        }
    }
    Flight { stair: None, risers, goings, edges: chain.iter().map(|c| c.0).collect() }
}

/// Stair risers (range, uniformity) and treads (depth, uniformity) of the flights the
/// route uses (or, with `all`, of every stair in the model).
#[derive(Debug, Clone, Copy, Default)]
pub struct Stairs {
    /// Judge every stair of the model, not only those on the route (whole-building mode).
    pub all: bool,
}

/// The measurement tolerance of a figure of `flight`: risers from heights; treads from the
/// model's nosing lines for a model stair, from region footprints for loose steps.
fn tread_tolerance(what: &str, flight: &str) -> f64 {
    if what.starts_with("riser") {
        tolerance::HEIGHT_M
    } else if flight.starts_with("stair") {
        tolerance::GOING_M
    } else {
        tolerance::LENGTH_M
    }
}

fn worst(values: &[(f64, DVec3)], larger: bool) -> Option<(usize, f64, DVec3)> {
    values
        .iter()
        .enumerate()
        .filter(|(_, v)| v.0.is_finite())
        .max_by(|a, b| if larger { a.1 .0.total_cmp(&b.1 .0) } else { b.1 .0.total_cmp(&a.1 .0) })
        .map(|(i, v)| (i, v.0, v.1))
}

#[allow(clippy::too_many_arguments)]
fn check(
    out: &mut Vec<Finding>,
    limit: &Limit,
    bound: Bound,
    values: &[(f64, DVec3)],
    what: &str,
    flight: &str,
    guidance: bool,
) {
    let Some((i, v, at)) = worst(values, bound == Bound::AtMost) else { return };
    let tol = tread_tolerance(what, flight);
    if let Some(mut sev) = judge(v, limit.value, bound, tol) {
        if guidance {
            // Guidance is advisory: a value the scan cannot decide against it is no line.
            if sev == Severity::CannotTell {
                return;
            }
            sev = Severity::Warning;
        }
        let cmp = if bound == Bound::AtMost { "above" } else { "below" };
        out.push(
            Finding::against(
                limit,
                sev,
                v,
                limit.value,
                "m",
                at,
                format!(
                    "{flight} {what} {i}: {:.0} mm, {cmp} the {:.0} mm limit",
                    v * 1000.0,
                    limit.value * 1000.0
                ),
            )
            .with_uncertainty(tol / COVERAGE_K)
            .with_element(format!("{flight} {what} {i}")),
        );
    }
}

/// Judges one flight.
pub fn judge_flight(ctx: &Context, f: &Flight, out: &mut Vec<Finding>) {
    let lim = ctx.limits();
    let name = f.name();
    let at = f.risers.first().map_or(DVec3::ZERO, |r| r.1);
    let range = |v: &[(f64, DVec3)]| {
        v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x.0), h.max(x.0)))
    };
    let (rlo, rhi) = range(&f.risers);
    let (glo, ghi) = range(&f.goings);
    out.push(
        Finding::info(
            "stair/risers",
            if f.stair.is_some() {
                "the environment model's stair (pointenv)"
            } else {
                "route step edges: region heights and tread extents"
            },
            rhi,
            "m",
            at,
            format!(
                "{name}: {} risers {:.0}–{:.0} mm, goings {}{}",
                f.risers.len(),
                rlo * 1000.0,
                rhi * 1000.0,
                if glo.is_finite() {
                    format!("{:.0}–{:.0} mm", glo * 1000.0, ghi * 1000.0)
                } else {
                    "unknown".into()
                },
                f.stair
                    .and_then(|id| ctx.model.stairs().iter().find(|s| s.id == id))
                    .map(|s| format!(", {:.0} mm wide", s.width_m * 1000.0))
                    .unwrap_or_default()
            ),
        )
        .with_element(name.clone()),
    );
    check(out, &lim.riser_max, Bound::AtMost, &f.risers, "riser", &name, false);
    if let Some(l) = &lim.riser_min {
        check(out, l, Bound::AtLeast, &f.risers, "riser", &name, false);
    }
    check(out, &lim.tread_min, Bound::AtLeast, &f.goings, "tread", &name, false);
    if let Some(l) = &lim.guidance_riser_max {
        check(out, l, Bound::AtMost, &f.risers, "riser", &name, true);
    }
    if let Some(l) = &lim.guidance_tread_min {
        check(out, l, Bound::AtLeast, &f.goings, "tread", &name, true);
    }
    for (what, v, lo, hi) in [("risers", &f.risers, rlo, rhi), ("treads", &f.goings, glo, ghi)] {
        let tol = tread_tolerance(what, &name);
        if v.len() < 2 {
            continue;
        }
        let spread = hi - lo;
        if let Some(sev) = judge(spread, lim.uniformity.value, Bound::AtMost, tol) {
            let at = worst(v, true).map_or(at, |w| w.2);
            out.push(
                Finding::against(
                    &lim.uniformity,
                    sev,
                    spread,
                    lim.uniformity.value,
                    "m",
                    at,
                    format!("{name} {what} differ by {:.0} mm", spread * 1000.0),
                )
                .with_uncertainty(tol / COVERAGE_K)
                .with_element(format!("{name} {what}")),
            );
        }
    }
}

/// Judges a model stair's clear width (against the rule set's minimum and, as a warning,
/// its guidance width), its rise as one flight, and the landings at its two ends.
fn judge_stair_geometry(ctx: &Context, s: &Stair, out: &mut Vec<Finding>) {
    let lim = ctx.limits();
    let name = format!("stair {}", s.id);
    let middle = |k: usize| s.nosings.get(k).map(|n| (n.a + n.b) * 0.5);
    let at = middle(s.nosings.len() / 2).unwrap_or(DVec3::ZERO);
    if s.width_m.is_finite() && s.width_m > 0.0 {
        for (limit, guidance) in
            [(Some(&lim.stair_width), false), (lim.guidance_stair_width.as_ref(), true)]
        {
            let Some(l) = limit else { continue };
            if let Some(sev) = judge(s.width_m, l.value, Bound::AtLeast, tolerance::WIDTH_M) {
                if guidance && sev == Severity::CannotTell {
                    break;
                }
                let sev = if guidance { Severity::Warning } else { sev };
                out.push(
                    Finding::against(
                        l,
                        sev,
                        s.width_m,
                        l.value,
                        "m",
                        at,
                        format!(
                            "{name}: {:.0} mm wide, below the {:.0} mm{}",
                            s.width_m * 1000.0,
                            l.value * 1000.0,
                            if guidance { " guidance" } else { " minimum" }
                        ),
                    )
                    .with_uncertainty(tolerance::WIDTH_M / COVERAGE_K)
                    .with_element(format!("{name} width")),
                );
                break;
            }
        }
    }
    let rise = s.rise_m();
    let l = &lim.flight_rise;
    if let Some(sev) = judge(rise, l.value, Bound::AtMost, tolerance::HEIGHT_M) {
        out.push(
            Finding::against(
                l,
                sev,
                rise,
                l.value,
                "m",
                at,
                format!(
                    "{name} rises {:.0} mm in one flight, above the {:.0} mm between landings",
                    rise * 1000.0,
                    l.value * 1000.0
                ),
            )
            .with_uncertainty(tolerance::HEIGHT_M / COVERAGE_K)
            .with_element(name.clone()),
        );
    }
    let need = lim.landing_of_stair(s.width_m);
    let l = &lim.stair_landing_length;
    for landing in super::stair_landings::landings(ctx.model, s) {
        if let Some(sev) = judge(landing.length_m, need, Bound::AtLeast, tolerance::LENGTH_M) {
            out.push(
                Finding::against(
                    l,
                    sev,
                    landing.length_m,
                    need,
                    "m",
                    landing.at,
                    format!(
                        "{name} {} landing: {:.0} mm long in the direction of travel, below \
                         {:.0} mm",
                        landing.end,
                        landing.length_m * 1000.0,
                        need * 1000.0
                    ),
                )
                .with_uncertainty(tolerance::LENGTH_M / COVERAGE_K)
                .with_element(format!("{name} {} landing", landing.end)),
            );
        }
    }
}

impl Criterion for Stairs {
    fn name(&self) -> &'static str {
        "stairs"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let mut flights = route_flights(ctx);
        if self.all {
            for s in ctx.model.stairs() {
                if !flights.iter().any(|f| f.stair == Some(s.id)) {
                    flights.push(flight_of_stair(s, ctx));
                }
            }
        }
        for f in &flights {
            judge_flight(ctx, f, out);
            if let Some(s) = f.stair.and_then(|id| ctx.model.stairs().iter().find(|s| s.id == id)) {
                judge_stair_geometry(ctx, s, out);
            }
        }
    }
}

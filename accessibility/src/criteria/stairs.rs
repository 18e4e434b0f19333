//! Stairs: riser heights, tread depths and their uniformity, and for the model's stairs
//! the clear width, the rise of the flight and the landings at its ends.

use glam::{DVec2, DVec3};
use pointenv::{Environment, Stair};

use super::Criterion;
use crate::context::Context;
use crate::finding::{judge, Bound, Finding, Severity};
use crate::place::PlaceUncertainty;
use crate::rule_ids;
use crate::rules::Limit;
use crate::uncertainty::{combine, COVERAGE_K};

/// Step edges closer than this (m, horizontally) belong to one flight when no stair is in
/// the model (two goings: a flight's nosings are a going apart).
const FLIGHT_LINK_M: f64 = 0.75;

/// One figure of a flight as measured on the scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// The value (m).
    pub value_m: f64,
    /// Where it is reported.
    pub at: DVec3,
    /// Its standard uncertainty (m), from the scan there and the method's accuracy
    /// ([`PlaceUncertainty`](crate::PlaceUncertainty)).
    pub uncertainty_m: f64,
}

/// How far from a nosing, along the flight, the surfaces either side of its riser are read
/// for their heights' uncertainty (m). Chosen: 0.1 m, inside the shortest tread the issue
/// asks for (0.15 m) and clear of the nosing's mixed columns.
const RISER_READ_M: f64 = 0.1;

/// A flight of steps the route climbs or descends.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// The model's stair, when the model names one.
    pub stair: Option<usize>,
    /// Riser heights bottom to top, each at the nosing's middle.
    pub risers: Vec<Measured>,
    /// Tread goings bottom to top, each at its tread.
    pub goings: Vec<Measured>,
    /// The route's step edges on it.
    pub edges: Vec<u32>,
}

impl Flight {
    /// How it is named in findings: `"stair 0"`, or `"steps"` when the model has none.
    pub fn name(&self) -> String {
        self.stair.map_or_else(|| "steps".to_string(), |s| format!("stair {s}"))
    }
}

/// The middle of stair `s`'s nosing `i`.
fn nosing_middle(s: &Stair, i: usize) -> Option<DVec3> {
    s.nosings.get(i).map(|n| (n.a + n.b) * 0.5)
}

/// The flight of a model stair: its risers measured again surface by surface
/// (from the treads' own columns), the model's where a surface is
/// too thinly scanned for that, and its goings, each with its uncertainty.
pub fn flight_of_stair(model: &dyn Environment, s: &Stair) -> Flight {
    let place = PlaceUncertainty::new(model);
    let acc = model.accuracy();
    let mut buf = Vec::new();
    let risers = s
        .riser_heights_m
        .iter()
        .enumerate()
        .map(|(i, &h)| {
            let at = nosing_middle(s, i).unwrap_or(DVec3::ZERO);
            let floor = acc.height_m / COVERAGE_K;
            match super::stair_measure::riser(model, s, i, &mut buf) {
                Some((above, below)) => Measured {
                    value_m: above.z - below.z,
                    at,
                    uncertainty_m: combine(&[floor, above.se_m, below.se_m]),
                },
                None => {
                    let ahead =
                        s.directions.get(i).copied().unwrap_or(s.direction).normalize_or_zero();
                    let step = (ahead * RISER_READ_M).extend(0.0);
                    let (above, below) = (at + step, at - step - DVec3::Z * h);
                    let u = place.rise(above, below, acc.height_m);
                    Measured { value_m: h, at, uncertainty_m: u }
                }
            }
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
                .and_then(|&t| model.region_plane(t))
                .map_or(DVec3::ZERO, |r| r.centroid);
            // A going runs from its tread's nosing to the next one's.
            let (a, b) = (nosing_middle(s, i).unwrap_or(at), nosing_middle(s, i + 1).unwrap_or(at));
            let u = place.going(a, b, s.width_m, acc.going_m);
            Measured { value_m: g, at, uncertainty_m: u }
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
                    let mut f = flight_of_stair(ctx.model, s);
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
    let place = ctx.place();
    let acc = ctx.model.accuracy();
    let height = |r: u32| ctx.model.region_plane(r).map(|r| r.height_m);
    let dir = (mid(chain[chain.len() - 1].1) - mid(chain[0].1)).truncate().normalize_or_zero();
    let risers = chain
        .iter()
        .map(|(_, e)| {
            let at = mid(e);
            let (h, u) = match (height(e.regions[0]), height(e.regions[1])) {
                (Some(a), Some(b)) => {
                    let side = |z: f64| DVec3::new(at.x, at.y, z);
                    ((a - b).abs(), place.rise(side(a), side(b), acc.height_m))
                }
                _ => (e.step_m, place.rise(at, at, acc.height_m)),
            };
            Measured { value_m: h, at, uncertainty_m: u }
        })
        .collect();
    // Treads: the regions between consecutive risers.
    let voxel = ctx.model.resolution_m();
    let mut goings = Vec::new();
    for w in chain.windows(2) {
        let shared = w[0].1.regions.iter().find(|r| w[1].1.regions.contains(r));
        if let (Some(&t), true) = (shared, dir != DVec2::ZERO) {
            let mut cells = Vec::new();
            ctx.model.region_footprint(t, &mut cells);
            let (lo, hi) = cells
                .into_iter()
                .map(|c| c.dot(dir))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
            if lo.is_finite() {
                let at = ctx.model.region_plane(t).map_or(mid(w[0].1), |r| r.centroid);
                let u = place.length(mid(w[0].1), mid(w[1].1), acc.length_m);
                goings.push(Measured { value_m: hi - lo + voxel, at, uncertainty_m: u });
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

/// The largest (or smallest) finite value and its index.
fn worst(values: &[Measured], larger: bool) -> Option<(usize, Measured)> {
    values.iter().copied().enumerate().filter(|(_, v)| v.value_m.is_finite()).max_by(|a, b| {
        let (a, b) = (a.1.value_m, b.1.value_m);
        if larger {
            a.total_cmp(&b)
        } else {
            b.total_cmp(&a)
        }
    })
}

#[allow(clippy::too_many_arguments)]
fn check(
    out: &mut Vec<Finding>,
    limit: &Limit,
    bound: Bound,
    values: &[Measured],
    what: &str,
    flight: &str,
    guidance: bool,
) {
    let Some((i, m)) = worst(values, bound == Bound::AtMost) else { return };
    let (v, at, u) = (m.value_m, m.at, m.uncertainty_m);
    if let Some(mut sev) = judge(v, limit.value, bound, COVERAGE_K * u) {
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
            .with_uncertainty(u)
            .with_element(format!("{flight} {what} {i}")),
        );
    }
}

/// Judges one flight.
pub fn judge_flight(ctx: &Context, f: &Flight, out: &mut Vec<Finding>) {
    let lim = ctx.limits();
    let name = f.name();
    let at = f.risers.first().map_or(DVec3::ZERO, |r| r.at);
    let range = |v: &[Measured]| {
        v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
            (l.min(x.value_m), h.max(x.value_m))
        })
    };
    let (rlo, rhi) = range(&f.risers);
    let (glo, ghi) = range(&f.goings);
    out.push(
        Finding::info(
            rule_ids::stair::RISERS,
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
        if v.len() < 2 {
            continue;
        }
        let spread = hi - lo;
        // The spread's two ends are measured apart: their uncertainties add.
        let (Some((_, top)), Some((_, bottom))) = (worst(v, true), worst(v, false)) else {
            continue;
        };
        let u = combine(&[top.uncertainty_m, bottom.uncertainty_m]);
        if let Some(sev) = judge(spread, lim.uniformity.value, Bound::AtMost, COVERAGE_K * u) {
            let at = top.at;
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
                .with_uncertainty(u)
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
    let place = ctx.place();
    let acc = ctx.model.accuracy();
    let at = nosing_middle(s, s.nosings.len() / 2).unwrap_or(DVec3::ZERO);
    if s.width_m.is_finite() && s.width_m > 0.0 {
        let u = place.width(at, acc.width_m);
        for (limit, guidance) in
            [(Some(&lim.stair_width), false), (lim.guidance_stair_width.as_ref(), true)]
        {
            let Some(l) = limit else { continue };
            if let Some(sev) = judge(s.width_m, l.value, Bound::AtLeast, COVERAGE_K * u) {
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
                    .with_uncertainty(u)
                    .with_element(format!("{name} width")),
                );
                break;
            }
        }
    }
    let rise = s.rise_m();
    let l = &lim.flight_rise;
    // The flight's bottom surface before its first nosing, its top beyond the last.
    let end = |i: usize, sign: f64| {
        let ahead = s.directions.get(i).copied().unwrap_or(s.direction).normalize_or_zero();
        nosing_middle(s, i).map(|m| m + (ahead * sign * RISER_READ_M).extend(0.0))
    };
    let first_riser = s.riser_heights_m.first().copied().unwrap_or(0.0);
    let (bottom, top) = (
        end(0, -1.0).map(|p| p - DVec3::Z * first_riser),
        end(s.nosings.len().saturating_sub(1), 1.0),
    );
    let u_rise = place.rise(bottom.unwrap_or(at), top.unwrap_or(at), acc.height_m);
    if let Some(sev) = judge(rise, l.value, Bound::AtMost, COVERAGE_K * u_rise) {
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
            .with_uncertainty(u_rise)
            .with_element(name.clone()),
        );
    }
    let need = lim.landing_of_stair(s.width_m);
    let l = &lim.stair_landing_length;
    for landing in super::stair_landings::landings(ctx.model, s) {
        let u = place.width(landing.at, acc.length_m);
        if let Some(sev) = judge(landing.length_m, need, Bound::AtLeast, COVERAGE_K * u) {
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
                .with_uncertainty(u)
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
                    flights.push(flight_of_stair(ctx.model, s));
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

//! Running and cross slopes of the level walking surfaces along the route.

use glam::{DVec2, DVec3};

use super::Criterion;
use crate::context::Context;
use crate::finding::{judge, ramp_threshold_deg, ratio, slope_deg, Bound, Finding};
use crate::uncertainty::{combine, COVERAGE_K};

use super::slope_fit::SlopeFit;
use crate::rule_ids;

/// Running and cross slopes of the walking surfaces the route crosses, judged region by
/// region from each region's fitted plane (a whole-region fit: node-level gradients carry
/// millimetres of scan noise over 0.25 m, about 0.7°, more than the 1:48 limit's 1.2°).
/// Regions steeper than 1:20 are ramps and left to [`Ramps`](super::Ramps).
#[derive(Debug, Clone, Copy, Default)]
pub struct Slopes;

impl Criterion for Slopes {
    fn name(&self) -> &'static str {
        "slopes"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let nodes: Vec<_> = ctx.route_nodes().collect();
        if nodes.is_empty() {
            return;
        }
        let ramp_deg = ramp_threshold_deg();
        let acc = ctx.model.accuracy();
        let lim = ctx.limits();
        let mut steepest: Option<(f64, DVec3)> = None;
        let mut i = 0;
        while i < nodes.len() {
            let region = nodes[i].region;
            let start = i;
            while i < nodes.len() && nodes[i].region == region {
                i += 1;
            }
            let Some(g) = ctx.model.region_plane(region) else { continue };
            if g.slope_deg > ramp_deg {
                continue;
            }
            let (a, b) = (nodes[start].position, nodes[i - 1].position);
            let dir = (b - a).truncate().normalize_or_zero();
            if dir == DVec2::ZERO {
                continue;
            }
            let running = g.gradient.dot(dir).abs();
            let cross = g.gradient.perp_dot(dir).abs();
            let at = (a + b) * 0.5;
            // The uncertainty of the region plane's slopes along and across the way: the
            // fit's own over the region's points, with the method's validated accuracy.
            let fit = SlopeFit::of_region(ctx.model, region, dir, 0.0, 0.0);
            let u =
                |fit_u: Option<f64>| combine(&[acc.slope_deg / COVERAGE_K, fit_u.unwrap_or(0.0)]);
            let (u_running, u_cross) =
                (u(fit.map(|f| f.u_running_deg)), u(fit.map(|f| f.u_cross_deg)));
            if steepest.is_none_or(|s| running > s.0) {
                steepest = Some((running, at));
            }
            if let Some(l) = &lim.running_slope {
                let (m, lim_deg) = (slope_deg(running), slope_deg(l.value));
                if let Some(sev) = judge(m, lim_deg, Bound::AtMost, COVERAGE_K * u_running) {
                    out.push(
                        Finding::against(
                            l,
                            sev,
                            m,
                            lim_deg,
                            "deg",
                            at,
                            format!(
                                "running slope {m:.2}° ({}) on region {region}",
                                ratio(running)
                            ),
                        )
                        .with_uncertainty(u_running)
                        .with_element(format!("region {region}")),
                    );
                }
            }
            if let Some(l) = &lim.cross_slope {
                let (m, lim_deg) = (slope_deg(cross), slope_deg(l.value));
                if let Some(sev) = judge(m, lim_deg, Bound::AtMost, COVERAGE_K * u_cross) {
                    out.push(
                        Finding::against(
                            l,
                            sev,
                            m,
                            lim_deg,
                            "deg",
                            at,
                            format!("cross slope {m:.2}° ({}) on region {region}", ratio(cross)),
                        )
                        .with_uncertainty(u_cross)
                        .with_element(format!("region {region}")),
                    );
                }
            }
        }
        if let Some((s, at)) = steepest {
            out.push(Finding::info(
                rule_ids::route::RUNNING_SLOPE,
                "walk-surface region planes along the route (ramps excluded)",
                slope_deg(s),
                "deg",
                at,
                format!("steepest running slope off ramps {:.2}° ({})", slope_deg(s), ratio(s)),
            ));
        }
    }
}

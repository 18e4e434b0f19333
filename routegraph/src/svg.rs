//! Plan-view pictures (SVG) of the walk surfaces, obstacles, the graph, a route with its
//! clearance cylinders, and its target trajectory.
//!
//! Hand-written SVG text, kept small: surfaces and obstacles are drawn as runs of coarse
//! cells, the graph by its narrow nodes and its steps only.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use glam::{DVec2, DVec3};
use pointenv::{EnvironmentModel, SurfaceSample, WalkSurface};

use crate::error::{Error, Result};
use crate::graph::{EdgeKind, RouteGraph};
use crate::search::Route;
use crate::trajectory::Trajectory;

/// What a plan picture draws of the environment: its walk surfaces and its obstacles.
/// [`EnvironmentModel`] implements it; another map can too.
pub trait PlanView {
    /// Samples of the walk surfaces about `spacing` apart (each stands for a square cell
    /// of that side).
    fn plan_surfaces(&self, spacing: f64) -> Vec<SurfaceSample>;
    /// The obstacle points.
    fn plan_obstacles(&self) -> Vec<DVec3>;
}

impl PlanView for EnvironmentModel {
    fn plan_surfaces(&self, spacing: f64) -> Vec<SurfaceSample> {
        self.surface_samples(spacing)
    }
    fn plan_obstacles(&self) -> Vec<DVec3> {
        let q = self.q();
        self.obstacles().iter().filter_map(|&i| q.get(i as usize).copied()).collect()
    }
}

/// Options of a plan picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SvgOptions {
    /// Pixels per metre of the picture's nominal size. Default 40.
    pub pixels_per_m: f64,
    /// Cell side for surfaces (m); 0 for the graph's spacing. Default 0.
    pub surface_cell_m: f64,
    /// Cell side for obstacles (m). Default 0.1.
    pub obstacle_cell_m: f64,
    /// Nodes narrower than this are marked (m). Default 0.4 (a wheelchair's half-width).
    pub narrow_m: f64,
    /// Nodes narrower than this are marked strongly (m). Default 0.275 (an adult's).
    pub very_narrow_m: f64,
    /// Only draw what lies between these heights (m), e.g. one storey.
    pub z_range: Option<(f64, f64)>,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self {
            pixels_per_m: 40.0,
            surface_cell_m: 0.0,
            obstacle_cell_m: 0.1,
            narrow_m: 0.4,
            very_narrow_m: 0.275,
            z_range: None,
        }
    }
}

/// Writes the plan view of `model`, `graph`, and optionally a route and its trajectory,
/// to the SVG file `path`, with [`SvgOptions::default`].
///
/// # Errors
///
/// [`Error::Io`] when the file cannot be written.
///
/// # Example
///
/// ```no_run
/// # fn demo(model: &pointenv::EnvironmentModel, graph: &routegraph::RouteGraph,
/// #         route: &routegraph::Route, s0: &routegraph::Trajectory) -> routegraph::Result<()> {
/// routegraph::svg::write_plan("out/plan.svg".as_ref(), model, graph, Some(route), Some(s0))?;
/// # Ok(()) }
/// ```
pub fn write_plan<M: PlanView + ?Sized>(
    path: &Path,
    model: &M,
    graph: &RouteGraph,
    route: Option<&Route>,
    trajectory: Option<&Trajectory>,
) -> Result<()> {
    write_plan_with(path, model, graph, route, trajectory, &SvgOptions::default())
}

/// [`write_plan`] with options.
///
/// # Errors
///
/// [`Error::Io`] when the file cannot be written.
pub fn write_plan_with<M: PlanView + ?Sized>(
    path: &Path,
    model: &M,
    graph: &RouteGraph,
    route: Option<&Route>,
    trajectory: Option<&Trajectory>,
    opts: &SvgOptions,
) -> Result<()> {
    let text = render_plan(model, graph, route, trajectory, opts);
    std::fs::write(path, text).map_err(|source| Error::Io { path: path.to_path_buf(), source })
}

/// The plan view as SVG text.
pub fn render_plan<M: PlanView + ?Sized>(
    model: &M,
    graph: &RouteGraph,
    route: Option<&Route>,
    trajectory: Option<&Trajectory>,
    opts: &SvgOptions,
) -> String {
    let keep = |z: f64| opts.z_range.is_none_or(|(lo, hi)| z >= lo && z <= hi);
    let cell = if opts.surface_cell_m > 0.0 { opts.surface_cell_m } else { graph.params.spacing_m };
    let surfaces: Vec<SurfaceSample> = model
        .plan_surfaces(cell)
        .into_iter()
        .filter(|s| s.position.is_finite() && keep(s.position.z))
        .collect();
    let obstacles: Vec<DVec3> =
        model.plan_obstacles().into_iter().filter(|p| p.is_finite() && keep(p.z)).collect();

    // Extent: the surfaces, the nodes and the route.
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    let (mut zlo, mut zhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in surfaces.iter().map(|s| s.position).chain(graph.nodes.iter().map(|n| n.position)) {
        if keep(p.z) {
            lo = lo.min(p.truncate());
            hi = hi.max(p.truncate());
            zlo = zlo.min(p.z);
            zhi = zhi.max(p.z);
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi, zlo, zhi) = (DVec2::ZERO, DVec2::ONE, 0.0, 1.0);
    }
    let pad = 0.5;
    let (lo, hi) = (lo - DVec2::splat(pad), hi + DVec2::splat(pad));
    let size = hi - lo;
    let px = opts.pixels_per_m.clamp(1.0, 400.0);
    let mut svg = String::with_capacity(1 << 16);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.2} {:.2}">"#,
        size.x * px,
        size.y * px + 40.0,
        size.x,
        size.y + 40.0 / px
    );
    let _ = writeln!(svg, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    // Plan coordinates: x to the right, y up.
    let map = |p: DVec2| DVec2::new(p.x - lo.x, hi.y - p.y);

    // Walk surfaces, by height band, as runs of cells along x.
    let band =
        |z: f64| if zhi - zlo > 1e-9 { ((z - zlo) / (zhi - zlo) * 8.0).round() as i64 } else { 0 };
    let mut by_band: BTreeMap<i64, Vec<(i64, i64)>> = BTreeMap::new();
    for s in &surfaces {
        let c = (s.position.truncate() / cell).floor();
        by_band.entry(band(s.position.z)).or_default().push((c.y as i64, c.x as i64));
    }
    let _ = writeln!(svg, r#"<g id="walk-surfaces" fill-opacity="0.55">"#);
    for (b, mut cells) in by_band {
        let colour = height_colour(b as f64 / 8.0);
        let _ = write!(svg, r#"<path fill="{colour}" d=""#);
        cells.sort_unstable();
        cells.dedup();
        for (y, x0, x1) in runs(&cells) {
            let p = map(DVec2::new(x0 as f64 * cell, (y + 1) as f64 * cell));
            let _ = write!(
                svg,
                "M{:.2} {:.2}h{:.2}v{:.2}h{:.2}z",
                p.x,
                p.y,
                (x1 - x0 + 1) as f64 * cell,
                cell,
                -((x1 - x0 + 1) as f64 * cell)
            );
        }
        let _ = writeln!(svg, r#""/>"#);
    }
    let _ = writeln!(svg, "</g>");

    // Obstacles, as runs of cells.
    let oc = opts.obstacle_cell_m.clamp(0.01, 1.0);
    let mut cells: Vec<(i64, i64)> = obstacles
        .iter()
        .map(|p| {
            let c = (p.truncate() / oc).floor();
            (c.y as i64, c.x as i64)
        })
        .collect();
    cells.sort_unstable();
    cells.dedup();
    let _ = write!(svg, r##"<path id="obstacles" fill="#404040" d=""##);
    for (y, x0, x1) in runs(&cells) {
        let p = map(DVec2::new(x0 as f64 * oc, (y + 1) as f64 * oc));
        let _ = write!(
            svg,
            "M{:.2} {:.2}h{:.2}v{:.2}h{:.2}z",
            p.x,
            p.y,
            (x1 - x0 + 1) as f64 * oc,
            oc,
            -((x1 - x0 + 1) as f64 * oc)
        );
    }
    let _ = writeln!(svg, r#""/>"#);

    // The graph: its narrow nodes and its steps.
    let d = graph.params.spacing_m * 0.3;
    for (class, colour, lo_r, hi_r) in [
        ("narrow", "#f0a020", opts.very_narrow_m, opts.narrow_m),
        ("very-narrow", "#d02020", f64::NEG_INFINITY, opts.very_narrow_m),
    ] {
        let _ = write!(svg, r#"<path id="{class}-nodes" fill="{colour}" d=""#);
        for n in graph.nodes.iter().filter(|n| keep(n.position.z)) {
            if n.radius_m >= lo_r && n.radius_m < hi_r {
                let p = map(n.position.truncate());
                let _ = write!(
                    svg,
                    "M{:.2} {:.2}h{d:.2}v{d:.2}h-{d:.2}z",
                    p.x - d / 2.0,
                    p.y - d / 2.0
                );
            }
        }
        let _ = writeln!(svg, r#""/>"#);
    }
    let _ =
        write!(svg, r##"<path id="steps" stroke="#2050c0" stroke-width="0.02" fill="none" d=""##);
    for e in graph.edges.iter().filter(|e| e.kind == EdgeKind::Step) {
        let (a, b) = (graph.nodes[e.a as usize].position, graph.nodes[e.b as usize].position);
        if keep(a.z) || keep(b.z) {
            let (a, b) = (map(a.truncate()), map(b.truncate()));
            let _ = write!(svg, "M{:.2} {:.2}L{:.2} {:.2}", a.x, a.y, b.x, b.y);
        }
    }
    let _ = writeln!(svg, r#""/>"#);

    // The route: its cylinders and its node line.
    if let Some(route) = route {
        let _ = writeln!(
            svg,
            r##"<g id="cylinders" fill="#30a0ff" fill-opacity="0.08" stroke="#3080d0" stroke-opacity="0.5" stroke-width="0.01">"##
        );
        for n in route.nodes.iter().filter_map(|&v| graph.node(v)) {
            let p = map(n.position.truncate());
            let _ =
                writeln!(svg, r#"<circle cx="{:.2}" cy="{:.2}" r="{:.2}"/>"#, p.x, p.y, n.radius_m);
        }
        let _ = writeln!(svg, "</g>");
        let pts: Vec<DVec2> = route
            .nodes
            .iter()
            .filter_map(|&v| graph.node(v))
            .map(|n| map(n.position.truncate()))
            .collect();
        polyline(&mut svg, "route", &pts, "#1040a0", 0.03, Some("0.1 0.06"));
    }
    if let Some(t) = trajectory {
        let pts: Vec<DVec2> = t.points.iter().map(|p| map(p.truncate())).collect();
        polyline(&mut svg, "trajectory", &pts, "#10a040", 0.05, None);
        let _ = write!(svg, r##"<g id="trajectory-points" fill="#087030">"##);
        for p in &pts {
            let _ = write!(svg, r#"<circle cx="{:.2}" cy="{:.2}" r="0.05"/>"#, p.x, p.y);
        }
        let _ = writeln!(svg, "</g>");
    }

    // Caption: the graph, and the route, each on a line sized to fit the width.
    let mut lines = vec![format!(
        "{} nodes, {} edges ({} steps); surfaces coloured by height {:.2}–{:.2} m",
        graph.nodes.len(),
        graph.edges.len(),
        graph.stats.step_edges,
        zlo,
        zhi
    )];
    if let Some(r) = route {
        lines.push(format!(
            "route `{}`: {:.1} m, {} steps up, {} down, narrowest {:.2} m",
            r.profile, r.length_m, r.steps_up, r.steps_down, r.min_clearance_m
        ));
    }
    let longest = lines.iter().map(|l| l.chars().count()).max().unwrap_or(1).max(1) as f64;
    let font = (14.0 / px).min(size.x / (0.6 * longest));
    for (k, line) in lines.iter().enumerate() {
        let _ = writeln!(
            svg,
            r#"<text x="0.2" y="{:.2}" font-family="sans-serif" font-size="{:.3}">{}</text>"#,
            size.y + font * (1.2 + 1.2 * k as f64),
            font,
            escape(line)
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Runs of consecutive cells along x: `(row, first, last)`; `cells` sorted by (row, x).
fn runs(cells: &[(i64, i64)]) -> Vec<(i64, i64, i64)> {
    let mut out: Vec<(i64, i64, i64)> = Vec::new();
    for &(y, x) in cells {
        match out.last_mut() {
            Some(r) if r.0 == y && r.2 + 1 == x => r.2 = x,
            _ => out.push((y, x, x)),
        }
    }
    out
}

fn polyline(
    svg: &mut String,
    id: &str,
    pts: &[DVec2],
    colour: &str,
    width: f64,
    dash: Option<&str>,
) {
    if pts.is_empty() {
        return;
    }
    let _ =
        write!(svg, r#"<polyline id="{id}" fill="none" stroke="{colour}" stroke-width="{width}""#);
    if let Some(d) = dash {
        let _ = write!(svg, r#" stroke-dasharray="{d}""#);
    }
    svg.push_str(r#" points=""#);
    for p in pts {
        let _ = write!(svg, "{:.2},{:.2} ", p.x, p.y);
    }
    svg.push_str("\"/>\n");
}

/// Blue (low) to red (high), `t` in 0..=1.
fn height_colour(t: f64) -> String {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.5 {
        let u = t * 2.0;
        (0.2 + 0.3 * u, 0.5 + 0.4 * u, 0.9 - 0.5 * u)
    } else {
        let u = (t - 0.5) * 2.0;
        (0.5 + 0.45 * u, 0.9 - 0.5 * u, 0.4 - 0.2 * u)
    };
    format!("#{:02x}{:02x}{:02x}", (r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_merge_neighbouring_cells() {
        let cells = [(0, 1), (0, 2), (0, 3), (0, 5), (1, 5), (1, 6)];
        assert_eq!(runs(&cells), vec![(0, 1, 3), (0, 5, 5), (1, 5, 6)]);
    }

    #[test]
    fn colours_are_hex() {
        for t in [-1.0, 0.0, 0.3, 0.5, 0.9, 1.0, 2.0, f64::NAN] {
            let c = height_colour(t);
            assert_eq!(c.len(), 7, "{c}");
        }
    }
}

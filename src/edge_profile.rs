//! A height profile across the edge of a level-change finding (SVG): the measured surface
//! columns and the two fitted planes, so a reader can see why it was, or was not, flagged.

use std::fmt::Write as _;

use accessibility::criteria::{fit_edge, EdgeFit};
use glam::{DVec2, DVec3};
use pointenv::SurfaceEvidence;

/// Directions tried across the edge: the one in which the surface changes most is drawn.
/// Chosen: 8, every 22.5° of a half turn (a step's offset falls with the cosine of the
/// angle off its normal: under 8 % at 11.25°).
const DIRECTIONS: usize = 8;

/// Height band around the finding read (m). Chosen: the route graph's largest single step
/// a finding here can be, 5 cm, with room for noise.
const BAND_M: f64 = 0.06;

/// Measures the surface across `at` in the direction it changes most; `None` when there is
/// too little surface.
pub fn fit_across<E: SurfaceEvidence + ?Sized>(env: &E, at: DVec3) -> Option<EdgeFit> {
    let mut buf = Vec::new();
    (0..DIRECTIONS)
        .filter_map(|k| {
            let a = std::f64::consts::PI * k as f64 / DIRECTIONS as f64;
            fit_edge(env, at, DVec2::new(a.cos(), a.sin()), BAND_M, &mut buf)
        })
        .max_by(|a, b| strength(a).total_cmp(&strength(b)))
}

fn strength(f: &EdgeFit) -> f64 {
    let s = f.step.map_or(0.0, |s| s.offset_m.abs());
    let r = f.ridge.map_or(0.0, |r| r.height_m);
    s.max(r)
}

/// The SVG: columns as dots (height relative to the behind plane at the edge, in mm, over
/// the distance along the walking direction), the two fitted planes as lines, the title.
pub fn profile_svg(fit: &EdgeFit, title: &str) -> String {
    const W: f64 = 640.0;
    const H: f64 = 320.0;
    const M: f64 = 40.0;
    let z0 = fit.planes.map_or(fit.at.z, |p| p[1].1);
    let zs: Vec<f64> = fit.columns.iter().map(|c| (c.2 - z0) * 1000.0).collect();
    let (lo, hi) = zs.iter().fold((-5.0f64, 5.0f64), |(l, h), &z| (l.min(z), h.max(z)));
    let (lo, hi) = (lo - 2.0, hi + 2.0);
    let reach = accessibility::criteria::REACH_M;
    let x = |u: f64| M + (u + reach) / (2.0 * reach) * (W - 2.0 * M);
    let y = |mm: f64| H - M - (mm - lo) / (hi - lo) * (H - 2.0 * M);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{M}" y="20">{}</text>"#, escape(title));
    let _ = writeln!(
        s,
        r#"<line x1="{M}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="black"/>"#,
        H - M,
        W - M,
        H - M
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">along the walking direction: −{reach} m … edge … +{reach} m; height in mm ({lo:.0} to {hi:.0})</text>"#,
        W / 2.0,
        H - 10.0
    );
    let _ = writeln!(
        s,
        r#"<line x1="{0:.1}" y1="{M}" x2="{0:.1}" y2="{1:.1}" stroke="grey" stroke-dasharray="4 3"/>"#,
        x(0.0),
        H - M
    );
    for (c, z) in fit.columns.iter().zip(&zs) {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.1}" cy="{:.1}" r="1.6" fill="#1f4e79" fill-opacity="0.5"/>"##,
            x(c.0),
            y(*z)
        );
    }
    if let Some(p) = fit.planes {
        for (a, b) in [(p[0], p[1]), (p[2], p[3])] {
            let _ = writeln!(
                s,
                r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#b00d10" stroke-width="2"/>"##,
                x(a.0),
                y((a.1 - z0) * 1000.0),
                x(b.0),
                y((b.1 - z0) * 1000.0)
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

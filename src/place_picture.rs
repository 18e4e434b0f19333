//! A picture of the place a doubtful finding measures (SVG): the scan around it from above
//! (walk surface coloured by height, obstacles in black) and a height section through it,
//! with the scan's quality there, so a reader can see what the measurement rests on.

use std::fmt::Write as _;

use accessibility::Finding;
use glam::{DVec2, DVec3};
use pointenv::fit::LocalPlane;
use pointenv::{EnvironmentModel, PointClass, SurfaceColumn, SurfaceEvidence};

/// Half the side of the square drawn from above (m). Chosen: 1 m, a door and its reveals,
/// or four treads of a stair.
const HALF_SIDE_M: f64 = 1.0;

/// Heights drawn relative to the finding's (m): a storey's furniture and a flight's few
/// risers either way, not the floor above.
const BAND_M: f64 = 0.6;

/// Heights at which obstacles are drawn, above the finding's (m): from a kerb to a head.
const OBSTACLE_BAND_M: (f64, f64) = (0.05, 2.0);

/// Half the width of the strip the section takes its columns from (m). Chosen: two 5 cm
/// columns.
const SECTION_HALF_WIDTH_M: f64 = 0.1;

/// Radius of the fit whose gradient orients the section (m): the fall line of a ramp or a
/// flight crosses it.
const ORIENT_RADIUS_M: f64 = 0.6;

/// The SVG of the place of `f` in `model`.
pub fn place_svg(model: &EnvironmentModel, f: &Finding, title: &str) -> String {
    const W: f64 = 760.0;
    const PANEL: f64 = 340.0;
    let title = wrap(title, TITLE_CHARS);
    let top = 34.0 + 16.0 * title.len() as f64;
    let h = top + PANEL + 50.0;
    let at = DVec3::from_array(f.location);
    let mut cols = Vec::new();
    model.surface_columns(
        at.truncate(),
        HALF_SIDE_M * 2f64.sqrt(),
        at.z - BAND_M,
        at.z + BAND_M,
        &mut cols,
    );
    cols.retain(|c| (c.xy - at.truncate()).abs().max_element() <= HALF_SIDE_M);

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{h}" viewBox="0 0 {W} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{h}" fill="white"/>"#);
    for (k, line) in title.iter().enumerate() {
        let _ = writeln!(s, r#"<text x="20" y="{}">{}</text>"#, 20 + 16 * k, escape(line));
    }
    let _ = writeln!(
        s,
        r##"<text x="20" y="{:.0}" fill="#444">{}</text>"##,
        top - 12.0,
        escape(&quality_line(model, at))
    );

    // From above: x right, y up, the finding at the centre.
    let (x0, y0) = (20.0, top);
    let scale = PANEL / (2.0 * HALF_SIDE_M);
    let px = |p: DVec2| {
        let d = p - at.truncate();
        (x0 + (d.x + HALF_SIDE_M) * scale, y0 + (HALF_SIDE_M - d.y) * scale)
    };
    let cell = model.column_size() * scale;
    let _ = writeln!(
        s,
        r##"<rect x="{x0}" y="{y0}" width="{PANEL}" height="{PANEL}" fill="#9e9e9e" stroke="black"/>"##
    );
    for c in &cols {
        let (x, y) = px(c.xy);
        let _ = writeln!(
            s,
            r#"<rect x="{:.1}" y="{:.1}" width="{cell:.1}" height="{cell:.1}" fill="{}"/>"#,
            x - cell / 2.0,
            y - cell / 2.0,
            height_colour(c.z - at.z)
        );
    }
    for (p, class) in model.q().iter().zip(model.classes()) {
        let d = p.truncate() - at.truncate();
        let dz = p.z - at.z;
        if *class == PointClass::Obstacle
            && d.abs().max_element() <= HALF_SIDE_M
            && (OBSTACLE_BAND_M.0..=OBSTACLE_BAND_M.1).contains(&dz)
        {
            let (x, y) = px(p.truncate());
            let _ = writeln!(s, r#"<circle cx="{x:.1}" cy="{y:.1}" r="1.2" fill="black"/>"#);
        }
    }
    let (cx, cy) = px(at.truncate());
    let _ = writeln!(
        s,
        r##"<path d="M{:.1} {cy:.1}H{:.1}M{cx:.1} {:.1}V{:.1}" stroke="#7b2cbf" stroke-width="2.5"/>"##,
        cx - 8.0,
        cx + 8.0,
        cy - 8.0,
        cy + 8.0
    );
    caption(
        &mut s,
        x0,
        y0 + PANEL + 16.0,
        &[
            &format!(
                "from above, {0:.0} × {0:.0} m: walk surface −{BAND_M} m (blue) … +{BAND_M} m (red)",
                2.0 * HALF_SIDE_M
            ),
            "relative to the place (+); obstacles black; grey: no walk surface scanned",
        ],
    );

    // The section along the fall line (the x axis on a level floor).
    let dir = section_direction(&cols, at);
    let (sx0, sy0) = (x0 + PANEL + 40.0, top);
    let section: Vec<(f64, f64)> = cols
        .iter()
        .map(|c| c.xy - at.truncate())
        .zip(&cols)
        .filter(|(d, _)| dir.perp_dot(*d).abs() <= SECTION_HALF_WIDTH_M)
        .map(|(d, c)| (d.dot(dir), (c.z - at.z) * 1000.0))
        .collect();
    let (lo, hi) = section.iter().fold((-10.0f64, 10.0f64), |(l, h), p| (l.min(p.1), h.max(p.1)));
    let (lo, hi) = (lo - 5.0, hi + 5.0);
    let sx = |u: f64| sx0 + (u + HALF_SIDE_M) * scale;
    let sy = |mm: f64| sy0 + PANEL - (mm - lo) / (hi - lo) * PANEL;
    let _ = writeln!(
        s,
        r#"<rect x="{sx0}" y="{sy0}" width="{PANEL}" height="{PANEL}" fill="none" stroke="black"/>"#
    );
    let _ = writeln!(
        s,
        r#"<line x1="{sx0}" y1="{0:.1}" x2="{1:.1}" y2="{0:.1}" stroke="grey" stroke-dasharray="4 3"/>"#,
        sy(0.0),
        sx0 + PANEL
    );
    let _ = writeln!(
        s,
        r#"<line x1="{0:.1}" y1="{sy0}" x2="{0:.1}" y2="{1:.1}" stroke="grey" stroke-dasharray="4 3"/>"#,
        sx(0.0),
        sy0 + PANEL
    );
    for (u, mm) in &section {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.1}" cy="{:.1}" r="2" fill="#1f4e79" fill-opacity="0.6"/>"##,
            sx(*u),
            sy(*mm)
        );
    }
    caption(
        &mut s,
        sx0,
        sy0 + PANEL + 16.0,
        &[
            &format!(
                "section along ({:.2}, {:.2}), the columns within {SECTION_HALF_WIDTH_M} m",
                dir.x, dir.y
            ),
            &format!("height relative to the place: {lo:.0} … {hi:.0} mm"),
        ],
    );
    s.push_str("</svg>\n");
    s
}

/// Characters of the title a line holds at 12 px in the picture's width.
const TITLE_CHARS: usize = 110;

/// `text` broken at spaces into lines of at most `width` characters (a longer word stands
/// alone).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 1 + word.chars().count() <= width => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Lines of small text from `(x, y)` down.
fn caption(s: &mut String, x: f64, y: f64, lines: &[&str]) {
    for (k, line) in lines.iter().enumerate() {
        let _ = writeln!(
            s,
            r#"<text x="{x}" y="{:.1}" font-size="11">{}</text>"#,
            y + 14.0 * k as f64,
            escape(line)
        );
    }
}

/// The scan's quality at the place, in one line.
fn quality_line(model: &EnvironmentModel, at: DVec3) -> String {
    match model.scan_quality(at, accessibility::place::QUALITY_RADIUS_M) {
        Some(q) => format!(
            "scan within {} m: residual {:.1} mm, range noise {:.1} mm, {:.0} points/m², {:.0} % scanned{}, {:.0} mm voxels",
            accessibility::place::QUALITY_RADIUS_M,
            q.surface_rms_m * 1000.0,
            q.range_noise_m * 1000.0,
            q.density_per_m2,
            q.scanned_fraction * 100.0,
            if q.bridged { " (the place itself bridged)" } else { "" },
            q.voxel_m * 1000.0
        ),
        None => "scan: too little walk surface here for a plane".to_string(),
    }
}

/// The direction in which the surface around `at` rises: a plane's gradient over the
/// columns near it; the x axis where it is level.
fn section_direction(cols: &[SurfaceColumn], at: DVec3) -> DVec2 {
    let near: Vec<(DVec2, f64)> = cols
        .iter()
        .map(|c| (c.xy - at.truncate(), c.z))
        .filter(|(d, _)| d.length() <= ORIENT_RADIUS_M)
        .collect();
    LocalPlane::fit(&near)
        .map(|p| p.gradient)
        .filter(|g| g.length() > 0.01)
        .map_or(DVec2::X, |g| g.normalize())
}

/// Blue below, white level, red above, saturated at ±`BAND_M`.
fn height_colour(dz: f64) -> String {
    let t = (dz / BAND_M).clamp(-1.0, 1.0);
    let fade = |v: f64| (255.0 * (1.0 - v.abs())) as u8;
    if t < 0.0 {
        format!("rgb({0},{0},255)", fade(t))
    } else {
        format!("rgb(255,{0},{0})", fade(t))
    }
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_run_from_blue_through_white_to_red() {
        assert_eq!(height_colour(-BAND_M), "rgb(0,0,255)");
        assert_eq!(height_colour(0.0), "rgb(255,255,255)");
        assert_eq!(height_colour(2.0 * BAND_M), "rgb(255,0,0)");
    }

    #[test]
    fn titles_wrap_at_spaces() {
        assert_eq!(wrap("ab cd ef", 5), vec!["ab cd", "ef"]);
        assert_eq!(wrap("abcdefg h", 3), vec!["abcdefg", "h"]);
    }

    #[test]
    fn the_section_follows_the_fall_line() {
        let cols: Vec<SurfaceColumn> = (-10..=10)
            .flat_map(|i| (-10..=10).map(move |j| (i, j)))
            .map(|(i, j)| {
                let xy = DVec2::new(i as f64 * 0.05, j as f64 * 0.05);
                SurfaceColumn { xy, z: 0.08 * xy.y, points: 4 }
            })
            .collect();
        let d = section_direction(&cols, DVec3::ZERO);
        assert!((d - DVec2::Y).length() < 1e-6, "{d}");
        let flat: Vec<SurfaceColumn> =
            cols.iter().map(|c| SurfaceColumn { z: 0.0, ..*c }).collect();
        assert_eq!(section_direction(&flat, DVec3::ZERO), DVec2::X);
    }
}

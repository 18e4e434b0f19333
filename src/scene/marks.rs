//! What the scene marks on the building: the route as a line, the footprints, pins at the
//! start, the goal, the stop and every finding.

use glam::{DVec2, DVec3};
use gltf_json as json;
use json::{mesh, Index};

use accessibility::Severity;
use dhm::Side;
use gait::Footprint;

use super::builder::{GltfBuilder, Use};

/// The route line floats this far over the floor so the points do not hide it (m).
const LINE_LIFT_M: f64 = 0.03;
/// A footprint's length from the heel and its width (m).
const FOOT_LENGTH_M: f64 = 0.25;
const FOOT_WIDTH_M: f64 = 0.09;
/// Footprints float this far over the floor (m).
const FOOT_LIFT_M: f64 = 0.01;

/// Colours (linear RGBA): those of the plan pictures.
pub(crate) const ROUTE: [f32; 4] = [0.012, 0.10, 0.72, 1.0];
pub(crate) const REFUSED: [f32; 4] = [0.68, 0.01, 0.012, 1.0];
const LEFT_FOOT: [u8; 4] = [20, 150, 60, 255];
const RIGHT_FOOT: [u8; 4] = [150, 40, 170, 255];

/// The linear RGBA of a finding's pin.
pub(crate) fn severity_colour(s: Severity) -> [f32; 4] {
    match s {
        Severity::Violation => [0.68, 0.01, 0.012, 1.0],
        Severity::Warning => [0.83, 0.26, 0.0, 1.0],
        // Chosen: purple, apart from the warm colours of judgements and the blue of figures.
        Severity::CannotTell => [0.30, 0.05, 0.55, 1.0],
        Severity::Info => [0.05, 0.30, 0.55, 1.0],
    }
}

/// A polyline through `points` (Z up), lifted a little; `None` for fewer than two points.
pub(crate) fn line_mesh(
    b: &mut GltfBuilder,
    name: &str,
    points: &[DVec3],
    material: Index<json::Material>,
) -> Option<Index<json::Mesh>> {
    let pos: Vec<[f32; 3]> = points
        .iter()
        .filter(|p| p.is_finite())
        .map(|p| (*p + DVec3::Z * LINE_LIFT_M).as_vec3().to_array())
        .collect();
    if pos.len() < 2 {
        return None;
    }
    let p = b.floats(&pos, Use::Vertices)?;
    Some(b.mesh(
        name,
        mesh::Mode::LineStrip,
        &[(mesh::Semantic::Positions, p)],
        None,
        Some(material),
    ))
}

/// A quad per footprint, from the heel towards the next footprint (the last one keeps the
/// previous direction), coloured by side; `None` without footprints.
pub(crate) fn footprints_mesh(
    b: &mut GltfBuilder,
    name: &str,
    footprints: &[Footprint],
    material: Index<json::Material>,
) -> Option<Index<json::Mesh>> {
    let feet: Vec<&Footprint> = footprints.iter().filter(|f| f.position.is_finite()).collect();
    let mut pos = Vec::with_capacity(feet.len() * 4);
    let mut col = Vec::with_capacity(feet.len() * 4);
    let mut idx = Vec::with_capacity(feet.len() * 6);
    let mut heading = DVec2::X;
    for (i, f) in feet.iter().enumerate() {
        if let Some(next) = feet.get(i + 1) {
            let d = (next.position - f.position).truncate();
            if d.length() > 1e-3 {
                heading = d.normalize();
            }
        }
        let along = heading.extend(0.0) * FOOT_LENGTH_M;
        let across = heading.perp().extend(0.0) * (FOOT_WIDTH_M / 2.0);
        let heel = f.position + DVec3::Z * FOOT_LIFT_M;
        let base = pos.len() as u32;
        for p in [heel - across, heel + along - across, heel + along + across, heel + across] {
            pos.push(p.as_vec3().to_array());
            col.push(if f.side == Side::Left { LEFT_FOOT } else { RIGHT_FOOT });
        }
        idx.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    let p = b.floats(&pos, Use::Vertices)?;
    let c = b.colours(&col)?;
    let i = b.indices(&idx)?;
    Some(b.mesh(
        name,
        mesh::Mode::Triangles,
        &[(mesh::Semantic::Positions, p), (mesh::Semantic::Colors(0), c)],
        Some(i),
        Some(material),
    ))
}

/// A pin: an octahedron standing on its lower tip at the origin, `height` tall (Z up), so
/// a pin's node sits exactly at the point it marks.
pub(crate) fn pin_mesh(
    b: &mut GltfBuilder,
    name: &str,
    height: f64,
    material: Index<json::Material>,
) -> Option<Index<json::Mesh>> {
    let (h, r) = (height as f32, (height * 0.3) as f32);
    let top = [0.0, 0.0, h];
    let bottom = [0.0, 0.0, 0.0];
    let ring = [[r, 0.0, h * 0.6], [0.0, r, h * 0.6], [-r, 0.0, h * 0.6], [0.0, -r, h * 0.6]];
    // Each face its own three vertices, for flat normals.
    let mut pos = Vec::with_capacity(24);
    let mut nor = Vec::with_capacity(24);
    for k in 0..4 {
        let (a, c) = (ring[k], ring[(k + 1) % 4]);
        for tri in [[a, c, top], [c, a, bottom]] {
            let v = tri.map(glam::Vec3::from_array);
            let n = (v[1] - v[0]).cross(v[2] - v[0]).normalize_or_zero();
            for p in tri {
                pos.push(p);
                nor.push(n.to_array());
            }
        }
    }
    let p = b.floats(&pos, Use::Vertices)?;
    let n = b.floats(&nor, Use::Vertices)?;
    Some(b.mesh(
        name,
        mesh::Mode::Triangles,
        &[(mesh::Semantic::Positions, p), (mesh::Semantic::Normals, n)],
        None,
        Some(material),
    ))
}

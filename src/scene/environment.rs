//! The environment as one point primitive: Q, each walk-surface point in its region's
//! colour (the plan pictures' colours), obstacles and everything else grey, thinned to at
//! most [`MAX_POINTS`] so a large building stays a file a browser opens quickly.

use pointenv::{EnvironmentModel, PointClass};

use crate::plan::region_colour;

/// Points kept at most. 16 bytes each (position f32 × 3, colour u8 × 4): 6.4 MB, 8.5 MB
/// as the base64 the viewer page embeds, whatever the size of the scan.
pub const MAX_POINTS: usize = 400_000;

/// Obstacles (between foot and head height over a walk surface): dark grey.
const OBSTACLE: [u8; 4] = [95, 95, 100, 255];
/// Walls above head height, ceilings, relief: light grey.
const OTHER: [u8; 4] = [175, 175, 180, 255];

/// Positions (the model's frame, Z up) and colours of the kept points: every `k`-th point
/// of Q, `k` the smallest stride that keeps at most `max_points`. Q is in voxel-key order,
/// so a stride thins it evenly over the building. Non-finite points are skipped.
pub(crate) fn thinned_points(
    model: &EnvironmentModel,
    max_points: usize,
) -> (Vec<[f32; 3]>, Vec<[u8; 4]>) {
    let q = model.q();
    let classes = model.classes();
    let stride = q.len().div_ceil(max_points.max(1)).max(1);
    let mut positions = Vec::with_capacity(q.len() / stride + 1);
    let mut colours = Vec::with_capacity(q.len() / stride + 1);
    for (i, p) in q.iter().enumerate().step_by(stride) {
        if !p.is_finite() {
            continue;
        }
        let colour = match classes.get(i) {
            Some(PointClass::Walk(r)) => {
                let [r, g, b] = region_colour(*r);
                [r, g, b, 255]
            }
            Some(PointClass::Obstacle) => OBSTACLE,
            _ => OTHER,
        };
        positions.push(p.as_vec3().to_array());
        colours.push(colour);
    }
    (positions, colours)
}

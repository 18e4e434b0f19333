//! The environment as point primitives: Q, each walk-surface point in its region's colour
//! (the plan pictures' colours) and obstacles dark grey in one, everything else (walls
//! above head height, ceilings) light grey in another, so a viewer can fade or hide the
//! ceilings that hide the walk; thinned to at most [`MAX_POINTS`] in all so a large
//! building stays a file a browser opens quickly.

use pointenv::{EnvironmentModel, PointClass};

use crate::plan::region_colour;

/// Points kept at most. 16 bytes each (position f32 × 3, colour u8 × 4): 6.4 MB, 8.5 MB
/// as the base64 the viewer page embeds, whatever the size of the scan.
pub const MAX_POINTS: usize = 400_000;

/// Obstacles (between foot and head height over a walk surface): dark grey.
const OBSTACLE: [u8; 4] = [95, 95, 100, 255];
/// Walls above head height, ceilings, relief: light grey.
const OTHER: [u8; 4] = [175, 175, 180, 255];

/// Positions (the model's frame, Z up) and colours of kept points.
#[derive(Default)]
pub(crate) struct Points {
    pub(crate) positions: Vec<[f32; 3]>,
    pub(crate) colours: Vec<[u8; 4]>,
}

/// The kept points of Q: walk surfaces and obstacles first, everything else second. Every
/// `k`-th point, `k` the smallest stride that keeps at most `max_points`; Q is in
/// voxel-key order, so a stride thins it evenly over the building. Non-finite points are
/// skipped.
pub(crate) fn thinned_points(model: &EnvironmentModel, max_points: usize) -> (Points, Points) {
    let q = model.q();
    let classes = model.classes();
    let stride = q.len().div_ceil(max_points.max(1)).max(1);
    let (mut walk, mut other) = (Points::default(), Points::default());
    for (i, p) in q.iter().enumerate().step_by(stride) {
        if !p.is_finite() {
            continue;
        }
        let (to, colour) = match classes.get(i) {
            Some(PointClass::Walk(r)) => {
                let [r, g, b] = region_colour(*r);
                (&mut walk, [r, g, b, 255])
            }
            Some(PointClass::Obstacle) => (&mut walk, OBSTACLE),
            _ => (&mut other, OTHER),
        };
        to.positions.push(p.as_vec3().to_array());
        to.colours.push(colour);
    }
    (walk, other)
}

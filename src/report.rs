//! JSON summaries printed by the command line.

use serde::Serialize;

use pointenv::EnvironmentModel;

/// One region in `scanwalk model --json`.
#[derive(Debug, Clone, Serialize)]
pub struct RegionSummary {
    /// Region id (largest first).
    pub id: u32,
    /// Points of Q in the region.
    pub points: usize,
    /// Footprint area, bridged gaps included (m²).
    pub area_m2: f64,
    /// Of that, bridged over blind spots and shadows (m²).
    pub bridged_area_m2: f64,
    /// Mean height (m).
    pub height_m: f64,
    /// Slope of the fitted plane (degrees).
    pub slope_deg: f64,
    /// Centroid `[x, y, z]` (m).
    pub centroid: [f64; 3],
    /// Horizontal bounds `[[xmin, ymin], [xmax, ymax]]` (m).
    pub bounds: [[f64; 2]; 2],
}

/// The summary of `scanwalk model --json`.
#[derive(Debug, Clone, Serialize)]
pub struct ModelSummary {
    /// Every record in the file.
    pub points_read: u64,
    /// Records dropped (non-finite coordinates).
    pub points_dropped: u64,
    /// Points of Q.
    pub q_points: usize,
    /// The walk-surface regions W, largest first.
    pub regions: Vec<RegionSummary>,
    /// Total walk-surface area (m²).
    pub walkable_area_m2: f64,
    /// Obstacle points.
    pub obstacle_points: usize,
    /// Nodes of the route graph G_N, when it was built.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graph_nodes: Option<usize>,
    /// Edges of G_N, when it was built.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graph_edges: Option<usize>,
    /// Seconds per stage, in order: `read`, the model's stages, `graph`.
    pub seconds: serde_json::Map<String, serde_json::Value>,
}

impl ModelSummary {
    /// Summarize a model built from a file of `points_read` records; `seconds` are the
    /// stages' times in order.
    pub fn new(
        model: &EnvironmentModel,
        points_read: u64,
        points_dropped: u64,
        seconds: &[(String, f64)],
    ) -> Self {
        let regions = model
            .regions()
            .iter()
            .map(|r| RegionSummary {
                id: r.id,
                points: r.points.len(),
                area_m2: round(r.area_m2, 4),
                bridged_area_m2: round(r.bridged_area_m2, 4),
                height_m: round(r.height_m, 4),
                slope_deg: round(r.slope_deg, 3),
                centroid: r.centroid.to_array().map(|v| round(v, 4)),
                bounds: [r.bounds.0.to_array(), r.bounds.1.to_array()]
                    .map(|b| b.map(|v| round(v, 3))),
            })
            .collect();
        let seconds = seconds.iter().map(|(k, v)| (k.clone(), (*v).into())).collect();
        Self {
            points_read,
            points_dropped: points_dropped + model.stats().dropped_points as u64,
            q_points: model.q().len(),
            regions,
            walkable_area_m2: round(model.walkable_area_m2(), 3),
            obstacle_points: model.obstacles().len(),
            graph_nodes: None,
            graph_edges: None,
            seconds,
        }
    }
}

fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

//! JSON summaries printed by the command line.

use serde::Serialize;

use pointenv::{EnvironmentModel, Ramp, Stair};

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

/// One stair in `scanwalk model --json`.
#[derive(Debug, Clone, Serialize)]
pub struct StairSummary {
    /// Index in the model's stairs.
    pub id: usize,
    /// Number of risers.
    pub risers: usize,
    /// Height of each riser, bottom to top (m).
    pub riser_heights_m: Vec<f64>,
    /// Going of each tread, nosing to nosing (m), bottom to top.
    pub goings_m: Vec<f64>,
    /// Clear width of the flight (m).
    pub width_m: f64,
    /// Horizontal unit direction going up `[x, y]`.
    pub direction: [f64; 2],
    /// Height of the surface at the foot (m).
    pub bottom_z: f64,
    /// Height of the surface at the head (m).
    pub top_z: f64,
    /// Region ids: the surface at the foot, the treads bottom to top, the surface at the
    /// head.
    pub regions: Vec<u32>,
}

impl StairSummary {
    fn new(model: &EnvironmentModel, s: &Stair) -> Self {
        let z = |id| model.region(id).map_or(f64::NAN, |r| r.height_m);
        let mut regions = vec![s.bottom];
        regions.extend(&s.treads);
        regions.push(s.top);
        let bottom_z = s.nosings.first().map_or(z(s.bottom), |n| n.a.z - s.riser_heights_m[0]);
        Self {
            id: s.id,
            risers: s.risers(),
            riser_heights_m: s.riser_heights_m.iter().map(|&v| round(v, 4)).collect(),
            goings_m: s.goings_m.iter().map(|&v| round(v, 4)).collect(),
            width_m: round(s.width_m, 3),
            direction: s.direction.to_array().map(|v| round(v, 4)),
            bottom_z: round(bottom_z, 4),
            top_z: round(bottom_z + s.rise_m(), 4),
            regions,
        }
    }
}

/// One run of a ramp in `scanwalk model --json`.
#[derive(Debug, Clone, Serialize)]
pub struct RampRunSummary {
    /// The sloped region.
    pub region: u32,
    /// Running slope (degrees).
    pub slope_deg: f64,
    /// Cross slope (degrees).
    pub cross_slope_deg: f64,
    /// Rise (m).
    pub rise_m: f64,
    /// Horizontal length (m).
    pub length_m: f64,
    /// Clear width (m).
    pub width_m: f64,
    /// Horizontal unit direction uphill `[x, y]`.
    pub direction: [f64; 2],
}

/// One ramp in `scanwalk model --json`.
#[derive(Debug, Clone, Serialize)]
pub struct RampSummary {
    /// Index in the model's ramps.
    pub id: usize,
    /// The steepest run's slope (degrees).
    pub slope_deg: f64,
    /// Total rise (m).
    pub rise_m: f64,
    /// Total horizontal length of the runs (m), landings not included.
    pub length_m: f64,
    /// The runs, bottom to top.
    pub runs: Vec<RampRunSummary>,
    /// Length of each landing in the direction of travel (m): the bottom surface (its free
    /// length before the first run), those between runs, the top surface (free length
    /// beyond the last run).
    pub landings_m: Vec<f64>,
    /// Region ids of the landings, as `landings_m`.
    pub landing_regions: Vec<u32>,
}

impl RampSummary {
    fn new(r: &Ramp) -> Self {
        Self {
            id: r.id,
            slope_deg: round(r.slope_deg(), 3),
            rise_m: round(r.rise_m(), 4),
            length_m: round(r.length_m(), 3),
            runs: r
                .runs
                .iter()
                .map(|run| RampRunSummary {
                    region: run.region,
                    slope_deg: round(run.slope_deg, 3),
                    cross_slope_deg: round(run.cross_slope_deg, 3),
                    rise_m: round(run.rise_m, 4),
                    length_m: round(run.length_m, 3),
                    width_m: round(run.width_m, 3),
                    direction: run.direction.to_array().map(|v| round(v, 4)),
                })
                .collect(),
            landings_m: r.landings.iter().map(|l| round(l.length_m, 3)).collect(),
            landing_regions: r.landings.iter().map(|l| l.region).collect(),
        }
    }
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
    /// The stairs found in W.
    pub stairs: Vec<StairSummary>,
    /// The ramps found in W.
    pub ramps: Vec<RampSummary>,
    /// Nodes of the route graph G_N, when it was built.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graph_nodes: Option<usize>,
    /// Edges of G_N, when it was built.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graph_edges: Option<usize>,
    /// Seconds per stage, in order: the model's stages (for a file, `bounds` and `voxel`
    /// read it while voxelizing), then `graph`.
    pub seconds: serde_json::Map<String, serde_json::Value>,
    /// The process's peak resident memory (bytes) when the summary was made, where the
    /// system tells it (Linux: `VmHWM` in `/proc/self/status`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_rss_bytes: Option<u64>,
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
            stairs: model.stairs().iter().map(|st| StairSummary::new(model, st)).collect(),
            ramps: model.ramps().iter().map(RampSummary::new).collect(),
            graph_nodes: None,
            peak_rss_bytes: peak_rss_bytes(),
            graph_edges: None,
            seconds,
        }
    }
}

fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

/// The process's peak resident set size (bytes), or `None` where `/proc/self/status` does
/// not tell it (not Linux).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 =
        line.trim_start_matches("VmHWM:").trim().trim_end_matches("kB").trim().parse().ok()?;
    // The kernel reports kibibytes.
    Some(kib * 1024)
}

//! Tutorial: the environment model of a real scan and of a synthetic building, with a
//! plan-view picture of each.
//!
//! ```sh
//! cargo run --release --example environment
//! ```
//! writes `out/plan_real_scan.png` and one `out/plan_synthetic_office_<floor>.png` a storey.

use std::path::Path;

use scanwalk::plan::Plan;
use scanwalk::pointenv::io::{read_cloud, ReadOptions};
use scanwalk::pointenv::{synth, EnvironmentBuilder, EnvironmentModel, WalkSurface};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all("out")?;

    // 1. A real indoor lidar scan (PCD, LZF-compressed), bundled in data/.
    let scan = concat!(env!("CARGO_MANIFEST_DIR"), "/data/scans/indoor_room_lidar.pcd");
    let read = read_cloud(Path::new(scan), &ReadOptions::default())?;
    let model = EnvironmentBuilder::default().build(&read.cloud)?;
    describe("real scan", &model);
    Plan::of_model(&model, 0.02)?.write_png(Path::new("out/plan_real_scan.png"))?;

    // 2. The synthetic two-storey office, scanned from its stations, with its truth.
    let (cloud, truth) = synth::office(2_000_000, 1)?;
    let model = EnvironmentBuilder::default().build(&cloud)?;
    describe("synthetic office", &model);
    for floor in &truth.floors {
        let found = model.regions().iter().find(|r| (r.height_m - floor.z).abs() < 0.02);
        println!("  truth: floor `{}` at {:.2} m → {:?}", floor.name, floor.z, found.map(|r| r.id));
    }
    let entrance = truth.places["entrance"];
    let s = model.support(glam::DVec2::new(entrance[0], entrance[1]), entrance[2], 0.1);
    println!("  the entrance stands on {s:?}");
    // One picture a storey: each shows the surfaces from its floor up to the next floor.
    for (k, floor) in truth.floors.iter().enumerate() {
        let next = truth.floors.get(k + 1).map_or(f64::INFINITY, |f| f.z - 0.05);
        let path = format!("out/plan_synthetic_office_{}.png", floor.name);
        Plan::of_level(&model, 0.04, floor.z - 0.05, next)?.write_png(Path::new(&path))?;
        println!("wrote {path}");
    }
    println!("wrote out/plan_real_scan.png");
    Ok(())
}

fn describe(name: &str, m: &EnvironmentModel) {
    println!(
        "{name}: {} points of Q, {} walk regions ({:.1} m²), {} obstacle points",
        m.q().len(),
        m.regions().len(),
        m.walkable_area_m2(),
        m.obstacles().len()
    );
    for r in m.regions().iter().take(5) {
        println!(
            "  region {:>3}: {:>7.2} m² at {:>6.3} m, slope {:.1}°",
            r.id, r.area_m2, r.height_m, r.slope_deg
        );
    }
}

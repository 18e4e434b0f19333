//! Tutorial: evaluate the bundled real indoor lidar scan for the four profiles: a walk
//! across the room, between the two far-apart places where an adult fits.
//!
//! ```sh
//! cargo run --release --example evaluate_real_scan
//! ```
//! writes `out/evaluate_real_scan/` (report.json, summary.txt, plan pictures with the
//! findings, stick pictures).

use std::path::Path;

use scanwalk::accessibility::{Profile, RuleSet};
use scanwalk::evaluation_report::{write_report, Traced};
use scanwalk::pointenv::io::ReadOptions;
use scanwalk::pointenv::EnvironmentBuilder;
use scanwalk::scenario::{far_apart_roomy_places, Building};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scan = concat!(env!("CARGO_MANIFEST_DIR"), "/data/scans/indoor_room_lidar.pcd");
    let building = Building::read(
        Path::new(scan),
        &ReadOptions::default(),
        &EnvironmentBuilder::default(),
        &mut |_| {},
    )?;
    // Two far-apart places where a walker fits: the extremes of x + y on the largest part.
    let Some((from, to)) = far_apart_roomy_places(&building.graph, 0.4) else {
        return Err("no room to walk in the scan".into());
    };
    let profiles = [Profile::adult(), Profile::elderly(), Profile::child(), Profile::wheelchair()];
    let outcomes = building.evaluate(from, to, &profiles, RuleSet::Ada2010)?;
    for (_, o) in &outcomes {
        println!("{}", scanwalk::accessibility::text_summary(&o.evaluation));
    }
    let traced: Vec<Traced> = outcomes.iter().map(|(ev, o)| Traced::of(ev, o)).collect();
    let dir = Path::new("out/evaluate_real_scan");
    let files = write_report(dir, &building.model, &traced)?;
    println!("wrote {} files to {}", files.len(), dir.display());
    Ok(())
}

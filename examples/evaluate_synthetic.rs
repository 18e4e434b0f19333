//! Tutorial: evaluate the synthetic office, entrance to the far end of the upper floor, for
//! the four profiles under both rule sets, and every room to the entrance (whole-building
//! mode).
//!
//! ```sh
//! cargo run --release --example evaluate_synthetic
//! ```
//! writes `out/evaluate_synthetic/ada2010/` and `…/japan/` (report.json, summary.txt, a plan
//! per profile and storey with the route, the footprints and the numbered findings, stick
//! pictures for findings about the body) and `out/evaluate_synthetic/building/` (the table
//! of every room × profile and a map per profile of where it fails).

use std::path::Path;

use scanwalk::accessibility::{evaluate_many, Pair, Profile, RuleSet};
use scanwalk::evaluation_report::{write_building_report, write_report, Traced};
use scanwalk::scenario::{Building, DEFAULT_POINTS, DEFAULT_SEED};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 1. The building: scanned, modelled and its route graph built once.
    let building = Building::synthetic(DEFAULT_POINTS, DEFAULT_SEED)?;
    for (stage, s) in &building.seconds {
        println!("{stage:>10}: {s:.3} s");
    }
    let (from, to) = (building.place("entrance")?, building.place("top")?);
    let profiles = [Profile::adult(), Profile::elderly(), Profile::child(), Profile::wheelchair()];

    // 2. One trip, four profiles, two rule sets.
    for rules in [RuleSet::Ada2010, RuleSet::Japan] {
        let outcomes = building.evaluate(from, to, &profiles, rules)?;
        for (_, o) in &outcomes {
            let e = &o.evaluation;
            println!(
                "{:>8} {:>10}: {} — {} violations, {} warnings",
                rules.name(),
                e.profile,
                if e.reachable { "reached" } else { "not reachable" },
                e.violations,
                e.warnings
            );
        }
        let traced: Vec<Traced> = outcomes.iter().map(|(ev, o)| Traced::of(ev, o)).collect();
        let dir = Path::new("out/evaluate_synthetic").join(rules.name());
        let files = write_report(&dir, &building.model, &traced)?;
        println!("wrote {} files to {}", files.len(), dir.display());
    }

    // 3. Whole building: every room (and the other named places) to the entrance.
    let pairs: Vec<Pair> = building
        .places
        .iter()
        .filter(|(name, _)| name.as_str() != "entrance")
        .map(|(name, &p)| Pair { name: format!("{name} → entrance"), from: p, to: from })
        .collect();
    let table =
        evaluate_many(&building.model, &building.graph, &pairs, &profiles, RuleSet::Ada2010)?;
    let dir = Path::new("out/evaluate_synthetic/building");
    write_building_report(dir, &building.model, &table, &pairs)?;
    print!("{}", scanwalk::evaluation_report::building_table_text(&table));
    Ok(())
}

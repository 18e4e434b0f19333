//! `scanwalk evaluate`: the whole scenario, from the cloud (or the default synthetic
//! office) to the report.

use std::path::{Path, PathBuf};

use glam::DVec3;
use indicatif::ProgressBar;

use scanwalk::accessibility::{evaluate_many, text_summary, Pair, Profile, RuleSet};
use scanwalk::evaluation_report::{
    building_table_text, write_building_report, write_report_with, ReportOptions, Traced,
};
use scanwalk::scenario::{Building, DEFAULT_SEED};

use crate::{seconds_json, ReadArgs, Result};

/// Where the report goes when no CLOUD and no `--report` are given.
const DEFAULT_REPORT: &str = "out/report";
/// Floors smaller than this are not rooms to start from in whole-building mode without
/// named places (m²): treads, landings and table tops are smaller.
const ROOM_AREA_M2: f64 = 4.0;

/// The options of `scanwalk evaluate` other than how to read the cloud.
pub(crate) struct EvaluateArgs {
    pub(crate) from: Option<String>,
    pub(crate) to: Option<String>,
    pub(crate) profile: Option<String>,
    pub(crate) rules: String,
    pub(crate) report: Option<PathBuf>,
    pub(crate) json: bool,
    pub(crate) building: bool,
    pub(crate) points: usize,
    pub(crate) no_scene: bool,
}

pub(crate) fn run(cloud: Option<&Path>, read: &ReadArgs, args: &EvaluateArgs) -> Result<()> {
    let rules = RuleSet::from_name(&args.rules)?;
    let profiles = profiles(args.profile.as_deref(), cloud.is_none())?;
    let building = load(cloud, read, args.points)?;
    let report = args.report.clone().or_else(|| cloud.is_none().then(|| DEFAULT_REPORT.into()));
    if args.building {
        return whole_building(&building, &profiles, rules, args, report.as_deref());
    }
    let (from, to) = match (&args.from, &args.to, cloud) {
        (Some(f), Some(t), _) => (building.place(f)?, building.place(t)?),
        (None, None, None) => (building.place("entrance")?, building.place("top")?),
        _ => return Err("give both --from and --to (X,Y,Z or a place name)".into()),
    };
    let spinner = crate::stage_spinner("evaluating");
    let outcomes = building.evaluate(from, to, &profiles, rules)?;
    spinner.finish_and_clear();
    if let Some(dir) = &report {
        let traced: Vec<Traced> = outcomes.iter().map(|(e, o)| Traced::of(e, o)).collect();
        let options = ReportOptions { scene: !args.no_scene };
        let t = std::time::Instant::now();
        let files = write_report_with(dir, &building.model, &traced, &options)?;
        let secs = t.elapsed().as_secs_f64();
        eprintln!("wrote {} files to {} in {secs:.2} s", files.len(), dir.display());
        if let Some(page) = files.iter().find(|f| f.ends_with("index.html")) {
            eprintln!("the walk in 3D: open {} in a browser", page.display());
        }
    }
    if args.json {
        let values: Vec<&_> = outcomes.iter().map(|(_, o)| &o.evaluation).collect();
        let text = match values.as_slice() {
            [one] => serde_json::to_string_pretty(one)?,
            many => serde_json::to_string_pretty(many)?,
        };
        println!("{text}");
    } else {
        for (_, o) in &outcomes {
            println!("{}", text_summary(&o.evaluation));
        }
    }
    Ok(())
}

/// `--profile NAME`, `all`, or the default: all four for the synthetic office, adult for
/// a cloud.
fn profiles(name: Option<&str>, synthetic: bool) -> Result<Vec<Profile>> {
    match name {
        Some("all") => Ok(all_profiles()),
        Some(name) => Ok(vec![Profile::from_name(name)?]),
        None if synthetic => Ok(all_profiles()),
        None => Ok(vec![Profile::adult()]),
    }
}

fn all_profiles() -> Vec<Profile> {
    vec![Profile::adult(), Profile::elderly(), Profile::child(), Profile::wheelchair()]
}

fn load(cloud: Option<&Path>, read: &ReadArgs, points: usize) -> Result<Building> {
    let Some(path) = cloud else {
        let spinner = crate::stage_spinner("scanning and modelling the synthetic office");
        let b = Building::synthetic(points, DEFAULT_SEED)?;
        spinner.finish_and_clear();
        return Ok(b);
    };
    crate::load(path, read)
}

fn whole_building(
    building: &Building,
    profiles: &[Profile],
    rules: RuleSet,
    args: &EvaluateArgs,
    report: Option<&Path>,
) -> Result<()> {
    let goal_name = args.to.as_deref().unwrap_or("entrance");
    let goal = building.place(goal_name)?;
    let pairs = start_points(building, goal_name)
        .into_iter()
        .map(|(name, from)| Pair { name: format!("{name} → {goal_name}"), from, to: goal })
        .collect::<Vec<_>>();
    let spinner: ProgressBar = crate::stage_spinner(&format!(
        "evaluating {} trips × {} profiles",
        pairs.len(),
        profiles.len()
    ));
    let table = evaluate_many(&building.model, &building.graph, &pairs, profiles, rules)?;
    spinner.finish_and_clear();
    if let Some(dir) = report {
        let files = write_building_report(dir, &building.model, &table, &pairs)?;
        eprintln!("wrote {} files to {}", files.len(), dir.display());
    }
    if args.json {
        let mut value = serde_json::to_value(&table)?;
        if let Some(obj) = value.as_object_mut() {
            obj.insert("building_seconds".into(), seconds_json(&building.seconds));
        }
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        print!("{}", building_table_text(&table));
    }
    Ok(())
}

/// Named places other than the goal; without names, a point on each large floor region
/// (its graph node nearest the region's centroid).
fn start_points(building: &Building, goal: &str) -> Vec<(String, DVec3)> {
    if !building.places.is_empty() {
        return building
            .places
            .iter()
            .filter(|(name, _)| name.as_str() != goal)
            .map(|(name, &p)| (name.clone(), p))
            .collect();
    }
    building
        .model
        .regions()
        .iter()
        .filter(|r| r.area_m2 >= ROOM_AREA_M2)
        .filter_map(|r| {
            let (node, _) = building.graph.nearest_node(r.centroid)?;
            let p = building.graph.node(node)?.position;
            Some((format!("region {}", r.id), p))
        })
        .collect()
}

//! `scanwalk evaluate` and `scanwalk model --json` end to end, through the built binary.

use std::path::{Path, PathBuf};
use std::process::Command;

use scanwalk::accessibility::rule_ids;
use serde_json::Value;

fn scanwalk(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_scanwalk")).args(args).output().expect("run");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scanwalk-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// `scanwalk evaluate` of a small synthetic office for the wheelchair profile with `extra`
/// arguments, its report into `report`: the JSON printed, parsed and as text.
fn wheelchair_json(extra: &[&str], report: &Path) -> (Value, String) {
    let mut args = vec!["evaluate", "--points", "600000", "--profile", "wheelchair", "--json"];
    args.extend_from_slice(extra);
    args.extend(["--report", report.to_str().expect("path")]);
    let (code, out, err) = scanwalk(&args);
    assert_eq!(code, 0, "{err}");
    (serde_json::from_str(&out).expect("JSON"), out)
}

#[test]
fn evaluate_json_has_the_documented_keys_and_writes_its_report() {
    let dir = temp_dir("evaluate");
    let report = dir.join("report");
    let (v, out) = wheelchair_json(&[], &report);
    for key in
        ["reachable", "steps", "path_length_m", "walk_time_s", "min_clear_width_m", "findings"]
    {
        assert!(v.get(key).is_some(), "missing `{key}` in {out}");
    }
    let seconds = v["seconds"].as_object().expect("seconds");
    let stages: Vec<&str> = seconds.keys().map(String::as_str).collect();
    assert_eq!(stages.first(), Some(&"synth"), "{stages:?}");
    assert!(stages.contains(&"graph") && stages.contains(&"route"), "{stages:?}");
    for f in v["findings"].as_array().expect("findings") {
        for key in ["rule", "source", "severity", "measured", "limit", "location"] {
            assert!(f.get(key).is_some(), "finding without `{key}`: {f}");
        }
    }
    for file in ["report.json", "summary.txt", "plan_wheelchair_storey0.png"] {
        assert!(report.join(file).is_file(), "no {file} in the report");
    }
    // A picture for each doubtful finding (docs/uncertainty.md): level changes their edge
    // profile, every other measure of the building its place.
    let doubtful = |f: &&Value| {
        matches!(f["severity"].as_str(), Some("violation" | "cannot_tell"))
            && f["uncertainty"].is_number()
    };
    let level = ["threshold", "level change", "single step"];
    let findings = v["findings"].as_array().expect("findings");
    let (edges, places) = findings.iter().filter(doubtful).fold((0, 0), |(e, p), f| {
        let rule = f["rule"].as_str().unwrap_or_default();
        let element = f["element"].as_str().unwrap_or_default();
        if level.contains(&element) || element.ends_with(" lip") {
            (e + 1, p)
        } else if rule.contains("body") || rule.contains("toe") {
            (e, p)
        } else {
            (e, p + 1)
        }
    });
    let pictures = |prefix: &str| {
        std::fs::read_dir(&report)
            .expect("report")
            .filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().starts_with(prefix))
            .map(|e| std::fs::read_to_string(e.path()).expect("svg"))
            .collect::<Vec<_>>()
    };
    assert!(places > 0, "the 0.75 m door is a doubtful finding: {out}");
    let place_pictures = pictures("place_wheelchair_");
    assert_eq!(place_pictures.len(), places, "place pictures");
    assert!(place_pictures.iter().all(|s| s.starts_with("<svg") && s.contains("±")));
    assert!(pictures("edge_wheelchair_").len() <= edges, "edge profiles");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_json_lists_stairs_and_ramps() {
    let dir = temp_dir("model");
    let cloud = dir.join("office.ply");
    let path = cloud.to_str().expect("path");
    let (code, _, err) =
        scanwalk(&["synth", "office", "--points", "1500000", "--seed", "3", "--out", path]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = scanwalk(&["model", path, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let stairs = v["stairs"].as_array().expect("stairs");
    assert_eq!(stairs.len(), 1, "{}", v["stairs"]);
    let s = &stairs[0];
    assert_eq!(s["risers"].as_u64(), Some(17));
    for h in s["riser_heights_m"].as_array().expect("riser heights") {
        assert!((h.as_f64().expect("number") - 0.17).abs() < 0.01, "riser {h}");
    }
    assert!(s["goings_m"].is_array() && s["width_m"].is_number());
    let ramps = v["ramps"].as_array().expect("ramps");
    assert!(!ramps.is_empty());
    for r in ramps {
        for key in ["slope_deg", "rise_m", "length_m"] {
            assert!(r[key].is_number(), "ramp without `{key}`: {r}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_evaluate_input_is_one_line_and_exit_code_2() {
    let cases: [&[&str]; 5] = [
        &["evaluate", "/nonexistent/cloud.ply", "--from", "0,0,0", "--to", "1,1,0"],
        &["evaluate", "--points", "200000", "--rules", "iso"],
        &["evaluate", "--points", "200000", "--profile", "robot"],
        &["evaluate", "--points", "200000", "--from", "nan,0,0", "--to", "top"],
        &["evaluate", "--points", "200000", "--from", "entrance"],
    ];
    for args in cases {
        let (code, out, err) = scanwalk(args);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        let last = err.trim().lines().last().unwrap_or("");
        assert!(last.starts_with("scanwalk: "), "{args:?}: {err}");
    }
}

#[test]
fn whole_building_mode_gives_a_row_per_place_and_profile() {
    let dir = temp_dir("building");
    let report = dir.join("report");
    let (v, _) = wheelchair_json(&["--building"], &report);
    let rows = v["rows"].as_array().expect("rows");
    assert!(rows.len() > 10, "{} rows", rows.len());
    assert!(rows.iter().all(|r| r["profile"] == "wheelchair"));
    // Every stair and ramp of the model, judged once whatever the trips do.
    assert!(v["audit"].is_array() && v["audit_violations"].is_u64(), "{}", v["audit"]);
    assert!(report.join("building.txt").is_file() && report.join("building.json").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A stair of 0.26 m goings (ADA §504.2 asks 11 in = 280 mm) and risers of about 0.19 m
/// (above 7 in = 180 mm), the only way up: `scanwalk evaluate` of its cloud reports both
/// faults within 1 cm of the truth for a walker, whatever the walk does, and refuses the
/// wheelchair with the stair and its first riser named, still reporting the stair's faults.
#[test]
fn evaluate_audits_the_stair_for_a_walker_and_a_refused_wheelchair() {
    use scanwalk::pointenv::synth::{OfficeSpec, ScanOptions, SyntheticBuilding};
    let dir = temp_dir("stair-audit");
    let cloud = dir.join("office.ply");
    let spec = OfficeSpec {
        stair_going_m: 0.26,
        stair_riser_m: 0.19,
        long_ramp: false,
        ..OfficeSpec::default()
    };
    let building = SyntheticBuilding::office(spec).expect("office");
    let scan = ScanOptions { target_points: 1_000_000, seed: 3, ..ScanOptions::default() };
    let points = building.scan(&scan).expect("scan");
    scanwalk::pointenv::io::write_cloud(&cloud, &points, &Default::default()).expect("write");
    let truth = serde_json::to_string(building.truth()).expect("truth");
    std::fs::write(scanwalk::scenario::truth_path(&cloud), truth).expect("write truth");
    let riser = building.truth().stair.riser_heights.iter().copied().fold(0.0, f64::max);
    let going = building.truth().stair.going;
    let path = cloud.to_str().expect("path");
    let args = ["evaluate", path, "--from", "stair_bottom", "--to", "stair_top", "--json"];
    let (code, out, err) = scanwalk(&[&args[..], &["--profile", "all"]].concat());
    assert_eq!(code, 0, "{err}");
    let all: Value = serde_json::from_str(&out).expect("JSON");
    let all = all.as_array().expect("one evaluation a profile");
    let violation = |e: &Value, rule: &str| -> Vec<f64> {
        e["findings"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|f| f["rule"] == rule && f["severity"] == "violation")
            .filter_map(|f| f["measured"].as_f64())
            .collect()
    };
    for e in all {
        let who = e["profile"].as_str().unwrap_or("?");
        let treads = violation(e, rule_ids::ada2010::TREAD_DEPTH);
        assert!(treads.iter().any(|t| (t - going).abs() <= 0.01), "{who}: treads {treads:?}");
        let risers = violation(e, rule_ids::ada2010::RISER_HEIGHT);
        assert!(risers.iter().any(|r| (r - riser).abs() <= 0.01), "{who}: risers {risers:?}");
    }
    let chair = all.iter().find(|e| e["profile"] == "wheelchair").expect("wheelchair");
    assert_eq!(chair["reachable"], false);
    let reason = chair["reason"].as_str().unwrap_or_default();
    assert!(reason.contains("stair 0, whose riser 0"), "{reason}");
    let blocking = &chair["findings"][0];
    assert_eq!(blocking["rule"], rule_ids::route::REACHABLE, "{blocking}");
    assert_eq!(blocking["element"], "stair 0 riser 0", "{blocking}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The default office in whole-building mode: every walking profile reaches the entrance
/// from every named place (what this building has against people on foot, a threshold, a
/// 1:8 ramp, a 0.75 m door, stops none of them; the walk never steps off the ramp's open
/// side), and each of the wheelchair's refusals names what refuses it: the 1:8 ramp, the
/// stair or a passage narrower than the chair.
#[test]
fn in_the_default_office_every_walker_reaches_the_entrance_from_everywhere() {
    let dir = temp_dir("building-walkers");
    let report = dir.join("report");
    let (code, out, err) = scanwalk(&[
        "evaluate",
        "--building",
        "--no-scene",
        "--json",
        "--report",
        report.to_str().expect("path"),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let rows = v["rows"].as_array().expect("rows");
    assert!(rows.len() >= 100, "{} rows", rows.len());
    for r in rows {
        let why = &r["blocking"]["message"];
        if r["profile"] != "wheelchair" {
            assert_eq!(r["reachable"], true, "{} / {}: {why}", r["pair"], r["profile"]);
        } else if r["reachable"] != true {
            let why = why.as_str().unwrap_or_default();
            let named = ["ramp 1", "stair 0", "narrower"].iter().any(|n| why.contains(n));
            assert!(named, "{}: {why}", r["pair"]);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

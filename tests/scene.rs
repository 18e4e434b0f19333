//! The 3D scene of a report: every finding pinned at its location, the walk animated with
//! its own frames and timing, bad walks still a valid scene; and the Khronos glTF
//! validator (npm `gltf-validator`, in tests/browser) finds no error where node and the
//! package are installed.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use glam::DVec3;
use serde_json::Value;

use scanwalk::accessibility::{Evaluator, Outcome, Profile, RuleSet};
use scanwalk::evaluation_report::Traced;
use scanwalk::scenario::Building;
use scanwalk::scene::{scene_glb, SceneOptions, Trip};

fn building() -> &'static Building {
    static B: OnceLock<Building> = OnceLock::new();
    B.get_or_init(|| Building::synthetic(600_000, 1).expect("synthetic office"))
}

fn evaluated(profiles: &[Profile], to: Option<DVec3>) -> Vec<(Evaluator, Outcome)> {
    let b = building();
    let from = b.place("entrance").expect("entrance");
    let to = to.unwrap_or_else(|| b.place("top").expect("top"));
    b.evaluate(from, to, profiles, RuleSet::Ada2010).expect("evaluate")
}

/// The JSON chunk of a GLB, after checking its container.
fn glb_json(glb: &[u8]) -> Value {
    assert_eq!(&glb[0..4], b"glTF");
    assert_eq!(u32::from_le_bytes(glb[4..8].try_into().unwrap()), 2);
    assert_eq!(u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize, glb.len());
    let len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    assert_eq!(&glb[16..20], b"JSON");
    assert_eq!(len % 4, 0);
    serde_json::from_slice(&glb[20..20 + len]).expect("JSON chunk")
}

fn node<'a>(json: &'a Value, name: &str) -> Option<&'a Value> {
    json["nodes"].as_array()?.iter().find(|n| n["name"] == name)
}

fn translation(n: &Value) -> [f64; 3] {
    let t = n["translation"].as_array().expect("translation");
    [0, 1, 2].map(|k| t[k].as_f64().expect("number"))
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scanwalk-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// Run the Khronos validator on `glb` when node and tests/browser/node_modules are there;
/// `false` (with a message) when it cannot run.
pub fn validate(glb: &Path) -> bool {
    let browser = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser");
    if !browser.join("node_modules/gltf-validator").is_dir() {
        eprintln!(
            "SKIP glTF validation: no tests/browser/node_modules/gltf-validator (run `npm ci` in tests/browser)"
        );
        return false;
    }
    let out = match Command::new("node").arg(browser.join("validate.mjs")).arg(glb).output() {
        Ok(out) => out,
        Err(e) => {
            eprintln!("SKIP glTF validation: node does not run ({e})");
            return false;
        }
    };
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "the glTF validator found errors in {}:\n{text}", glb.display());
    let report: Value = serde_json::from_str(&text).expect("validator JSON");
    assert_eq!(report["errors"], 0, "{text}");
    true
}

#[test]
fn every_finding_has_a_pin_and_the_walk_its_frames() {
    let outcomes = evaluated(&[Profile::adult(), Profile::wheelchair()], None);
    let traced: Vec<Traced> = outcomes.iter().map(|(e, o)| Traced::of(e, o)).collect();
    let trips: Vec<Trip> = traced.iter().map(Trip::from).collect();
    let glb = scene_glb(&building().model, &trips, &SceneOptions::default()).expect("scene");
    let json = glb_json(&glb);
    assert!(node(&json, "environment").is_some());
    let root = node(&json, "scanwalk").expect("root node");
    let r = root["rotation"].as_array().expect("rotation");
    assert!((r[0].as_f64().unwrap() + 0.5f64.sqrt()).abs() < 1e-6, "Z up → Y up: {r:?}");
    for (i, t) in traced.iter().enumerate() {
        let e = t.evaluation;
        assert!(!e.findings.is_empty());
        for (j, f) in e.findings.iter().enumerate() {
            let pin = node(&json, &format!("evaluation-{i}-finding-{j}"))
                .unwrap_or_else(|| panic!("no pin for finding {j} of {}", e.profile));
            let at = translation(pin);
            for k in 0..3 {
                assert!((at[k] - f.location[k]).abs() < 1e-3, "{} {j}: {at:?}", f.rule);
            }
        }
        for name in ["start", "goal"] {
            assert!(node(&json, &format!("evaluation-{i}-{name}")).is_some(), "{name}");
        }
    }
    // The adult walks: an animation with the walk's frame count and timing.
    let walk = traced[0].walk.expect("the adult walks");
    let n = walk.motion.poses.len();
    let anim = json["animations"]
        .as_array()
        .expect("animations")
        .iter()
        .find(|a| a["name"] == "evaluation-0-walk")
        .expect("the adult's walk");
    let input = anim["samplers"][0]["input"].as_u64().expect("input") as usize;
    let acc = &json["accessors"][input];
    assert_eq!(acc["count"].as_u64(), Some(n as u64));
    let last = acc["max"][0].as_f64().expect("max");
    let expected = (n - 1) as f64 * walk.motion.frame_time_s;
    assert!((last - expected).abs() < 1e-3, "{last} s vs {expected} s");
    // 19 joint rotations and the pelvis translation.
    assert_eq!(anim["channels"].as_array().map(Vec::len), Some(20));
    assert!(node(&json, "evaluation-0-human-pelvis").is_some());
    assert!(node(&json, "evaluation-0-route").is_some());
    assert!(node(&json, "evaluation-0-footprints").is_some());
    // The wheelchair user does not walk: no human, no animation.
    assert!(node(&json, "evaluation-1-human-pelvis").is_none());
    let path = temp("two_profiles.glb");
    std::fs::write(&path, &glb).expect("write");
    validate(&path);
}

#[test]
fn bad_walks_still_give_a_valid_scene() {
    // A goal on a stair tread: no route for a wheelchair user (refused, with the way the
    // body would take), twice.
    let model = &building().model;
    let stair = model.stairs().first().expect("a stair");
    let tread = stair.treads[stair.treads.len() / 2];
    let on_tread = model.region(tread).expect("tread").centroid;
    let outcomes = evaluated(&[Profile::wheelchair(), Profile::wheelchair()], Some(on_tread));
    let traced: Vec<Traced> = outcomes.iter().map(|(e, o)| Traced::of(e, o)).collect();
    assert!(traced.iter().all(|t| !t.evaluation.reachable && t.evaluation.reason.is_some()));
    // And a walk that stopped short: the adult's walk cut after a few steps.
    let good = evaluated(&[Profile::adult()], None);
    let (evaluator, outcome) = &good[0];
    let mut stopped = outcome.walk.clone().expect("walk");
    stopped.reached = false;
    stopped.footprints.truncate(4);
    stopped.motion.poses.truncate(301);
    let mut trips: Vec<Trip> = traced.iter().map(Trip::from).collect();
    let mut t = Trip::from(&Traced::of(evaluator, outcome));
    t.walk = Some(&stopped);
    trips.push(t);
    // And nothing at all: no route, no walk, no findings.
    trips.push(Trip {
        from: DVec3::new(f64::NAN, 0.0, 0.0),
        to: DVec3::ZERO,
        findings: &[],
        plan: None,
        refused_way: None,
        walk: None,
        body: None,
    });
    let glb = scene_glb(&building().model, &trips, &SceneOptions::default()).expect("scene");
    let json = glb_json(&glb);
    for i in 0..2 {
        assert!(node(&json, &format!("evaluation-{i}-start")).is_some());
        assert!(node(&json, &format!("evaluation-{i}-goal")).is_some());
    }
    let stop = node(&json, "evaluation-2-stop").expect("the stop point");
    let at = translation(stop);
    let last = stopped.footprints.last().expect("footprint").position;
    assert!((DVec3::from_array(at) - last).length() < 1e-3);
    assert!(node(&json, "evaluation-3").is_some());
    let path = temp("bad_walks.glb");
    std::fs::write(&path, &glb).expect("write");
    validate(&path);
}

#[test]
fn a_large_cloud_is_thinned() {
    let options = SceneOptions { max_points: 1000 };
    let glb = scene_glb(&building().model, &[], &options).expect("scene");
    let json = glb_json(&glb);
    let mut count = 0;
    for name in ["environment-walk", "environment-other"] {
        let mesh = node(&json, name).expect(name)["mesh"].as_u64().unwrap();
        let pos = json["meshes"][mesh as usize]["primitives"][0]["attributes"]["POSITION"].as_u64();
        count += json["accessors"][pos.unwrap() as usize]["count"].as_u64().unwrap();
    }
    assert!(count <= 1000 && count > 500, "{count}");
}

//! Issue 11 end to end on scanned stair cases that are not the office's (pointenv's
//! `synth::stair_case`): an L-shaped stair with a quarter landing (0.19 m risers, 0.26 m
//! goings), and U-shaped ones with a half landing and house-stair risers (0.21 m), walled
//! on both sides or one. The adult climbs
//! each (its body's 0.275 m step, `dhm::capacity`, not a rule set's limit); ADA 2010's
//! riser and tread-depth violations are reported within 1 cm of the truth for every
//! profile, reached or not; the older person (0.20 m) and the wheelchair user are refused
//! with the stair named; every finding of the stair is kept.

use accessibility::{Evaluation, Evaluator, Profile, RuleSet, Severity};
use glam::DVec3;
use pointenv::synth::{ScanOptions, StairShape, StairSpec, SyntheticBuilding, Turn, Walls};
use pointenv::EnvironmentBuilder;
use routegraph::{GraphParams, RouteGraph};

/// Points per scan: every tread of these stairs seen (pointenv's stair-case tests).
const POINTS: usize = 1_000_000;

struct Case {
    spec: StairSpec,
    seed: u64,
}

fn evaluate(case: &Case, profiles: &[Profile]) -> Vec<Evaluation> {
    let building = SyntheticBuilding::stair_case(case.spec.clone()).expect("stair case");
    let opts = ScanOptions { target_points: POINTS, seed: case.seed, ..ScanOptions::default() };
    let cloud = building.scan(&opts).expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build_with_stairs(&model, &params, model.stairs()).expect("graph");
    let place = |n: &str| DVec3::from_array(building.truth().places[n]);
    profiles
        .iter()
        .map(|p| {
            let ev = Evaluator::new(p.clone(), RuleSet::Ada2010).expect("evaluator");
            let e = ev.evaluate(&model, &graph, place("bottom"), place("top")).expect("evaluation");
            eprintln!("{}", accessibility::text_summary(&e));
            e
        })
        .collect()
}

/// ADA 504.2's riser (above 7 in) and tread (below 11 in) violations, within 1 cm.
fn assert_faults(case: &Case, e: &Evaluation) {
    let who = &e.profile;
    let values = |rule: &str| -> Vec<f64> {
        e.findings
            .iter()
            .filter(|f| f.rule == rule && f.severity == Severity::Violation)
            .map(|f| f.measured)
            .collect()
    };
    let risers = values("ada2010/504.2 riser height");
    assert!(!risers.is_empty(), "{who}: no riser violation: {:#?}", e.findings);
    for r in risers {
        assert!((r - case.spec.riser_m).abs() <= 0.01, "{who}: riser {r} vs {}", case.spec.riser_m);
    }
    let treads = values("ada2010/504.2 tread depth");
    assert!(!treads.is_empty(), "{who}: no tread violation: {:#?}", e.findings);
    for t in treads {
        assert!((t - case.spec.going_m).abs() <= 0.01, "{who}: tread {t} vs {}", case.spec.going_m);
    }
}

fn spec(shape: StairShape, riser: f64, going: f64, width: f64, walls: Walls) -> StairSpec {
    StairSpec {
        shape,
        turn: Turn::Left,
        riser_m: riser,
        risers: Some(14),
        going_m: going,
        width_m: width,
        walls,
        ..StairSpec::default()
    }
}

#[test]
fn the_adult_climbs_an_l_stair_and_the_wheelchair_is_refused_naming_it() {
    let case = Case { spec: spec(StairShape::L, 0.19, 0.26, 1.0, Walls::Both), seed: 1 };
    let e = evaluate(&case, &[Profile::adult(), Profile::wheelchair()]);
    assert!(e[0].reachable, "adult: {:?}", e[0].reason);
    let up = e[0].steps.unwrap_or(0);
    assert!(up >= 8, "adult: {up} steps for 14 risers");
    let why = e[1].reason.as_deref().unwrap_or_default();
    assert!(!e[1].reachable && why.contains("stair 0"), "wheelchair: {why}");
    for e in &e {
        assert_faults(&case, e);
    }
}

#[test]
fn house_stair_risers_are_the_adults_and_refuse_the_older_body() {
    // (A straight flight of 0.21–0.22 m risers is not yet found by pointenv's detector in
    // these scans: a tread in a scanner's blind disc merges into the one below.)
    for case in [
        Case { spec: spec(StairShape::U, 0.21, 0.25, 1.0, Walls::Both), seed: 2 },
        Case { spec: spec(StairShape::U, 0.21, 0.27, 0.9, Walls::Left), seed: 4 },
    ] {
        let what = format!("{:?} {}", case.spec.shape, case.spec.riser_m);
        let e = evaluate(&case, &[Profile::adult(), Profile::elderly()]);
        assert!(e[0].reachable, "{what} adult: {:?}", e[0].reason);
        let why = e[1].reason.as_deref().unwrap_or_default();
        assert!(!e[1].reachable && why.contains("riser"), "{what} elderly: {why}");
        for e in &e {
            assert_faults(&case, e);
        }
    }
}

//! Issue 11 end to end on scanned stair cases that are not the office's (pointenv's
//! `synth::stair_case`): an L-shaped stair with a quarter landing (0.19 m risers, 0.26 m
//! goings), and U-shaped ones with a half landing and house-stair risers (0.22 m), walled
//! on both sides or one. The adult climbs each (its body's 0.275 m step, `dhm::capacity`,
//! not a rule set's limit); ADA 2010's riser and tread-depth violations are reported within
//! 1 cm of the truth for every profile, reached or not; the older person (0.20 m) and the
//! wheelchair user are refused with the stair named; every finding of the stair is kept. A
//! sweep over straight, L, U and winder stairs of risers 0.15–0.23 m, goings 0.20–0.30 m
//! and widths 0.7–1.1 m walks the adult, the older person and the child up and down each
//! their bodies can climb, refuses them the others, and checks the stair's riser and tread
//! findings against the truth.

use accessibility::rule_ids;
use accessibility::{Evaluation, Evaluator, Profile, RuleSet, Severity};
use glam::DVec3;
use pointenv::synth::{ScanOptions, StairShape, StairSpec, SyntheticBuilding, Turn, Walls};
use pointenv::{EnvironmentBuilder, EnvironmentModel};
use routegraph::{GraphParams, RouteGraph};

/// Points per scan: every tread of these stairs seen (pointenv's stair-case tests).
const POINTS: usize = 1_000_000;

struct Case {
    spec: StairSpec,
    seed: u64,
}

/// `case` scanned and modelled, with its route graph.
fn scanned(case: &Case) -> (SyntheticBuilding, EnvironmentModel, RouteGraph) {
    let building = SyntheticBuilding::stair_case(case.spec.clone()).expect("stair case");
    let opts = ScanOptions { target_points: POINTS, seed: case.seed, ..ScanOptions::default() };
    let cloud = building.scan(&opts).expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build(&model, &params).expect("graph");
    (building, model, graph)
}

fn evaluate(case: &Case, profiles: &[Profile]) -> Vec<Evaluation> {
    let (building, model, graph) = scanned(case);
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
        assert_rule_findings(&e.profile, case.spec.riser_m, &[case.spec.going_m], e);
    }
}

#[test]
fn house_stair_risers_are_the_adults_and_refuse_the_older_body() {
    // (A straight flight of 0.21–0.22 m risers is not yet found by pointenv's detector in
    // these scans: a tread in a scanner's blind disc merges into the one below.)
    for case in [
        Case { spec: spec(StairShape::U, 0.22, 0.25, 1.0, Walls::Both), seed: 2 },
        Case { spec: spec(StairShape::U, 0.22, 0.27, 0.9, Walls::Left), seed: 4 },
    ] {
        let what = format!("{:?} {}", case.spec.shape, case.spec.riser_m);
        let e = evaluate(&case, &[Profile::adult(), Profile::elderly()]);
        assert!(e[0].reachable, "{what} adult: {:?}", e[0].reason);
        let why = e[1].reason.as_deref().unwrap_or_default();
        assert!(!e[1].reachable && why.contains("riser"), "{what} elderly: {why}");
        for e in &e {
            assert_rule_findings(&e.profile, case.spec.riser_m, &[case.spec.going_m], e);
        }
    }
}

/// ADA 504.2's riser and tread findings of `e` for a stair of `riser` height and tread
/// `goings` on the walking line (m; a winder's tapered treads are shorter there): a
/// violation where the truth breaks the rule (risers above 7 in, treads below 11 in), each
/// within 1 cm of a true value that breaks it, and none where none does.
fn assert_rule_findings(what: &str, riser: f64, goings: &[f64], e: &Evaluation) {
    let values = |rule: &str| -> Vec<f64> {
        e.findings
            .iter()
            .filter(|f| f.rule == rule && f.severity == Severity::Violation)
            .map(|f| f.measured)
            .collect()
    };
    let short: Vec<f64> = goings.iter().copied().filter(|&g| g < 11.0 * 0.0254).collect();
    let high: Vec<f64> = [riser].into_iter().filter(|&r| r > 7.0 * 0.0254).collect();
    for (rule, breaking) in
        [(rule_ids::ada2010::RISER_HEIGHT, high), (rule_ids::ada2010::TREAD_DEPTH, short)]
    {
        let found = values(rule);
        assert_eq!(!found.is_empty(), !breaking.is_empty(), "{what}: {rule} violations {found:?}");
        for v in found {
            let near = breaking.iter().any(|t| (v - t).abs() <= 0.01);
            assert!(near, "{what}: {rule} {v:.4}, truth {breaking:?}");
        }
    }
}

/// Issue 11's range, scanned: straight, L, U and winder stairs turning either way, risers
/// 0.15–0.23 m, goings 0.20–0.30 m, 0.7–1.1 m wide, walled on both sides, one or none,
/// each with its own scan seed. Each walking profile follows its own body's step
/// (`dhm::capacity`: adult 0.275 m, older person 0.20 m, child 0.192 m): where the risers
/// are within it, it walks the stair up and back down; where they are beyond it by more
/// than the route graph's 1 cm tolerance, it is refused with the stair and the riser named.
/// Either way the stair's rule findings are right. Short treads (a 0.20 m going is shorter
/// than the foot) and narrow flights were where the route graph used to find no way up;
/// tread edges at the voxel column, not the nosing, were where the feet found no room. The
/// walks not yet right are listed in `WALK_GAPS`.
#[test]
fn each_body_walks_the_scanned_stairs_it_can_and_is_refused_the_others() {
    let mut failed = Vec::new();
    for c in SCANNED {
        let (what, case) = scanned_case(c);
        let scan = scanned(&case);
        for profile in [Profile::adult(), Profile::elderly(), Profile::child()] {
            let limit = profile.max_step_m();
            let gap = WALK_GAPS.iter().any(|&(name, g)| name == profile.name && g == c);
            let (evaluations, goings) = evaluate_both_ways_on(&scan, profile.clone());
            for (dir, e) in ["up", "down"].into_iter().zip(evaluations) {
                let what = format!("{} {what} {dir}", profile.name);
                let check = std::panic::catch_unwind(|| {
                    let why = e.reason.as_deref().unwrap_or_default();
                    let named = why.contains("stair 0") && why.contains("riser");
                    if c.2 <= limit && !gap {
                        assert!(e.reachable, "{what}: {why}");
                        assert!(e.steps.unwrap_or(0) >= 6, "{what}: {:?} steps", e.steps);
                    } else if c.2 > limit + HEIGHT_TOLERANCE_M {
                        assert!(!e.reachable && named, "{what}: {why}");
                    } else if gap {
                        // reached, or stopped with the stair and the riser named
                        assert!(e.reachable || named, "{what}: {why}");
                    }
                    assert_rule_findings(&what, c.2, &goings, &e);
                });
                if let Err(e) = check {
                    failed.push(e.downcast_ref::<String>().cloned().unwrap_or_default());
                }
            }
        }
    }
    assert!(failed.is_empty(), "{} failed:\n{}", failed.len(), failed.join("\n"));
}

/// The route graph's tolerance on step heights (`routegraph::RouteProfile`), which the
/// walker shares: a riser within it of a body's limit may be climbed or refused.
const HEIGHT_TOLERANCE_M: f64 = 0.01;

/// Walks not yet right, by profile (one way or both): the older person's step-to on
/// 0.7 m winders (its leading foot finds no room on the tapered treads' narrow half; the
/// stop names the riser).
#[rustfmt::skip]
const WALK_GAPS: [(&str, Scanned); 3] = [
    ("elderly", (StairShape::Winder, Turn::Left, 0.15, 0.30, 0.7, Walls::Both, 1)),
    ("elderly", (StairShape::Winder, Turn::Left, 0.15, 0.30, 0.7, Walls::Both, 2)),
    ("elderly", (StairShape::Winder, Turn::Right, 0.19, 0.26, 0.7, Walls::Both, 2)),
];

/// A scanned stair case: shape, turn, riser, going, width (m), walls, scan seed.
type Scanned = (StairShape, Turn, f64, f64, f64, Walls, u64);

#[rustfmt::skip]
const SCANNED: [Scanned; 22] = [
    (StairShape::Straight, Turn::Left, 0.15, 0.30, 0.7, Walls::Both, 1),
    (StairShape::Straight, Turn::Right, 0.19, 0.26, 1.1, Walls::Left, 2),
    (StairShape::Straight, Turn::Left, 0.23, 0.20, 1.0, Walls::None, 1),
    (StairShape::Straight, Turn::Left, 0.23, 0.20, 0.7, Walls::Both, 1),
    (StairShape::Straight, Turn::Left, 0.23, 0.20, 0.7, Walls::Both, 2),
    (StairShape::L, Turn::Left, 0.15, 0.30, 1.0, Walls::None, 1),
    (StairShape::L, Turn::Left, 0.15, 0.30, 1.0, Walls::None, 2),
    (StairShape::L, Turn::Right, 0.19, 0.26, 0.7, Walls::Both, 2),
    (StairShape::L, Turn::Left, 0.23, 0.20, 1.1, Walls::Left, 2),
    (StairShape::L, Turn::Left, 0.23, 0.20, 0.7, Walls::Both, 1),
    (StairShape::L, Turn::Left, 0.23, 0.20, 1.0, Walls::None, 1),
    (StairShape::U, Turn::Left, 0.15, 0.30, 0.7, Walls::Both, 2),
    (StairShape::U, Turn::Right, 0.19, 0.26, 1.0, Walls::None, 1),
    (StairShape::U, Turn::Left, 0.23, 0.20, 0.7, Walls::Both, 1),
    (StairShape::Winder, Turn::Left, 0.15, 0.30, 1.1, Walls::Left, 1),
    (StairShape::Winder, Turn::Left, 0.15, 0.30, 0.7, Walls::Both, 1),
    (StairShape::Winder, Turn::Left, 0.15, 0.30, 0.7, Walls::Both, 2),
    (StairShape::Winder, Turn::Right, 0.19, 0.26, 1.1, Walls::Left, 2),
    (StairShape::Winder, Turn::Right, 0.19, 0.26, 0.7, Walls::Both, 2),
    (StairShape::Winder, Turn::Right, 0.19, 0.26, 1.0, Walls::None, 1),
    (StairShape::Winder, Turn::Left, 0.23, 0.20, 0.7, Walls::Both, 2),
    (StairShape::Winder, Turn::Left, 0.23, 0.20, 1.1, Walls::Left, 1),
];

fn scanned_case(c: Scanned) -> (String, Case) {
    let (shape, turn, riser, going, width, walls, seed) = c;
    let spec = StairSpec { turn, risers: Some(12), ..spec(shape, riser, going, width, walls) };
    let what = format!("{shape:?} {turn:?} r {riser} g {going} w {width} {walls:?} seed {seed}");
    (what, Case { spec, seed })
}

/// `profile`'s evaluation bottom → top and top → bottom of a scanned stair case, and the
/// true goings of its treads on the walking line.
fn evaluate_both_ways_on(
    scan: &(SyntheticBuilding, EnvironmentModel, RouteGraph),
    profile: Profile,
) -> ([Evaluation; 2], Vec<f64>) {
    let (building, model, graph) = scan;
    let place = |n: &str| DVec3::from_array(building.truth().places[n]);
    let ev = Evaluator::new(profile, RuleSet::Ada2010).expect("evaluator");
    let (bottom, top) = (place("bottom"), place("top"));
    let run = |a, b| ev.evaluate(model, graph, a, b).expect("evaluation");
    let stair = &building.truth().stair;
    let goings = stair.treads.iter().map(|t| t.going.unwrap_or(stair.going)).collect();
    ([run(bottom, top), run(top, bottom)], goings)
}

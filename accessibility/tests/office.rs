//! The synthetic scanned office with known faults: each fault found at the right place with
//! its measured value within 1 cm or 0.5° of the truth, nothing where the truth has none.

use std::sync::OnceLock;

use accessibility::rule_ids;
use accessibility::{Evaluation, Evaluator, Finding, Profile, RuleSet, Severity};
use glam::{DVec2, DVec3};
use pointenv::synth::{BuildingTruth, OfficeSpec, ScanOptions, SyntheticBuilding};
use pointenv::{EnvironmentBuilder, EnvironmentModel};
use routegraph::{GraphParams, RouteGraph};

struct Office {
    model: EnvironmentModel,
    graph: RouteGraph,
    truth: BuildingTruth,
}

fn build(spec: OfficeSpec, points: usize, seed: u64) -> Office {
    let building = SyntheticBuilding::office(spec).expect("office");
    let opts = ScanOptions { target_points: points, seed, ..ScanOptions::default() };
    let cloud = building.scan(&opts).expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let graph =
        RouteGraph::build(&model, &GraphParams::for_environment(model.params())).expect("graph");
    Office { model, graph, truth: building.truth().clone() }
}

fn reference() -> &'static Office {
    static O: OnceLock<Office> = OnceLock::new();
    O.get_or_init(|| build(OfficeSpec::default(), 1_500_000, 3))
}

fn faulty() -> &'static Office {
    static O: OnceLock<Office> = OnceLock::new();
    O.get_or_init(|| build(OfficeSpec::with_faults(), 1_500_000, 5))
}

fn stair_only() -> &'static Office {
    static O: OnceLock<Office> = OnceLock::new();
    O.get_or_init(|| build(OfficeSpec::stair_only(), 1_000_000, 7))
}

fn place(o: &Office, name: &str) -> DVec3 {
    DVec3::from_array(o.truth.places[name])
}

fn run(o: &Office, profile: Profile, rules: RuleSet, from: &str, to: &str) -> Evaluation {
    let ev = Evaluator::new(profile, rules).expect("evaluator");
    let e = ev.evaluate(&o.model, &o.graph, place(o, from), place(o, to)).expect("evaluation");
    eprintln!("--- {from} → {to}\n{}", accessibility::text_summary(&e));
    eprintln!("{}", serde_json::to_string(&e.seconds).unwrap_or_default());
    e
}

fn violations<'a>(e: &'a Evaluation, rule: &'a str) -> impl Iterator<Item = &'a Finding> + 'a {
    e.findings.iter().filter(move |f| f.severity == Severity::Violation && f.rule == rule)
}

/// A violation's expanded uncertainty (2u) is smaller than its margin beyond the limit.
fn assert_within_margin(f: &Finding) {
    let u = f.uncertainty.unwrap_or_else(|| panic!("no uncertainty: {f:#?}"));
    let limit = f.limit.unwrap_or_else(|| panic!("no limit: {f:#?}"));
    let margin = (f.measured - limit).abs();
    assert!(accessibility::COVERAGE_K * u < margin, "2u {} vs margin {margin}: {f:#?}", 2.0 * u);
}

fn near(f: &Finding, p: [f64; 3], d: f64) -> bool {
    DVec3::from_array(f.location).distance(DVec3::from_array(p)) <= d
}

fn inside(f: &Finding, min: [f64; 2], max: [f64; 2], margin: f64) -> bool {
    let p = DVec2::new(f.location[0], f.location[1]);
    p.x >= min[0] - margin
        && p.x <= max[0] + margin
        && p.y >= min[1] - margin
        && p.y <= max[1] + margin
}

#[test]
fn the_0_75_m_door_is_found_at_the_door_with_its_width() {
    let o = reference();
    let door = o.truth.door("room_s2").expect("door");
    for rules in RuleSet::ALL {
        let e = run(o, Profile::adult(), rules, "corridor_g", "room_s2");
        let rule = rules.limits().door_width.rule;
        let v: Vec<_> = violations(&e, rule).collect();
        assert_eq!(v.len(), 1, "{rules:?}: {:#?}", e.findings);
        assert!(near(v[0], door.centre, 0.5), "{:?} vs {:?}", v[0].location, door.centre);
        assert!((v[0].measured - door.clear_width).abs() <= 0.01, "{}", v[0].measured);
        assert_within_margin(v[0]);
        let w = e.min_clear_width_m.expect("width");
        assert!((w - door.clear_width).abs() <= 0.01, "{w}");
    }
}

#[test]
fn the_12_mm_threshold_is_found_at_room_s3() {
    let o = reference();
    let door = o.truth.door("room_s3").expect("door");
    for rules in RuleSet::ALL {
        let e = run(o, Profile::adult(), rules, "corridor_g", "room_s3");
        let rule = rules.limits().level_change.rule;
        let v: Vec<_> = violations(&e, rule).collect();
        assert_eq!(v.len(), 1, "{rules:?}: {:#?}", e.findings);
        assert!(near(v[0], door.centre, 0.5), "{:?} vs {:?}", v[0].location, door.centre);
        assert!((v[0].measured - door.threshold_height).abs() <= 0.01, "{}", v[0].measured);
        assert_within_margin(v[0]);
        // The 1.0 m door passes both rule sets.
        assert_eq!(violations(&e, rules.limits().door_width.rule).count(), 0);
    }
}

#[test]
fn doors_of_0_9_and_1_0_m_and_their_rooms_have_no_violation() {
    let o = reference();
    for room in ["room_s1", "room_n2", "room_n1"] {
        let e = run(o, Profile::adult(), RuleSet::Ada2010, "corridor_g", room);
        assert!(e.reachable, "{room}");
        let v: Vec<_> = e.findings.iter().filter(|f| f.is_violation()).collect();
        assert!(v.is_empty(), "{room}: {v:#?}");
    }
}

#[test]
fn the_steep_ramp_is_found_with_its_slope() {
    let o = reference();
    let truth = o.truth.ramp("steep_ramp").expect("steep ramp");
    for rules in RuleSet::ALL {
        let e = run(o, Profile::adult(), rules, "corridor_g", "platform");
        let rule = rules.limits().ramp_slope.rule;
        let v: Vec<_> = violations(&e, rule).collect();
        assert_eq!(v.len(), 1, "{rules:?}: {:#?}", e.findings);
        assert!((v[0].measured - truth.slope_deg).abs() <= 0.5, "{}", v[0].measured);
        assert!(inside(v[0], truth.min, truth.max, 0.5), "{:?}", v[0].location);
        assert_within_margin(v[0]);
    }
}

#[test]
fn the_wheelchair_takes_the_1_12_ramp_without_a_ramp_violation() {
    let o = reference();
    let e = run(o, Profile::wheelchair(), RuleSet::Ada2010, "entrance", "top");
    assert!(e.reachable, "{:?}", e.reason);
    assert!(e.steps.is_none(), "a wheelchair does not walk");
    for f in e.findings.iter().filter(|f| f.is_violation()) {
        let ramp = [rule_ids::ada2010::RAMP_RUNNING_SLOPE, rule_ids::ada2010::RAMP_RISE_PER_RUN];
        assert!(!ramp.contains(&f.rule.as_str()), "{f:#?}");
    }
    // Landings are 1525 mm, the ADA minimum itself: pointenv's landing lengths must come
    // within 10 cm (they decide violation or not at the limit).
    let truth = o.truth.spec.office().expect("an office").ramp_landing_m;
    for f in e.findings.iter().filter(|f| f.rule == rule_ids::ada2010::LANDING_LENGTH) {
        assert!((f.measured - truth).abs() <= 0.1, "{f:#?}");
    }
}

#[test]
fn the_0_2_m_riser_and_the_0_5_m_steep_ramp_of_the_faulty_office_are_found() {
    let o = faulty();
    let stair = &o.truth.stair;
    let e = run(o, Profile::adult(), RuleSet::Ada2010, "entrance", "top");
    let v: Vec<_> = violations(&e, rule_ids::ada2010::RISER_HEIGHT).collect();
    assert_eq!(v.len(), 1, "{:#?}", e.findings);
    assert!((v[0].measured - 0.2).abs() <= 0.01, "{}", v[0].measured);
    assert!(inside(v[0], stair.min, stair.max, 0.5), "{:?}", v[0].location);
    let ramp = o.truth.ramp("steep_ramp").expect("ramp");
    let e = run(o, Profile::adult(), RuleSet::Ada2010, "corridor_g", "platform");
    let v: Vec<_> = violations(&e, rule_ids::ada2010::RAMP_RUNNING_SLOPE).collect();
    assert_eq!(v.len(), 1, "{:#?}", e.findings);
    assert!((v[0].measured - ramp.slope_deg).abs() <= 0.5, "{}", v[0].measured);
    assert!(inside(v[0], ramp.min, ramp.max, 0.5), "{:?}", v[0].location);
    // 0.5 m of rise in one run: within ADA's 760 mm and Japan's 750 mm.
    assert_eq!(violations(&e, rule_ids::ada2010::RAMP_RISE_PER_RUN).count(), 0);
}

#[test]
fn the_reference_stair_passes() {
    let o = reference();
    let e = run(o, Profile::adult(), RuleSet::Ada2010, "stair_bottom", "stair_top");
    for f in e.findings.iter().filter(|f| f.is_violation()) {
        let stair = [rule_ids::ada2010::RISER_HEIGHT, rule_ids::ada2010::TREAD_DEPTH];
        assert!(!stair.contains(&f.rule.as_str()), "{f:#?}");
    }
}

#[test]
fn a_wheelchair_cannot_go_up_where_the_stair_is_the_only_way() {
    let o = stair_only();
    let e = run(o, Profile::wheelchair(), RuleSet::Ada2010, "entrance", "top");
    assert!(!e.reachable);
    let reason = e.reason.as_deref().unwrap_or_default();
    assert!(reason.contains("stair"), "{reason}");
    let blocking = e.first_violation().expect("a blocking finding");
    assert_eq!(blocking.rule, rule_ids::route::REACHABLE);
    assert!(blocking.message.contains("stair"));
}

#[test]
fn the_json_has_the_fields_the_cli_prints() {
    let o = reference();
    let e = run(o, Profile::elderly(), RuleSet::Japan, "corridor_g", "room_s2");
    let v = serde_json::to_value(&e).expect("json");
    for key in [
        "reachable",
        "steps",
        "path_length_m",
        "walk_time_s",
        "min_clear_width_m",
        "findings",
        "seconds",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    let f = &v["findings"][0];
    for key in ["rule", "source", "severity", "measured", "limit", "location"] {
        assert!(f.get(key).is_some(), "{key}");
    }
    let back: Evaluation = serde_json::from_value(v).expect("round trip");
    assert_eq!(back.findings.len(), e.findings.len());
}

#[test]
fn whole_building_table() {
    let o = reference();
    let pairs: Vec<accessibility::Pair> = [("entrance", "top"), ("corridor_g", "room_s2")]
        .iter()
        .map(|(a, b)| accessibility::Pair {
            name: format!("{a} → {b}"),
            from: place(o, a),
            to: place(o, b),
        })
        .collect();
    let profiles = [Profile::adult(), Profile::wheelchair()];
    let t = accessibility::evaluate_many(&o.model, &o.graph, &pairs, &profiles, RuleSet::Ada2010)
        .expect("table");
    assert_eq!(t.rows.len(), 4);
    let chair = t.row("corridor_g → room_s2", "wheelchair").expect("row");
    assert!(!chair.reachable && chair.blocking.is_some());
    eprintln!("{} evaluations a minute", t.walks_per_minute);
    assert!(serde_json::to_string(&t).is_ok());
}

/// Every walking profile finds the 0.75 m door of room_s2, whichever slant its route takes
/// through the doorway (a child's narrow body routes off the door's centre line), within 3 cm:
/// a slanted crossing measures the throat less exactly than a square one (1 cm, above).
#[test]
fn every_walking_profile_finds_the_narrow_door() {
    let o = reference();
    let door = o.truth.doors.iter().find(|d| d.name == "room_s2").expect("door");
    for profile in [Profile::adult(), Profile::elderly(), Profile::child()] {
        let name = profile.name.clone();
        let e = run(o, profile, RuleSet::Ada2010, "room_s2", "entrance");
        let found: Vec<_> = violations(&e, rule_ids::ada2010::DOOR_CLEAR_WIDTH)
            .filter(|f| near(f, door.centre, 0.5))
            .collect();
        assert_eq!(found.len(), 1, "{name}: {:?}", e.findings);
        let w = found[0].measured;
        assert!((w - door.clear_width).abs() <= 0.03, "{name}: door measured {w:.3} m");
    }
}

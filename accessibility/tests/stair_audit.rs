//! Every stair and ramp the way uses is judged, reached or not (issue 11, part 5): a stair
//! of 0.26 m goings (ADA §504.2: 11 in = 280 mm at least) and risers above 7 in = 180 mm,
//! the only way up, reports both faults within 1 cm of the truth whether the walk arrives,
//! stops on it, or the route is refused; the refusal and the stop name the stair and the
//! riser; whole-building mode judges every stair and ramp of the model.
//!
//! The models are scanned with 1 M points: at 0.5 M the stair's treads are too sparse for
//! pointenv to find it.

use std::sync::OnceLock;

use accessibility::rule_ids;
use accessibility::{Evaluation, Evaluator, Finding, Profile, RuleSet, Severity};
use glam::DVec3;
use pointenv::synth::{BuildingTruth, OfficeSpec, ScanOptions, SyntheticBuilding};
use pointenv::{EnvironmentBuilder, EnvironmentModel};
use routegraph::{GraphParams, RouteGraph};

struct Office {
    model: EnvironmentModel,
    graph: RouteGraph,
    truth: BuildingTruth,
}

fn build(spec: OfficeSpec) -> Office {
    let building = SyntheticBuilding::office(spec).expect("office");
    let opts = ScanOptions { target_points: 1_000_000, seed: 3, ..ScanOptions::default() };
    let cloud = building.scan(&opts).expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build(&model, &params).expect("graph");
    Office { model, graph, truth: building.truth().clone() }
}

/// 15 risers of 0.193 m and goings of 0.26 m, no long ramp: the walkers' route takes the
/// stair (the adult climbs it; the elderly and the child stop where a scanned tread is
/// missing), the wheelchair's is refused.
fn shallow() -> &'static Office {
    static O: OnceLock<Office> = OnceLock::new();
    O.get_or_init(|| {
        build(OfficeSpec {
            stair_going_m: 0.26,
            stair_riser_m: 0.19,
            long_ramp: false,
            ..OfficeSpec::default()
        })
    })
}

/// 14 risers of exactly 0.21 m (storey 2.94 m) and goings of 0.26 m, no long ramp: within
/// the adult's 0.275 m step, above the child's 0.19 m.
fn steep() -> &'static Office {
    static O: OnceLock<Office> = OnceLock::new();
    O.get_or_init(|| {
        build(OfficeSpec {
            stair_going_m: 0.26,
            storey_height_m: 2.94,
            stair_risers: Some(14),
            long_ramp: false,
            ..OfficeSpec::default()
        })
    })
}

fn run(o: &Office, profile: Profile, rules: RuleSet, from: &str, to: &str) -> Evaluation {
    let place = |n: &str| DVec3::from_array(o.truth.places[n]);
    let ev = Evaluator::new(profile, rules).expect("evaluator");
    let e = ev.evaluate(&o.model, &o.graph, place(from), place(to)).expect("evaluation");
    eprintln!("--- {} {from} → {to}\n{}", e.profile, accessibility::text_summary(&e));
    e
}

fn of<'a>(e: &'a Evaluation, rule: &'a str, s: Severity) -> impl Iterator<Item = &'a Finding> {
    e.findings.iter().filter(move |f| f.rule == rule && f.severity == s)
}

/// A violation's expanded uncertainty (2u) is smaller than its margin beyond the limit.
fn assert_within_margin(f: &Finding) {
    let u = f.uncertainty.unwrap_or_else(|| panic!("no uncertainty: {f:#?}"));
    let limit = f.limit.unwrap_or_else(|| panic!("no limit: {f:#?}"));
    let margin = (f.measured - limit).abs();
    assert!(accessibility::COVERAGE_K * u < margin, "2u {} vs margin {margin}: {f:#?}", 2.0 * u);
}

/// The ADA riser and tread violations of `e`, each within 1 cm of the truth, each with an
/// uncertainty smaller than its margin.
fn assert_stair_faults(o: &Office, e: &Evaluation) {
    for rule in [rule_ids::ada2010::TREAD_DEPTH, rule_ids::ada2010::RISER_HEIGHT] {
        of(e, rule, Severity::Violation).for_each(assert_within_margin);
    }
    let stair = &o.truth.stair;
    let riser = stair.riser_heights.iter().copied().fold(0.0, f64::max);
    let who = &e.profile;
    let treads: Vec<f64> =
        of(e, rule_ids::ada2010::TREAD_DEPTH, Severity::Violation).map(|f| f.measured).collect();
    assert_eq!(treads.len(), 1, "{who}: {:#?}", e.findings);
    assert!(
        (treads[0] - stair.going).abs() <= 0.01,
        "{who}: tread {} vs {}",
        treads[0],
        stair.going
    );
    let risers: Vec<f64> =
        of(e, rule_ids::ada2010::RISER_HEIGHT, Severity::Violation).map(|f| f.measured).collect();
    assert_eq!(risers.len(), 1, "{who}: {:#?}", e.findings);
    assert!((risers[0] - riser).abs() <= 0.01, "{who}: riser {} vs {riser}", risers[0]);
}

#[test]
fn walkers_get_the_shallow_stairs_riser_and_tread_violations_whatever_the_walk_does() {
    let o = shallow();
    for profile in [Profile::adult(), Profile::elderly(), Profile::child()] {
        let e = run(o, profile, RuleSet::Ada2010, "entrance", "top");
        assert_stair_faults(o, &e);
        if !e.reachable {
            // A stop on the stair names the stair's riser, tread or landing it happened at.
            // (A walker past the stair, on its top floor or beyond its plan by more than a
            // landing, may stop elsewhere.)
            let stop = e.first_violation().expect("the stop");
            let s = &o.truth.stair;
            let [x, y, z] = stop.location;
            let beyond = x < s.min[0] - 1.5
                || x > s.max[0] + 1.5
                || y < s.min[1] - 1.5
                || y > s.max[1] + 1.5;
            if z > s.top_z - 0.15 || beyond {
                continue;
            }
            let element = stop.element.as_deref().unwrap_or_default();
            assert!(element.starts_with("stair 0"), "{}: {stop:#?}", e.profile);
            let reason = e.reason.as_deref().unwrap_or_default();
            assert!(reason.contains("stair 0"), "{reason}");
        }
    }
}

#[test]
fn a_wheelchair_is_refused_with_the_stair_and_its_first_riser_named_and_the_stair_judged() {
    let o = shallow();
    for (from, to) in [("entrance", "top"), ("stair_bottom", "stair_top")] {
        let e = run(o, Profile::wheelchair(), RuleSet::Ada2010, from, to);
        assert!(!e.reachable);
        let reason = e.reason.as_deref().unwrap_or_default();
        assert!(reason.contains("stair 0, whose riser 0 of 19"), "{reason}");
        let blocking = e.first_violation().expect("a blocking finding");
        assert_eq!(blocking.rule, rule_ids::route::REACHABLE);
        assert_eq!(blocking.element.as_deref(), Some("stair 0 riser 0"), "{blocking:#?}");
        // At the first nosing: the stair's foot, within the stair's footprint.
        let s = &o.truth.stair;
        assert!((blocking.location[0] - s.min[0]).abs() <= 0.3, "{:?}", blocking.location);
        assert_stair_faults(o, &e);
    }
}

#[test]
fn walkers_whose_body_cannot_climb_0_21_m_risers_still_get_the_stair_judged() {
    let o = steep();
    // 0.21 m is within the adult's own step (0.30 × leg length: 0.275 m, `dhm::capacity`):
    // no riser refuses it, whatever else may, and the stair is judged.
    let adult = run(o, Profile::adult(), RuleSet::Ada2010, "entrance", "top");
    assert_stair_faults(o, &adult);
    let why = adult.reason.as_deref().unwrap_or_default();
    assert!(!why.contains("cannot climb") && !why.contains("riser_m"), "{why}");
    // The older person's 0.20 m step plus the route graph's 1 cm tolerance is exactly
    // 0.21 m: the measured risers (within a few millimetres of it) may or may not pass,
    // and the stair is judged either way.
    let elderly = run(o, Profile::elderly(), RuleSet::Ada2010, "entrance", "top");
    assert_stair_faults(o, &elderly);
    // The child's 0.19 m (0.20 m with the tolerance) is below it.
    let e = run(o, Profile::child(), RuleSet::Ada2010, "entrance", "top");
    assert!(!e.reachable, "{}", e.profile);
    assert_stair_faults(o, &e);
    let first = e.first_violation().expect("why not reachable");
    let element = first.element.as_deref().unwrap_or_default();
    assert!(element.starts_with("stair 0 riser "), "{}: {first:#?}", e.profile);
    assert!(e.reason.as_deref().unwrap_or_default().contains("riser"), "{:?}", e.reason);
}

#[test]
fn japans_numbers_pass_the_treads_and_warn_on_guidance_and_width() {
    let o = shallow();
    let e = run(o, Profile::wheelchair(), RuleSet::Japan, "entrance", "top");
    // 0.26 m ≥ 21 cm and 0.193 m ≤ 22 cm (建築基準法施行令 第23条 表(四)).
    for rule in
        [rule_ids::japan::TREAD_DEPTH, rule_ids::japan::RISER_HEIGHT, rule_ids::japan::STAIR_WIDTH]
    {
        assert_eq!(of(&e, rule, Severity::Violation).count(), 0, "{rule}: {:#?}", e.findings);
    }
    // Guidance (誘導基準 第4条): 30 cm treads, 16 cm risers, 140 cm width: warnings.
    let going = o.truth.stair.going;
    let t: Vec<_> = of(&e, rule_ids::japan::GUIDANCE_TREAD_DEPTH, Severity::Warning).collect();
    assert!(t.len() == 1 && (t[0].measured - going).abs() <= 0.01, "{t:#?}");
    assert_eq!(of(&e, rule_ids::japan::GUIDANCE_RISER_HEIGHT, Severity::Warning).count(), 1);
    let w: Vec<_> = of(&e, rule_ids::japan::GUIDANCE_STAIR_WIDTH, Severity::Warning).collect();
    // pointenv's stair widths are within 5 cm of the truth (its model_features test).
    assert!(w.len() == 1 && (w[0].measured - o.truth.stair.width).abs() <= 0.05, "{w:#?}");
    // The 1.2 m stair passes the IBC's 44 in; its landings are floors: the ground floor
    // before its foot, the upper floor beyond its head, each longer than the stair is wide.
    let s = o.model.stairs().first().expect("the stair");
    let landings = accessibility::criteria::landings(&o.model, s);
    assert_eq!(landings.len(), 2, "{landings:#?}");
    assert!(landings.iter().all(|l| l.length_m > s.width_m), "{landings:#?}");
    let e = run(o, Profile::wheelchair(), RuleSet::Ada2010, "entrance", "top");
    assert_eq!(e.findings.iter().filter(|f| f.rule == rule_ids::ibc2018::STAIR_WIDTH).count(), 0);
    assert_eq!(e.findings.iter().filter(|f| f.rule.contains("landing")).count(), 0);
}

#[test]
fn building_mode_judges_every_stair_and_ramp_of_the_model() {
    let o = shallow();
    let place = |n: &str| DVec3::from_array(o.truth.places[n]);
    // A trip that uses neither the stair nor a ramp.
    let pairs = [accessibility::Pair {
        name: "corridor_g → room_s1".into(),
        from: place("corridor_g"),
        to: place("room_s1"),
    }];
    let t = accessibility::evaluate_many(
        &o.model,
        &o.graph,
        &pairs,
        &[Profile::adult()],
        RuleSet::Ada2010,
    )
    .expect("table");
    for s in o.model.stairs() {
        let name = format!("stair {}", s.id);
        assert!(
            t.audit
                .iter()
                .any(|f| f.rule == rule_ids::stair::RISERS && f.element.as_deref() == Some(&name)),
            "{name}: {:#?}",
            t.audit
        );
    }
    for r in o.model.ramps() {
        let name = format!("ramp {}", r.id);
        assert!(
            t.audit
                .iter()
                .any(|f| f.rule == rule_ids::ramp::FIGURES && f.element.as_deref() == Some(&name)),
            "{name}: {:#?}",
            t.audit
        );
    }
    assert!(!o.model.ramps().is_empty(), "the steep ramp to the platform");
    let treads: Vec<_> = t
        .audit
        .iter()
        .filter(|f| f.rule == rule_ids::ada2010::TREAD_DEPTH && f.is_violation())
        .collect();
    assert!(treads.len() == 1 && (treads[0].measured - o.truth.stair.going).abs() <= 0.01);
    // The steep 1:8 ramp's slope, judged though no trip goes up it.
    assert!(t
        .audit
        .iter()
        .any(|f| f.rule == rule_ids::ada2010::RAMP_RUNNING_SLOPE && f.is_violation()));
    assert_eq!(t.audit_violations, t.audit.iter().filter(|f| f.is_violation()).count());
    let row = t.row("corridor_g → room_s1", "adult").expect("row");
    assert!(row.reachable, "{row:#?}");
}

/// The 1:8 ramp to the platform is too steep for the wheelchair (1:10): the refusal names
/// the ramp and its run, and the ramp's own slope violation is still reported. (With its
/// limits lifted the wheelchair's way also steps onto the ramp's open side, 0.2 m up, and
/// that step is named first: it comes first on the way.)
#[test]
fn a_wheelchair_refused_by_the_steep_ramp_still_gets_the_ramp_judged() {
    let o = shallow();
    let ramp = o.truth.ramp("steep_ramp").expect("steep ramp");
    let e = run(o, Profile::wheelchair(), RuleSet::Ada2010, "corridor_g", "platform");
    assert!(!e.reachable);
    let blocking = e.first_violation().expect("a blocking finding");
    assert_eq!(blocking.rule, rule_ids::route::REACHABLE);
    let reason = e.reason.as_deref().unwrap_or_default();
    assert!(reason.contains("ramp 0, whose run 0"), "{reason}");
    let v: Vec<_> = of(&e, rule_ids::ada2010::RAMP_RUNNING_SLOPE, Severity::Violation).collect();
    assert_eq!(v.len(), 1, "{:#?}", e.findings);
    assert!(
        (v[0].measured - ramp.slope_deg).abs() <= 0.5,
        "{} vs {}",
        v[0].measured,
        ramp.slope_deg
    );
}

//! Bad input gives a clear error, never a panic.

use accessibility::{Error, Evaluator, Profile, RuleSet};
use glam::DVec3;
use pointenv::{EnvironmentBuilder, PointCloud};
use routegraph::{GraphParams, RouteGraph};

fn floor() -> (pointenv::EnvironmentModel, RouteGraph) {
    let pts: Vec<DVec3> = (0..200)
        .flat_map(|i| (0..100).map(move |j| DVec3::new(i as f64 * 0.02, j as f64 * 0.02, 0.0)))
        .collect();
    let env = EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).expect("env");
    let g = RouteGraph::build(&env, &GraphParams::default()).expect("graph");
    (env, g)
}

#[test]
fn unknown_names_are_errors() {
    assert!(matches!(Profile::from_name("giant"), Err(Error::UnknownProfile(_))));
    assert!(matches!(RuleSet::from_name("din"), Err(Error::UnknownRuleSet(_))));
    assert!(Profile::from_name("Elderly").is_ok() && RuleSet::from_name("JAPAN").is_ok());
}

#[test]
fn degenerate_profiles_name_the_field() {
    for (field, p) in [
        ("stature_m", Profile { stature_m: f64::NAN, ..Profile::adult() }),
        ("stature_m", Profile { stature_m: -1.7, ..Profile::adult() }),
        ("max_turn_deg", Profile { max_turn_deg: 0.0, ..Profile::elderly() }),
        ("mass_kg", Profile { mass_kg: Some(f64::INFINITY), ..Profile::child() }),
        ("footprint_m[0]", Profile { footprint_m: Some([0.0, 1.3]), ..Profile::wheelchair() }),
    ] {
        match Evaluator::new(p, RuleSet::Ada2010) {
            Err(Error::InvalidProfile { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn nan_and_off_surface_points_are_errors() {
    let (env, g) = floor();
    let ev = Evaluator::new(Profile::adult(), RuleSet::Ada2010).expect("evaluator");
    let ok = DVec3::new(0.5, 1.0, 0.0);
    let e = ev.evaluate(&env, &g, DVec3::new(f64::NAN, 0.0, 0.0), ok);
    assert!(matches!(e, Err(Error::NonFinitePoint { .. })), "{e:?}");
    let e = ev.evaluate(&env, &g, ok, DVec3::new(1.0, 1.0, f64::INFINITY));
    assert!(matches!(e, Err(Error::NonFinitePoint { .. })), "{e:?}");
    let e = ev.evaluate(&env, &g, ok, DVec3::new(50.0, 1.0, 0.0));
    assert!(matches!(e, Err(Error::Route(_))), "{e:?}");
    assert!(e.unwrap_err().to_string().contains("off every walk surface"));
}

#[test]
fn a_walk_on_a_plain_floor_has_no_violation() {
    let (env, g) = floor();
    for p in [Profile::adult(), Profile::elderly(), Profile::child(), Profile::wheelchair()] {
        let name = p.name.clone();
        let ev = Evaluator::new(p, RuleSet::Ada2010).expect("evaluator");
        let e = ev
            .evaluate(&env, &g, DVec3::new(0.5, 1.0, 0.0), DVec3::new(3.5, 1.0, 0.0))
            .expect("evaluation");
        assert!(e.reachable, "{name}: {:?}", e.reason);
        assert_eq!(e.violations, 0, "{name}: {:#?}", e.findings);
    }
}

#[test]
fn an_empty_plan_is_an_error() {
    let (env, g) = floor();
    let ev = Evaluator::new(Profile::adult(), RuleSet::Ada2010).expect("evaluator");
    let mut plan = routegraph::plan_route(
        &env,
        &g,
        DVec3::new(0.5, 1.0, 0.0),
        DVec3::new(3.5, 1.0, 0.0),
        &routegraph::RouteProfile::adult(),
        &Default::default(),
    )
    .expect("plan");
    plan.route.nodes.clear();
    let e = ev.evaluate_plan(&env, &g, DVec3::ZERO, DVec3::X, Some(&plan), None);
    assert!(matches!(e, Err(Error::EmptyRoute(_))), "{e:?}");
}

//! One evaluation (route + walk + criteria) on the synthetic office, model and graph built
//! once; and the criteria alone. Prints evaluations a minute.

use std::hint::black_box;
use std::time::Instant;

use accessibility::{evaluate, evaluate_many, Context, Evaluator, Pair, Profile, RuleSet};
use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use pointenv::EnvironmentBuilder;
use routegraph::{plan_route, GraphParams, PlanOptions, RouteGraph};

fn bench(c: &mut Criterion) {
    let (cloud, truth) = pointenv::synth::office(2_000_000, 1).expect("office");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build(&model, &params).expect("graph");
    let place = |n: &str| DVec3::from_array(truth.places[n]);
    let (a, b) = (place("corridor_g"), place("room_s3"));
    let adult = Evaluator::new(Profile::adult(), RuleSet::Ada2010).expect("evaluator");
    let chair = Evaluator::new(Profile::wheelchair(), RuleSet::Ada2010).expect("evaluator");

    let t = Instant::now();
    let n = 20;
    for _ in 0..n {
        black_box(adult.evaluate(&model, &graph, a, b).expect("evaluation"));
    }
    let per = t.elapsed().as_secs_f64() / n as f64;
    eprintln!(
        "adult corridor_g → room_s3: {:.1} ms an evaluation, {:.0} a minute (one thread)",
        per * 1e3,
        60.0 / per
    );

    c.bench_function("evaluate adult corridor_g → room_s3 (route + walk + criteria)", |bn| {
        bn.iter(|| black_box(adult.evaluate(&model, &graph, a, b).expect("evaluation")))
    });
    c.bench_function("evaluate wheelchair entrance → top (route + criteria)", |bn| {
        bn.iter(|| {
            black_box(chair.evaluate(&model, &graph, place("entrance"), place("top")).expect("e"))
        })
    });
    // The criteria alone, on a planned and walked route.
    let plan = plan_route(
        &model,
        &graph,
        a,
        b,
        &Profile::adult().route_profile(),
        &PlanOptions::default(),
    )
    .expect("plan");
    let walker = adult.walker().expect("walker");
    let walk = walker
        .walk(&model, &plan.trajectory.points, &Profile::adult().walk_options())
        .expect("walk");
    let profile = Profile::adult();
    let ctx = Context {
        model: &model,
        graph: &graph,
        from: a,
        to: b,
        plan: Some(&plan),
        route_error: None,
        refused_way: None,
        walk: Some(&walk),
        body: Some(walker.body()),
        profile: &profile,
        rules: RuleSet::Ada2010,
    };
    let criteria = accessibility::default_criteria();
    c.bench_function("criteria only (adult corridor_g → room_s3)", |bn| {
        bn.iter(|| black_box(evaluate(&ctx, &criteria)))
    });

    // Whole-building mode: every named place to the entrance, all four profiles, in
    // parallel (rayon) on the machine's cores.
    let entrance = place("entrance");
    let pairs: Vec<Pair> = truth
        .places
        .iter()
        .filter(|(name, _)| name.as_str() != "entrance")
        .map(|(name, p)| Pair { name: name.clone(), from: DVec3::from_array(*p), to: entrance })
        .collect();
    let profiles = [Profile::adult(), Profile::elderly(), Profile::child(), Profile::wheelchair()];
    let walks = pairs.len() * profiles.len();
    let mut group = c.benchmark_group("whole_building");
    group.sample_size(10);
    group.bench_function(format!("{walks} evaluations (places → entrance × 4 profiles)"), |bn| {
        bn.iter(|| {
            let t = evaluate_many(&model, &graph, &pairs, &profiles, RuleSet::Ada2010);
            black_box(t.expect("table").rows.len())
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);

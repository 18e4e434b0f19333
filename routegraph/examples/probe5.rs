use glam::DVec3;
use pointenv::*;
use routegraph::*;
fn main() {
    let (cloud, truth) = synth::office(2_000_000, 1).unwrap();
    let m = EnvironmentBuilder::default().build(&cloud).unwrap();
    let g = RouteGraph::build(&m, &GraphParams::default()).unwrap();
    let p = |n: &str| DVec3::from_array(truth.places[n]);
    let (a, b) = (p("entrance"), p("top"));
    for prof in [Profile::adult(), Profile::wheelchair()] {
        let t = std::time::Instant::now();
        let mut n = 0;
        for _ in 0..200 {
            let r = g.route(a, b, &prof, &SearchOptions::default()).unwrap();
            n += r.nodes.len();
        }
        eprintln!("{} {:?} per query ({n})", prof.name, t.elapsed() / 200);
    }
}

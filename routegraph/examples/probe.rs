use glam::DVec3;
use pointenv::{synth, EnvironmentBuilder};
use routegraph::*;
fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1_500_000);
    let seed: u64 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let (cloud, truth) = synth::office(n, seed).unwrap();
    let m = EnvironmentBuilder::default().build(&cloud).unwrap();
    let t = std::time::Instant::now();
    let g = RouteGraph::build(&m, &GraphParams::default()).unwrap();
    println!("graph {:?} {:?}", t.elapsed(), g.stats());
    for c in g.components().iter().take(8) {
        println!("  {c}");
    }
    let p = |name: &str| {
        let a = truth.places[name];
        DVec3::new(a[0], a[1], a[2])
    };
    std::fs::create_dir_all("out").unwrap();
    for (a, b, prof) in [
        ("entrance", "top", Profile::adult()),
        ("entrance", "top", Profile::wheelchair()),
        ("corridor_g", "room_s2", Profile::adult()),
        ("corridor_g", "room_s2", Profile::wheelchair()),
        ("stair_bottom", "stair_top", Profile::adult()),
        ("entrance", "room_s3", Profile::wheelchair()),
        ("entrance", "platform", Profile::wheelchair()),
        ("entrance", "platform", Profile::adult()),
    ] {
        let t = std::time::Instant::now();
        let r = g.route(p(a), p(b), &prof, &SearchOptions::default());
        let dt = t.elapsed();
        match r {
            Ok(r) => {
                let tr = Trajectory::from_route(
                    &m,
                    &g,
                    &r,
                    prof.half_width_m,
                    &TrajectoryParams::default(),
                )
                .unwrap();
                println!("{a}->{b} {}: {:?} len {:.2} rise {:.2} up {} down {} maxstep {:.3} grade {:.3} minclr {:.3} at {:.2?}; traj {} pts len {:.2} minclr {:.3}",
                  prof.name, dt, r.length_m, r.rise_m, r.steps_up, r.steps_down, r.max_step_m, r.max_grade, r.min_clearance_m, r.narrowest, tr.len(), tr.length_m(), tr.min_clearance_m());
                let fname = format!("out/probe_{a}_{b}_{}.svg", prof.name);
                routegraph::svg::write_plan(fname.as_ref(), &m, &g, Some(&r), Some(&tr)).unwrap();
            }
            Err(e) => println!("{a}->{b} {}: {:?} ERR {e}", prof.name, dt),
        }
    }
}

use glam::{DVec2, DVec3};
use pointenv::{synth, EnvironmentBuilder, WalkSurface};
use routegraph::*;
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let (x0, x1, y0, y1) = (args[0], args[1], args[2], args[3]);
    let (cloud, _truth) = synth::office(1_500_000, 3).unwrap();
    let m = EnvironmentBuilder::default().build(&cloud).unwrap();
    let g = RouteGraph::build(&m, &GraphParams::default()).unwrap();
    for (i, n) in g.nodes().iter().enumerate() {
        let p = n.position;
        if p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1 {
            continue;
        }
        let nb: Vec<String> = g
            .neighbours(i as u32)
            .map(|(j, e)| {
                let q = g.nodes()[j as usize].position;
                format!(
                    "({:.2},{:.2},{:.2} {:?} s{:.2} c{:.2})",
                    q.x, q.y, q.z, e.kind, e.step_m, e.clearance_m
                )
            })
            .collect();
        println!(
            "n{i} ({:.2},{:.2},{:.3}) r{} rad {:.2} marg {:.2} g {:.3?} comp {} br {} | {}",
            p.x,
            p.y,
            p.z,
            n.region,
            n.radius_m,
            n.margin_m,
            n.gradient,
            n.component,
            n.bridged,
            nb.len()
        );
        if args.len() > 4 {
            for s in nb {
                println!("      {s}");
            }
        }
    }
    let _ = (DVec2::ZERO, DVec3::ZERO, m.region_count());
}

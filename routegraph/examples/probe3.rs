use glam::{DVec2, DVec3};
use pointenv::{synth, EnvironmentBuilder, WalkSurface};
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let (x0, x1, y) = (args[0], args[1], args[2]);
    let (cloud, _truth) = synth::office(1_500_000, 3).unwrap();
    let m = EnvironmentBuilder::default().build(&cloud).unwrap();
    let mut x = x0;
    while x <= x1 {
        let mut top = 6.0;
        let mut col = Vec::new();
        while let Some(su) = m.support_below(DVec3::new(x, y, top), 0.0) {
            col.push(format!("{}:{:.3}{}", su.region, su.z, if su.bridged { "b" } else { "" }));
            top = su.z - 0.005;
        }
        let pts: Vec<String> = m
            .q()
            .iter()
            .zip(m.classes())
            .filter(|(p, _)| (p.x - x).abs() < 0.025 && (p.y - y).abs() < 0.025)
            .map(|(p, c)| format!("{:.3}{:?}", p.z, c))
            .collect();
        println!("x {x:.3}: {} | pts {}", col.join(" "), pts.join(" "));
        x += 0.05;
    }
    let _ = DVec2::ZERO;
}

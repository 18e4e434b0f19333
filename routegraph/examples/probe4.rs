use glam::{DVec2, DVec3};
use pointenv::*;
use routegraph::*;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
struct Count<'a> {
    m: &'a EnvironmentModel,
    sup: AtomicU64,
    below: AtomicU64,
    clr: AtomicU64,
    samp: AtomicU64,
}
impl WalkSurface for Count<'_> {
    fn regions_in_cylinder(&self, c: &Cylinder) -> Vec<RegionHit> {
        self.m.regions_in_cylinder(c)
    }
    fn support(&self, xy: DVec2, z: f64, d: f64) -> Option<Support> {
        self.sup.fetch_add(1, Relaxed);
        self.m.support(xy, z, d)
    }
    fn support_below(&self, p: DVec3, t: f64) -> Option<Support> {
        self.below.fetch_add(1, Relaxed);
        self.m.support_below(p, t)
    }
    fn region_count(&self) -> usize {
        self.m.region_count()
    }
    fn surface_samples(&self, s: f64) -> Vec<SurfaceSample> {
        self.samp.fetch_add(1, Relaxed);
        self.m.surface_samples(s)
    }
}
impl ObstacleQuery for Count<'_> {
    fn clearance(&self, at: DVec3, f: f64, h: f64, r: f64) -> f64 {
        self.clr.fetch_add(1, Relaxed);
        self.m.clearance(at, f, h, r)
    }
    fn segment_clearance(&self, a: DVec3, b: DVec3, r: f64) -> f64 {
        self.m.segment_clearance(a, b, r)
    }
}
fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1_500_000);
    let (cloud, _) = synth::office(n, 1).unwrap();
    let m = EnvironmentBuilder::default().build(&cloud).unwrap();
    let c = Count { m: &m, sup: 0.into(), below: 0.into(), clr: 0.into(), samp: 0.into() };
    let t = std::time::Instant::now();
    let g = RouteGraph::build(&c, &GraphParams::default()).unwrap();
    println!("graph {:?} {:?}", t.elapsed(), g.stats());
    println!(
        "support {} below {} clearance {} samples {}",
        c.sup.load(Relaxed),
        c.below.load(Relaxed),
        c.clr.load(Relaxed),
        c.samp.load(Relaxed)
    );
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let g = RouteGraph::build(&m, &GraphParams::default()).unwrap();
        println!("graph {:?} {:?}", t.elapsed(), g.stats().seconds);
    }
    for w in [0.0, 0.3, 0.5] {
        c.clr.store(0, Relaxed);
        c.sup.store(0, Relaxed);
        c.below.store(0, Relaxed);
        let _g =
            RouteGraph::build(&c, &GraphParams { wide_m: w, ..GraphParams::default() }).unwrap();
        println!(
            "wide {w}: support {} below {} clearance {}",
            c.sup.load(Relaxed),
            c.below.load(Relaxed),
            c.clr.load(Relaxed)
        );
    }
    for w in [0.0, 0.3] {
        let t = std::time::Instant::now();
        let g =
            RouteGraph::build(&m, &GraphParams { wide_m: w, ..GraphParams::default() }).unwrap();
        println!("wide {w} graph {:?} {:?}", t.elapsed(), g.stats().seconds);
    }
    // time queries
    let t = std::time::Instant::now();
    let mut k = 0.0;
    for i in 0..100000 {
        let x = (i % 300) as f64 * 0.1;
        let y = (i / 300 % 200) as f64 * 0.1;
        k += m.clearance(DVec3::new(x, y, 0.0), 0.25, 2.0, 1.5);
    }
    println!("clr1.5 {:?}/100k {k}", t.elapsed());
    let t = std::time::Instant::now();
    let mut k = 0.0;
    for i in 0..100000 {
        let x = (i % 300) as f64 * 0.1;
        let y = (i / 300 % 200) as f64 * 0.1;
        k += m.clearance(DVec3::new(x, y, 0.0), 0.25, 2.0, 0.3);
    }
    println!("clr0.3 {:?}/100k {k}", t.elapsed());
    let t = std::time::Instant::now();
    let mut k = 0;
    for i in 0..100000 {
        let x = (i % 300) as f64 * 0.1;
        let y = (i / 300 % 200) as f64 * 0.1;
        k += m.support_below(DVec3::new(x, y, 1.0), 0.0).is_some() as usize;
    }
    println!("below {:?}/100k {k}", t.elapsed());
}

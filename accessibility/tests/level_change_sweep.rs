//! Synthetic floors with range noise 0–10 mm, tilts up to 2° and real steps of 5–30 mm (and
//! bevelled ones): a step of 13 mm or more is a violation wherever its uncertainty is
//! below the margin, a plain floor never gives a violation, and the reported uncertainty
//! (±2u, the interval the verdicts use) covers the true height in at least 90 % of cases.

mod common;

use accessibility::criteria::{surface_changes, ChangeKind, RouteSample, SurfaceChange};
use accessibility::{verdict, Bound, Verdict, COVERAGE_K};
use glam::{DVec2, DVec3};
use pointenv::{EnvironmentBuilder, EnvironmentModel, PointCloud, WalkSurface};
use proptest::prelude::*;

use common::Rng;

/// ADA 2010 303.2: 1/4 inch.
const LIMIT_M: f64 = 0.00635;
/// Where the step is (m along x) and the floor's extent.
const EDGE_X: f64 = 1.5;
const LEN_X: f64 = 3.0;
const LEN_Y: f64 = 1.6;

#[derive(Debug, Clone, Copy)]
struct Floor {
    noise_m: f64,
    tilt_deg: f64,
    tilt_dir: f64,
    step_m: f64,
    /// Run of a 1:2 bevel (m), 0 for a square edge.
    bevel_run_m: f64,
    seed: u64,
}

impl Floor {
    fn z(&self, x: f64, y: f64) -> f64 {
        let t = self.tilt_deg.to_radians().tan();
        let base = 0.013 + t * (x * self.tilt_dir.cos() + y * self.tilt_dir.sin());
        let up = if self.bevel_run_m > 0.0 {
            ((x - EDGE_X) / self.bevel_run_m).clamp(0.0, 1.0) * self.step_m
        } else if x >= EDGE_X {
            self.step_m
        } else {
            0.0
        };
        base + up
    }

    /// A scan of the floor: about 12 points per 5 cm cell, range noise on z.
    fn model(&self) -> EnvironmentModel {
        let mut rng = Rng(self.seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x51);
        let n = (LEN_X * LEN_Y / 0.0025 * 12.0) as usize;
        let pts: Vec<DVec3> = (0..n)
            .map(|_| {
                let (x, y) = (rng.unit() * LEN_X, rng.unit() * LEN_Y);
                DVec3::new(x, y, self.z(x, y) + self.noise_m * rng.normal())
            })
            .collect();
        EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).expect("model")
    }
}

/// The route along x through the middle of the floor, every 5 cm.
fn samples(m: &EnvironmentModel, f: &Floor) -> Vec<RouteSample> {
    (6..=54)
        .filter_map(|k| {
            let (x, y) = (k as f64 * 0.05, LEN_Y / 2.0);
            let s = m.support(DVec2::new(x, y), f.z(x, y), 0.05)?;
            Some(RouteSample { along_m: x, at: DVec3::new(x, y, s.z), dir: DVec2::X })
        })
        .collect()
}

fn changes(f: &Floor) -> Vec<SurfaceChange> {
    let m = f.model();
    // Steps up to 5 cm on the profile (the route graph's step edges start at 3 cm; here
    // the profile is asked for all).
    surface_changes(&m, &samples(&m, f), 0.06, 0.05).changes
}

fn brief(c: &[SurfaceChange]) -> Vec<String> {
    c.iter()
        .map(|c| {
            format!(
                "{:?} {:.2} ± {:.2} mm at x {:.2}, step fit {:?}",
                c.kind,
                c.height_m * 1e3,
                c.uncertainty_m * 1e3,
                c.at.x,
                c.fit.step
            )
        })
        .collect()
}

fn violations(c: &[SurfaceChange]) -> Vec<&SurfaceChange> {
    c.iter()
        .filter(|c| c.kind != ChangeKind::Relief)
        .filter(|c| {
            verdict(c.height_m, c.uncertainty_m, LIMIT_M, Bound::AtMost) == Verdict::Violation
        })
        .collect()
}

#[test]
fn steps_are_found_and_their_uncertainty_covers_the_truth() {
    let mut cases = 0;
    let mut covered = 0;
    let mut rows = Vec::new();
    for &noise in &[0.0, 0.002, 0.005, 0.01] {
        for &tilt in &[0.0, 0.9, 2.0] {
            for &(step, bevel) in &[
                (0.005, false),
                (0.010, false),
                (0.013, false),
                (0.013, true),
                (0.020, false),
                (0.030, false),
            ] {
                for seed in 0..2u64 {
                    let f = Floor {
                        noise_m: noise,
                        tilt_deg: tilt,
                        tilt_dir: 0.3 + seed as f64,
                        step_m: step,
                        bevel_run_m: if bevel { 2.0 * step } else { 0.0 },
                        // Every case its own noise draw.
                        seed: seed
                            + 7 * (noise * 1e4) as u64
                            + 1000 * (tilt * 10.0) as u64
                            + 100_000 * (step * 1e4) as u64
                            + u64::from(bevel) * 10_000_000,
                    };
                    let c = changes(&f);
                    let at_edge: Vec<&SurfaceChange> = c
                        .iter()
                        .filter(|c| c.kind == ChangeKind::Step && (c.at.x - EDGE_X).abs() < 0.3)
                        .collect();
                    let found = at_edge.first().copied();
                    rows.push(format!(
                        "noise {:>4.1} mm tilt {tilt:.1}° step {:>4.1} mm{}: {} z {}",
                        noise * 1e3,
                        step * 1e3,
                        if bevel { " bevelled" } else { "" },
                        found.map_or("not found".to_string(), |s| format!(
                            "{:.2} ± {:.2} mm (2u)",
                            s.height_m * 1e3,
                            COVERAGE_K * s.uncertainty_m * 1e3
                        )),
                        found.map_or(0.0, |s| (s.height_m - step) / s.uncertainty_m.max(1e-12))
                    ));
                    // Nothing but the step (and nothing judged a violation elsewhere).
                    for o in violations(&c) {
                        assert!(
                            (o.at.x - EDGE_X).abs() < 0.3,
                            "{f:?}: violation off the edge {:?}",
                            brief(&[(*o).clone()])
                        );
                    }
                    if let Some(s) = found {
                        cases += 1;
                        if (s.height_m - step).abs() <= COVERAGE_K * s.uncertainty_m {
                            covered += 1;
                        }
                    }
                    if step >= 0.013 {
                        let s = found
                            .unwrap_or_else(|| panic!("{f:?}: no step found in {:?}", brief(&c)));
                        let margin = step - LIMIT_M;
                        if COVERAGE_K * s.uncertainty_m < margin {
                            assert_eq!(
                                verdict(s.height_m, s.uncertainty_m, LIMIT_M, Bound::AtMost),
                                Verdict::Violation,
                                "{f:?}: {:?}",
                                brief(std::slice::from_ref(s))
                            );
                        }
                    }
                }
            }
        }
    }
    eprintln!("{}", rows.join("\n"));
    eprintln!("covered {covered} of {cases}");
    assert!(cases >= 100, "{cases} steps measured");
    assert!(covered as f64 >= 0.9 * cases as f64, "covered {covered} of {cases}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn a_plain_floor_never_gives_a_violation(
        noise in 0.0f64..0.010,
        tilt in 0.0f64..2.0,
        dir in 0.0f64..std::f64::consts::TAU,
        seed in 0u64..1_000_000,
    ) {
        let f = Floor { noise_m: noise, tilt_deg: tilt, tilt_dir: dir, step_m: 0.0, bevel_run_m: 0.0, seed };
        let c = changes(&f);
        let v = violations(&c);
        prop_assert!(v.is_empty(), "{:?}: {:#?}", f, v);
        // Japan's 5 mm too.
        let j: Vec<_> = c.iter().filter(|c| c.kind != ChangeKind::Relief)
            .filter(|c| verdict(c.height_m, c.uncertainty_m, 0.005, Bound::AtMost) == Verdict::Violation)
            .collect();
        prop_assert!(j.is_empty(), "{:?}: {:#?}", f, j);
    }
}

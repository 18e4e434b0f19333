//! Ramp runs meeting their landings (ADA 2010 §405.4: no change of level on a ramp run
//! but its slope): synthetic landing-to-run junctions, foot and head, slopes 1:20 to 1:12,
//! range noise 0–5 mm and lips of 0–25 mm. `fit_lip` must read a plain kink as no lip
//! (never a violation of the 1/4 in level-change limit), find a real lip wherever its
//! uncertainty leaves room, and its ±2u must cover the true lip in at least 90 % of cases,
//! wherever along the run the model's run end lies (up to 5 cm off the true junction).

mod common;

use accessibility::criteria::fit_lip;
use accessibility::{verdict, Bound, Verdict, COVERAGE_K};
use glam::{DVec2, DVec3};
use pointenv::{EnvironmentBuilder, EnvironmentModel, PointCloud};

use common::Rng;

/// ADA 2010 303.2: 1/4 inch.
const LIMIT_M: f64 = 0.00635;
/// Where the run meets the landing (m along x) and the scanned extent.
const JUNCTION_X: f64 = 1.5;
const LEN_X: f64 = 3.0;
const LEN_Y: f64 = 1.4;

#[derive(Debug, Clone, Copy)]
struct Junction {
    /// Run slope as rise over run.
    slope: f64,
    /// The run's surface above the landing's where they meet (m).
    lip_m: f64,
    /// The run lies before the junction (a ramp's head) instead of after it (its foot).
    head: bool,
    noise_m: f64,
    seed: u64,
}

impl Junction {
    /// The surface: a level landing on one side, the run on the other, `lip_m` between.
    fn z(&self, x: f64) -> f64 {
        let landing = 0.8;
        let d = x - JUNCTION_X;
        match (self.head, d >= 0.0) {
            // Foot: landing, then the run rising away from it, lip_m up.
            (false, false) => landing,
            (false, true) => landing + self.lip_m + self.slope * d,
            // Head: the run rising to the junction, then the landing, lip_m up.
            (true, false) => landing + self.slope * d,
            (true, true) => landing + self.lip_m,
        }
    }

    /// A scan: about 12 points per 5 cm cell, range noise on z.
    fn model(&self) -> EnvironmentModel {
        let mut rng = Rng(self.seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x1b);
        let n = (LEN_X * LEN_Y / 0.0025 * 12.0) as usize;
        let pts: Vec<DVec3> = (0..n)
            .map(|_| {
                let (x, y) = (rng.unit() * LEN_X, rng.unit() * LEN_Y);
                DVec3::new(x, y, self.z(x) + self.noise_m * rng.normal())
            })
            .collect();
        EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).expect("model")
    }
}

#[test]
fn lips_are_measured_and_kinks_are_not_lips() {
    let (mut cases, mut covered) = (0, 0);
    let mut rows = Vec::new();
    for &slope in &[1.0 / 20.0, 1.0 / 16.0, 1.0 / 12.0] {
        for &lip in &[0.0, 0.004, 0.010, 0.015, 0.025] {
            for &head in &[false, true] {
                for &noise in &[0.0, 0.002, 0.005] {
                    let seed = cases as u64;
                    let j = Junction { slope, lip_m: lip, head, noise_m: noise, seed };
                    let m = j.model();
                    // The model's run end is not exactly the junction.
                    let off = 0.05 * (2.0 * Rng(seed + 99).unit() - 1.0);
                    let x = JUNCTION_X + off;
                    let at = DVec3::new(x, LEN_Y / 2.0, j.z(x));
                    let band = slope * 0.6 + 0.05;
                    let mut buf = Vec::new();
                    let f = fit_lip(&m, at, DVec2::X, band, &mut buf)
                        .unwrap_or_else(|| panic!("{j:?}: no lip fit"));
                    cases += 1;
                    let err = f.offset_m.abs() - lip;
                    if err.abs() <= COVERAGE_K * f.uncertainty_m {
                        covered += 1;
                    }
                    rows.push(format!(
                        "slope 1:{:.0} lip {:>4.1} mm {} noise {:.0} mm: {:.2} ± {:.2} mm (2u) at {:+.3} m",
                        1.0 / slope,
                        lip * 1e3,
                        if head { "head" } else { "foot" },
                        noise * 1e3,
                        f.offset_m * 1e3,
                        COVERAGE_K * f.uncertainty_m * 1e3,
                        f.junction_m + off,
                    ));
                    let v = verdict(f.offset_m.abs(), f.uncertainty_m, LIMIT_M, Bound::AtMost);
                    if lip < LIMIT_M {
                        assert_ne!(v, Verdict::Violation, "{j:?}: {}", rows.last().unwrap());
                    }
                    if lip >= 2.0 * LIMIT_M && COVERAGE_K * f.uncertainty_m < lip - LIMIT_M {
                        assert_eq!(v, Verdict::Violation, "{j:?}: {}", rows.last().unwrap());
                    }
                    if lip >= 0.010 {
                        // The junction is found where the surfaces meet, within a column.
                        assert!(
                            (f.junction_m + off).abs() <= 0.06,
                            "{j:?}: {}",
                            rows.last().unwrap()
                        );
                    }
                }
            }
        }
    }
    eprintln!("{}", rows.join("\n"));
    eprintln!("covered {covered} of {cases}");
    assert!(covered as f64 >= 0.9 * cases as f64, "covered {covered} of {cases}");
}

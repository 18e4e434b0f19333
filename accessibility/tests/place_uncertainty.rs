//! The uncertainty of a stair's risers and goings read at each nosing
//! (`accessibility::PlaceUncertainty`): on straight stairs scanned with range noise from
//! 2 to 10 mm and from 1 M to 250 k points, with several seeds, risers and goings,
//! `±2u` covers the true value in at least 90 % of the measured risers and of the goings,
//! and the risers' `u` grows with the scan's noise and with its sparseness.

use accessibility::criteria::{flight_of_stair, Measured};
use pointenv::synth::{ScanOptions, StairShape, StairSpec, SyntheticBuilding, Walls};
use pointenv::EnvironmentBuilder;

struct Scan {
    noise_m: f64,
    points: usize,
}

/// Risers and goings of the scanned stair, with the truth, `None` when no stair is found.
fn measure(spec: &StairSpec, scan: &Scan, seed: u64) -> Option<(Vec<Measured>, Vec<Measured>)> {
    let building = SyntheticBuilding::stair_case(spec.clone()).expect("stair case");
    let opts = ScanOptions {
        target_points: scan.points,
        seed,
        range_noise_m: scan.noise_m,
        ..ScanOptions::default()
    };
    let cloud = building.scan(&opts).expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let s = model.stairs().first()?;
    let f = flight_of_stair(&model, s);
    Some((f.risers, f.goings))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn two_u_covers_the_truth_and_u_grows_with_noise_and_sparseness() {
    let scans = [
        Scan { noise_m: 0.002, points: 1_000_000 },
        Scan { noise_m: 0.006, points: 1_000_000 },
        Scan { noise_m: 0.010, points: 1_000_000 },
        Scan { noise_m: 0.006, points: 250_000 },
    ];
    // (riser, going, width, walls, rotation): two of the stairs pointenv finds in its sweep,
    // one turned off the axes.
    let stairs = [(0.15, 0.30, 0.7, Walls::Both, 0.0), (0.19, 0.26, 1.1, Walls::Left, 30.0)];
    let (mut covered, mut total) = ([0usize; 2], [0usize; 2]);
    let (mut scans_made, mut found) = (0, 0);
    let mut median_u = vec![[0.0f64; 2]; scans.len()];
    for (k, scan) in scans.iter().enumerate() {
        let mut us = [Vec::new(), Vec::new()];
        for (j, &(riser, going, width, walls, rotation)) in stairs.iter().enumerate() {
            let spec = StairSpec {
                shape: StairShape::Straight,
                riser_m: riser,
                risers: Some(14),
                going_m: going,
                width_m: width,
                walls,
                rotation_deg: rotation,
                ..StairSpec::default()
            };
            for seed in [1, 2] {
                scans_made += 1;
                let Some((risers, goings)) = measure(&spec, scan, seed + 10 * j as u64) else {
                    // A detector gap (pointenv), not this test's: counted below.
                    eprintln!(
                        "no stair found: {riser} m risers at {rotation}°, noise {} mm, {} points",
                        scan.noise_m * 1e3,
                        scan.points
                    );
                    continue;
                };
                found += 1;
                for (m, (values, truth)) in [(&risers, riser), (&goings, going)].iter().enumerate()
                {
                    for v in values.iter() {
                        total[m] += 1;
                        let ok = (v.value_m - truth).abs() <= 2.0 * v.uncertainty_m;
                        covered[m] += usize::from(ok);
                        us[m].push(v.uncertainty_m);
                        if !ok {
                            eprintln!(
                                "noise {} mm, {} points, {}: {:.1} ± {:.1} mm for {:.0}",
                                scan.noise_m * 1e3,
                                scan.points,
                                ["riser", "going"][m],
                                v.value_m * 1e3,
                                2e3 * v.uncertainty_m,
                                truth * 1e3
                            );
                        }
                    }
                }
            }
        }
        median_u[k] = [median(us[0].clone()), median(us[1].clone())];
        eprintln!(
            "noise {} mm, {} points: median u riser {:.2} mm, going {:.2} mm",
            scan.noise_m * 1e3,
            scan.points,
            median_u[k][0] * 1e3,
            median_u[k][1] * 1e3
        );
    }
    assert!(4 * found >= 3 * scans_made, "stairs found in {found} of {scans_made} scans");
    for m in 0..2 {
        let share = covered[m] as f64 / total[m] as f64;
        eprintln!("{}: ±2u covers {}/{}", ["risers", "goings"][m], covered[m], total[m]);
        assert!(total[m] >= 60, "too few measured: {}", total[m]);
        assert!(
            share >= 0.9,
            "±2u covers {:.0} % of the {}",
            share * 100.0,
            ["risers", "goings"][m]
        );
    }
    // Noisier and sparser scans widen the risers (each tread's columns scatter more, or
    // are fewer); the goings' nosing lines rest on a point every spacing across the
    // flight, which keeps their scan part under the method's floor on these scans, so
    // their `u` never falls below it.
    assert!(median_u[2][0] > median_u[0][0], "{median_u:?}");
    assert!(median_u[3][0] > median_u[1][0], "{median_u:?}");
    for u in &median_u {
        assert!(u[1] >= accessibility::rules::tolerance::GOING_M / 2.0 - 1e-12, "{median_u:?}");
    }
}

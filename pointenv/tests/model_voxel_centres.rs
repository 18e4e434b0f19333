//! A cloud delivered as voxel centres (an OctoMap export, a grid-subsampled cloud) gives as
//! good a model as the raw scan it came from (issue 13): the same floors and the same
//! stair, its risers as close as the grid allows.

use pointenv::synth;
use pointenv::{EnvironmentBuilder, EnvironmentModel, PointCloud, Stair};

/// The raw synthetic office (as `model_synth.rs` has it) and its truth.
fn raw() -> (PointCloud, synth::BuildingTruth) {
    synth::office(1_500_000, 3).expect("synthetic office")
}

fn model(cloud: &PointCloud) -> EnvironmentModel {
    EnvironmentBuilder::default().build(cloud).expect("model")
}

/// The one stair with the truth's riser count.
fn the_stair<'a>(m: &'a EnvironmentModel, truth: &synth::BuildingTruth) -> &'a Stair {
    let risers = truth.stair.treads.len() + 1;
    let found: Vec<&Stair> = m.stairs().iter().filter(|s| s.risers() == risers).collect();
    assert_eq!(found.len(), 1, "stairs found: {:?}", m.stairs());
    found[0]
}

/// The floors of `m` at the truth's storeys, within `dz` of their height: (height, area).
fn floors(m: &EnvironmentModel, truth: &synth::BuildingTruth, dz: f64) -> Vec<(f64, f64)> {
    truth
        .floors
        .iter()
        .map(|floor| {
            let r = m
                .regions()
                .iter()
                .find(|r| (r.height_m - floor.z).abs() <= dz && r.area_m2 > 100.0)
                .unwrap_or_else(|| panic!("floor `{}` at {} m not found", floor.name, floor.z));
            (r.height_m, r.area_m2)
        })
        .collect()
}

/// `grid`'s model against the raw model: the same floors (height within `dz`, area within
/// 5 %), the same stair (risers within `riser_tol` of the raw model's).
fn same_model(
    raw: &EnvironmentModel,
    grid: &EnvironmentModel,
    truth: &synth::BuildingTruth,
    dz: f64,
    riser_tol: f64,
) {
    for ((_, a_raw), (_, a_grid)) in
        floors(raw, truth, 0.01).into_iter().zip(floors(grid, truth, dz))
    {
        assert!((a_grid - a_raw).abs() <= 0.05 * a_raw, "floor area {a_grid} m² vs raw {a_raw} m²");
    }
    let (s_raw, s_grid) = (the_stair(raw, truth), the_stair(grid, truth));
    for (k, (a, b)) in s_raw.riser_heights_m.iter().zip(&s_grid.riser_heights_m).enumerate() {
        assert!((a - b).abs() <= riser_tol, "riser {k}: {b} m vs raw {a} m");
    }
    // The stair runs between the same two floors.
    for (a, b) in [(s_raw.bottom, s_grid.bottom), (s_raw.top, s_grid.top)] {
        let (a, b) = (raw.region(a).expect("region"), grid.region(b).expect("region"));
        assert!(
            (a.height_m - b.height_m).abs() <= dz,
            "stair end {} m vs raw {} m",
            b.height_m,
            a.height_m
        );
    }
}

#[test]
fn voxel_centres_model_as_the_raw_scan() {
    let (cloud, truth) = raw();
    let raw_model = model(&cloud);

    // 1 cm centres: finer than Q's 5 cm voxels, so heights are kept to half a centimetre
    // and each riser to a centimetre.
    let fine = synth::voxel_centres(&cloud, 0.01).expect("1 cm centres");
    same_model(&raw_model, &model(&fine), &truth, 0.01, 0.01);

    // 5 cm centres, Q's own voxel size: every centre its own voxel of Q (not two in one and
    // none beside, as with voxel boundaries through the centres). Heights are quantized to
    // the grid: a floor or a tread is up to half a voxel off, a riser up to a voxel.
    let coarse = synth::voxel_centres(&cloud, 0.05).expect("5 cm centres");
    let coarse_model = model(&coarse);
    assert_eq!(coarse_model.q().len(), coarse.len(), "one point of Q per voxel centre");
    same_model(&raw_model, &coarse_model, &truth, 0.025 + 1e-6, 0.05 + 1e-6);
    // The ramps, terraced by the grid into one-voxel steps, are no stairs: the only stair
    // is the real one.
    let risers = truth.stair.treads.len() + 1;
    let stairs: Vec<usize> = coarse_model.stairs().iter().map(Stair::risers).collect();
    assert_eq!(stairs, [risers], "stairs of the 5 cm centres: {:?}", coarse_model.stairs());
}

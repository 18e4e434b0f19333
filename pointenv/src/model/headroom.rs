//! Surfaces nobody stands on: a level patch that lies, over most of its area, less than a
//! person's height under another walk surface.
//!
//! A scanner below a storey sees horizontal faces under the floor above: the soffit of a
//! door's lintel, the underside of a bulkhead, a shelf under a worktop. With unoriented
//! normals they grow like any floor, and the ceiling test (a slab 8–60 cm thick above,
//! `grow::slab_test`) misses them when they hang lower than that, or where the slab's
//! underside shows in too few columns. Kept, such a patch makes the floor above it an
//! "obstacle" (between foot and head height over the patch), and a body walking that floor
//! then "reaches into" its own floor.

use rayon::prelude::*;

use super::bridge::Footprint;
use super::voxel::pack_column;

/// Less room than this above a surface (m), and no one stands on it: well below the
/// stature of the smallest walker profiled (a child of about 7, 1.22 m; Lythgo et al.
/// 2011). Walk surfaces have far more over them: 80 in = 2.03 m of headroom (ADA 2010
/// §307.4; IBC 2018 §1011.3 for stairs). What is left under 1 m is furniture (a shelf
/// under a worktop) or the building's own soffits.
pub(crate) const MIN_HEADROOM_M: f64 = 1.0;

/// A region is under another surface when at least this share of its own columns is.
const COVERED_SHARE: f64 = 0.7;

/// Less than this between two surfaces (m) and they are one floor's seam or layers, not
/// one over the other: the thinnest floor slab (`grow::SLAB_MIN`).
const MIN_GAP_M: f64 = 0.08;

/// Which of `footprints` lie, over at least 70 % of their own columns, between
/// [`MIN_GAP_M`] and [`MIN_HEADROOM_M`] under another footprint's own surface. Only
/// scanned columns count: a surface bridged over a blind spot may be bridged wrongly, and
/// must not take away what lies under it.
pub(crate) fn covered(footprints: &[&Footprint]) -> Vec<bool> {
    // Every region's own columns, sorted by column: the surfaces one above another in a
    // column come together (a sort is several times faster than hashing every column of
    // a building's floors).
    let mut cells: Vec<(u64, u32, f64)> = footprints
        .iter()
        .enumerate()
        .flat_map(|(r, fp)| fp.own.iter().map(move |&(x, y, z)| (pack_column(x, y), r as u32, z)))
        .collect();
    cells.par_sort_unstable_by_key(|c| c.0);
    let mut under = vec![0usize; footprints.len()];
    for column in cells.chunk_by(|a, b| a.0 == b.0).filter(|c| c.len() > 1) {
        for &(_, r, z) in column {
            let gap = |&(_, o, zo): &(u64, u32, f64)| {
                o != r && zo - z > MIN_GAP_M && zo - z < MIN_HEADROOM_M
            };
            if column.iter().any(gap) {
                under[r as usize] += 1;
            }
        }
    }
    footprints
        .iter()
        .zip(under)
        .map(|(fp, n)| !fp.own.is_empty() && n as f64 >= COVERED_SHARE * fp.own.len() as f64)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn patch(x: std::ops::Range<u64>, y: std::ops::Range<u64>, z: f64) -> Footprint {
        let own = x.flat_map(|i| y.clone().map(move |j| (i, j, z))).collect();
        Footprint { own, filled: Vec::new(), filled_reach: Vec::new() }
    }

    #[test]
    fn a_patch_under_a_floor_is_covered_and_the_floor_is_not() {
        let floor = patch(0..40, 0..40, 3.0);
        let soffit = patch(10..20, 5..8, 2.2);
        let ground = patch(0..40, 0..40, 0.0);
        let cov = covered(&[&floor, &soffit, &ground]);
        assert_eq!(cov, vec![false, true, false]);
    }

    #[test]
    fn a_table_is_not_what_covers_a_floor_and_steps_do_not_count() {
        let floor = patch(0..40, 0..40, 0.0);
        let table = patch(10..20, 10..20, 0.75);
        // A tread 0.17 m above the floor's edge columns (a step, not a cover).
        let tread = patch(0..40, 38..40, 0.17);
        let cov = covered(&[&floor, &table, &tread]);
        assert_eq!(cov, vec![false, false, false]);
        // A shelf wholly under the table top is covered.
        let shelf = patch(12..18, 12..18, 0.35);
        assert_eq!(covered(&[&floor, &table, &shelf]), vec![false, false, true]);
    }
}

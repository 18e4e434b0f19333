//! Where a body can stand: a walk surface with no other surface less than body height
//! above it, and not a guess that contradicts a scanned surface.
//!
//! Scanned models report some spots twice: a table over the floor, or a stair tread that
//! gap bridging continued over or under its neighbours. Two surfaces in one column less
//! than body height apart cannot both be stood on. A scanned surface beats a bridged one
//! (bridging is a guess, the scan is evidence); between two guesses, the one whose scanned
//! part is nearest wins (a tread continued under or over its neighbour is nearer its own
//! scanned part than the neighbour's), then the upper one; between two scanned surfaces
//! the upper one wins (the lower is covered: under a table).

use glam::{DVec2, DVec3};
use pointenv::{Support, WalkSurface};

/// Surfaces closer than this in one column are one surface seen twice (m).
pub(crate) const SAME_SURFACE_M: f64 = 0.05;

/// Most surfaces listed over one column.
const MAX_LAYERS: usize = 12;

/// The walk surfaces over `xy` between `lo` and `hi`, highest first.
pub(crate) fn column<W: WalkSurface + ?Sized>(w: &W, xy: DVec2, lo: f64, hi: f64) -> Vec<Support> {
    let mut out: Vec<Support> = Vec::new();
    if !(xy.is_finite() && lo.is_finite() && hi.is_finite()) {
        return out;
    }
    let mut top = hi;
    for _ in 0..2 * MAX_LAYERS {
        let Some(s) = w.support_below(DVec3::new(xy.x, xy.y, top), 0.0) else { break };
        if !s.z.is_finite() || s.z < lo {
            break;
        }
        let again = out.last().is_some_and(|l| l.region == s.region && (l.z - s.z).abs() < 0.02);
        if !again {
            out.push(s);
            if out.len() == MAX_LAYERS {
                break;
            }
        }
        // Surfaces report plane heights that may differ slightly from the column's own.
        top = top.min(s.z) - if again { 0.03 } else { 0.01 };
    }
    out
}

/// True when `s`, one of the surfaces of `col` over `xy`, can be stood on (see the module
/// docs).
pub(crate) fn standable<W: WalkSurface + ?Sized>(
    w: &W,
    xy: DVec2,
    col: &[Support],
    s: &Support,
    body: f64,
) -> bool {
    let mut own_evidence: Option<f64> = None;
    col.iter().all(|o| {
        let dz = o.z - s.z;
        if (o.region == s.region && dz.abs() < 0.02)
            || dz.abs() <= SAME_SURFACE_M
            || dz.abs() >= body
        {
            return true;
        }
        match (s.bridged, o.bridged) {
            (true, false) => false, // a scanned surface within body height: this is a guess
            (false, true) => true,  // the other is the guess
            (false, false) => dz < 0.0, // both scanned: covered by the upper one
            (true, true) => {
                let mine = *own_evidence.get_or_insert_with(|| evidence(w, xy, s));
                let theirs = evidence(w, xy, o);
                mine < theirs || (mine == theirs && dz < 0.0)
            }
        }
    })
}

/// How far from `xy` the nearest scanned (not bridged) part of surface `s` is, in a few
/// rings up to 0.3 m; infinity when farther.
fn evidence<W: WalkSurface + ?Sized>(w: &W, xy: DVec2, s: &Support) -> f64 {
    const RINGS: [f64; 5] = [0.05, 0.1, 0.15, 0.2, 0.3];
    const D: f64 = std::f64::consts::FRAC_1_SQRT_2;
    const DIRS: [(f64, f64); 8] =
        [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0), (D, D), (-D, D), (-D, -D), (D, -D)];
    for r in RINGS {
        for (dx, dy) in DIRS {
            let q = xy + DVec2::new(dx, dy) * r;
            if w.support(q, s.z, SAME_SURFACE_M).is_some_and(|o| o.region == s.region && !o.bridged)
            {
                return r;
            }
        }
    }
    f64::INFINITY
}

/// The surface of region `region` nearest `z` (within `SAME_SURFACE_M`) over `xy`, if it
/// can be stood on. `Err(())` when there is one but it cannot.
pub(crate) fn own<W: WalkSurface + ?Sized>(
    w: &W,
    xy: DVec2,
    z: f64,
    region: Option<u32>,
    body: f64,
) -> Option<Result<Support, ()>> {
    let col = column(w, xy, z - body, z + body);
    let pick = col
        .iter()
        .filter(|s| (s.z - z).abs() <= SAME_SURFACE_M && region.is_none_or(|r| r == s.region))
        .min_by(|a, b| (a.z - z).abs().total_cmp(&(b.z - z).abs()))
        .or_else(|| {
            // The region may be hidden by a near twin in the listing: any surface that near.
            col.iter()
                .filter(|s| (s.z - z).abs() <= SAME_SURFACE_M)
                .min_by(|a, b| (a.z - z).abs().total_cmp(&(b.z - z).abs()))
        })?;
    Some(if standable(w, xy, &col, pick, body) { Ok(*pick) } else { Err(()) })
}

/// The highest surface over `xy` between `lo` and `hi` that can be stood on.
pub(crate) fn stand<W: WalkSurface + ?Sized>(
    w: &W,
    xy: DVec2,
    lo: f64,
    hi: f64,
    body: f64,
) -> Option<Support> {
    let col = column(w, xy, lo - body, hi + body);
    col.iter()
        .filter(|s| s.z >= lo && s.z <= hi + SAME_SURFACE_M)
        .find(|s| standable(w, xy, &col, s, body))
        .copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(z: f64, region: u32, bridged: bool) -> Support {
        Support { z, region, bridged }
    }

    #[test]
    fn the_scan_beats_a_guess_and_the_upper_beats_the_lower() {
        // A map that has no scanned evidence anywhere near: guesses tie, the upper wins.
        struct Nowhere;
        impl WalkSurface for Nowhere {
            fn regions_in_cylinder(&self, _: &pointenv::Cylinder) -> Vec<pointenv::RegionHit> {
                Vec::new()
            }
            fn support(&self, _: DVec2, _: f64, _: f64) -> Option<Support> {
                None
            }
            fn support_below(&self, _: DVec3, _: f64) -> Option<Support> {
                None
            }
            fn region_count(&self) -> usize {
                0
            }
            fn surface_samples(&self, _: f64) -> Vec<pointenv::SurfaceSample> {
                Vec::new()
            }
        }
        let (w, xy, body) = (&Nowhere, DVec2::ZERO, 2.0);
        // A bridged tread over a scanned one: the scanned one stands.
        let col = [s(0.68, 1, true), s(0.51, 2, false)];
        assert!(standable(w, xy, &col, &col[1], body));
        assert!(!standable(w, xy, &col, &col[0], body));
        // Two guesses with no evidence: the upper one.
        let col = [s(0.68, 1, true), s(0.51, 2, true)];
        assert!(standable(w, xy, &col, &col[0], body) && !standable(w, xy, &col, &col[1], body));
        // A table over the floor, both scanned: the table top.
        let col = [s(0.75, 3, false), s(0.0, 0, false)];
        assert!(standable(w, xy, &col, &col[0], body) && !standable(w, xy, &col, &col[1], body));
        // Two storeys: both.
        let col = [s(2.89, 1, true), s(0.0, 0, false)];
        assert!(standable(w, xy, &col, &col[0], body) && standable(w, xy, &col, &col[1], body));
    }
}

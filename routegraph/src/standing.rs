//! Where a body can stand: a walk surface with no other surface less than body height
//! above it, and not a guess that contradicts a scanned surface.
//!
//! Scanned models report some spots twice: a table over the floor, or a stair tread that
//! gap bridging continued over or under its neighbours. Two surfaces in one column less
//! than body height apart cannot both be stood on. A scanned surface beats a bridged one
//! (bridging is a guess, the scan is evidence); between two of the same kind, the upper
//! one wins (the lower is covered: under a table).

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

/// True when `s`, one of the surfaces of `col`, can be stood on (see the module docs).
pub(crate) fn standable(col: &[Support], s: &Support, body: f64) -> bool {
    col.iter().all(|o| {
        let dz = o.z - s.z;
        if (o.region == s.region && dz.abs() < 0.02)
            || dz.abs() <= SAME_SURFACE_M
            || dz.abs() >= body
        {
            return true;
        }
        if s.bridged && !o.bridged {
            return false; // a scanned surface within body height: this one is a guess
        }
        // Covered by a surface above that is scanned, or a guess like this one.
        !(dz > 0.0 && (!o.bridged || s.bridged))
    })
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
    Some(if standable(&col, pick, body) { Ok(*pick) } else { Err(()) })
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
        .find(|s| standable(&col, s, body))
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
        let body = 2.0;
        // A bridged tread over a scanned one: the scanned one stands.
        let col = [s(0.68, 1, true), s(0.51, 2, false)];
        assert!(standable(&col, &col[1], body));
        assert!(!standable(&col, &col[0], body));
        // Two guesses: the upper one.
        let col = [s(0.68, 1, true), s(0.51, 2, true)];
        assert!(standable(&col, &col[0], body) && !standable(&col, &col[1], body));
        // A table over the floor, both scanned: the table top.
        let col = [s(0.75, 3, false), s(0.0, 0, false)];
        assert!(standable(&col, &col[0], body) && !standable(&col, &col[1], body));
        // Two storeys: both.
        let col = [s(2.89, 1, true), s(0.0, 0, false)];
        assert!(standable(&col, &col[0], body) && standable(&col, &col[1], body));
    }
}

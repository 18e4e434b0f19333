//! Risers measured again on the scan, surface by surface: each surface of a flight (its
//! bottom floor, every tread, its top floor) is read over its own columns beside the
//! nosing, and a riser is the difference of the two surfaces' heights, with the standard
//! error of each. The model's stair detector places its nosings from few points at the
//! edge, where a noisy scan mixes tread and riser (a 12 mm range noise put one nosing of a
//! 150 mm stair 11 mm high, a 160 mm riser); the treads' own columns hold that noise to
//! a few tenths of a millimetre.

use glam::{DVec2, DVec3};
use pointenv::{Stair, SurfaceColumn, SurfaceEvidence};

/// Depth read of the floors below the first nosing and beyond the last (m). Chosen: a
/// going (0.3 m), as much floor as a tread has.
const FLOOR_DEPTH_M: f64 = 0.3;

/// Half the height band a surface's columns are read in, about its expected height (m).
/// Chosen: under half the lowest riser the issue asks for (0.1 m), so the next tread is
/// never in it.
const BAND_M: f64 = 0.045;

/// Fewest columns for a surface's height: a row of three across even the narrowest tread.
const MIN_COLUMNS: usize = 3;

/// MAD to standard deviation for Gaussian noise (Rousseeuw & Croux 1993).
const MAD_TO_SIGMA: f64 = 1.4826;

/// A surface's height and its standard error (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHeight {
    /// Mean of the kept columns' heights.
    pub z: f64,
    /// Their standard deviation over the square root of their number.
    pub se_m: f64,
    /// Columns kept.
    pub columns: usize,
}

/// The height of the surface between `from` and `to` metres along `ahead` from `origin`
/// (negative: behind), within `half_width` of the line through it, near `origin.z`: the
/// mean of its columns within 3 robust σ of their median, one column clear of both ends
/// (the nosing's mixed column, the riser's foot).
pub fn surface_height<E: SurfaceEvidence + ?Sized>(
    env: &E,
    origin: DVec3,
    ahead: DVec2,
    (from, to): (f64, f64),
    half_width: f64,
    buf: &mut Vec<SurfaceColumn>,
) -> Option<SurfaceHeight> {
    let gap = env.column_size();
    let (from, to) = (from.min(to) + gap, from.max(to) - gap);
    if !(to > from && half_width > 0.0) || ahead == DVec2::ZERO {
        return None;
    }
    let centre = origin.truncate() + ahead * (0.5 * (from + to));
    let radius = (0.5 * (to - from)).hypot(half_width);
    buf.clear();
    env.surface_columns(centre, radius, origin.z - BAND_M, origin.z + BAND_M, buf);
    let mut z: Vec<f64> = buf
        .iter()
        .filter(|c| {
            let d = c.xy - origin.truncate();
            (from..=to).contains(&d.dot(ahead)) && ahead.perp_dot(d).abs() <= half_width
        })
        .map(|c| c.z)
        .collect();
    if z.len() < MIN_COLUMNS {
        return None;
    }
    z.sort_by(f64::total_cmp);
    let median = z[z.len() / 2];
    let mut dev: Vec<f64> = z.iter().map(|v| (v - median).abs()).collect();
    dev.sort_by(f64::total_cmp);
    let cut = 3.0 * MAD_TO_SIGMA * dev[dev.len() / 2];
    let kept: Vec<f64> =
        if cut > 0.0 { z.into_iter().filter(|v| (v - median).abs() <= cut).collect() } else { z };
    let n = kept.len() as f64;
    let mean = kept.iter().sum::<f64>() / n;
    let var = if n > 1.0 {
        kept.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    Some(SurfaceHeight { z: mean, se_m: (var / n).sqrt(), columns: kept.len() })
}

/// Riser `i` of stair `s` measured on the scan: the surface above its nosing less the one
/// below, each read over its own depth (the goings either side, a going of floor at the
/// flight's ends) within the flight's width less a column each side. `None` where either
/// surface has too few columns.
pub fn riser<E: SurfaceEvidence + ?Sized>(
    env: &E,
    s: &Stair,
    i: usize,
    buf: &mut Vec<SurfaceColumn>,
) -> Option<(SurfaceHeight, SurfaceHeight)> {
    let n = s.nosings.get(i)?;
    let h = *s.riser_heights_m.get(i)?;
    let at = (n.a + n.b) * 0.5;
    let ahead = s.directions.get(i).copied().unwrap_or(s.direction).normalize_or_zero();
    let half = 0.5 * s.width_m - env.column_size();
    let above_depth = s.goings_m.get(i).copied().unwrap_or(FLOOR_DEPTH_M);
    let below_depth =
        i.checked_sub(1).and_then(|k| s.goings_m.get(k)).copied().unwrap_or(FLOOR_DEPTH_M);
    let above = surface_height(env, at, ahead, (0.0, above_depth), half, buf)?;
    let below = surface_height(env, at - DVec3::Z * h, ahead, (-below_depth, 0.0), half, buf)?;
    Some((above, below))
}

//! Level changes measured as edges between fitted surfaces, with their uncertainty.
//!
//! At a place on the route, looking along the walking direction `d` (across it: `n`), the
//! walk-surface columns of the environment ([`SurfaceEvidence`]) in a rectangle
//! `|u| ≤ REACH_M` along and `|v| ≤ HALF_WIDTH_M` across are split into the part behind
//! (`u < −gap`), the part ahead (`u > gap`) and the strip between.
//!
//! * **Step**: a plane `z = a + g·(u, v)` is fitted to each side ([`LocalPlane`], trimmed
//!   of objects); the step is the offset of the two planes at the edge line, `a_ahead −
//!   a_behind`, and its standard uncertainty `sqrt(se(a_ahead)² + se(a_behind)²)` (the two
//!   fits are independent). It must be **consistent across the walking direction**: the
//!   same offset, within its noise, in each of three strips across; otherwise it is an
//!   uneven surface, not a change of level.
//! * **Ridge** (a threshold): with a wider gap ([`RIDGE_GAP_M`]) the strip between is
//!   compared with the higher of the two side planes, in bins one column long; the ridge is
//!   the run of bins standing above, its height the mean over the bins above 70 % of the
//!   highest, with uncertainty `sqrt(rms²/n + se(floor)²)`. A ridge standing in all three
//!   strips across is a threshold (a level change); one standing in only part of the width
//!   is an object on the floor (relief), reported with its size.
//!
//! What this leaves out, and why it is small here: the edge's position (the fits are
//! extrapolated to the edge line; sampling every column puts the line within half a
//! column of the true edge, and a step's two planes do not depend on it); spatially
//! correlated roughness of a real floor (it shows in the residuals, so in `rms`, but the
//! standard errors assume independent columns: a floor's waviness at the scale of the
//! window is what makes the margin `COVERAGE_K` matter).

use glam::{DVec2, DVec3};
use pointenv::fit::LocalPlane;
use pointenv::{SurfaceColumn, SurfaceEvidence};

use crate::uncertainty::{combine, COVERAGE_K};

/// How far along the walking direction each side reaches from the edge line (m). Chosen:
/// 0.6 m is about a stride's step length (Schwartz 2008: 0.6–0.7 m for adults), the
/// surface a foot meets either side of an edge, and gives ~100 columns of 5 cm per side.
pub const REACH_M: f64 = 0.6;
/// The strip left out either side of a step's edge line (m). Chosen: 0.1 m keeps a mixed
/// column (5 cm) and a 1:2 bevel of up to 13 mm rise (26 mm run, ADA 303.3) out of both
/// fits, with the sampling's half column to spare.
pub const STEP_GAP_M: f64 = 0.1;
/// The strip left out either side for a ridge (m). Chosen: 0.3 m holds a threshold in a
/// 0.3 m wall (the synthetic office's exterior wall) and the mixed columns at its edges.
pub const RIDGE_GAP_M: f64 = 0.3;
/// Half the width across the walking direction that is measured (m). Chosen: 0.3 m, the
/// half width of a walker's path (ADA 403.5.1's 915 mm route less the 0.15 m either side a
/// body sways, and within the narrowest door the office has, 0.75 m).
pub const HALF_WIDTH_M: f64 = 0.3;
/// Strips across the walking direction for the consistency test. Chosen: three strips of
/// 0.2 m are each wider than a shoe (0.1 m) yet hold ~30 columns per side.
const STRIPS: usize = 3;
/// The smallest uncertainty a height is given (m). Chosen: 1 µm, the resolution of a
/// 32-bit float coordinate (PCD, LAS scaled) some 10 m from the origin: an exact surface
/// is measured to it, not to zero.
pub const HEIGHT_RESOLUTION_M: f64 = 1e-6;
/// Fewest columns in a strip's side or a ridge bin for it to count. Chosen: 3.
const MIN_STRIP_COLUMNS: usize = 3;

/// A step measured across an edge line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFit {
    /// Height ahead minus height behind, at the edge line (m).
    pub offset_m: f64,
    /// Its standard uncertainty (m).
    pub uncertainty_m: f64,
    /// The offset in each strip across the walking direction (m), `NaN` where a strip had
    /// too few columns.
    pub strips_m: [f64; STRIPS],
    /// The offset is the same in every strip, within its noise (a change of level across
    /// the walking direction, not an uneven patch).
    pub consistent: bool,
    /// The surface noise of the two fits (pooled residual RMS of column heights, m).
    pub rms_m: f64,
}

/// What stands out of the strip between the two sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RidgeFit {
    /// Mean height above the higher side's plane of the ridge's columns (m).
    pub height_m: f64,
    /// Its standard uncertainty (m).
    pub uncertainty_m: f64,
    /// Where its highest bin lies along the walking direction (m from the place).
    pub at_u_m: f64,
    /// Length along the walking direction (m).
    pub length_m: f64,
    /// Width across the walking direction of the columns standing out (m).
    pub width_m: f64,
    /// Highest column above the floor (m).
    pub top_m: f64,
    /// It stands in every strip across (a threshold); otherwise it is an object (relief).
    pub across_whole_width: bool,
}

/// Both measures at one place, and the profile across the edge for pictures.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeFit {
    /// The place (on the surface) and the walking direction (unit, horizontal).
    pub at: DVec3,
    /// The walking direction.
    pub dir: DVec2,
    /// The step, when both sides had a plane.
    pub step: Option<StepFit>,
    /// The ridge, when the wider sides had planes.
    pub ridge: Option<RidgeFit>,
    /// The measured columns as `(u along, v across, z)`, for a height profile.
    pub columns: Vec<(f64, f64, f64)>,
    /// The two step planes' heights at `u = ±REACH_M` and at the edge line, for drawing:
    /// `[(u, z behind), (u, z ahead)]` pairs at `u = −REACH_M, 0` and `0, REACH_M`.
    pub planes: Option<[(f64, f64); 4]>,
}

/// Measures the surface across the line through `at` perpendicular to `dir`, in the height
/// band `at.z ± band_m`. `buf` is scratch space (reused between calls). `None` when `dir`
/// is not a direction or `at` is not finite.
pub fn fit_edge<E: SurfaceEvidence + ?Sized>(
    env: &E,
    at: DVec3,
    dir: DVec2,
    band_m: f64,
    buf: &mut Vec<SurfaceColumn>,
) -> Option<EdgeFit> {
    let d = dir.try_normalize()?;
    if !at.is_finite() || !(band_m > 0.0) {
        return None;
    }
    let cols = columns_across(env, at, d, band_m, buf);
    let side = |lo, hi| side_of(&cols, lo, hi);
    let behind = LocalPlane::fit(&side(-REACH_M, -STEP_GAP_M));
    let ahead = LocalPlane::fit(&side(STEP_GAP_M, REACH_M));
    let step = match (behind, ahead) {
        (Some(b), Some(a)) => Some(step_fit(&cols, &b, &a)),
        _ => None,
    };
    let planes = match (behind, ahead) {
        (Some(b), Some(a)) => Some([
            (-REACH_M, b.z_at(DVec2::new(-REACH_M, 0.0))),
            (0.0, b.a),
            (0.0, a.a),
            (REACH_M, a.z_at(DVec2::new(REACH_M, 0.0))),
        ]),
        _ => None,
    };
    let rb = LocalPlane::fit(&side(-REACH_M, -RIDGE_GAP_M));
    let ra = LocalPlane::fit(&side(RIDGE_GAP_M, REACH_M));
    let ridge = match (rb, ra) {
        (Some(b), Some(a)) => ridge_fit(&cols, &b, &a, env.column_size().clamp(0.01, 0.5)),
        _ => None,
    };
    Some(EdgeFit { at, dir: d, step, ridge, columns: cols, planes })
}

/// The walk-surface columns within [`REACH_M`] along `d` and [`HALF_WIDTH_M`] across of
/// `at`, in the band `at.z ± band_m`, as `(u along, v across, z)`.
fn columns_across<E: SurfaceEvidence + ?Sized>(
    env: &E,
    at: DVec3,
    d: DVec2,
    band_m: f64,
    buf: &mut Vec<SurfaceColumn>,
) -> Vec<(f64, f64, f64)> {
    let n = d.perp();
    buf.clear();
    let radius = (REACH_M * REACH_M + HALF_WIDTH_M * HALF_WIDTH_M).sqrt();
    env.surface_columns(at.truncate(), radius, at.z - band_m, at.z + band_m, buf);
    buf.iter()
        .map(|c| {
            let r = c.xy - at.truncate();
            (r.dot(d), r.dot(n), c.z)
        })
        .filter(|&(u, v, _)| u.abs() <= REACH_M && v.abs() <= HALF_WIDTH_M)
        .collect()
}

/// The columns with `lo ≤ u ≤ hi`, as plane-fit samples.
fn side_of(cols: &[(f64, f64, f64)], lo: f64, hi: f64) -> Vec<(DVec2, f64)> {
    cols.iter().filter(|c| c.0 >= lo && c.0 <= hi).map(|&(u, v, z)| (DVec2::new(u, v), z)).collect()
}

/// A lip where two surfaces of different slope meet (a ramp run's end against its
/// landing), measured across the line through `at` perpendicular to `dir`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipFit {
    /// Height ahead minus height behind where the surfaces meet (m).
    pub offset_m: f64,
    /// Its standard uncertainty (m).
    pub uncertainty_m: f64,
    /// Where they meet, along `dir` from `at` (m).
    pub junction_m: f64,
}

/// Measures a lip across the line through `at` perpendicular to `dir`: each side's plane
/// (sloped or level) fitted beyond the step gap, as for a step; the junction where the
/// columns between change from fitting the one plane to the other (least absolute
/// misfit); the lip the two planes' offset there. Where the two surfaces only change
/// slope, the planes cross at the junction and the lip is zero: the slopes' difference
/// times the junction's uncertainty (a column over √12, the columns' spacing) joins the
/// fits' standard errors in its uncertainty. `None` without a plane on either side.
pub fn fit_lip<E: SurfaceEvidence + ?Sized>(
    env: &E,
    at: DVec3,
    dir: DVec2,
    band_m: f64,
    buf: &mut Vec<SurfaceColumn>,
) -> Option<LipFit> {
    let d = dir.try_normalize()?;
    if !at.is_finite() || !(band_m > 0.0) {
        return None;
    }
    let cols = columns_across(env, at, d, band_m, buf);
    let behind = LocalPlane::fit(&side_of(&cols, -REACH_M, -STEP_GAP_M))?;
    let ahead = LocalPlane::fit(&side_of(&cols, STEP_GAP_M, REACH_M))?;
    let mut between: Vec<(f64, f64, f64)> =
        cols.iter().copied().filter(|c| c.0.abs() < STEP_GAP_M).collect();
    between.sort_by(|a, b| a.0.total_cmp(&b.0));
    let misfit = |p: &LocalPlane, c: &(f64, f64, f64)| (c.2 - p.z_at(DVec2::new(c.0, c.1))).abs();
    // Junction after the first k columns between: cost = behind's misfit of those, ahead's
    // of the rest.
    let mut cost: f64 = between.iter().map(|c| misfit(&ahead, c)).sum();
    let (mut best, mut best_k) = (cost, 0);
    for (k, c) in between.iter().enumerate() {
        cost += misfit(&behind, c) - misfit(&ahead, c);
        if cost < best {
            (best, best_k) = (cost, k + 1);
        }
    }
    let junction_m = match (best_k.checked_sub(1).map(|k| between[k].0), between.get(best_k)) {
        (Some(a), Some(b)) => 0.5 * (a + b.0),
        (Some(a), None) => 0.5 * (a + STEP_GAP_M),
        (None, Some(b)) => 0.5 * (b.0 - STEP_GAP_M),
        (None, None) => 0.0,
    };
    let uv = DVec2::new(junction_m, 0.0);
    let kink = (ahead.gradient.x - behind.gradient.x).abs() * env.column_size() / 12f64.sqrt();
    Some(LipFit {
        offset_m: ahead.z_at(uv) - behind.z_at(uv),
        uncertainty_m: combine(&[ahead.se_at(uv), behind.se_at(uv), kink, HEIGHT_RESOLUTION_M]),
        junction_m,
    })
}

fn strip_of(v: f64) -> usize {
    let w = 2.0 * HALF_WIDTH_M / STRIPS as f64;
    (((v + HALF_WIDTH_M) / w).floor().max(0.0) as usize).min(STRIPS - 1)
}

fn step_fit(cols: &[(f64, f64, f64)], b: &LocalPlane, a: &LocalPlane) -> StepFit {
    let offset_m = a.a - b.a;
    let uncertainty_m = combine(&[a.se_a_m, b.se_a_m, HEIGHT_RESOLUTION_M]);
    let rms_m = ((a.rms_m.powi(2) + b.rms_m.powi(2)) / 2.0).sqrt();
    // Per strip: each side's plane at the strip's centre line on the edge, corrected by
    // the mean residual of the side's columns in that strip.
    let mut sums = [[(0.0f64, 0usize); 2]; STRIPS];
    for &(u, v, z) in cols {
        let (side, p) = if u <= -STEP_GAP_M {
            (0, b)
        } else if u >= STEP_GAP_M {
            (1, a)
        } else {
            continue;
        };
        let r = z - p.z_at(DVec2::new(u, v));
        // Outliers trimmed by the fit stay out of the strips too.
        if r.abs() > pointenv::fit::TRIM_SIGMAS * p.rms_m.max(1e-6) * 1.5 {
            continue;
        }
        let s = &mut sums[strip_of(v)][side];
        s.0 += r;
        s.1 += 1;
    }
    let w = 2.0 * HALF_WIDTH_M / STRIPS as f64;
    let mut strips_m = [f64::NAN; STRIPS];
    let mut consistent = true;
    for (k, s) in sums.iter().enumerate() {
        let [(rb, nb), (ra, na)] = *s;
        if nb < MIN_STRIP_COLUMNS || na < MIN_STRIP_COLUMNS {
            consistent = false;
            continue;
        }
        let vc = -HALF_WIDTH_M + (k as f64 + 0.5) * w;
        let h = (a.z_at(DVec2::new(0.0, vc)) + ra / na as f64)
            - (b.z_at(DVec2::new(0.0, vc)) + rb / nb as f64);
        strips_m[k] = h;
        // A strip's offset has about STRIPS times the variance of the whole.
        let u_strip = combine(&[
            uncertainty_m * (STRIPS as f64).sqrt(),
            a.rms_m / (na as f64).sqrt(),
            b.rms_m / (nb as f64).sqrt(),
        ]);
        // Chosen: a strip may differ by its own expanded uncertainty plus a quarter of the
        // offset (a slightly skewed edge); more is an uneven patch, not a level change.
        if (h - offset_m).abs() > COVERAGE_K * u_strip + 0.25 * offset_m.abs() {
            consistent = false;
        }
    }
    StepFit { offset_m, uncertainty_m, strips_m, consistent, rms_m }
}

fn ridge_fit(
    cols: &[(f64, f64, f64)],
    b: &LocalPlane,
    a: &LocalPlane,
    column_m: f64,
) -> Option<RidgeFit> {
    let bins = ((2.0 * RIDGE_GAP_M) / column_m).ceil().max(1.0) as usize;
    let bin_of = |u: f64| (((u + RIDGE_GAP_M) / column_m).floor().max(0.0) as usize).min(bins - 1);
    // (u, v, residual above the higher floor) of the strip's columns.
    let mid: Vec<(f64, f64, f64)> = cols
        .iter()
        .filter(|c| c.0.abs() < RIDGE_GAP_M)
        .map(|&(u, v, z)| {
            let uv = DVec2::new(u, v);
            (u, v, z - b.z_at(uv).max(a.z_at(uv)))
        })
        .collect();
    let mut sum = vec![(0.0f64, 0usize); bins];
    for &(u, _, r) in &mid {
        let s = &mut sum[bin_of(u)];
        s.0 += r;
        s.1 += 1;
    }
    let mean: Vec<f64> = sum
        .iter()
        .map(|&(s, n)| if n >= MIN_STRIP_COLUMNS { s / n as f64 } else { f64::NAN })
        .collect();
    let (top_bin, top) = mean
        .iter()
        .enumerate()
        .filter(|(_, m)| m.is_finite())
        .max_by(|x, y| x.1.total_cmp(y.1))
        .map(|(i, &m)| (i, m))?;
    if !(top > 0.0) {
        return None;
    }
    // The ridge: the run of bins around the top standing above half of it.
    let (mut lo, mut hi) = (top_bin, top_bin);
    while lo > 0 && mean[lo - 1] > 0.5 * top {
        lo -= 1;
    }
    while hi + 1 < bins && mean[hi + 1] > 0.5 * top {
        hi += 1;
    }
    // Chosen: the bins above 70 % of the highest make the height, so that the mixed
    // columns at a threshold's two edges do not pull it down.
    let core: Vec<usize> = (lo..=hi).filter(|&k| mean[k] >= 0.7 * top).collect();
    let in_core = |u: f64| core.contains(&bin_of(u));
    let pts: Vec<&(f64, f64, f64)> = mid.iter().filter(|c| in_core(c.0)).collect();
    if pts.is_empty() {
        return None;
    }
    let height_m = pts.iter().map(|c| c.2).sum::<f64>() / pts.len() as f64;
    let floor = if b.a >= a.a { b } else { a };
    let rms = ((a.rms_m.powi(2) + b.rms_m.powi(2)) / 2.0).sqrt();
    let uncertainty_m =
        combine(&[rms / (pts.len() as f64).sqrt(), floor.se_a_m, HEIGHT_RESOLUTION_M]);
    // Across: the core's mean per strip, and the width of the columns standing out.
    let mut strip = [(0.0f64, 0usize); STRIPS];
    let mut vs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut top_m = 0.0f64;
    for c in &pts {
        let s = &mut strip[strip_of(c.1)];
        s.0 += c.2;
        s.1 += 1;
        if c.2 > 0.5 * top {
            vs = (vs.0.min(c.1), vs.1.max(c.1));
        }
        top_m = top_m.max(c.2);
    }
    // Every strip must stand at least half as high as the whole ridge (chosen: a
    // threshold is one height across the door; an object stands in part of it).
    let across_whole_width =
        strip.iter().all(|&(s, n)| n >= 1 && s / n as f64 > 0.5 * height_m.max(0.0));
    Some(RidgeFit {
        height_m,
        uncertainty_m,
        at_u_m: -RIDGE_GAP_M + (top_bin as f64 + 0.5) * column_m,
        length_m: (hi - lo + 1) as f64 * column_m,
        width_m: if vs.1 >= vs.0 { vs.1 - vs.0 + column_m } else { 0.0 },
        top_m,
        across_whole_width,
    })
}

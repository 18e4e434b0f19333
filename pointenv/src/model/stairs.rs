//! Stair detection: chains of level regions, each one riser above the last.
//!
//! Two level regions meeting on the plan with a jump in height between them are joined by
//! a riser, pointing from the lower to the upper. A stair is a chain of such risers, all in
//! one direction, from a floor (or landing) through tread-sized regions to another floor:
//! a desk or a low table beside a floor is no stair, as no chain goes on from its top to
//! a surface one can walk away on.

use glam::{DVec2, DVec3};

use super::contacts::{median, quantile, Contact, Contacts};
use super::features::{Segment, Stair};
use super::EnvironmentModel;
use crate::query::RegionId;

/// Lowest riser (m): lower level changes are thresholds or kerbs, not steps of a stair.
const MIN_RISER_M: f64 = 0.05;
/// Highest riser (m): higher level changes are no step anyone climbs (building codes stop
/// well below; 0.30 m leaves room for odd old stairs).
const MAX_RISER_M: f64 = 0.30;
/// Steepest fitted tilt of a tread or floor (degrees): a tread holds few points, and its
/// fitted plane may tilt by a few degrees from scanner noise alone; ramps are told apart
/// by their length, not only their slope.
const MAX_TREAD_TILT_DEG: f64 = 5.0;
/// Deepest tread (m), in the walking direction: goings in use run to 0.45 m (0.50 m in the
/// synthetic buildings' range); a deeper level surface is a landing or a floor.
const MAX_TREAD_DEPTH_M: f64 = 0.6;
/// Shortest contact along a riser (m): half the narrowest stair (0.6 m), so that a
/// sparsely scanned tread still counts.
const MIN_RISER_CONTACT_M: f64 = 0.3;
/// Largest angle between a riser and the flight's direction: the risers of one straight
/// flight are parallel (a winder turns by less per step).
const MAX_TURN_DEG: f64 = 30.0;
/// Heights are medians of a surface's points within this many columns of the riser.
const HEIGHT_REACH: i64 = 3;
/// Riser face points lie within this many columns of the contact.
const FACE_REACH: i64 = 1;
/// Riser face points are taken away from both treads, in the middle of the riser: this
/// fraction of the riser is left out at each end (tread and nosing voxels).
const FACE_MARGIN: f64 = 0.2;
/// Riser face points face along the flight: |n·d| at least this (cos 45°), which leaves
/// out the parapets and walls beside the stair.
const FACE_MIN_ALIGN: f64 = 0.7;
/// Fewest face points for the riser's position from the face, and for its direction.
const MIN_FACE_POINTS: usize = 5;
/// Quantiles of the points' spread taken as a surface's extent (robust to stray points).
const EXTENT_QUANTILES: (f64, f64) = (0.01, 0.99);
/// Longest chain followed (risers): against loops in odd data.
const MAX_RISERS: usize = 200;

/// A riser between two level regions.
#[derive(Debug, Clone)]
struct Riser {
    lower: RegionId,
    upper: RegionId,
    z_lower: f64,
    z_upper: f64,
    /// Unit direction from the lower to the upper region, on the plan.
    dir: DVec2,
    contact: Contact,
}

impl Riser {
    fn height(&self) -> f64 {
        self.z_upper - self.z_lower
    }
}

/// The stairs of the model.
pub(crate) fn find(model: &EnvironmentModel, contacts: &Contacts) -> Vec<Stair> {
    let risers = risers(model, contacts);
    let mut up: Vec<Vec<usize>> = vec![Vec::new(); model.regions.len()];
    for (k, r) in risers.iter().enumerate() {
        up[r.lower as usize].push(k);
    }
    let mut stairs: Vec<Stair> = Vec::new();
    for first in &risers {
        if is_tread(model, first.lower, first.dir) || !is_tread(model, first.upper, first.dir) {
            continue;
        }
        let Some(chain) = follow(model, &risers, &up, first) else { continue };
        if stairs.iter().any(|s| s.treads.iter().any(|t| chain.iter().any(|r| r.upper == *t))) {
            continue;
        }
        if let Some(mut stair) = measure(model, &chain) {
            stair.id = stairs.len();
            stairs.push(stair);
        }
    }
    stairs
}

/// Every riser between two level regions.
fn risers(model: &EnvironmentModel, contacts: &Contacts) -> Vec<Riser> {
    let level = |r: RegionId| {
        model.regions.get(r as usize).is_some_and(|g| g.slope_deg < MAX_TREAD_TILT_DEG)
    };
    let mut out = Vec::new();
    for a in 0..model.regions.len() as RegionId {
        if !level(a) {
            continue;
        }
        for &b in contacts.neighbours(a) {
            if b < a || !level(b) {
                continue;
            }
            let Some(contact) = contacts.between(a, b) else { continue };
            let height = |r: RegionId, side_b: bool| {
                let mut z: Vec<f64> = model
                    .region_points_near(r, &contact.columns(side_b), HEIGHT_REACH)
                    .iter()
                    .map(|p| p.z)
                    .collect();
                median(&mut z)
            };
            let (Some(za), Some(zb)) = (height(a, false), height(b, true)) else { continue };
            let dz = (zb - za).abs();
            if !(MIN_RISER_M..=MAX_RISER_M).contains(&dz) {
                continue;
            }
            let (lower, upper, z_lower, z_upper, contact) = if za < zb {
                (a, b, za, zb, contact)
            } else {
                let flipped = contacts.between(b, a).unwrap_or_default();
                (b, a, zb, za, flipped)
            };
            let along = contact.columns(true).len() as f64 * model.grid.size;
            let offset = contact.offset_sum();
            if along < MIN_RISER_CONTACT_M || offset.length() < 1e-9 {
                continue;
            }
            out.push(Riser { lower, upper, z_lower, z_upper, dir: offset.normalize(), contact });
        }
    }
    out
}

/// A region's extent along `dir` from its own points (m): the spread between the given
/// quantiles, plus a voxel (the points are voxel centroids, half a voxel inside each edge).
fn extent_along(
    model: &EnvironmentModel,
    region: RegionId,
    dir: DVec2,
    quantiles: (f64, f64),
) -> Option<(f64, f64)> {
    let r = model.regions.get(region as usize)?;
    let mut s: Vec<f64> =
        r.points.iter().map(|&i| model.q[i as usize].truncate().dot(dir)).collect();
    let lo = quantile(&mut s, quantiles.0)?;
    let hi = quantile(&mut s, quantiles.1)?;
    let half = model.grid.size * 0.5;
    Some((lo - half, hi + half))
}

/// Whether a region is tread-sized in the walking direction `dir`.
fn is_tread(model: &EnvironmentModel, region: RegionId, dir: DVec2) -> bool {
    extent_along(model, region, dir, EXTENT_QUANTILES)
        .is_some_and(|(lo, hi)| hi - lo <= MAX_TREAD_DEPTH_M)
}

/// The chain of risers from `first` up to a surface that is not a tread, or `None` when it
/// ends on a tread (a furniture top) or turns.
fn follow(
    model: &EnvironmentModel,
    risers: &[Riser],
    up: &[Vec<usize>],
    first: &Riser,
) -> Option<Vec<Riser>> {
    let cos_turn = MAX_TURN_DEG.to_radians().cos();
    let dir = first.dir;
    let mut chain = vec![first.clone()];
    let mut at = first.upper;
    while chain.len() < MAX_RISERS {
        let next = up[at as usize]
            .iter()
            .map(|&k| &risers[k])
            .filter(|r| r.dir.dot(dir) >= cos_turn && chain.iter().all(|c| c.lower != r.upper))
            .max_by_key(|r| r.contact.pairs.len())?;
        chain.push(next.clone());
        at = next.upper;
        if !is_tread(model, at, dir) {
            return Some(chain);
        }
    }
    None
}

/// The stair's figures from its chain of risers (bottom first).
fn measure(model: &EnvironmentModel, chain: &[Riser]) -> Option<Stair> {
    let seed_dir = chain
        .iter()
        .fold(DVec2::ZERO, |acc, r| acc + r.dir * r.contact.pairs.len() as f64)
        .try_normalize()?;
    // The faces of the risers: their points, in the middle of each riser's height.
    let faces: Vec<Vec<DVec3>> = chain
        .iter()
        .map(|r| {
            let mut cols = r.contact.columns(false);
            cols.extend(r.contact.columns(true));
            let m = FACE_MARGIN * r.height();
            model
                .face_points_near(&cols, FACE_REACH, r.z_lower + m, r.z_upper - m)
                .into_iter()
                .filter(|(_, n)| n.truncate().dot(seed_dir).abs() >= FACE_MIN_ALIGN)
                .map(|(p, _)| p)
                .collect()
        })
        .collect();
    let dir = faces
        .iter()
        .filter_map(|f| face_normal(f, seed_dir))
        .fold(DVec2::ZERO, |acc, n| acc + n)
        .try_normalize()
        .unwrap_or(seed_dir);
    let across = dir.perp();
    // Each riser's position along the flight: its face's median, or, without a face seen,
    // half way between the columns on both sides of the contact.
    let positions: Vec<f64> = chain
        .iter()
        .zip(&faces)
        .map(|(r, f)| {
            let mut s: Vec<f64> = f.iter().map(|p| p.truncate().dot(dir)).collect();
            if s.len() >= MIN_FACE_POINTS {
                median(&mut s)
            } else {
                let mean = |side_b| {
                    let c = r.contact.columns(side_b);
                    let sum: f64 =
                        c.iter().map(|&(x, y)| model.grid.column_centre(x, y).dot(dir)).sum();
                    sum / c.len().max(1) as f64
                };
                Some((mean(false) + mean(true)) * 0.5)
            }
        })
        .collect::<Option<_>>()?;
    let goings: Vec<f64> = positions.windows(2).map(|w| w[1] - w[0]).collect();
    if goings.iter().any(|&g| g <= model.grid.size) {
        return None;
    }
    // Width: each tread's extent across the flight, with its riser's face (a sparse
    // tread's points may not reach both sides). All points, no quantiles: a tread's points
    // end at its parapets, and the riser's face points face along the flight.
    let treads: Vec<RegionId> = chain[1..].iter().map(|r| r.lower).collect();
    let across_extent = |k: usize| {
        let own = extent_along(model, treads[k], across, (0.0, 1.0));
        let face = faces[k]
            .iter()
            .map(|p| p.truncate().dot(across))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| (lo.min(s), hi.max(s)));
        match own {
            Some((lo, hi)) => (lo.min(face.0), hi.max(face.1)),
            None if face.0 <= face.1 => face,
            None => (0.0, 0.0),
        }
    };
    let extents: Vec<(f64, f64)> = (0..treads.len()).map(across_extent).collect();
    // The median tread's width: a sparse tread's points may not reach both sides.
    let mut widths: Vec<f64> = extents.iter().map(|e| e.1 - e.0).collect();
    let width = median(&mut widths).unwrap_or(0.0);
    let nosings = chain
        .iter()
        .zip(&positions)
        .enumerate()
        .map(|(k, (r, &s))| {
            // The nosing spans the surface above: the tread's extent, the top's as the
            // tread below it.
            let (lo, hi) = extents[k.min(extents.len() - 1)];
            let at = |t: f64| {
                let xy = dir * s + across * t;
                DVec3::new(xy.x, xy.y, r.z_upper)
            };
            Segment { a: at(lo), b: at(hi) }
        })
        .collect();
    Some(Stair {
        id: 0,
        bottom: chain[0].lower,
        top: chain[chain.len() - 1].upper,
        treads,
        riser_heights_m: chain.iter().map(Riser::height).collect(),
        goings_m: goings,
        width_m: width,
        direction: dir,
        nosings,
    })
}

/// The horizontal normal of a riser face (sign along `towards`): the minor axis of its
/// points' spread on the plan, when they spread along a line.
fn face_normal(points: &[DVec3], towards: DVec2) -> Option<DVec2> {
    // The face is a line on the plan when its spread along is this many times across.
    const MIN_ELONGATION: f64 = 10.0;
    if points.len() < MIN_FACE_POINTS {
        return None;
    }
    let n = points.len() as f64;
    let mean = points.iter().fold(DVec2::ZERO, |a, p| a + p.truncate()) / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let d = p.truncate() - mean;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    // Eigen-decomposition of the 2 × 2 covariance.
    let tr = sxx + syy;
    let det = sxx * syy - sxy * sxy;
    let disc = (tr * tr * 0.25 - det).max(0.0).sqrt();
    let (major, minor) = (tr * 0.5 + disc, tr * 0.5 - disc);
    if major <= 0.0 || minor * MIN_ELONGATION * MIN_ELONGATION > major {
        return None;
    }
    // Eigenvector of the minor eigenvalue.
    let v = if sxy.abs() > 1e-12 {
        DVec2::new(minor - syy, sxy)
    } else if sxx < syy {
        DVec2::X
    } else {
        DVec2::Y
    };
    let v = v.try_normalize()?;
    Some(if v.dot(towards) < 0.0 { -v } else { v })
}

//! Ramp detection: sloped regions with the level surfaces they join at both ends.
//!
//! A run is a sloped region that meets a level region flush at its low end and another at
//! its high end (its landings). Runs are chained where one's high landing is the next
//! one's low landing: a switchback ramp is run, landing, run, landing, ...

use glam::{DVec2, DVec3};

use super::contacts::{median, quantile, Contacts};
use super::features::{Landing, Ramp, RampRun, Segment};
use super::EnvironmentModel;
use crate::query::RegionId;

/// Gentlest running slope of a ramp (degrees): below it a surface is level (a floor laid to
/// fall for drainage is about 1°; ISO 21542 calls a walk steeper than 1:20, 2.9°, a ramp).
const MIN_RAMP_DEG: f64 = 2.0;
/// A ramp's fitted slope may exceed the model's `max_slope_deg` by this much (degrees):
/// the points are taken by their normals, the slope is that of the fitted plane.
const SLOPE_MARGIN_DEG: f64 = 2.0;
/// Smallest run (m²): smaller sloped patches are the bevel of a threshold or noise.
const MIN_RUN_AREA_M2: f64 = 0.25;
/// Largest height difference (m) between a run's plane and a landing where they meet:
/// a ramp meets its landings flush; more is a step (the model's step tolerance is 0.03 m,
/// doubled for the plane's error at its end).
const MAX_LANDING_DZ: f64 = 0.06;
/// A landing lies off the run's end, not its side: the contact's direction from the run
/// is within about 60° of the uphill or downhill direction (cos 60° = 0.5).
const MIN_END_ALIGN: f64 = 0.5;
/// A landing's height is the median of its points in a band beside the run: farther than
/// `SEAM_REACH` columns from it and at most `HEIGHT_REACH`.
const SEAM_REACH: i64 = 2;
const HEIGHT_REACH: i64 = 8;
/// Smallest rise of a run (m): less is no ramp to speak of.
const MIN_RISE_M: f64 = 0.02;
/// Quantiles of the points' spread taken as a surface's extent.
const EXTENT_QUANTILES: (f64, f64) = (0.01, 0.99);

/// One run with the regions at its ends.
#[derive(Debug, Clone)]
struct Run {
    run: RampRun,
    low: RegionId,
    high: RegionId,
    z_low: f64,
    z_high: f64,
}

/// Sloped regions whose gradients differ by less than this (rise over run, about 1.1°) and
/// that meet flush are pieces of one run (the tolerance of bridging's own merge test).
const MAX_GRADIENT_DIFFERENCE: f64 = 0.02;
/// Pieces of one run meet within this height (m): the model's default step tolerance.
const MAX_SEAM_DZ: f64 = 0.03;
/// The run's plane is refitted without the points farther than this from it (m): twice
/// the model's plane tolerance halved, i.e. what region growing lets a plane hold.
const TRIM_M: f64 = 0.02;

/// The ramps of the model.
pub(crate) fn find(model: &EnvironmentModel, contacts: &Contacts) -> Vec<Ramp> {
    let runs: Vec<Run> =
        pieces(model, contacts).iter().filter_map(|g| run_of(model, contacts, g)).collect();
    let mut used = vec![false; runs.len()];
    let mut ramps = Vec::new();
    for start in 0..runs.len() {
        // A ramp starts at a run whose low landing no other run arrives at.
        if used[start] || runs.iter().any(|r| r.high == runs[start].low) {
            continue;
        }
        let mut chain = vec![start];
        used[start] = true;
        while let Some(next) =
            (0..runs.len()).find(|&k| !used[k] && runs[k].low == runs[chain[chain.len() - 1]].high)
        {
            used[next] = true;
            chain.push(next);
        }
        ramps.push(assemble(model, &runs, &chain, ramps.len()));
    }
    // Runs left over form loops (odd data): each its own ramp, so that none is lost.
    for k in 0..runs.len() {
        if !used[k] {
            ramps.push(assemble(model, &runs, &[k], ramps.len()));
        }
    }
    ramps
}

/// The sloped regions grouped into runs: pieces on one plane that meet flush.
fn pieces(model: &EnvironmentModel, contacts: &Contacts) -> Vec<Vec<RegionId>> {
    let max_deg = model.params.max_slope_deg + SLOPE_MARGIN_DEG;
    let sloped = |r: RegionId| {
        model
            .regions
            .get(r as usize)
            .is_some_and(|g| (MIN_RAMP_DEG..=max_deg).contains(&g.slope_deg))
    };
    let n = model.regions.len();
    let mut union = super::bridge::Union::new(n);
    for a in 0..n as RegionId {
        if !sloped(a) {
            continue;
        }
        for &b in contacts.neighbours(a) {
            if b < a || !sloped(b) {
                continue;
            }
            let (ra, rb) = (&model.regions[a as usize], &model.regions[b as usize]);
            if (ra.gradient - rb.gradient).length() > MAX_GRADIENT_DIFFERENCE {
                continue;
            }
            let Some(c) = contacts.between(a, b) else { continue };
            let cols = c.columns(false);
            let centre = centre_of(model, &cols);
            if (ra.plane_z(centre.x, centre.y) - rb.plane_z(centre.x, centre.y)).abs()
                <= MAX_SEAM_DZ
            {
                union.join(a, b);
            }
        }
    }
    // Pieces that do not touch (a sparsely scanned run, split where its points thin out):
    // one tilt, one plane where they come closest, within the bridging gap of each other.
    let tilted: Vec<RegionId> = (0..n as RegionId).filter(|&r| sloped(r)).collect();
    for (i, &a) in tilted.iter().enumerate() {
        for &b in &tilted[i + 1..] {
            let (ra, rb) = (&model.regions[a as usize], &model.regions[b as usize]);
            if (ra.gradient - rb.gradient).length() > MAX_GRADIENT_DIFFERENCE {
                continue;
            }
            let Some((pa, pb)) = closest_in_bounds(ra.bounds, rb.bounds) else { continue };
            if pa.distance(pb) > model.params.bridge_gap_m {
                continue;
            }
            let at = (pa + pb) * 0.5;
            if (ra.plane_z(at.x, at.y) - rb.plane_z(at.x, at.y)).abs() <= MAX_SEAM_DZ {
                union.join(a, b);
            }
        }
    }
    let mut groups: Vec<Vec<RegionId>> = vec![Vec::new(); n];
    for a in 0..n as RegionId {
        if sloped(a) {
            groups[union.find(a) as usize].push(a);
        }
    }
    groups
        .into_iter()
        .filter(|g| {
            g.iter().map(|&r| model.regions[r as usize].area_m2).sum::<f64>() >= MIN_RUN_AREA_M2
        })
        .collect()
}

/// The closest points of two axis-aligned rectangles `(min, max)` (the same point twice
/// where they overlap, then the middle of the overlap).
fn closest_in_bounds(a: (DVec2, DVec2), b: (DVec2, DVec2)) -> Option<(DVec2, DVec2)> {
    let axis = |a0: f64, a1: f64, b0: f64, b1: f64| -> (f64, f64) {
        if a1 < b0 {
            (a1, b0)
        } else if b1 < a0 {
            (a0, b1)
        } else {
            let m = (a0.max(b0) + a1.min(b1)) * 0.5;
            (m, m)
        }
    };
    if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
        return None;
    }
    let (xa, xb) = axis(a.0.x, a.1.x, b.0.x, b.1.x);
    let (ya, yb) = axis(a.0.y, a.1.y, b.0.y, b.1.y);
    Some((DVec2::new(xa, ya), DVec2::new(xb, yb)))
}

fn centre_of(model: &EnvironmentModel, cols: &[(u64, u64)]) -> DVec2 {
    cols.iter().fold(DVec2::ZERO, |a, &(x, y)| a + model.grid.column_centre(x, y))
        / cols.len().max(1) as f64
}

/// A plane `z = z0 + g·(xy − origin)` fitted to points by least squares, refitted without
/// the points far from the previous fit, down to [`TRIM_M`] (stray layers at the seams).
fn robust_plane(points: &[DVec3]) -> Option<(DVec3, DVec2)> {
    let fit = |pts: &mut dyn Iterator<Item = DVec3>| -> Option<(DVec3, DVec2)> {
        let pts: Vec<DVec3> = pts.collect();
        if pts.len() < 3 {
            return None;
        }
        let o = pts.iter().fold(DVec3::ZERO, |a, p| a + *p) / pts.len() as f64;
        let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for p in &pts {
            let d = *p - o;
            sxx += d.x * d.x;
            sxy += d.x * d.y;
            syy += d.y * d.y;
            sxz += d.x * d.z;
            syz += d.y * d.z;
        }
        let det = sxx * syy - sxy * sxy;
        if det.abs() < 1e-12 {
            return None;
        }
        let g = DVec2::new((sxz * syy - syz * sxy) / det, (syz * sxx - sxz * sxy) / det);
        Some((o, g))
    };
    let mut best = fit(&mut points.iter().copied())?;
    // Trim in stages, so that a first fit pulled by many stray points (a strip of floor
    // beside the run's foot) does not keep them.
    for trim in [4.0 * TRIM_M, 2.0 * TRIM_M, TRIM_M] {
        let (o, g) = best;
        let z = |p: &DVec3| o.z + g.dot(p.truncate() - o.truncate());
        match fit(&mut points.iter().copied().filter(|p| (p.z - z(p)).abs() <= trim)) {
            Some(f) => best = f,
            None => break,
        }
    }
    Some(best)
}

/// The run of a group of sloped regions, when a landing meets it flush at both ends.
fn run_of(model: &EnvironmentModel, contacts: &Contacts, group: &[RegionId]) -> Option<Run> {
    let points: Vec<DVec3> = group
        .iter()
        .flat_map(|&r| model.regions[r as usize].points.iter().map(|&i| model.q[i as usize]))
        .collect();
    let (origin, gradient) = robust_plane(&points)?;
    let plane_z = |xy: DVec2| origin.z + gradient.dot(xy - origin.truncate());
    let uphill = gradient.try_normalize()?;
    // The landing at each end: the level region with the longest flush contact.
    let mut ends: Vec<(bool, usize, RegionId, f64, DVec2)> = Vec::new();
    for &m in group {
        for &other in contacts.neighbours(m) {
            let Some(o) = model.regions.get(other as usize) else { continue };
            if o.slope_deg >= MIN_RAMP_DEG {
                continue;
            }
            let Some(contact) = contacts.between(m, other) else { continue };
            // The landing's height beside the seam, not at it: layers at the seam may be
            // the run's foot, taken by the landing within its plane tolerance.
            let band_z = |cols: &[(u64, u64)]| {
                let mut z: Vec<f64> = model
                    .region_points_in_band(other, cols, SEAM_REACH, HEIGHT_REACH)
                    .iter()
                    .map(|p| p.z)
                    .collect();
                median(&mut z)
            };
            let Some(z) = band_z(&contact.columns(true)) else { continue };
            // Only where the run meets it flush: a run's bridged columns may lie beside a
            // landing far from the run's end, where its plane is well above or below.
            let flush: Vec<_> = contact
                .pairs
                .iter()
                .copied()
                .filter(|&(p, _)| {
                    (plane_z(model.grid.column_centre(p.0, p.1)) - z).abs() <= MAX_LANDING_DZ
                })
                .collect();
            let flush = super::contacts::Contact { pairs: flush };
            let Some(side) = flush.offset_sum().try_normalize() else { continue };
            let cols = flush.columns(true);
            let Some(z) = band_z(&cols) else { continue };
            let centre = centre_of(model, &cols);
            if (plane_z(centre) - z).abs() > MAX_LANDING_DZ {
                continue;
            }
            let align = side.dot(uphill);
            if align.abs() < MIN_END_ALIGN {
                continue;
            }
            ends.push((align > 0.0, flush.pairs.len(), other, z, centre));
        }
    }
    let best = |high: bool| {
        ends.iter().filter(|e| e.0 == high).max_by_key(|e| e.1).map(|e| (e.2, e.3, e.4))
    };
    let (low, high) = match (best(false), best(true)) {
        (Some(l), Some(h)) => (l, h),
        (Some(l), None) => (l, distant_landing(model, group, &points, origin, gradient, true)?),
        (None, Some(h)) => (distant_landing(model, group, &points, origin, gradient, false)?, h),
        (None, None) => return None,
    };
    let ((low, z_low, at_low), (high, z_high, at_high)) = (low, high);
    let rise = z_high - z_low;
    if rise < MIN_RISE_M {
        return None;
    }
    // Running direction: from the middle of the low end to the middle of the high end.
    let dir = (at_high - at_low).try_normalize().unwrap_or(uphill);
    let across = dir.perp();
    let running = gradient.dot(dir);
    if running <= 0.0 {
        return None;
    }
    // The ends, on the run's centre line: where its plane reaches each landing's height.
    let s_low = origin.truncate().dot(dir) + (z_low - origin.z) / running;
    let s_high = origin.truncate().dot(dir) + (z_high - origin.z) / running;
    let mut a: Vec<f64> = points.iter().map(|p| p.truncate().dot(across)).collect();
    let half = model.grid.size * 0.5;
    let a_lo = quantile(&mut a, EXTENT_QUANTILES.0)? - half;
    let a_hi = quantile(&mut a, EXTENT_QUANTILES.1)? + half;
    let edge = |s: f64, z: f64| {
        let p = |t: f64| (dir * s + across * t).extend(z);
        Segment { a: p(a_lo), b: p(a_hi) }
    };
    let mut regions = group.to_vec();
    regions.sort_by(|x, y| {
        model.regions[*y as usize].area_m2.total_cmp(&model.regions[*x as usize].area_m2)
    });
    Some(Run {
        run: RampRun {
            region: regions[0],
            regions,
            slope_deg: running.atan().to_degrees(),
            cross_slope_deg: gradient.dot(across).abs().atan().to_degrees(),
            rise_m: rise,
            length_m: s_high - s_low,
            width_m: a_hi - a_lo,
            direction: dir,
            low_end: edge(s_low, z_low),
            high_end: edge(s_high, z_high),
        },
        low,
        high,
        z_low,
        z_high,
    })
}

/// The landing at one end of a run that touches none there (a blind spot between them):
/// the level region whose footprint comes within the bridging gap of where the run's plane,
/// carried on past its last points along its centre line, reaches that region's height.
fn distant_landing(
    model: &EnvironmentModel,
    group: &[RegionId],
    points: &[DVec3],
    origin: DVec3,
    gradient: DVec2,
    high: bool,
) -> Option<(RegionId, f64, DVec2)> {
    let uphill = gradient.try_normalize()?;
    let across = uphill.perp();
    let slope = gradient.length();
    let mut s: Vec<f64> = points.iter().map(|p| p.truncate().dot(uphill)).collect();
    let mut a: Vec<f64> = points.iter().map(|p| p.truncate().dot(across)).collect();
    let (s_lo, s_hi) = (quantile(&mut s, 0.0)?, quantile(&mut s, 1.0)?);
    let mid = median(&mut a)?;
    let o = origin.truncate().dot(uphill);
    let gap = model.params.bridge_gap_m;
    let mut best: Option<(f64, RegionId, f64, DVec2)> = None;
    for (id, r) in model.regions.iter().enumerate() {
        let id = id as RegionId;
        if r.slope_deg >= MIN_RAMP_DEG || group.contains(&id) {
            continue;
        }
        // Where the plane reaches the region's height, on the run's centre line: beyond the
        // run's last points on this end, by no more than the gap.
        let s_end = o + (r.height_m - origin.z) / slope;
        let beyond = if high { s_end - s_hi } else { s_lo - s_end };
        if !(-model.grid.size..=gap).contains(&beyond) {
            continue;
        }
        let end = uphill * s_end + across * mid;
        let (lo, hi) = r.bounds;
        if end.x < lo.x - gap || end.x > hi.x + gap || end.y < lo.y - gap || end.y > hi.y + gap {
            continue;
        }
        // The nearest footprint column on the far side of the end.
        let near = model
            .region_footprint(id)
            .filter(|c| (c - end).dot(uphill) * if high { 1.0 } else { -1.0 } >= 0.0)
            .map(|c| c.distance(end))
            .fold(f64::INFINITY, f64::min);
        if near <= gap && best.is_none_or(|b| near < b.0) {
            best = Some((near, id, r.height_m, end));
        }
    }
    best.map(|(_, id, z, at)| (id, z, at))
}

/// A region's extent along `dir` from its own points: robust quantiles, widened by half a
/// voxel each side (the points are voxel centroids).
fn extent(model: &EnvironmentModel, region: RegionId, dir: DVec2) -> Option<(f64, f64)> {
    let r = model.regions.get(region as usize)?;
    let mut s: Vec<f64> =
        r.points.iter().map(|&i| model.q[i as usize].truncate().dot(dir)).collect();
    let lo = quantile(&mut s, EXTENT_QUANTILES.0)?;
    let hi = quantile(&mut s, EXTENT_QUANTILES.1)?;
    let half = model.grid.size * 0.5;
    Some((lo - half, hi + half))
}

/// The far boundary of landing `region` seen from a run's end at `s_end` along `dir`, in
/// the band `a_lo..a_hi` across: the face of the wall or guard that bounds it, from the
/// points standing on its edge, else the edge of its footprint (bridged columns included).
/// `sign` is 1 looking along `dir`, −1 looking back.
fn far_boundary(
    model: &EnvironmentModel,
    region: RegionId,
    dir: DVec2,
    s_end: f64,
    (a_lo, a_hi): (f64, f64),
    sign: f64,
) -> Option<f64> {
    let across = dir.perp();
    let half = model.grid.size * 0.5;
    let z = model.regions.get(region as usize)?.height_m;
    let edge = model
        .region_footprint(region)
        .filter(|c| (a_lo..=a_hi).contains(&c.dot(across)))
        .map(|c| sign * (c.dot(dir) - s_end))
        .filter(|&d| d >= 0.0)
        .fold(f64::NEG_INFINITY, f64::max);
    if !edge.is_finite() {
        return None;
    }
    let edge = edge + half;
    // Points of a wall just past the edge, between foot and head height above the landing.
    let p = &model.params;
    let centre = |d: f64| dir * (s_end + sign * d);
    let (lo, hi) = (centre(edge - FACE_SEARCH_M.0), centre(edge + FACE_SEARCH_M.1));
    let (ca, cb) = (across * a_lo, across * a_hi);
    let min = lo.min(hi) + ca.min(cb);
    let max = lo.max(hi) + ca.max(cb);
    let mut face: Vec<f64> = Vec::new();
    let (Some((x0, y0)), Some((x1, y1))) =
        (model.grid.column_of(min.x, min.y), model.grid.column_of(max.x, max.y))
    else {
        return Some(edge);
    };
    for ix in x0..=x1 {
        for iy in y0..=y1 {
            for q in &model.q[model.columns.run(ix, iy)] {
                if q.z < z + p.foot_height_m || q.z > z + p.head_height_m {
                    continue;
                }
                let (d, a) = (sign * (q.truncate().dot(dir) - s_end), q.truncate().dot(across));
                if (a_lo..=a_hi).contains(&a)
                    && (edge - FACE_SEARCH_M.0..=edge + FACE_SEARCH_M.1).contains(&d)
                {
                    face.push(d);
                }
            }
        }
    }
    const MIN_FACE_POINTS: usize = 10;
    if face.len() < MIN_FACE_POINTS {
        return Some(edge);
    }
    // The nearest face: a guard or wall shows two faces, its near one first; a few points
    // before it (a post, a stray) are passed over by taking a low quantile, not the least.
    let near = quantile(&mut face, NEAR_FACE_QUANTILE)?;
    let mut at: Vec<f64> = face.into_iter().filter(|d| (d - near).abs() <= FACE_M).collect();
    median(&mut at).or(Some(edge))
}

/// Where a landing's far boundary is looked for, around its footprint's edge (m): short of
/// it, a bridged footprint overshoots the wall; past it, a sparse one stops short of it.
const FACE_SEARCH_M: (f64, f64) = (0.15, 0.3);
/// The low quantile of the wall points' distances taken as its near face, and the band
/// around it whose median is the face (m).
const NEAR_FACE_QUANTILE: f64 = 0.1;
const FACE_M: f64 = 0.04;

/// A ramp from a chain of runs. Landings are the first run's low surface and each run's
/// high surface. A landing's length is its clear length in the direction of travel of the
/// run arriving at it, from that run's high end (where the run's plane meets the landing's
/// height: exact for a planar run meeting a flat landing, where the scanned points may stop
/// short) to the next run's low end when that one goes on the same way, else to the
/// landing's far boundary (the wall or guard bounding it, or its footprint's edge); the
/// bottom surface's, back from the first run's low end. Measured from the run's end, not
/// across the landing's own extent: a landing may hold a strip of the runs' feet.
fn assemble(model: &EnvironmentModel, runs: &[Run], chain: &[usize], id: usize) -> Ramp {
    let first = &runs[chain[0]];
    let mut landings = Vec::with_capacity(chain.len() + 1);
    let band = |r: &RampRun| {
        let across = r.direction.perp();
        let (a, b) = (r.low_end.a.truncate().dot(across), r.low_end.b.truncate().dot(across));
        (a.min(b), a.max(b))
    };
    let dir = first.run.direction;
    let s_low = first.run.low_end.a.truncate().dot(dir);
    let before = far_boundary(model, first.low, dir, s_low, band(&first.run), -1.0)
        .or_else(|| extent(model, first.low, dir).map(|(lo, _)| s_low - lo))
        .map_or(0.0, |d| d.max(0.0));
    landings.push(Landing { region: first.low, length_m: before, z: first.z_low });
    for (k, &i) in chain.iter().enumerate() {
        let r = &runs[i];
        let dir = r.run.direction;
        let s_high = r.run.high_end.a.truncate().dot(dir);
        let next = chain.get(k + 1).map(|&n| &runs[n].run);
        let beyond = match next {
            Some(n) if n.direction.dot(dir) > MIN_END_ALIGN => {
                let m = (n.low_end.a + n.low_end.b).truncate() * 0.5;
                Some(m.dot(dir) - s_high)
            }
            _ => far_boundary(model, r.high, dir, s_high, band(&r.run), 1.0),
        }
        .or_else(|| extent(model, r.high, dir).map(|(_, hi)| hi - s_high))
        .map_or(0.0, |d| d.max(0.0));
        landings.push(Landing { region: r.high, length_m: beyond, z: r.z_high });
    }
    Ramp { id, runs: chain.iter().map(|&i| runs[i].run.clone()).collect(), landings }
}

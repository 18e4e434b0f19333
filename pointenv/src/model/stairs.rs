//! Stair detection: chains of level regions, each one riser above the last.
//!
//! Two level regions meeting on the plan with a jump in height between them are joined by
//! a riser, pointing from the lower to the upper. A stair is a chain of such risers, each
//! turned by at most a winder's turn from the one before, from a floor (or landing)
//! through treads to another floor: a desk or a low table beside a floor is no stair, as
//! no chain goes on from its top to a surface one can walk away on. A tread is shallow
//! along the flight, or (a winder, wide at its outer end) lies between two risers whose
//! contacts are a tread's depth apart; a landing is neither, so an L or U stair is two
//! stairs, a stair turning through winders one.
//!
//! Each straight run of the chain is measured in one direction (its risers' faces), each
//! winder riser in its own; goings are taken on the walking line: a straight flight's
//! centre line, a turning stair's line 0.5 m from the inner end of each nosing (see
//! `WALKING_LINE_FROM_INNER_M` for what the codes say).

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
/// Largest turn from one riser to the next (degrees): the risers of a straight flight are
/// parallel; winders turn by 90° / n per step (30° for the usual three in a quarter turn,
/// 45° for two). A landing's turn (90° on an L stair, 180° on a U) is more: such a stair
/// is two flights, as a landing is no tread.
const MAX_STEP_TURN_DEG: f64 = 50.0;
/// Risers whose contact directions lie within this of a run's first (degrees) are one
/// straight run, measured in one direction: contact directions (from column offsets)
/// scatter by up to 13° on a sparse tread (seen on a scanned 0.16/0.25 winder stair); a
/// winder turns by 30° (three in a quarter turn; four turn by 22.5°, still apart).
const STRAIGHT_DEG: f64 = 16.0;
/// Two risers whose directions differ by at least this (degrees) meet at a tapered
/// tread's narrow end; below it the lines meet far off (nearly parallel risers).
const MIN_CORNER_TURN_DEG: f64 = 10.0;
/// A riser line's meeting with its neighbour's is taken as the riser's inner end when it
/// lies within this of the inner end of its points (m): a tapered tread's points thin out
/// towards the corner, a newel is about this wide.
const CORNER_REACH_M: f64 = 0.25;
/// Distance of the walking line from the inner edge of a turning stair (m), the centre
/// line on one narrower than twice this: the line most people walk and the one the
/// synthetic stair cases' goings are given on. (IBC 1011.5.3 measures winder treads on a
/// walkline 12 in = 0.305 m from the narrow end; ADA 504.2 wants uniform treads, which no
/// winder has.) The going of a tapered tread is the distance between its nosings'
/// meetings with the line (IBC: "between the vertical planes of the foremost projection
/// of adjacent treads at the intersections with the walkline"), the chord of the arc.
const WALKING_LINE_FROM_INNER_M: f64 = 0.5;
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
    let steps = Steps::new(model, &risers);
    // Every chain, longest first: where a tread's region touches the floor below the one
    // under it (an open side, a sparse tread), a chain may also start with one riser over
    // two; the chain through every tread is the longer.
    let mut chains: Vec<Vec<Riser>> = risers
        .iter()
        .filter(|first| steps.starts_a_stair(first))
        .filter_map(|first| steps.follow(first))
        .collect();
    chains.sort_by_key(|c| std::cmp::Reverse(c.len()));
    let mut stairs: Vec<Stair> = Vec::new();
    for chain in chains {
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

/// The risers of the model, indexed by the regions they climb from and to.
struct Steps<'a> {
    model: &'a EnvironmentModel,
    risers: &'a [Riser],
    /// Risers from each region up.
    up: Vec<Vec<usize>>,
    /// Risers up to each region.
    down: Vec<Vec<usize>>,
}

impl<'a> Steps<'a> {
    fn new(model: &'a EnvironmentModel, risers: &'a [Riser]) -> Self {
        let mut up: Vec<Vec<usize>> = vec![Vec::new(); model.regions.len()];
        let mut down: Vec<Vec<usize>> = vec![Vec::new(); model.regions.len()];
        for (k, r) in risers.iter().enumerate() {
            up[r.lower as usize].push(k);
            down[r.upper as usize].push(k);
        }
        Steps { model, risers, up, down }
    }

    fn up_from(&self, region: RegionId) -> impl Iterator<Item = &'a Riser> + '_ {
        self.up.get(region as usize).into_iter().flatten().map(|&k| &self.risers[k])
    }

    fn down_to(&self, region: RegionId) -> impl Iterator<Item = &'a Riser> + '_ {
        self.down.get(region as usize).into_iter().flatten().map(|&k| &self.risers[k])
    }

    /// Whether `next` may follow `prev` in one chain: it climbs on from `prev`'s upper
    /// surface, turned by at most [`MAX_STEP_TURN_DEG`] from `prev` (not from the first
    /// riser: a chain may turn through winders).
    fn follows(prev: &Riser, next: &Riser) -> bool {
        next.lower == prev.upper && next.dir.dot(prev.dir) >= MAX_STEP_TURN_DEG.to_radians().cos()
    }

    /// Whether the surface between `below` and `above` is a tapered tread: the two risers
    /// follow each other and their contacts' middles are at most a tread's depth apart. A
    /// winder's outer end can be deeper than any tread along its riser's direction, but
    /// its walking line is not.
    fn tread_between(&self, below: &Riser, above: &Riser) -> bool {
        Self::follows(below, above)
            && contact_middle(self.model, below).distance(contact_middle(self.model, above))
                <= MAX_TREAD_DEPTH_M
    }

    /// Whether the surface `r` climbs to is a tread of the chain (a chain goes on from it),
    /// not a floor or landing (the chain ends on it).
    fn is_step(&self, r: &Riser) -> bool {
        is_tread(self.model, r.upper, r.dir)
            || self.up_from(r.upper).any(|n| self.tread_between(r, n))
    }

    /// Whether `first` is a stair's first riser: from a surface that is no tread (of a
    /// chain arriving from below) onto one that is.
    fn starts_a_stair(&self, first: &Riser) -> bool {
        let from_step = is_tread(self.model, first.lower, first.dir)
            || self.down_to(first.lower).any(|b| self.tread_between(b, first));
        !from_step && self.is_step(first)
    }

    /// The chain of risers from `first` up to a surface that is not a tread, or `None` when
    /// it ends on a tread (a furniture top) or turns by more than a winder. From each tread
    /// the lowest riser on is taken (then the longest contact): at winders' narrow ends
    /// the treads two risers apart touch too, and that riser would pass over a tread.
    fn follow(&self, first: &Riser) -> Option<Vec<Riser>> {
        let mut chain = vec![first.clone()];
        while chain.len() < MAX_RISERS {
            let prev = chain.last()?;
            let next = self
                .up_from(prev.upper)
                .filter(|r| Self::follows(prev, r) && chain.iter().all(|c| c.lower != r.upper))
                .min_by(|a, b| {
                    let (ha, hb) = (a.height(), b.height());
                    let same = (ha - hb).abs() < MIN_RISER_M;
                    let by_height =
                        if same { std::cmp::Ordering::Equal } else { ha.total_cmp(&hb) };
                    by_height.then(b.contact.pairs.len().cmp(&a.contact.pairs.len()))
                })?;
            chain.push(next.clone());
            if !self.is_step(next) {
                return Some(chain);
            }
        }
        None
    }
}

/// The middle of a riser's contact on the plan: the mean of its columns on both sides.
fn contact_middle(model: &EnvironmentModel, r: &Riser) -> DVec2 {
    let mut cols = r.contact.columns(false);
    cols.extend(r.contact.columns(true));
    let sum = cols.iter().fold(DVec2::ZERO, |a, &(x, y)| a + model.grid.column_centre(x, y));
    sum / cols.len().max(1) as f64
}

/// Every riser between two level regions.
fn risers(model: &EnvironmentModel, contacts: &Contacts) -> Vec<Riser> {
    let level = |r: RegionId| {
        model.regions.get(r as usize).is_some_and(|g| g.slope_deg < MAX_TREAD_TILT_DEG)
    };
    // On a cloud whose heights lie on the voxel lattice, a ramp comes as terraces one
    // voxel high (a 1:12 ramp as 5 cm voxel centres: 50 mm "risers" 0.6 m apart, taken
    // for stairs, issue 13); a riser must span more than one lattice step there.
    let min_riser =
        if model.grid.z_lattice { MIN_RISER_M.max(1.5 * model.grid.size) } else { MIN_RISER_M };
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
            if !(min_riser..=MAX_RISER_M).contains(&dz) {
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

/// The stair's figures from its chain of risers (bottom first).
fn measure(model: &EnvironmentModel, chain: &[Riser]) -> Option<Stair> {
    let runs = straight_runs(chain);
    // Each riser's face is sought along its run's contacts' direction.
    let towards: Vec<DVec2> = runs.iter().flat_map(|r| vec![r.1; r.0.len()]).collect();
    let faces: Vec<Vec<DVec3>> =
        chain.iter().zip(&towards).map(|(r, &d)| face_points(model, r, d)).collect();
    let straight = runs.len() == 1;
    // Each run's direction from its faces; a run whose faces no scanner saw well takes a
    // neighbouring run's, where that is within a straight run's spread of its own contacts'
    // line (the sparse run then is the same flight, split by its ragged contacts), else
    // its contacts' line.
    let seen: Vec<Option<DVec2>> =
        runs.iter().map(|(range, seed)| run_direction(&faces[range.clone()], *seed)).collect();
    let cos_straight = STRAIGHT_DEG.to_radians().cos();
    let mut dirs = Vec::with_capacity(chain.len());
    for (k, (range, seed_dir)) in runs.iter().enumerate() {
        let d = seen[k].unwrap_or_else(|| {
            let own =
                contact_line_normal(model, &chain[range.clone()], *seed_dir).unwrap_or(*seed_dir);
            [k.checked_sub(1), Some(k + 1)]
                .into_iter()
                .flatten()
                .filter_map(|j| seen.get(j).copied().flatten())
                .filter(|n| n.dot(own) >= cos_straight)
                .max_by(|a, b| a.dot(own).total_cmp(&b.dot(own)))
                .unwrap_or(own)
        });
        dirs.extend(vec![d; range.len()]);
    }
    // Each riser's position along its direction: its face's median, or, without a face
    // seen, half way between the columns on both sides of the contact.
    let positions: Vec<f64> = chain
        .iter()
        .zip(&faces)
        .zip(&dirs)
        .map(|((r, f), &dir)| riser_position(model, r, f, dir))
        .collect::<Option<_>>()?;
    // Each riser's extent along its line: that of the surface above it, the top's as the
    // tread below it (all points, no quantiles: a tread's points end at its parapets, and
    // the riser's face points face along the flight), with its riser's face.
    let treads: Vec<RegionId> = chain[1..].iter().map(|r| r.lower).collect();
    if treads.is_empty() {
        return None;
    }
    let extents: Vec<(f64, f64)> = (0..chain.len())
        .map(|k| {
            let t = k.min(treads.len() - 1);
            across_extent(model, treads[t], &faces[t], dirs[k].perp())
        })
        .collect();
    // The median tread's width: a sparse tread's points may not reach both sides.
    let mut widths: Vec<f64> = extents[..treads.len()].iter().map(|e| e.1 - e.0).collect();
    let width = median(&mut widths).unwrap_or(0.0);
    let lines: Vec<Line> = (0..chain.len())
        .map(|k| Line { dir: dirs[k], at: positions[k], extent: extents[k] })
        .collect();
    let (walking_line, offset) = walking_line(&lines, width, straight);
    let goings = goings_on(&lines, &walking_line);
    if goings.iter().any(|&g| g <= model.grid.size) {
        return None;
    }
    let nosings = chain
        .iter()
        .zip(&lines)
        .map(|(r, l)| Segment {
            a: l.point(l.extent.0, r.z_upper),
            b: l.point(l.extent.1, r.z_upper),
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
        direction: dirs[0],
        directions: dirs,
        walking_line,
        walking_line_offset_m: offset,
        nosings,
    })
}

/// The points of a riser's face, in the middle of its height, facing along `towards`.
fn face_points(model: &EnvironmentModel, r: &Riser, towards: DVec2) -> Vec<DVec3> {
    let mut cols = r.contact.columns(false);
    cols.extend(r.contact.columns(true));
    let m = FACE_MARGIN * r.height();
    model
        .face_points_near(&cols, FACE_REACH, r.z_lower + m, r.z_upper - m)
        .into_iter()
        .filter(|(_, n)| n.truncate().dot(towards).abs() >= FACE_MIN_ALIGN)
        .map(|(p, _)| p)
        .collect()
}

/// The chain's straight runs, bottom first: each a range of risers whose contacts'
/// directions lie within [`STRAIGHT_DEG`] of the run's first, with their direction
/// (weighted by contact length). A straight flight is one run, each winder its own.
fn straight_runs(chain: &[Riser]) -> Vec<(std::ops::Range<usize>, DVec2)> {
    let cos_straight = STRAIGHT_DEG.to_radians().cos();
    let mut runs = Vec::new();
    let mut start = 0;
    for k in 1..=chain.len() {
        if k < chain.len() && chain[k].dir.dot(chain[start].dir) >= cos_straight {
            continue;
        }
        let dir = chain[start..k]
            .iter()
            .fold(DVec2::ZERO, |acc, r| acc + r.dir * r.contact.pairs.len() as f64)
            .try_normalize()
            .unwrap_or(chain[start].dir);
        runs.push((start..k, dir));
        start = k;
    }
    runs
}

/// A straight run's walking direction: its risers' face normals summed; `None` when no
/// face is seen well.
fn run_direction(faces: &[Vec<DVec3>], seed_dir: DVec2) -> Option<DVec2> {
    faces
        .iter()
        .filter_map(|f| face_normal(f, seed_dir))
        .fold(DVec2::ZERO, |acc, n| acc + n)
        .try_normalize()
}

/// A straight run's walking direction from its contacts' lines: the normal (toward
/// `towards`) of the line the middles of each riser's column pairs lie along, their
/// spreads about each riser's own mean summed. The contacts' offsets summed (the seed)
/// lean by 10–15° on a sparsely scanned tread whose columns end raggedly on one side;
/// the line through the pairs does not. `None` where the middles spread along no line.
fn contact_line_normal(
    model: &EnvironmentModel,
    risers: &[Riser],
    towards: DVec2,
) -> Option<DVec2> {
    /// The middles must spread this many times farther along the line than across it
    /// (standard deviations): a riser's pairs lie one column deep along a metre.
    const MIN_ELONGATION: f64 = 3.0;
    let mut spread = Spread::default();
    for r in risers {
        let mids: Vec<DVec2> = r
            .contact
            .pairs
            .iter()
            .map(|&(p, q)| {
                0.5 * (model.grid.column_centre(p.0, p.1) + model.grid.column_centre(q.0, q.1))
            })
            .collect();
        if mids.len() >= 2 {
            spread.add(&mids);
        }
    }
    spread.line_normal(MIN_ELONGATION, towards)
}

/// Second moments of points on the plan, each group's about its own mean, summed.
#[derive(Debug, Default)]
struct Spread {
    sxx: f64,
    sxy: f64,
    syy: f64,
}

impl Spread {
    /// Adds `points` about their mean.
    fn add(&mut self, points: &[DVec2]) {
        let n = points.len().max(1) as f64;
        let mean = points.iter().fold(DVec2::ZERO, |a, &p| a + p) / n;
        for p in points {
            let d = *p - mean;
            self.sxx += d.x * d.x;
            self.sxy += d.x * d.y;
            self.syy += d.y * d.y;
        }
    }

    /// The unit normal (toward `towards`) of the line the points spread along, when they
    /// spread at least `elongation` times as far along it as across it (standard
    /// deviations): the eigenvector of the 2 × 2 spread's smaller eigenvalue.
    fn line_normal(&self, elongation: f64, towards: DVec2) -> Option<DVec2> {
        let Spread { sxx, sxy, syy } = *self;
        let tr = sxx + syy;
        let det = sxx * syy - sxy * sxy;
        let disc = (tr * tr * 0.25 - det).max(0.0).sqrt();
        let (major, minor) = (tr * 0.5 + disc, tr * 0.5 - disc);
        if major <= 0.0 || minor * elongation * elongation > major {
            return None;
        }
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
}

/// A riser's position along `dir`: its face's median, or, with too few face points, half
/// way between the columns on both sides of its contact.
fn riser_position(model: &EnvironmentModel, r: &Riser, face: &[DVec3], dir: DVec2) -> Option<f64> {
    let mut s: Vec<f64> = face.iter().map(|p| p.truncate().dot(dir)).collect();
    if s.len() >= MIN_FACE_POINTS {
        return median(&mut s);
    }
    let mean = |side_b| {
        let c = r.contact.columns(side_b);
        let sum: f64 = c.iter().map(|&(x, y)| model.grid.column_centre(x, y).dot(dir)).sum();
        sum / c.len().max(1) as f64
    };
    Some((mean(false) + mean(true)) * 0.5)
}

/// A tread's extent along `across`, with its riser's face (a sparse tread's points may
/// not reach both sides).
fn across_extent(
    model: &EnvironmentModel,
    tread: RegionId,
    face: &[DVec3],
    across: DVec2,
) -> (f64, f64) {
    let own = extent_along(model, tread, across, (0.0, 1.0));
    let f = face
        .iter()
        .map(|p| p.truncate().dot(across))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| (lo.min(s), hi.max(s)));
    match own {
        Some((lo, hi)) => (lo.min(f.0), hi.max(f.1)),
        None if f.0 <= f.1 => f,
        None => (0.0, 0.0),
    }
}

/// A riser's line on the plan: the points `x` with `x · dir = at`, its nosing from
/// `extent.0` to `extent.1` along `dir.perp()` (to the left going up).
#[derive(Debug, Clone, Copy)]
struct Line {
    dir: DVec2,
    at: f64,
    extent: (f64, f64),
}

impl Line {
    /// The point `t` along the line, at height `z`.
    fn point(&self, t: f64, z: f64) -> DVec3 {
        (self.dir * self.at + self.dir.perp() * t).extend(z)
    }

    /// Where this line meets `other`, as a place along this line, when they turn by at
    /// least [`MIN_CORNER_TURN_DEG`] from each other.
    fn meets(&self, other: &Line) -> Option<f64> {
        let cross = self.dir.perp_dot(other.dir);
        if cross.abs() < MIN_CORNER_TURN_DEG.to_radians().sin() {
            return None;
        }
        // x = dir·at + perp·t on `other`: dir·other.dir·at + perp·other.dir·t = other.at.
        let t = (other.at - self.dir.dot(other.dir) * self.at) / self.dir.perp().dot(other.dir);
        t.is_finite().then_some(t)
    }
}

/// Each tread's going: the step between its two risers' walking-line points along the
/// mean of their directions (on a straight run, the risers' distance; on a tapered tread,
/// the chord between the points, which lies along that mean when both are as far from
/// the corner).
fn goings_on(lines: &[Line], walking_line: &[DVec2]) -> Vec<f64> {
    (1..lines.len().min(walking_line.len()))
        .map(|k| {
            let (a, b) = (lines[k - 1].dir, lines[k].dir);
            let mid = (a + b).try_normalize().unwrap_or(b);
            (walking_line[k] - walking_line[k - 1]).dot(mid)
        })
        .collect()
}

/// Where each riser's nosing meets the walking line, and the line's distance from the
/// inner edge (m). A straight flight's line is its centre line; a turning stair's is
/// [`WALKING_LINE_FROM_INNER_M`] from the inner end of each nosing (the centre line when
/// narrower than twice that), the inner end being where the riser meets its turned
/// neighbours (the narrow end of a tapered tread) when that is near its points' end.
fn walking_line(lines: &[Line], width: f64, straight: bool) -> (Vec<DVec2>, f64) {
    let mid = |l: &Line| (l.extent.0 + l.extent.1) * 0.5;
    if straight {
        let pts = lines.iter().map(|l| l.point(mid(l), 0.0).truncate()).collect();
        return (pts, width * 0.5);
    }
    // The turn's sign: left (counter-clockwise) when positive; the inner side is the left.
    let turn: f64 = lines.windows(2).map(|w| w[0].dir.perp_dot(w[1].dir)).sum();
    let left = turn > 0.0;
    let offset = WALKING_LINE_FROM_INNER_M.min(width * 0.5);
    let pts = (0..lines.len())
        .map(|k| {
            let l = &lines[k];
            let end = if left { l.extent.1 } else { l.extent.0 };
            let corners: Vec<f64> = [k.checked_sub(1), Some(k + 1)]
                .into_iter()
                .flatten()
                .filter_map(|j| lines.get(j))
                .filter_map(|o| l.meets(o))
                .filter(|t| (t - end).abs() <= CORNER_REACH_M)
                .collect();
            let inner = if corners.is_empty() {
                end
            } else {
                corners.iter().sum::<f64>() / corners.len() as f64
            };
            let t = if left { inner - offset } else { inner + offset };
            l.point(t, 0.0).truncate()
        })
        .collect();
    (pts, offset)
}

/// The horizontal normal of a riser face (sign along `towards`): the minor axis of its
/// points' spread on the plan, when they spread along a line.
fn face_normal(points: &[DVec3], towards: DVec2) -> Option<DVec2> {
    // The face is a line on the plan when its spread along is this many times across.
    const MIN_ELONGATION: f64 = 10.0;
    if points.len() < MIN_FACE_POINTS {
        return None;
    }
    let mut spread = Spread::default();
    spread.add(&points.iter().map(|p| p.truncate()).collect::<Vec<_>>());
    spread.line_normal(MIN_ELONGATION, towards)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A left quarter turn through three winders about the inner corner at the origin, 1 m
    /// wide: a riser before, the winders' four risers through the corner, two after.
    fn quarter_turn(winder_inner_end: f64) -> Vec<Line> {
        let dir = |deg: f64| DVec2::from_angle(deg.to_radians());
        let straight = |deg: f64, at: f64| Line { dir: dir(deg), at, extent: (-1.0, 0.0) };
        // A winder riser reaches the outer corner's edge: 1 / cos 30° from the corner.
        let winder = |deg: f64| Line {
            dir: dir(deg),
            at: 0.0,
            extent: (-1.0 / 30f64.to_radians().cos(), winder_inner_end),
        };
        vec![
            straight(0.0, -0.25),
            straight(0.0, 0.0),
            winder(30.0),
            winder(60.0),
            straight(90.0, 0.0),
            straight(90.0, 0.25),
            straight(90.0, 0.5),
        ]
    }

    #[test]
    fn winder_goings_are_chords_on_the_walking_line() {
        // Thinned-out points short of the corner still find it where the risers meet.
        for inner_end in [0.0, -0.1] {
            let lines = quarter_turn(inner_end);
            let (pts, offset) = walking_line(&lines, 1.0, false);
            assert_eq!(offset, WALKING_LINE_FROM_INNER_M);
            let chord = 2.0 * 0.5 * 15f64.to_radians().sin();
            let want = [0.25, chord, chord, chord, 0.25, 0.25];
            let got = goings_on(&lines, &pts);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-9, "{got:?}");
            }
        }
    }

    #[test]
    fn a_straight_run_walks_its_centre_line() {
        let lines: Vec<Line> = (0..3)
            .map(|k| Line { dir: DVec2::X, at: 0.3 * k as f64, extent: (-0.4, 0.6) })
            .collect();
        let (pts, offset) = walking_line(&lines, 1.0, true);
        assert_eq!(offset, 0.5);
        assert!(pts.iter().all(|p| (p.y - 0.1).abs() < 1e-12));
        let g = goings_on(&lines, &pts);
        assert!(g.iter().all(|g| (g - 0.3).abs() < 1e-12), "{g:?}");
    }

    #[test]
    fn parallel_lines_do_not_meet() {
        let a = Line { dir: DVec2::X, at: 0.0, extent: (0.0, 1.0) };
        let b = Line { dir: DVec2::X, at: 0.3, extent: (0.0, 1.0) };
        assert_eq!(a.meets(&b), None);
        let c = Line { dir: DVec2::Y, at: 0.5, extent: (0.0, 1.0) };
        // `a` is the line x = 0 (its t is y), `c` the line y = 0.5.
        assert!((a.meets(&c).unwrap_or(f64::NAN) - 0.5).abs() < 1e-12);
    }
}

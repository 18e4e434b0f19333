//! Where walk-surface regions meet on the plan: the raw material of stairs and ramps.
//!
//! Two regions are in contact where one holds a column and the other holds the same or a
//! neighbouring column, at heights not far apart. A riser shows as a contact with a jump
//! in height; a ramp's end as one without.

use glam::{DVec2, DVec3};
use rustc_hash::FxHashMap;

use super::{EnvironmentModel, PointClass};
use crate::query::RegionId;

/// Contacts farther apart in height than this are not between a surface and the next
/// (m): above the highest riser (0.30 m) that a stair detection accepts, with room for the
/// error of a column's height.
const MAX_CONTACT_DZ: f64 = 0.35;

/// The half of the 8-neighbourhood looked at from each column (the other half is found
/// from the other side), and the column itself (two surfaces over one column).
const HALF_RING: [(i64, i64); 5] = [(0, 0), (1, 0), (0, 1), (1, 1), (1, -1)];

/// The contact of region `a` with region `b` (`a < b`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Contact {
    /// Column pairs `(column of a, column of b)`.
    pub pairs: Vec<((u64, u64), (u64, u64))>,
}

impl Contact {
    /// Sum of the column offsets from `a`'s to `b`'s side: across a straight edge, the
    /// offsets along the edge cancel and the sum points from `a` to `b`.
    pub fn offset_sum(&self) -> DVec2 {
        self.pairs.iter().fold(DVec2::ZERO, |acc, &(p, q)| {
            acc + DVec2::new(q.0 as f64 - p.0 as f64, q.1 as f64 - p.1 as f64)
        })
    }

    /// The distinct columns on `a`'s side (`side_b` false) or `b`'s.
    pub fn columns(&self, side_b: bool) -> Vec<(u64, u64)> {
        let mut c: Vec<(u64, u64)> =
            self.pairs.iter().map(|&(p, q)| if side_b { q } else { p }).collect();
        c.sort_unstable();
        c.dedup();
        c
    }
}

/// All contacts of the model, keyed `(a, b)` with `a < b`.
pub(crate) struct Contacts {
    map: FxHashMap<(RegionId, RegionId), Contact>,
    /// The regions each region touches, ascending.
    adjacent: Vec<Vec<RegionId>>,
}

impl Contacts {
    pub fn find(model: &EnvironmentModel) -> Self {
        let mut map: FxHashMap<(RegionId, RegionId), Contact> = FxHashMap::default();
        for ((x, y), here) in model.surface.iter() {
            for (dx, dy) in HALF_RING {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                if nx < 0 || ny < 0 {
                    continue;
                }
                let (nx, ny) = (nx as u64, ny as u64);
                let there = model.surface.at_column(nx, ny);
                for s in here {
                    for t in there {
                        if s.region == t.region || (s.z - t.z).abs() as f64 > MAX_CONTACT_DZ {
                            continue;
                        }
                        let (key, pair) = if s.region < t.region {
                            ((s.region, t.region), ((x, y), (nx, ny)))
                        } else {
                            ((t.region, s.region), ((nx, ny), (x, y)))
                        };
                        map.entry(key).or_default().pairs.push(pair);
                    }
                }
            }
        }
        let mut adjacent = vec![Vec::new(); model.regions.len()];
        for &(a, b) in map.keys() {
            adjacent[a as usize].push(b);
            adjacent[b as usize].push(a);
        }
        for list in &mut adjacent {
            list.sort_unstable();
        }
        Self { map, adjacent }
    }

    /// The contact between `a` and `b`, with `a`'s columns first in each pair.
    pub fn between(&self, a: RegionId, b: RegionId) -> Option<Contact> {
        if a < b {
            self.map.get(&(a, b)).cloned()
        } else {
            self.map
                .get(&(b, a))
                .map(|c| Contact { pairs: c.pairs.iter().map(|&(p, q)| (q, p)).collect() })
        }
    }

    /// The regions `a` touches, ascending.
    pub fn neighbours(&self, a: RegionId) -> &[RegionId] {
        self.adjacent.get(a as usize).map_or(&[], Vec::as_slice)
    }
}

impl EnvironmentModel {
    /// The points of `region` in the given columns and the columns up to `reach` around
    /// them.
    pub(crate) fn region_points_near(
        &self,
        region: RegionId,
        columns: &[(u64, u64)],
        reach: i64,
    ) -> Vec<DVec3> {
        let mut seen = rustc_hash::FxHashSet::default();
        let mut out = Vec::new();
        for &(x, y) in columns {
            for dx in -reach..=reach {
                for dy in -reach..=reach {
                    let (cx, cy) = (x as i64 + dx, y as i64 + dy);
                    if cx < 0 || cy < 0 || !seen.insert((cx, cy)) {
                        continue;
                    }
                    let run = self.columns.run(cx as u64, cy as u64);
                    for i in run {
                        if self.class[i] == PointClass::Walk(region) {
                            out.push(self.q[i]);
                        }
                    }
                }
            }
        }
        out
    }

    /// The points of `region` in the columns farther than `inner` and at most `outer`
    /// columns (Chebyshev) from the given ones: a band beside an edge, clear of its seam.
    pub(crate) fn region_points_in_band(
        &self,
        region: RegionId,
        columns: &[(u64, u64)],
        inner: i64,
        outer: i64,
    ) -> Vec<DVec3> {
        let near: rustc_hash::FxHashSet<(i64, i64)> = columns
            .iter()
            .flat_map(|&(x, y)| {
                (-inner..=inner).flat_map(move |dx| {
                    (-inner..=inner).map(move |dy| (x as i64 + dx, y as i64 + dy))
                })
            })
            .collect();
        let mut seen = rustc_hash::FxHashSet::default();
        let mut out = Vec::new();
        for &(x, y) in columns {
            for dx in -outer..=outer {
                for dy in -outer..=outer {
                    let c = (x as i64 + dx, y as i64 + dy);
                    if c.0 < 0 || c.1 < 0 || near.contains(&c) || !seen.insert(c) {
                        continue;
                    }
                    for i in self.columns.run(c.0 as u64, c.1 as u64) {
                        if self.class[i] == PointClass::Walk(region) {
                            out.push(self.q[i]);
                        }
                    }
                }
            }
        }
        out
    }

    /// The points that are not walk surface (risers, walls) in the given columns and the
    /// columns up to `reach` around them, with heights in `lo..hi` and a normal within 30°
    /// of horizontal: a vertical face. Each with its normal.
    pub(crate) fn face_points_near(
        &self,
        columns: &[(u64, u64)],
        reach: i64,
        lo: f64,
        hi: f64,
    ) -> Vec<(DVec3, DVec3)> {
        // |n.z| below sin 30°: the face is within 30° of vertical.
        const MAX_NZ: f64 = 0.5;
        let mut seen = rustc_hash::FxHashSet::default();
        let mut out = Vec::new();
        for &(x, y) in columns {
            for dx in -reach..=reach {
                for dy in -reach..=reach {
                    let (cx, cy) = (x as i64 + dx, y as i64 + dy);
                    if cx < 0 || cy < 0 || !seen.insert((cx, cy)) {
                        continue;
                    }
                    let run = self.columns.run(cx as u64, cy as u64);
                    let start = run.start;
                    let col = &self.q[run];
                    let first = col.partition_point(|p| p.z < lo);
                    for (k, p) in col[first..].iter().enumerate() {
                        if p.z >= hi {
                            break;
                        }
                        let i = start + first + k;
                        if !matches!(self.class[i], PointClass::Walk(_))
                            && self.normals[i].z.abs() < MAX_NZ
                        {
                            out.push((*p, self.normals[i]));
                        }
                    }
                }
            }
        }
        out
    }
}

/// The median of `values` (NaN-free), or `None` when empty.
pub(crate) fn median(values: &mut [f64]) -> Option<f64> {
    quantile(values, 0.5)
}

/// The `q`-quantile (0–1, nearest rank) of `values`, or `None` when empty.
pub(crate) fn quantile(values: &mut [f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let k = ((values.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
    let (_, v, _) = values.select_nth_unstable_by(k, f64::total_cmp);
    Some(*v)
}

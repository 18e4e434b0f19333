//! [`WalkSurface`], [`ObstacleQuery`] and [`BuildingFeatures`] for the built model.

use glam::{DVec2, DVec3};

use super::surface::ColumnSurface;
use super::voxel::pack_column;
use super::{EnvironmentModel, PointClass};
use crate::model::{Ramp, Stair};
use crate::query::{
    BuildingFeatures, Cylinder, ObstacleQuery, RegionHit, RegionId, RegionPlane, Support,
    SurfaceSample, WalkSurface,
};

impl WalkSurface for EnvironmentModel {
    fn regions_in_cylinder(&self, cyl: &Cylinder) -> Vec<RegionHit> {
        let mut hits: Vec<(u32, usize, DVec3)> = Vec::new();
        let finite = cyl.centre.is_finite() && cyl.radius_m.is_finite() && cyl.z_min <= cyl.z_max;
        if !finite || cyl.radius_m < 0.0 {
            return Vec::new();
        }
        let g = &self.grid;
        let lo = cyl.centre - DVec2::splat(cyl.radius_m);
        let hi = cyl.centre + DVec2::splat(cyl.radius_m);
        let (Some((x0, y0)), Some((x1, y1))) = (clamp_column(g, lo), clamp_column(g, hi)) else {
            return Vec::new();
        };
        let r2 = cyl.radius_m * cyl.radius_m;
        for x in x0..=x1 {
            for y in y0..=y1 {
                let run = self.columns.run(x, y);
                let start = run.start;
                let col = &self.q[run];
                let first = col.partition_point(|p| p.z < cyl.z_min);
                for (k, p) in col[first..].iter().enumerate() {
                    if p.z > cyl.z_max {
                        break;
                    }
                    let PointClass::Walk(region) = self.class[start + first + k] else {
                        continue;
                    };
                    if p.truncate().distance_squared(cyl.centre) > r2 {
                        continue;
                    }
                    match hits.iter_mut().find(|h| h.0 == region) {
                        Some(h) => {
                            h.1 += 1;
                            h.2 += *p;
                        }
                        None => hits.push((region, 1, *p)),
                    }
                }
            }
        }
        let mut out: Vec<RegionHit> = hits
            .into_iter()
            .map(|(region, count, sum)| RegionHit { region, count, centroid: sum / count as f64 })
            .collect();
        out.sort_by(|a, b| b.count.cmp(&a.count).then(a.region.cmp(&b.region)));
        out
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        let (ix, iy) = self.grid.column_of(xy.x, xy.y)?;
        self.column_surfaces(ix, iy, xy)
            .filter(|s| (f64::from(s.z) - near_z).abs() <= max_dz)
            .min_by(|a, b| {
                (f64::from(a.z) - near_z).abs().total_cmp(&(f64::from(b.z) - near_z).abs())
            })
            .map(|s| self.support_at(xy, s.region, f64::from(s.z), s.bridged))
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        let (ix, iy) = self.grid.column_of(p.x, p.y)?;
        self.column_surfaces(ix, iy, p.truncate())
            .filter(|s| f64::from(s.z) <= p.z + tolerance)
            .max_by(|a, b| a.z.total_cmp(&b.z))
            .map(|s| self.support_at(p.truncate(), s.region, f64::from(s.z), s.bridged))
    }

    fn region_count(&self) -> usize {
        self.regions.len()
    }

    fn surface_samples(&self, spacing: f64) -> Vec<SurfaceSample> {
        let step = ((spacing / self.grid.size).round() as u64).max(1);
        let mut out = Vec::new();
        for r in &self.regions {
            let before = out.len();
            for &(x, y) in &r.columns {
                if x % step == 0 && y % step == 0 {
                    let c = self.grid.column_centre(x, y);
                    out.push(SurfaceSample {
                        position: DVec3::new(c.x, c.y, r.plane_z(c.x, c.y)),
                        region: r.id,
                    });
                }
            }
            if out.len() == before {
                // A region smaller than the lattice still gets one sample, at its centroid.
                out.push(SurfaceSample { position: r.centroid, region: r.id });
            }
        }
        out
    }
}

impl EnvironmentModel {
    /// The walk surfaces over column `(ix, iy)` as seen at `xy`: near a stair's nosing, the
    /// tread on `xy`'s side of it in place of the column's own (see [`super::nosings`]).
    fn column_surfaces(
        &self,
        ix: u64,
        iy: u64,
        xy: DVec2,
    ) -> impl Iterator<Item = ColumnSurface> + '_ {
        let own = self.surface.at_column(ix, iy);
        let plane = |id: RegionId| self.regions[id as usize].plane_z(xy.x, xy.y);
        let side = self.nosings.side(pack_column(ix, iy), xy, own, plane);
        own.iter()
            .copied()
            .filter(move |s| side.is_none_or(|side| !side.replaces(s)))
            .chain(side.map(|side| side.surface))
    }

    /// Height on a sloped region is taken from its plane; on a level one from the column.
    fn support_at(&self, xy: DVec2, region: u32, column_z: f64, bridged: bool) -> Support {
        let z = match self.region(region) {
            Some(r) if r.slope_deg > 1.0 || bridged => r.plane_z(xy.x, xy.y),
            _ => column_z,
        };
        Support { z, region, bridged }
    }
}

fn clamp_column(g: &super::voxel::VoxelGrid, p: DVec2) -> Option<(u64, u64)> {
    let fx = ((p.x - g.origin.x) / g.size).floor().max(0.0);
    let fy = ((p.y - g.origin.y) / g.size).floor().max(0.0);
    let cap = super::voxel::AXIS_MAX as f64 - 1.0;
    (fx.is_finite() && fy.is_finite()).then(|| (fx.min(cap) as u64, fy.min(cap) as u64))
}

impl ObstacleQuery for EnvironmentModel {
    fn clearance(&self, at: DVec3, foot: f64, head: f64, max_radius: f64) -> f64 {
        self.obstacle_grid.horizontal_clearance(at.truncate(), at.z + foot, at.z + head, max_radius)
    }

    fn segment_clearance(&self, a: DVec3, b: DVec3, max_radius: f64) -> f64 {
        self.obstacle_grid.segment_clearance(a, b, max_radius)
    }
}

impl BuildingFeatures for EnvironmentModel {
    fn stairs(&self) -> &[Stair] {
        &self.stairs
    }

    fn ramps(&self) -> &[Ramp] {
        &self.ramps
    }

    fn region_plane(&self, id: RegionId) -> Option<RegionPlane> {
        self.region(id).map(RegionPlane::from)
    }

    fn region_footprint(&self, id: RegionId, out: &mut Vec<DVec2>) {
        out.extend(EnvironmentModel::region_footprint(self, id));
    }

    fn region_points(&self, id: RegionId, out: &mut Vec<DVec3>) {
        if let Some(r) = self.region(id) {
            out.extend(r.points.iter().filter_map(|&i| self.q.get(i as usize)));
        }
    }

    fn resolution_m(&self) -> f64 {
        self.voxel_size()
    }
}

//! [`SurfaceEvidence`] for the built model: its walk-surface columns and their noise.
//!
//! A column's height is the mean of the raw points of its walk-surface voxels within the
//! asked band, weighted by each voxel's count ([`EnvironmentModel::point_counts`]): a floor
//! whose points straddle two voxels of one column is not pulled toward either voxel's mean.

use glam::{DVec2, DVec3};

use super::{EnvironmentModel, PointClass};
use crate::fit::LocalPlane;
use crate::query::{MeasureAccuracy, ScanQuality, SurfaceColumn, SurfaceEvidence};

/// Half the height band around `at.z` read by [`SurfaceEvidence::scan_quality`] (m).
/// Chosen: a tenth of a metre takes the floor and steps below the route graph's step
/// threshold (3 cm) and leaves out furniture tops.
const QUALITY_BAND_M: f64 = 0.1;

impl SurfaceEvidence for EnvironmentModel {
    fn surface_columns(
        &self,
        centre: DVec2,
        radius: f64,
        z_min: f64,
        z_max: f64,
        out: &mut Vec<SurfaceColumn>,
    ) {
        if !(centre.is_finite() && radius.is_finite() && radius >= 0.0 && z_min <= z_max) {
            return;
        }
        let g = &self.grid;
        let (Some((x0, y0)), Some((x1, y1))) = (
            g.column_of(centre.x - radius, centre.y - radius),
            g.column_of(centre.x + radius, centre.y + radius),
        ) else {
            return;
        };
        let r2 = radius * radius;
        for x in x0..=x1 {
            for y in y0..=y1 {
                if g.column_centre(x, y).distance_squared(centre) > r2 {
                    continue;
                }
                let run = self.columns.run(x, y);
                let start = run.start;
                let col = &self.q[run];
                let first = col.partition_point(|p| p.z < z_min);
                let (mut n, mut sum) = (0u32, DVec3::ZERO);
                for (k, p) in col[first..].iter().enumerate() {
                    if p.z > z_max {
                        break;
                    }
                    let i = start + first + k;
                    if !matches!(self.class[i], PointClass::Walk(_)) {
                        continue;
                    }
                    let c = self.counts.get(i).copied().unwrap_or(1);
                    n += c;
                    sum += *p * f64::from(c);
                }
                if n > 0 {
                    let m = sum / f64::from(n);
                    out.push(SurfaceColumn { xy: m.truncate(), z: m.z, points: n });
                }
            }
        }
    }

    fn column_size(&self) -> f64 {
        self.grid.size
    }

    fn scan_quality(&self, at: DVec3, radius: f64) -> Option<ScanQuality> {
        let mut cols = Vec::new();
        self.surface_columns(
            at.truncate(),
            radius,
            at.z - QUALITY_BAND_M,
            at.z + QUALITY_BAND_M,
            &mut cols,
        );
        let samples: Vec<(DVec2, f64)> = cols.iter().map(|c| (c.xy - at.truncate(), c.z)).collect();
        let plane = LocalPlane::fit(&samples)?;
        let points: u64 = cols.iter().map(|c| u64::from(c.points)).sum();
        let per_column = points as f64 / cols.len() as f64;
        let area = std::f64::consts::PI * radius * radius;
        let (mut scanned, mut bridged) = (0usize, 0usize);
        let g = &self.grid;
        let near = |z: f32| (f64::from(z) - at.z).abs() <= QUALITY_BAND_M;
        if let (Some((x0, y0)), Some((x1, y1))) =
            (g.column_of(at.x - radius, at.y - radius), g.column_of(at.x + radius, at.y + radius))
        {
            for x in x0..=x1 {
                for y in y0..=y1 {
                    if g.column_centre(x, y).distance_squared(at.truncate()) > radius * radius {
                        continue;
                    }
                    for s in self.surface.at_column(x, y).iter().filter(|s| near(s.z)) {
                        if s.bridged {
                            bridged += 1;
                        } else {
                            scanned += 1;
                        }
                    }
                }
            }
        }
        let centre_bridged = g
            .column_of(at.x, at.y)
            .map(|(x, y)| {
                let here = self.surface.at_column(x, y);
                let nearest = here.iter().filter(|s| near(s.z)).min_by(|a, b| {
                    (f64::from(a.z) - at.z).abs().total_cmp(&(f64::from(b.z) - at.z).abs())
                });
                nearest.is_some_and(|s| s.bridged)
            })
            .unwrap_or(false);
        Some(ScanQuality {
            surface_rms_m: plane.rms_m,
            range_noise_m: plane.rms_m * per_column.sqrt(),
            columns: cols.len(),
            density_per_m2: points as f64 / area,
            scanned_fraction: if scanned + bridged > 0 {
                scanned as f64 / (scanned + bridged) as f64
            } else {
                1.0
            },
            bridged: centre_bridged,
            voxel_m: g.size,
            column_m: g.size,
        })
    }

    /// [`MeasureAccuracy::SCAN`], its lengths to half this model's voxel (the footprint's
    /// resolution; 25 mm at the default 5 cm).
    fn accuracy(&self) -> MeasureAccuracy {
        MeasureAccuracy { length_m: 0.5 * self.voxel_size(), ..MeasureAccuracy::SCAN }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cloud::PointCloud;
    use crate::synth::prng::{key, std_normal};
    use crate::EnvironmentBuilder;

    /// A 3 m × 3 m floor at z = 0.0251 (straddling a voxel boundary), `per` raw points per
    /// 5 cm cell with Gaussian range noise `noise`.
    fn floor(noise: f64, per: u64) -> EnvironmentModel {
        floor_points(noise, per).1
    }

    fn floor_points(noise: f64, per: u64) -> (f64, EnvironmentModel) {
        let mut pts = Vec::new();
        for i in 0..60u64 {
            for j in 0..60u64 {
                for k in 0..per {
                    let h = key(7, i, j * 64 + k, 0);
                    let dx = (h & 0xFFFF) as f64 / 65536.0;
                    let dy = ((h >> 16) & 0xFFFF) as f64 / 65536.0;
                    let z = 0.0251 + noise * std_normal(key(8, i, j * 64 + k, 0));
                    pts.push(DVec3::new((i as f64 + dx) * 0.05, (j as f64 + dy) * 0.05, z));
                }
            }
        }
        let n = pts.len() as f64;
        let mean = pts.iter().map(|p| p.z).sum::<f64>() / n;
        let sd = (pts.iter().map(|p| (p.z - mean).powi(2)).sum::<f64>() / n).sqrt();
        (sd, EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).expect("model"))
    }

    #[test]
    fn range_noise_is_measured_and_heights_are_raw_means() {
        let (sd, m) = floor_points(0.004, 16);
        let q = m.scan_quality(DVec3::new(1.5, 1.5, 0.025), 0.4).expect("quality");
        // The raw points' own spread, whatever the generator gave.
        assert!((q.range_noise_m - sd).abs() < 0.25 * sd, "{q:?} vs {sd}");
        assert!(q.scanned_fraction > 0.99 && !q.bridged, "{q:?}");
        assert!((q.voxel_m - 0.05).abs() < 1e-12);
        assert!((q.density_per_m2 - 16.0 * 400.0).abs() < 16.0 * 400.0 * 0.2, "{q:?}");
        let mut cols = Vec::new();
        m.surface_columns(DVec2::new(1.5, 1.5), 0.4, -0.1, 0.1, &mut cols);
        let mean = cols.iter().map(|c| c.z).sum::<f64>() / cols.len() as f64;
        // Unweighted voxel means would sit up to a noise level off the floor here.
        assert!((mean - 0.0251).abs() < 0.0005, "{mean}");
    }

    #[test]
    fn an_exact_floor_has_no_noise_and_nowhere_gives_none() {
        let m = floor(0.0, 4);
        let q = m.scan_quality(DVec3::new(1.5, 1.5, 0.025), 0.4).expect("quality");
        assert!(q.range_noise_m < 1e-6, "{q:?}");
        assert!(m.scan_quality(DVec3::new(50.0, 50.0, 0.0), 0.4).is_none());
        assert!(m.scan_quality(DVec3::new(f64::NAN, 0.0, 0.0), 0.4).is_none());
    }
}

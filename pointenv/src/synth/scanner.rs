//! Terrestrial laser scanning by ray casting: stations, the angular pattern, range noise.
//!
//! Each station casts one ray per (elevation row, azimuth column) of a regular angular
//! grid, as a phase-shift scanner does: a full turn in azimuth and, by default, elevations
//! from −60° to +90°, so that each scanner leaves a blind disc of radius
//! `1.5 m · tan 30° ≈ 0.87 m` on the floor beneath it. Point density falls off with range
//! and with grazing incidence because the sampling is angular. The first solid a ray
//! enters is the return; the range gets Gaussian noise (clipped at ±4σ) drawn from a
//! hash of `(seed, station, row, column)`, so the cloud does not depend on the number of
//! threads.

use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::accel::{Grid, Mailbox};
use super::geometry::{Ray, Solid, SolidKind};
use super::prng;
use crate::{Error, PointCloud, Result};

/// Height of the scanner head above the floor it stands on (m).
pub const SCANNER_HEAD_M: f64 = 1.5;

/// Smallest and largest point counts [`ScanOptions::target_points`] accepts.
pub const TARGET_POINTS_RANGE: (usize, usize) = (1_000, 200_000_000);

/// A scanner position.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Name (the room, landing or corridor part it stands in).
    pub name: String,
    /// Position of the scanner head (m), [`SCANNER_HEAD_M`] above the floor.
    pub position: DVec3,
}

/// How to scan a synthetic building.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScanOptions {
    /// Wanted number of points in the whole cloud (all stations together); the angular
    /// steps are chosen to meet it within a few per cent. 1 000–200 000 000.
    pub target_points: usize,
    /// Seed of the range noise and of each station's azimuth offset.
    pub seed: u64,
    /// Standard deviation of the Gaussian range noise (m), 0–0.1; the noise is clipped
    /// at ±4σ.
    pub range_noise_m: f64,
    /// Largest range that gives a return (m), 1–1000.
    pub max_range_m: f64,
    /// Smallest range that gives a return (m), 0 to `max_range_m`.
    pub min_range_m: f64,
    /// Lowest elevation of the vertical field of view (degrees, −90 to 90).
    pub elevation_min_deg: f64,
    /// Highest elevation of the vertical field of view (degrees, above the lowest, ≤ 90).
    pub elevation_max_deg: f64,
    /// Whether to attach a synthetic intensity (0–1, from incidence angle, range and
    /// material) to each point.
    pub intensity: bool,
}

impl Default for ScanOptions {
    fn default() -> Self {
        Self {
            target_points: 300_000,
            seed: 1,
            range_noise_m: 0.003,
            max_range_m: 60.0,
            min_range_m: 0.4,
            elevation_min_deg: -60.0,
            elevation_max_deg: 90.0,
            intensity: true,
        }
    }
}

/// The angular sampling of every station: `azimuth_steps` columns over a full turn times
/// `elevation_steps` rows over the vertical field of view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ScanPattern {
    /// Columns per full turn.
    pub azimuth_steps: usize,
    /// Rows over the vertical field of view.
    pub elevation_steps: usize,
}

impl ScanPattern {
    /// Rays cast by one station.
    pub fn rays_per_station(&self) -> usize {
        self.azimuth_steps * self.elevation_steps
    }

    /// The azimuth step (degrees).
    pub fn azimuth_step_deg(&self) -> f64 {
        360.0 / self.azimuth_steps.max(1) as f64
    }

    /// A near-square pattern with about `rays` rays per station over an elevation span of
    /// `span_rad`.
    pub(crate) fn with_rays(rays: f64, span_rad: f64) -> Self {
        let rays = rays.max(8.0);
        let step = (std::f64::consts::TAU * span_rad / rays).sqrt();
        let elevation_steps = ((span_rad / step).round() as usize).max(2);
        let azimuth_steps = ((rays / elevation_steps as f64).round() as usize).max(4);
        Self { azimuth_steps, elevation_steps }
    }
}

fn invalid(field: &str, value: impl ToString, reason: &str) -> Error {
    Error::InvalidSpec {
        field: field.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

impl ScanOptions {
    /// Checks the options' ranges (see each field).
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = TARGET_POINTS_RANGE;
        if !(lo..=hi).contains(&self.target_points) {
            return Err(invalid(
                "target_points",
                self.target_points,
                "must be between 1000 and 200000000",
            ));
        }
        if !(self.range_noise_m.is_finite() && (0.0..=0.1).contains(&self.range_noise_m)) {
            return Err(invalid(
                "range_noise_m",
                self.range_noise_m,
                "must be between 0 and 0.1 m",
            ));
        }
        if !(self.max_range_m.is_finite() && (1.0..=1000.0).contains(&self.max_range_m)) {
            return Err(invalid("max_range_m", self.max_range_m, "must be between 1 and 1000 m"));
        }
        if !(self.min_range_m.is_finite()
            && self.min_range_m >= 0.0
            && self.min_range_m < self.max_range_m)
        {
            return Err(invalid(
                "min_range_m",
                self.min_range_m,
                "must be at least 0 and below max_range_m",
            ));
        }
        let (a, b) = (self.elevation_min_deg, self.elevation_max_deg);
        if !(a.is_finite() && (-90.0..90.0).contains(&a)) {
            return Err(invalid("elevation_min_deg", a, "must be in [-90, 90)"));
        }
        if !(b.is_finite() && b > a && b <= 90.0) {
            return Err(invalid(
                "elevation_max_deg",
                b,
                "must be above elevation_min_deg and at most 90",
            ));
        }
        Ok(())
    }

    pub(crate) fn elevation_span_rad(&self) -> f64 {
        (self.elevation_max_deg - self.elevation_min_deg).to_radians()
    }
}

/// The solids and their grid: what rays are cast against.
pub(crate) struct Scene<'a> {
    pub solids: &'a [Solid],
    pub grid: &'a Grid,
}

fn reflectance(kind: SolidKind) -> f32 {
    match kind {
        SolidKind::Floor | SolidKind::Stair | SolidKind::Landing | SolidKind::Platform => 0.55,
        SolidKind::Ramp | SolidKind::Threshold => 0.45,
        SolidKind::Wall | SolidKind::Roof => 0.8,
        SolidKind::Guard => 0.35,
        SolidKind::Furniture => 0.6,
    }
}

/// Points (and intensities) of one elevation row of one station.
struct RowOut {
    points: Vec<DVec3>,
    intensity: Vec<f32>,
}

/// Casts the rays of row `row` of a station; with `keep == false` only counts hits.
#[allow(clippy::too_many_arguments)]
fn scan_row(
    scene: &Scene<'_>,
    origin: DVec3,
    station: u64,
    row: usize,
    pattern: &ScanPattern,
    az: &[(f64, f64)],
    opts: &ScanOptions,
    mailbox: &mut Mailbox,
    keep: bool,
) -> (RowOut, usize) {
    let d_el = opts.elevation_span_rad() / pattern.elevation_steps as f64;
    let el = opts.elevation_min_deg.to_radians() + (row as f64 + 0.5) * d_el;
    let (se, ce) = el.sin_cos();
    let mut out = RowOut { points: Vec::new(), intensity: Vec::new() };
    if keep {
        out.points.reserve(az.len());
        if opts.intensity {
            out.intensity.reserve(az.len());
        }
    }
    let mut hits = 0;
    let sigma = opts.range_noise_m;
    for (col, &(ca, sa)) in az.iter().enumerate() {
        let dir = DVec3::new(ce * ca, ce * sa, se);
        let ray = Ray::new(origin, dir);
        let Some(hit) = scene.grid.cast(scene.solids, &ray, opts.max_range_m, mailbox) else {
            continue;
        };
        if hit.t < opts.min_range_m {
            continue;
        }
        hits += 1;
        if !keep {
            continue;
        }
        let noise = if sigma > 0.0 {
            let bits = prng::key(opts.seed, station, row as u64, col as u64);
            prng::std_normal(bits).clamp(-4.0, 4.0) * sigma
        } else {
            0.0
        };
        out.points.push(ray.at(hit.t + noise));
        if opts.intensity {
            let cos_inc = hit.normal.dot(ray.dir).abs() as f32;
            let fall = 1.0 / (1.0 + (hit.t as f32 / 25.0).powi(2));
            let kind = scene.solids.get(hit.solid).map_or(SolidKind::Wall, |s| s.kind);
            out.intensity
                .push((reflectance(kind) * (0.25 + 0.75 * cos_inc) * fall).clamp(0.0, 1.0));
        }
    }
    (out, hits)
}

fn azimuth_table(seed: u64, station: u64, pattern: &ScanPattern) -> Vec<(f64, f64)> {
    let d_az = std::f64::consts::TAU / pattern.azimuth_steps as f64;
    let offset = prng::unit_f64(prng::key(seed, station, u64::MAX, 0xA21)) * d_az;
    (0..pattern.azimuth_steps)
        .map(|j| {
            let (s, c) = (offset + j as f64 * d_az).sin_cos();
            (c, s)
        })
        .collect()
}

/// Number of returns the stations would give with `pattern` (nothing is stored).
pub(crate) fn count_returns(
    scene: &Scene<'_>,
    stations: &[Station],
    pattern: &ScanPattern,
    opts: &ScanOptions,
) -> usize {
    let mut total = 0;
    for (si, st) in stations.iter().enumerate() {
        let az = azimuth_table(opts.seed, si as u64, pattern);
        total += (0..pattern.elevation_steps)
            .into_par_iter()
            .map_init(
                || Mailbox::new(scene.solids.len()),
                |mb, row| {
                    scan_row(scene, st.position, si as u64, row, pattern, &az, opts, mb, false).1
                },
            )
            .sum::<usize>();
    }
    total
}

/// Scans from every station with `pattern`; points are ordered by station, then row
/// (bottom first), then azimuth.
pub(crate) fn scan(
    scene: &Scene<'_>,
    stations: &[Station],
    pattern: &ScanPattern,
    opts: &ScanOptions,
) -> PointCloud {
    let mut positions = Vec::new();
    let mut intensity = Vec::new();
    for (si, st) in stations.iter().enumerate() {
        let az = azimuth_table(opts.seed, si as u64, pattern);
        let rows: Vec<RowOut> = (0..pattern.elevation_steps)
            .into_par_iter()
            .map_init(
                || Mailbox::new(scene.solids.len()),
                |mb, row| {
                    scan_row(scene, st.position, si as u64, row, pattern, &az, opts, mb, true).0
                },
            )
            .collect();
        let n: usize = rows.iter().map(|r| r.points.len()).sum();
        positions.reserve(n);
        if opts.intensity {
            intensity.reserve(n);
        }
        for r in rows {
            positions.extend_from_slice(&r.points);
            intensity.extend_from_slice(&r.intensity);
        }
    }
    let mut cloud = PointCloud::from_positions(positions);
    if opts.intensity {
        cloud.intensity = Some(intensity);
    }
    cloud
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_meets_ray_budget() {
        let span = 150f64.to_radians();
        for rays in [2_000.0, 37_000.0, 250_000.0, 1e6] {
            let p = ScanPattern::with_rays(rays, span);
            let got = p.rays_per_station() as f64;
            assert!((got / rays - 1.0).abs() < 0.03, "{rays}: {p:?}");
            // Near-square angular steps.
            let d_el = 150.0 / p.elevation_steps as f64;
            assert!((d_el / p.azimuth_step_deg() - 1.0).abs() < 0.1, "{p:?}");
        }
    }

    #[test]
    fn options_validation() {
        assert!(ScanOptions::default().validate().is_ok());
        let bad = [
            ScanOptions { target_points: 10, ..Default::default() },
            ScanOptions { range_noise_m: f64::NAN, ..Default::default() },
            ScanOptions { range_noise_m: -0.001, ..Default::default() },
            ScanOptions { max_range_m: f64::INFINITY, ..Default::default() },
            ScanOptions { min_range_m: 100.0, ..Default::default() },
            ScanOptions { elevation_min_deg: 10.0, elevation_max_deg: 5.0, ..Default::default() },
            ScanOptions { elevation_max_deg: 95.0, ..Default::default() },
        ];
        for o in bad {
            assert!(matches!(o.validate(), Err(Error::InvalidSpec { .. })), "{o:?}");
        }
    }
}

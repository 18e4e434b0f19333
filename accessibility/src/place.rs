//! How well the scan resolves what a criterion measures at one place: the standard
//! uncertainty of a height difference (a riser, a rise) and of a horizontal length (a
//! width, a going, a landing), from the environment's own account of its scan there
//! ([`SurfaceEvidence::scan_quality`]) and the method's validated accuracy
//! ([`tolerance`](crate::rules::tolerance)).
//!
//! Each measure has two parts (GUM, JCGM 100:2008 §4.2–4.3: type A from the data, type B
//! from what is known of the method):
//!
//! * the **method's floor**: half the environment's validated accuracy
//!   ([`SurfaceEvidence::accuracy`], read as `2u`;
//!   for a scan, [`MeasureAccuracy::SCAN`](pointenv::MeasureAccuracy::SCAN)), what the
//!   model gets wrong on a clean scan (mixed columns at nosings, clearance
//!   cylinders on a lattice);
//! * the **scan's part** at the place:
//!   * a surface's height is the mean of its scanned columns within
//!     [`QUALITY_RADIUS_M`], so its `u` is the columns' residual about their plane over
//!     the square root of their number (bridged columns carry no evidence and are not
//!     counted);
//!   * a horizontal edge (a wall's face, a surface's end) is placed by the points nearest
//!     it, so its `u` is `sqrt(σ_r² + s²/12)`: a point's range noise `σ_r` and a uniform
//!     position within one point spacing `s = 1/sqrt(density)` (GUM §4.3.7, a rectangular
//!     distribution of width `s`); a straight edge fitted along a length (a stair's nosing
//!     line) rests on a point every `s` along it, which divides that by their number's
//!     square root. The walk surface's noise and density stand for the scan's at that
//!     place, walls included.
//!
//! Heights add the two parts in quadrature: the floor is a bias of the model, the scan's
//! part the noise of a mean. Lengths take the larger: the validated accuracy was measured
//! on scans of a known density, so it already holds that scan's sampling, and a sparser or
//! noisier scan replaces it. A place with too little surface for a plane is resolved only
//! to its column: its height to `column/√12`, its edge to `column/√3` (anywhere within a
//! column either side).

use glam::DVec3;
use pointenv::{ScanQuality, SurfaceEvidence};

use crate::uncertainty::{combine, COVERAGE_K};

/// Radius of the disc whose scan stands for a place (m). Chosen: 0.3 m, a tread's depth
/// either side of a nosing and a door's reveal, which holds about 110 columns of 5 cm for
/// a plane.
pub const QUALITY_RADIUS_M: f64 = 0.3;

/// Fewest scanned columns for a mean height to rest on. Chosen: 3, the fewest that span a
/// plane; with fewer the place counts as resolved only to its column.
const MIN_SCANNED_COLUMNS: f64 = 3.0;

/// Raw points per m² of scanned walk surface: [`ScanQuality::density_per_m2`] is over the
/// whole disc of `radius`, of which a tread or a strip beside a wall may cover only part.
fn surface_density(q: &ScanQuality, radius: f64) -> f64 {
    let disc = std::f64::consts::PI * radius * radius;
    let scanned = q.columns as f64 * q.column_m * q.column_m;
    q.density_per_m2 * disc / scanned.min(disc)
}

/// Standard uncertainties of measures at places of one environment.
#[derive(Clone, Copy)]
pub struct PlaceUncertainty<'e, E: ?Sized> {
    env: &'e E,
}

impl<'e, E: SurfaceEvidence + ?Sized> PlaceUncertainty<'e, E> {
    /// Reads places of `env`.
    pub fn new(env: &'e E) -> Self {
        PlaceUncertainty { env }
    }

    fn quality(&self, at: DVec3) -> Option<ScanQuality> {
        if !at.is_finite() {
            return None;
        }
        self.env.scan_quality(at, QUALITY_RADIUS_M)
    }

    /// The scan's part of the standard uncertainty of the surface height at `at` (m): the
    /// columns' residual over the square root of the scanned columns.
    pub fn surface_height(&self, at: DVec3) -> f64 {
        match self.quality(at) {
            Some(q) if q.columns as f64 >= MIN_SCANNED_COLUMNS => {
                q.surface_rms_m / (q.columns as f64).sqrt()
            }
            Some(q) => q.column_m / 12f64.sqrt(),
            None => self.env.column_size() / 12f64.sqrt(),
        }
    }

    /// A point's range noise and the points' spacing on the surface at `at` (m), read
    /// within [`QUALITY_RADIUS_M`] or, where no walk surface is scanned that near (a wall
    /// beside a stair, a scanner's blind spot), twice as far: for an edge the surface
    /// only stands for the scanner's noise and density there.
    fn points(&self, at: DVec3) -> Option<(f64, f64)> {
        if !at.is_finite() {
            return None;
        }
        let usable = |q: &ScanQuality| q.density_per_m2 > 0.0 && q.columns > 0;
        let (q, radius) = [QUALITY_RADIUS_M, 2.0 * QUALITY_RADIUS_M]
            .into_iter()
            .find_map(|r| self.env.scan_quality(at, r).filter(usable).map(|q| (q, r)))?;
        Some((q.range_noise_m, 1.0 / surface_density(&q, radius).sqrt()))
    }

    /// The scan's part of the standard uncertainty of where a horizontal edge near `at`
    /// lies, placed by its nearest points (m): `sqrt(σ_r² + s²/12)`.
    pub fn edge(&self, at: DVec3) -> f64 {
        match self.points(at) {
            Some((noise, spacing)) => (noise * noise + spacing * spacing / 12.0).sqrt(),
            None => self.env.column_size() / 3f64.sqrt(),
        }
    }

    /// The same for a straight edge fitted along `length` m (a nosing line across a
    /// flight): the [`edge`](Self::edge) of one point over the square root of the points
    /// along it, one a spacing.
    pub fn line(&self, at: DVec3, length: f64) -> f64 {
        let spacing = self.points(at).map_or(self.env.column_size(), |p| p.1);
        let along = if length.is_finite() { (length / spacing).max(1.0) } else { 1.0 };
        self.edge(at) / along.sqrt()
    }

    /// Standard uncertainty of a height above the surface at `at` (m; a toe's clearance),
    /// with the method's validated accuracy `floor_2u`.
    pub fn height(&self, at: DVec3, floor_2u: f64) -> f64 {
        combine(&[floor_2u / COVERAGE_K, self.surface_height(at)])
    }

    /// Standard uncertainty of a distance to one face near `at` (m; a body's clearance to
    /// a wall): the larger of the method's validated accuracy `floor_2u` and the
    /// [`edge`](Self::edge)'s scan part.
    pub fn face(&self, at: DVec3, floor_2u: f64) -> f64 {
        (floor_2u / COVERAGE_K).max(self.edge(at))
    }

    /// Standard uncertainty of the height difference between the surfaces at `a` and `b`
    /// (m), with the method's validated accuracy `floor_2u` (an expanded uncertainty, as
    /// in [`tolerance`](crate::rules::tolerance)).
    pub fn rise(&self, a: DVec3, b: DVec3, floor_2u: f64) -> f64 {
        combine(&[floor_2u / COVERAGE_K, self.surface_height(a), self.surface_height(b)])
    }

    /// Standard uncertainty of a horizontal length between an edge near `a` and one near
    /// `b` (m; a width measured at one place has both at it): the larger of the method's
    /// validated accuracy `floor_2u` and the two edges' scan parts.
    pub fn length(&self, a: DVec3, b: DVec3, floor_2u: f64) -> f64 {
        (floor_2u / COVERAGE_K).max(combine(&[self.edge(a), self.edge(b)]))
    }

    /// Standard uncertainty of a going between two nosing lines near `a` and `b` across a
    /// flight `width` m wide (m): the larger of the method's validated accuracy `floor_2u`
    /// and the two [`line`](Self::line)s combined.
    pub fn going(&self, a: DVec3, b: DVec3, width: f64, floor_2u: f64) -> f64 {
        (floor_2u / COVERAGE_K).max(combine(&[self.line(a, width), self.line(b, width)]))
    }

    /// [`length`](Self::length) of a width measured across one place.
    pub fn width(&self, at: DVec3, floor_2u: f64) -> f64 {
        self.length(at, at, floor_2u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use pointenv::SurfaceColumn;

    /// A flat floor of 5 cm columns at z = 0 whose quality is given.
    struct Floor(Option<ScanQuality>);

    impl SurfaceEvidence for Floor {
        fn surface_columns(&self, _: DVec2, _: f64, _: f64, _: f64, _: &mut Vec<SurfaceColumn>) {}
        fn column_size(&self) -> f64 {
            0.05
        }
        fn accuracy(&self) -> pointenv::MeasureAccuracy {
            pointenv::MeasureAccuracy::SCAN
        }
        fn scan_quality(&self, _: DVec3, _: f64) -> Option<ScanQuality> {
            self.0
        }
    }

    /// A disc of 0.3 m fully covered holds 113 columns of 5 cm.
    fn quality(rms: f64, noise: f64, density: f64, columns: usize) -> ScanQuality {
        ScanQuality {
            surface_rms_m: rms,
            range_noise_m: noise,
            columns,
            density_per_m2: density,
            scanned_fraction: 1.0,
            bridged: false,
            voxel_m: 0.05,
            column_m: 0.05,
        }
    }

    #[test]
    fn an_exact_surface_leaves_the_method_floor() {
        let exact = Floor(Some(quality(0.0, 0.0, f64::INFINITY, 113)));
        let p = PlaceUncertainty::new(&exact);
        assert_eq!(p.rise(DVec3::ZERO, DVec3::Z, 0.003), 0.0015);
        assert_eq!(p.width(DVec3::ZERO, 0.01), 0.005);
    }

    #[test]
    fn a_noisier_or_sparser_scan_widens_every_measure() {
        let clean = Floor(Some(quality(0.001, 0.003, 4000.0, 113)));
        let noisy = Floor(Some(quality(0.004, 0.012, 4000.0, 113)));
        // Half the disc scanned, at 100 points a m² of the disc: 200 a m² of surface.
        let sparse = Floor(Some(quality(0.001, 0.003, 100.0, 57)));
        let [c, n, s] = [&clean, &noisy, &sparse].map(PlaceUncertainty::new);
        let (a, b) = (DVec3::ZERO, DVec3::Z);
        assert!(n.rise(a, b, 0.003) > c.rise(a, b, 0.003));
        assert!(s.rise(a, b, 0.003) > c.rise(a, b, 0.003));
        assert!(n.width(a, 0.01) > c.width(a, 0.01));
        // About 200 points a m² of surface: 7 cm apart, an edge to 7/√12 = 20 mm.
        let density = 100.0 * std::f64::consts::PI * 0.09 / (57.0 * 0.0025);
        let expected = (0.003f64.powi(2) + 1.0 / density / 12.0).sqrt();
        assert!((s.edge(a) - expected).abs() < 1e-12, "{} {expected}", s.edge(a));
    }

    #[test]
    fn an_unresolved_place_is_known_only_to_its_column() {
        let none = Floor(None);
        let p = PlaceUncertainty::new(&none);
        assert!((p.surface_height(DVec3::ZERO) - 0.05 / 12f64.sqrt()).abs() < 1e-12);
        assert!((p.edge(DVec3::ZERO) - 0.05 / 3f64.sqrt()).abs() < 1e-12);
        let few = Floor(Some(quality(0.001, 0.003, 4000.0, 2)));
        let p = PlaceUncertainty::new(&few);
        assert!((p.surface_height(DVec3::ZERO) - 0.05 / 12f64.sqrt()).abs() < 1e-12);
        assert!(!p.edge(DVec3::new(f64::NAN, 0.0, 0.0)).is_nan());
    }
}

//! Plan-view pictures (PNG): walk surfaces coloured by region, obstacles dark.

use std::path::Path;

use glam::DVec2;

use pointenv::{EnvironmentModel, PointClass};

/// An RGB raster over a horizontal window of the model, `pixel` metres a pixel, +y up.
#[derive(Debug, Clone)]
pub struct Plan {
    origin: DVec2,
    pixel: f64,
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

/// Errors of picture output.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The picture would be empty or absurdly large.
    #[error("a plan of {width} × {height} pixels is not drawable (pixel size {pixel} m)")]
    Size {
        /// Pixels across.
        width: usize,
        /// Pixels down.
        height: usize,
        /// Metres a pixel.
        pixel: f64,
    },
    /// Writing the file failed.
    #[error("{path}: {reason}")]
    Write {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
}

/// Largest picture side, pixels.
const MAX_SIDE: usize = 8192;

impl Plan {
    /// A white picture of the model's walk surfaces and obstacles, with a margin of 0.5 m.
    pub fn of_model(model: &EnvironmentModel, pixel: f64) -> Result<Self, PlanError> {
        Self::of_level(model, pixel, f64::NEG_INFINITY, f64::INFINITY)
    }

    /// The plan of one level: the walk surfaces whose height is in `z_lo..z_hi`, and the
    /// points from `z_lo` up to head height above `z_hi`. The window is the whole model's,
    /// so the pictures of several storeys line up.
    pub fn of_level(
        model: &EnvironmentModel,
        pixel: f64,
        z_lo: f64,
        z_hi: f64,
    ) -> Result<Self, PlanError> {
        let top = z_hi + model.params().head_height;
        let in_level = |z: f64| z >= z_lo && z < top;
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in model.q() {
            lo = lo.min(p.truncate());
            hi = hi.max(p.truncate());
        }
        let margin = DVec2::splat(0.5);
        let (lo, hi) = (lo - margin, hi + margin);
        let size = ((hi - lo) / pixel).ceil();
        let ok = pixel > 0.0 && size.is_finite() && size.x >= 1.0 && size.y >= 1.0;
        let (width, height) = if ok { (size.x as usize, size.y as usize) } else { (0, 0) };
        if !ok || width > MAX_SIDE || height > MAX_SIDE {
            return Err(PlanError::Size { width, height, pixel });
        }
        let mut plan =
            Self { origin: lo, pixel, width, height, rgb: vec![255; width * height * 3] };
        // Everything scanned, faint; then walk surfaces by region; obstacles on top.
        for p in model.q().iter().filter(|p| in_level(p.z)) {
            plan.dot(p.truncate(), [225, 225, 225]);
        }
        for r in model.regions().iter().filter(|r| r.height_m >= z_lo && r.height_m < z_hi) {
            let colour = region_colour(r.id);
            for c in model.region_footprint(r.id) {
                plan.fill_square(c, model.voxel_size(), colour);
            }
        }
        for (p, class) in model.q().iter().zip(model.classes()) {
            if *class == PointClass::Obstacle && in_level(p.z) {
                plan.dot(p.truncate(), [40, 30, 30]);
            }
        }
        Ok(plan)
    }

    fn pixel_of(&self, p: DVec2) -> Option<(usize, usize)> {
        let f = (p - self.origin) / self.pixel;
        let (x, y) = (f.x.floor(), f.y.floor());
        let inside =
            x >= 0.0 && y >= 0.0 && (x as usize) < self.width && (y as usize) < self.height;
        // Image rows run downward; plans have +y up.
        inside.then(|| (x as usize, self.height - 1 - y as usize))
    }

    /// Colour the pixel under `p`.
    pub fn dot(&mut self, p: DVec2, rgb: [u8; 3]) {
        if let Some((x, y)) = self.pixel_of(p) {
            let i = (y * self.width + x) * 3;
            self.rgb[i..i + 3].copy_from_slice(&rgb);
        }
    }

    /// Colour the square of side `side` centred on `c`.
    pub fn fill_square(&mut self, c: DVec2, side: f64, rgb: [u8; 3]) {
        let h = side / 2.0;
        let steps = (side / self.pixel).ceil().max(1.0) as usize;
        for i in 0..steps {
            for j in 0..steps {
                let p = c - DVec2::splat(h)
                    + DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * (side / steps as f64);
                self.dot(p, rgb);
            }
        }
    }

    /// Draw a line from `a` to `b`.
    pub fn line(&mut self, a: DVec2, b: DVec2, rgb: [u8; 3]) {
        let n = (a.distance(b) / self.pixel).ceil().max(1.0) as usize;
        for k in 0..=n {
            self.dot(a.lerp(b, k as f64 / n as f64), rgb);
        }
    }

    /// Picture size in pixels.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Write as PNG.
    pub fn write_png(&self, path: &Path) -> Result<(), PlanError> {
        let err = |reason: String| PlanError::Write { path: path.display().to_string(), reason };
        let file = std::fs::File::create(path).map_err(|e| err(e.to_string()))?;
        let mut enc =
            png::Encoder::new(std::io::BufWriter::new(file), self.width as u32, self.height as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().map_err(|e| err(e.to_string()))?;
        w.write_image_data(&self.rgb).map_err(|e| err(e.to_string()))?;
        w.finish().map_err(|e| err(e.to_string()))
    }
}

/// A distinct, bright colour per region (golden-angle hues).
pub fn region_colour(id: u32) -> [u8; 3] {
    let h = (id as f64 * 137.508) % 360.0;
    let (s, v) = (0.65, 0.95);
    let c = v * s;
    let x = c * (1.0 - ((h / 60.0) % 2.0 - 1.0).abs());
    let (r, g, b) = match (h / 60.0) as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [r, g, b].map(|u| ((u + m) * 255.0).round() as u8)
}

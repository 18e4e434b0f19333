//! Plan-view pictures (PNG): walk surfaces coloured by region, obstacles dark, and the
//! drawing primitives reports mark routes, footprints and findings with.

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
        let top = z_hi + model.params().head_height_m;
        let in_level = |z: f64| z >= z_lo && z < top;
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in model.q() {
            lo = lo.min(p.truncate());
            hi = hi.max(p.truncate());
        }
        let margin = DVec2::splat(0.5);
        let (lo, hi) = (lo - margin, hi + margin);
        let mut plan = Self::canvas(lo, hi, pixel)?;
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

    /// A white canvas over the window `lo..hi` (m), `pixel` metres a pixel: for side views
    /// and other pictures that are not of the model.
    pub fn canvas(lo: DVec2, hi: DVec2, pixel: f64) -> Result<Self, PlanError> {
        let size = ((hi - lo) / pixel).ceil();
        let ok = pixel > 0.0 && size.is_finite() && size.x >= 1.0 && size.y >= 1.0;
        let (width, height) = if ok { (size.x as usize, size.y as usize) } else { (0, 0) };
        if !ok || width > MAX_SIDE || height > MAX_SIDE {
            return Err(PlanError::Size { width, height, pixel });
        }
        Ok(Self { origin: lo, pixel, width, height, rgb: vec![255; width * height * 3] })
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

    /// Draw a line `width` pixels wide.
    pub fn thick_line(&mut self, a: DVec2, b: DVec2, width: f64, rgb: [u8; 3]) {
        let n = (a.distance(b) / self.pixel).ceil().max(1.0) as usize;
        for k in 0..=n {
            self.disc(a.lerp(b, k as f64 / n as f64), width * self.pixel / 2.0, rgb);
        }
    }

    /// Fill the disc of `radius` metres around `c`.
    pub fn disc(&mut self, c: DVec2, radius: f64, rgb: [u8; 3]) {
        let r = (radius / self.pixel).ceil() as i64;
        for i in -r..=r {
            for j in -r..=r {
                let d = DVec2::new(i as f64, j as f64) * self.pixel;
                if d.length() <= radius.max(self.pixel * 0.5) {
                    self.dot(c + d, rgb);
                }
            }
        }
    }

    /// Draw the circle of `radius` metres around `c`, `width` pixels wide.
    pub fn ring(&mut self, c: DVec2, radius: f64, width: f64, rgb: [u8; 3]) {
        let n = (std::f64::consts::TAU * radius / self.pixel).ceil().max(8.0) as usize;
        let at = |k: usize| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            c + DVec2::new(a.cos(), a.sin()) * radius
        };
        for k in 0..n {
            self.thick_line(at(k), at(k + 1), width, rgb);
        }
    }

    /// Write a number with its top-left corner at `at`, `scale` pixels a font pixel, on a
    /// white box so it stays legible over the drawing.
    pub fn number(&mut self, at: DVec2, n: usize, scale: usize, rgb: [u8; 3]) {
        let digits: Vec<usize> = n.to_string().bytes().map(|b| (b - b'0') as usize).collect();
        let Some((x0, y0)) = self.pixel_of(at) else { return };
        let (w, h) = (digits.len() * 4 * scale + scale, 7 * scale);
        for y in 0..h {
            for x in 0..w {
                self.put(x0 + x, y0 + y, [255, 255, 255]);
            }
        }
        for (k, &d) in digits.iter().enumerate() {
            for (row, bits) in DIGITS[d].iter().enumerate() {
                for col in 0..3 {
                    if bits & (0b100 >> col) != 0 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                let x = x0 + scale + (k * 4 + col) * scale + dx;
                                self.put(x, y0 + (row + 1) * scale + dy, rgb);
                            }
                        }
                    }
                }
            }
        }
    }

    fn put(&mut self, x: usize, y: usize, rgb: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = (y * self.width + x) * 3;
            self.rgb[i..i + 3].copy_from_slice(&rgb);
        }
    }

    /// Blend the whole picture towards white by `amount` (0 keeps it, 1 blanks it), so
    /// marks drawn afterwards stand out.
    pub fn fade(&mut self, amount: f64) {
        let k = amount.clamp(0.0, 1.0);
        for c in &mut self.rgb {
            *c = (*c as f64 + (255.0 - *c as f64) * k).round() as u8;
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

/// Digits 0–9 as 3 × 5 bitmaps, one row a byte, high bit left.
const DIGITS: [[u8; 5]; 10] = [
    [0b111, 0b101, 0b101, 0b101, 0b111],
    [0b010, 0b110, 0b010, 0b010, 0b111],
    [0b111, 0b001, 0b111, 0b100, 0b111],
    [0b111, 0b001, 0b011, 0b001, 0b111],
    [0b101, 0b101, 0b111, 0b001, 0b001],
    [0b111, 0b100, 0b111, 0b001, 0b111],
    [0b111, 0b100, 0b111, 0b101, 0b111],
    [0b111, 0b001, 0b010, 0b010, 0b010],
    [0b111, 0b101, 0b111, 0b101, 0b111],
    [0b111, 0b101, 0b111, 0b001, 0b111],
];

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

//! The file-to-project frame conversion (origin, units, up axis) and the point sink every
//! reader pushes into.

use std::path::Path;

use glam::DVec3;

use super::{ReadOptions, ReadResult, UpAxis};
use crate::{Error, PointCloud};

/// Origin shift, unit scale and up-axis rotation, in that order (see [`ReadOptions`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FrameTransform {
    origin: DVec3,
    scale: f64,
    up: UpAxis,
}

impl FrameTransform {
    pub(crate) fn new(opts: &ReadOptions) -> Self {
        Self { origin: opts.origin, scale: opts.units.metres_per_unit(), up: opts.up }
    }

    /// A file point (file units, f64) in the project frame (metres, Z up).
    #[inline]
    pub(crate) fn apply(&self, p: DVec3) -> DVec3 {
        self.up.to_z_up((p - self.origin) * self.scale)
    }
}

/// Collects points as a reader decodes them: transforms each, drops non-finite ones and
/// counts both, keeping the attribute vectors aligned with the positions.
#[derive(Debug)]
pub(crate) struct PointSink {
    tf: FrameTransform,
    positions: Vec<DVec3>,
    intensity: Option<Vec<f32>>,
    colors: Option<Vec<[u8; 3]>>,
    /// 16-bit colours whose scale is decided at the end (LAS, text): kept as is when no
    /// channel exceeds 255, else divided by 257.
    wide_colors: Option<Vec<[u16; 3]>>,
    wide_max: u16,
    read: u64,
    dropped: u64,
}

/// How a reader delivers colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ColorKind {
    /// No colours.
    None,
    /// 8-bit colours, already scaled.
    Narrow,
    /// Colours whose 8- or 16-bit scale is decided from the data (see `wide_colors`).
    Wide,
}

impl PointSink {
    pub(crate) fn new(
        opts: &ReadOptions,
        capacity: usize,
        has_intensity: bool,
        colors: ColorKind,
    ) -> Self {
        Self {
            tf: FrameTransform::new(opts),
            positions: Vec::with_capacity(capacity),
            intensity: has_intensity.then(|| Vec::with_capacity(capacity)),
            colors: (colors == ColorKind::Narrow).then(|| Vec::with_capacity(capacity)),
            wide_colors: (colors == ColorKind::Wide).then(|| Vec::with_capacity(capacity)),
            wide_max: 0,
            read: 0,
            dropped: 0,
        }
    }

    /// Records read so far.
    pub(crate) fn read(&self) -> u64 {
        self.read
    }

    /// Adds a point with 8-bit colour (ignored when the sink has no colours). Returns false
    /// when it was dropped as non-finite.
    #[inline]
    pub(crate) fn push(&mut self, p: DVec3, intensity: f32, color: [u8; 3]) -> bool {
        self.read += 1;
        let q = self.tf.apply(p);
        if !q.is_finite() {
            self.dropped += 1;
            return false;
        }
        self.positions.push(q);
        if let Some(v) = &mut self.intensity {
            v.push(intensity);
        }
        if let Some(v) = &mut self.colors {
            v.push(color);
        }
        true
    }

    /// Adds a point with a colour of undecided 8- or 16-bit scale.
    #[inline]
    pub(crate) fn push_wide(&mut self, p: DVec3, intensity: f32, color: [u16; 3]) {
        if self.push(p, intensity, [0; 3]) {
            if let Some(v) = &mut self.wide_colors {
                self.wide_max = self.wide_max.max(color[0]).max(color[1]).max(color[2]);
                v.push(color);
            }
        }
    }

    /// The result, or `EmptyCloud` when no point was kept.
    pub(crate) fn finish(self, path: &Path) -> Result<ReadResult, Error> {
        if self.positions.is_empty() {
            return Err(Error::EmptyCloud {
                path: path.to_path_buf(),
                read: self.read,
                dropped: self.dropped,
            });
        }
        let colors = match self.wide_colors {
            Some(wide) => {
                let sixteen = self.wide_max > 255;
                Some(wide.into_iter().map(|c| c.map(|v| narrow(v, sixteen))).collect())
            }
            None => self.colors,
        };
        Ok(ReadResult {
            cloud: PointCloud { positions: self.positions, intensity: self.intensity, colors },
            points_read: self.read,
            points_dropped: self.dropped,
        })
    }
}

fn narrow(v: u16, sixteen: bool) -> u8 {
    if sixteen {
        (v >> 8) as u8
    } else {
        v as u8
    }
}

/// A 16-bit colour channel in 8 bits (`65535 → 255`).
#[inline]
pub(crate) fn u16_to_u8(v: u16) -> u8 {
    (v >> 8) as u8
}

/// A colour channel given as a float, normalised 0–1 (the PLY and E57 convention),
/// clamped.
#[inline]
pub(crate) fn float_to_u8(v: f64) -> u8 {
    if v.is_finite() {
        (v.clamp(0.0, 1.0) * 255.0).round() as u8
    } else {
        0
    }
}

/// An integer colour channel clamped to 0–255.
#[inline]
pub(crate) fn int_to_u8(v: i64) -> u8 {
    v.clamp(0, 255) as u8
}

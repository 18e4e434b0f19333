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
/// counts both. Into a [`PointCloud`], keeping the attribute vectors aligned with the
/// positions, or, streaming, in chunks of positions handed to a consumer as they fill (the
/// cloud is never held whole; attributes are not kept).
pub(crate) struct PointSink<'a> {
    tf: FrameTransform,
    store: Store<'a>,
    read: u64,
    dropped: u64,
}

enum Store<'a> {
    Cloud(Box<CloudStore>),
    Stream { chunk: Vec<DVec3>, consumer: Consumer<'a> },
}

#[derive(Debug, Default)]
struct CloudStore {
    positions: Vec<DVec3>,
    intensity: Option<Vec<f32>>,
    colors: Option<Vec<[u8; 3]>>,
    /// 16-bit colours whose scale is decided at the end (LAS, text): kept as is when no
    /// channel exceeds 255, else divided by 257.
    wide_colors: Option<Vec<[u16; 3]>>,
    wide_max: u16,
}

/// Where a streaming read hands its chunks of positions.
pub(crate) type Consumer<'a> = &'a mut dyn FnMut(&[DVec3]);

/// Positions a streaming sink hands its consumer at a time.
pub(crate) const STREAM_CHUNK: usize = 1 << 16;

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

impl<'a> PointSink<'a> {
    /// A sink into a cloud of `capacity` points (the reader's checked estimate), or into
    /// `stream` when given (then `capacity` and the attributes are ignored).
    pub(crate) fn new(
        opts: &ReadOptions,
        stream: Option<Consumer<'a>>,
        capacity: usize,
        has_intensity: bool,
        colors: ColorKind,
    ) -> Self {
        let store = match stream {
            Some(consumer) => Store::Stream { chunk: Vec::with_capacity(STREAM_CHUNK), consumer },
            None => Store::Cloud(Box::new(CloudStore {
                positions: Vec::with_capacity(capacity),
                intensity: has_intensity.then(|| Vec::with_capacity(capacity)),
                colors: (colors == ColorKind::Narrow).then(|| Vec::with_capacity(capacity)),
                wide_colors: (colors == ColorKind::Wide).then(|| Vec::with_capacity(capacity)),
                wide_max: 0,
            })),
        };
        Self { tf: FrameTransform::new(opts), store, read: 0, dropped: 0 }
    }

    /// Records read so far.
    pub(crate) fn read(&self) -> u64 {
        self.read
    }

    /// Adds a point with 8-bit colour (ignored when the sink keeps no colours).
    #[inline]
    pub(crate) fn push(&mut self, p: DVec3, intensity: f32, color: [u8; 3]) {
        if let Some(c) = self.position(p) {
            if let Some(v) = &mut c.intensity {
                v.push(intensity);
            }
            if let Some(v) = &mut c.colors {
                v.push(color);
            }
        }
    }

    /// Adds a point with a colour of undecided 8- or 16-bit scale.
    #[inline]
    pub(crate) fn push_wide(&mut self, p: DVec3, intensity: f32, color: [u16; 3]) {
        if let Some(c) = self.position(p) {
            if let Some(v) = &mut c.intensity {
                v.push(intensity);
            }
            if let Some(v) = &mut c.wide_colors {
                c.wide_max = c.wide_max.max(color[0]).max(color[1]).max(color[2]);
                v.push(color);
            }
        }
    }

    /// Counts, transforms and stores a position; the cloud's attribute vectors when it
    /// was kept in a cloud, `None` when it was dropped as non-finite or streamed.
    #[inline]
    fn position(&mut self, p: DVec3) -> Option<&mut CloudStore> {
        self.read += 1;
        let q = self.tf.apply(p);
        if !q.is_finite() {
            self.dropped += 1;
            return None;
        }
        match &mut self.store {
            Store::Cloud(c) => {
                c.positions.push(q);
                Some(c)
            }
            Store::Stream { chunk, consumer } => {
                chunk.push(q);
                if chunk.len() == STREAM_CHUNK {
                    consumer(chunk);
                    chunk.clear();
                }
                None
            }
        }
    }

    /// The result (an empty cloud when streamed), or `EmptyCloud` when no point was kept.
    pub(crate) fn finish(self, path: &Path) -> Result<ReadResult, Error> {
        if self.read == self.dropped {
            return Err(Error::EmptyCloud {
                path: path.to_path_buf(),
                read: self.read,
                dropped: self.dropped,
            });
        }
        let cloud = match self.store {
            Store::Cloud(c) => {
                let colors = match c.wide_colors {
                    Some(wide) => {
                        let sixteen = c.wide_max > 255;
                        Some(wide.into_iter().map(|v| v.map(|v| narrow(v, sixteen))).collect())
                    }
                    None => c.colors,
                };
                PointCloud { positions: c.positions, intensity: c.intensity, colors }
            }
            Store::Stream { chunk, consumer } => {
                if !chunk.is_empty() {
                    consumer(&chunk);
                }
                PointCloud::default()
            }
        };
        Ok(ReadResult { cloud, points_read: self.read, points_dropped: self.dropped })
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

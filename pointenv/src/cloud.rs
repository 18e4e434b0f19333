//! The point cloud type every reader produces and the model builder consumes, and
//! [`PointSource`]: points the builder reads in chunks, never holding them whole.

use glam::DVec3;

/// Points that can be handed out in chunks, more than once, in the same order each time:
/// what [`EnvironmentBuilder::build_streamed`](crate::EnvironmentBuilder::build_streamed)
/// reads a cloud through (twice: once for its extent, once to voxelize), so that a scan
/// larger than memory is modelled in memory that follows Q. A file streamed from disk is
/// [`crate::io::CloudFile`]; a [`PointCloud`] in memory is one too.
///
/// Contract: positions in the project's frame (metres, Z up); non-finite ones may be
/// among them (the builder drops and counts them); every pass delivers the same points
/// in the same order (a source whose second pass differs is an error, not a model).
pub trait PointSource {
    /// Hands every point to `chunk`, in chunks of any size.
    ///
    /// # Errors
    ///
    /// Whatever reading the points can fail with (a file's I/O or format error).
    fn for_each_chunk(&mut self, chunk: &mut dyn FnMut(&[DVec3])) -> crate::Result<()>;
}

impl PointSource for PointCloud {
    fn for_each_chunk(&mut self, chunk: &mut dyn FnMut(&[DVec3])) -> crate::Result<()> {
        self.positions.chunks(1 << 16).for_each(chunk);
        Ok(())
    }
}

/// A point cloud: f64 positions in metres, Z up, with optional per-point attributes.
///
/// Readers convert units, up axis and origin shift on the way in (see
/// [`crate::io::ReadOptions`]), so a `PointCloud` is always in the project's frame.
/// Attribute vectors, when present, have exactly one entry per position.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// Point positions (m).
    pub positions: Vec<DVec3>,
    /// Intensity per point, in the file's own scale, if the file has it.
    pub intensity: Option<Vec<f32>>,
    /// Colour per point (8-bit RGB), if the file has it.
    pub colors: Option<Vec<[u8; 3]>>,
}

impl PointCloud {
    /// A cloud of bare positions.
    pub fn from_positions(positions: Vec<DVec3>) -> Self {
        Self { positions, intensity: None, colors: None }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when the cloud has no point.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Axis-aligned bounds `(min, max)`, or `None` for an empty cloud.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))))
    }
}

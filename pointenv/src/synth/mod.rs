//! Synthetic scanned buildings with their ground truth.
//!
//! [`SyntheticBuilding::office`] lays out a parametric two-storey office
//! ([`OfficeSpec`]) from convex solids (boxes, and boxes with a sloped top for ramps and
//! parapets); [`SyntheticBuilding::stair_case`] lays out a stand-alone stair case
//! ([`StairSpec`]: straight, L, U or winder) from convex prisms; [`SyntheticBuilding::scan`] "scans" it by ray casting from scanner stations
//! in every room, corridor, landing and on the stair's head ([`ScanOptions`]); and
//! [`SyntheticBuilding::truth`] tells what is where ([`BuildingTruth`]), for tests and for
//! `scanwalk synth`, which writes it next to the cloud as `<cloud file>.truth.json`.
//! Everything is deterministic: the same spec and seed give a bit-identical cloud.
//!
//! # The reference office (`OfficeSpec::default()`)
//!
//! Metres, Z up; the building is 30 × 20 m outside, exterior walls 0.3 m, interior walls
//! 0.15 m, storeys 2.89 m floor to floor (ground floor z = 0, upper floor z = 2.89),
//! slabs 0.25 m (ceilings at 2.64 m and 5.53 m). Ground floor:
//!
//! ```text
//!  y=20 +-------------+----------------------------------------------+--------------+
//!       |             | ramp lane 4 (-x) 2.17->2.89   top block z=2.89 <- exit west |
//!       |  room_n1    | ramp lane 3 (+x) 1.45->2.17  | landings at  |              |
//!       |  meeting    | ramp lane 2 (-x) 0.72->1.45  | 0.72 / 2.17  |  room_n2     |
//!       |  (table)    | ramp lane 1 (+x) 0->0.72     | (east end)   |  office      |
//!       |             |  y=14.5 .......slot........  |              |              |
//!       |             |  stair 17 x 0.17 (+x) | atrium under gallery|              |
//!  y=10 +----[n1]-----+--[ atrium_g 4 m ]------------------------+-------[n2]-------+
//!  entrance >  corridor_g  (y 8..10, x 0.3..29.7)                                   |
//!  y=8  +--------[s1]-------+---------[s2 0.75]--------+------[s3 1.0, 12 mm]-------+
//!       |  room_s1 office   |  room_s2 office          |  room_s3: 1:8 ramp -> platform
//!       |  desks, cabinet   |  desks, cabinet          |  (0.3 m, x 26..29.7)       |
//!  y=0  +-------------------+--------------------------+----------------------------+
//!      x=0                x=10                       x=20                         x=30
//! ```
//!
//! * **Corridor** `corridor_g`, clear y 8–10, from the **entrance** (west wall, 1.0 m
//!   wide, y 8.5–9.5) to the east wall. Rooms south: `room_s1` (x 0.3–10), `room_s2`
//!   (x 10.15–20, door 0.75 m), `room_s3` (x 20.15–29.7, door 1.0 m with a 12 mm
//!   threshold). North: `room_n1` (x 0.3–8), the **atrium** (x 8.15–22.12, open to the
//!   roof over the stair and the ramp), `room_n2` (x 22.27–29.7). Doors are 2.1 m high,
//!   in the middle of each room's corridor wall; the atrium opens on the corridor through
//!   `atrium_g` (x 8.3–12.3).
//! * **Stair**: straight, rising +x from the first riser at x = 10.2 to the stair head at
//!   x = 14.68 (16 treads of 0.28 m), y 12.0–13.2 (1.2 m between 0.1 m parapets),
//!   17 risers of 0.17 m. Its foot is reached from the atrium's west part (x 8.15–10.2);
//!   its head lands on the upper **gallery**.
//! * **Long ramp**: a 1:12 switchback of 4 runs of 8.67 m (rise 0.7225 m each) in lanes
//!   along x, 1.2 m clear, separated by 0.1 m parapets (1 m above the higher lane):
//!   lane 1 y 14.6–15.8 (+x), lane 2 y 15.9–17.1 (−x), lane 3 y 17.2–18.4 (+x),
//!   lane 4 y 18.5–19.7 (−x); runs over x 11.825–20.495; 1.525 m landings at the east
//!   end (z 0.7225 for lanes 1–2, 2.1675 for lanes 3–4) and the west end (z 1.445 for
//!   lanes 2–3). It starts on the ground floor at the west end of lane 1 and ends at the
//!   west end of lane 4 on the top block (z = 2.89, x 10.2–11.825), which joins the
//!   upper floor's west strip.
//! * **Platform** in `room_s3`: x 26–29.7, y 0.3–5.0, 0.3 m high, reached by a 1:8 ramp
//!   (x 23.6–26.0, y 1.5–2.7).
//! * **Upper floor** (z = 2.89): the same rooms (`room_us1..3`, `room_un1`, `room_un2`)
//!   along `corridor_u`; over the atrium a floor with one opening over the stair and the
//!   ramp, fenced by balustrades (toe board, mid and top rail at 1.05 m, posts): the
//!   walkway (y 10.15–11.9) that opens on the corridor over x 8.3–21.97 (`atrium_u`),
//!   the west strip (x 8.15–10.2) to the ramp's top block, and the gallery east of the
//!   stair head (x 14.68–22.12, y 11.9–14.5).
//! * Furniture (desks 0.75 m, cabinets 1.9 m, tables 0.74 m) stands along the rooms'
//!   walls, leaving each room's middle free.
//!
//! Named places ([`BuildingTruth::places`]) include `entrance` (0.9, 9, 0), `top`
//! (28.7, 9, 2.89), `stair_bottom`, `stair_top`, `ramp_bottom`, `ramp_top`,
//! `ramp_landing_1..3`, `steep_ramp_bottom`, `steep_ramp_top`, `platform`, and every
//! room's middle. The exact numbers for any spec are in the truth.
//!
//! # Stair cases (`StairSpec`)
//!
//! Metres, Z up. **Convention**: [`StairSpec::origin`] is the middle of the first riser
//! where it meets the bottom floor; with [`StairSpec::rotation_deg`] = 0 the first flight
//! rises along +x (its clear width spans y = −w/2…w/2); a rotation turns everything
//! anticlockwise about the vertical through the origin. "Left" and "right" are as seen
//! walking up. With `turn: left` and no rotation (w = width, g = going):
//!
//! ```text
//!   L                          U                             winder (3 winders)
//!         | flight 2 (+y) |    top <- flight 2 (-x) |        |   flight 2 (+y)   |
//!         |               |    ---------------------+ half   |                   |
//!  -------+ . . . . . . . +    ....U_GAP (well/wall)| landing+--------P----------+
//!  bottom > flight 1 (+x) |    bottom > flight 1 (+x)|       bottom > flight 1  |\ 3 /|
//!  -------+---------------+    ---------------------+        -------+-----------| 2 \ |
//!   x=0    x=k1*g  quarter landing w x w                              x=a1*g   |__1__\|
//! ```
//!
//! * **Risers**: [`StairSpec::risers`], or `round(total_rise / riser)` with the actual
//!   riser `total_rise / count`, or [`DEFAULT_RISERS`]. All risers are equal.
//! * **Straight**: `n − 1` treads of going g, then the top floor.
//! * **L**: flight 1 takes `ceil(n / 2)` risers (the last one onto the landing), a square
//!   quarter landing w × w, flight 2 (turned 90° to the turn side) the rest.
//! * **U**: as L, but the half landing is (2w + [`U_GAP_M`]) × w and flight 2 runs back
//!   beside flight 1, [`U_GAP_M`] = 0.2 m away (a wall on the inner side fills the gap;
//!   without one it is an open well).
//! * **Winder**: flight 1, then the quarter turn's square w × w cut into
//!   [`StairSpec::winders`] kite-shaped treads by lines from the inner corner `P` at equal
//!   angles, then flight 2; the `n − 1 − winders` straight treads are shared between the
//!   flights, the larger half first.
//! * **Walking line** ([`StairTruth::walking_line`]): the centre line of a straight stair;
//!   on a turning stair [`WALKING_LINE_FROM_INNER_M`] = 0.5 m from the inner edge (the
//!   centre line when narrower than 1 m), straight along the flights and on arcs about the
//!   inner corner(s) across landings and winders. Each tread's
//!   [`going`](TreadTruth::going) is its length of the line: g on straight treads, the
//!   arc `offset × 90° / winders` on a winder (0.26 m at 0.5 m and 3 winders).
//! * **Closed risers**: each tread (and landing, and the top floor) is a solid block from
//!   the bottom floor up; **open risers**: slabs [`StairSpec::tread_thickness_m`] thick
//!   with nothing between them (no nosing either way: the tread's front edge is on the
//!   riser line).
//! * **Walls**: [`WALL_THICKNESS_M`] thick along the clear edge of every flight and
//!   landing on the walled side(s), from below the ground slab to 2.2 m above the top
//!   floor; an open side has no wall and no rail.
//! * **Floors**: the ground slab (its top is the bottom floor) reaches 1 m beyond
//!   everything; the top floor is [`StairSpec::floor_depth_m`] deep past the last riser and
//!   reaches 1 m beyond the last flight's sides (not on a U stair's inner side, over the
//!   bottom flight).
//! * **Places**: `bottom` 1 m before the first riser and `top` 1 m past the last, both on
//!   the centre line of their flight, and `landing` at the landing's centre (L, U).
//! * **Stations**: `bottom` (2 m before the first riser), `top` (1.5 m past the last),
//!   `landing`, `winders` (on the middle winder), and on each flight one in the middle
//!   (3–7 treads) or two at a quarter and three quarters (8 or more; on its first and
//!   last treads when the tread half way between would lie in both blind discs). A steep flight
//!   (pitch over 45°, whose treads the top station cannot see past the nosings) gets
//!   instead a `foot_k` station just past its first tread's blind disc (in the landing's
//!   far corner when it starts from one) and one every few treads from its first, each
//!   seeing the treads between its blind disc and its head height.
//!
//! The truth's [`StairTruth`] gives every tread's polygon, height and going on the walking
//! line, the [`flights`](StairTruth::flights) (straight runs of parallel risers, the
//! risers onto and off a landing included), the landings, the walking line and both
//! [`sides`](StairTruth::sides); [`BuildingTruth::floors`] are `bottom` and `top`.
//!
//! # Scanning
//!
//! 30 stations in the reference office ([`SyntheticBuilding::stations`]): 3 per
//! corridor, one per room, the platform, two in the atrium, two on the stair (at a
//! quarter and three quarters of its treads), the stair head, the walkway, the gallery,
//! the west strip, and the ramp's foot, landings and top. Each scanner head is
//! [`SCANNER_HEAD_M`] = 1.5 m above its floor and sweeps the same regular angular grid
//! ([`ScanPattern`]): a full turn in azimuth, elevations −60°…+90° by default (so there is
//! a blind disc of ≈ 0.87 m radius on the floor under each scanner), the steps chosen
//! from [`ScanOptions::target_points`]. A ray returns the first solid it enters within
//! [`ScanOptions::max_range_m`]; its range gets Gaussian noise of
//! [`ScanOptions::range_noise_m`] (3 mm by default, clipped at ±4σ) drawn from a hash of
//! `(seed, station, row, column)`, so the cloud does not depend on the thread count.
//! Ray casting walks a uniform 1 m grid over the footprints; 7 M points take about 2 s
//! on two cores (release build).

mod accel;
mod geometry;
mod office;
pub(crate) mod prng;
mod scanner;
mod slab;
mod spec;
mod stair;
mod stair_plan;
mod stair_spec;
mod truth;
mod voxel_centres;

pub use geometry::{Hit, Plane, Ray, Solid, SolidKind};
pub use office::{BUILDING_LENGTH_M, BUILDING_WIDTH_M};
pub use scanner::{ScanOptions, ScanPattern, Station, SCANNER_HEAD_M, TARGET_POINTS_RANGE};
pub use spec::{default_door_widths, OfficeSpec, DOOR_NAMES};
pub use stair::WALL_THICKNESS_M;
pub use stair_plan::{U_GAP_M, WALKING_LINE_FROM_INNER_M};
pub use stair_spec::{Side, StairShape, StairSpec, Turn, Walls, DEFAULT_RISERS};
pub use truth::{
    BuildingSpec, BuildingTruth, DoorTruth, FlightTruth, FloorTruth, FurnitureTruth, LandingTruth,
    RampRunTruth, RampTruth, RoomTruth, StairSideTruth, StairTruth, StationTruth, TreadTruth,
};
pub use voxel_centres::voxel_centres;

use glam::DVec3;

use crate::{PointCloud, Result};
use accel::{Grid, Mailbox};
use scanner::Scene;

/// Grid cell size of the ray-casting accelerator (m).
const GRID_CELL_M: f64 = 1.0;
/// Rays per station of the pilot scan that measures the fraction of rays returning.
const PILOT_RAYS_PER_STATION: f64 = 1_500.0;

/// A synthetic building: its spec, solids, scanner stations and ground truth.
#[derive(Debug, Clone)]
pub struct SyntheticBuilding {
    /// The spec it was laid out from.
    pub spec: BuildingSpec,
    solids: Vec<Solid>,
    grid: Grid,
    stations: Vec<Station>,
    truth: BuildingTruth,
}

impl SyntheticBuilding {
    /// Lays out the two-storey office of `spec` (see the [module docs](self)).
    ///
    /// # Errors
    ///
    /// [`crate::Error::InvalidSpec`] when a field is not finite or out of range, or when
    /// the stair, the ramps or a door do not fit the 30 × 20 m plan; the error names the
    /// field and says what is available.
    ///
    /// # Example
    ///
    /// ```
    /// use pointenv::synth::{OfficeSpec, ScanOptions, SyntheticBuilding};
    ///
    /// let building = SyntheticBuilding::office(OfficeSpec::default())?;
    /// let truth = building.truth();
    /// assert_eq!(truth.stair.riser_heights.len(), 17);
    /// let top = truth.places["top"];
    /// assert!((top[2] - 2.89).abs() < 1e-12);
    ///
    /// let cloud = building.scan(&ScanOptions { target_points: 20_000, seed: 7, ..Default::default() })?;
    /// assert!((cloud.len() as f64 - 20_000.0).abs() < 2_000.0);
    /// # Ok::<(), pointenv::Error>(())
    /// ```
    pub fn office(spec: OfficeSpec) -> Result<Self> {
        spec.validate()?;
        let office::Office { solids, truth, stations } = office::build(&spec)?;
        let grid = Grid::build(&solids, GRID_CELL_M);
        Ok(Self { spec: BuildingSpec::Office(spec), solids, grid, stations, truth })
    }

    /// Lays out the stand-alone stair case of `spec` (see the [module docs](self)).
    ///
    /// # Errors
    ///
    /// [`crate::Error::InvalidSpec`] when a field is not finite or out of range, or the
    /// riser count does not suit the shape; the error names the field.
    ///
    /// # Example
    ///
    /// ```
    /// use pointenv::synth::{StairShape, StairSpec, SyntheticBuilding};
    ///
    /// let spec = StairSpec { risers: Some(12), ..StairSpec::new(StairShape::L, 0.18, 0.27, 1.0) };
    /// let building = SyntheticBuilding::stair_case(spec)?;
    /// let stair = &building.truth().stair;
    /// assert_eq!(stair.flights.len(), 2);
    /// assert_eq!(stair.landings.len(), 1);
    /// assert!((building.truth().places["top"][2] - 12.0 * 0.18).abs() < 1e-12);
    /// # Ok::<(), pointenv::Error>(())
    /// ```
    pub fn stair_case(spec: StairSpec) -> Result<Self> {
        spec.validate()?;
        let stair::StairCase { solids, truth, stations } = stair::build(&spec)?;
        let grid = Grid::build(&solids, GRID_CELL_M);
        Ok(Self { spec: BuildingSpec::StairCase(spec), solids, grid, stations, truth })
    }

    /// The ground truth (geometry, stair, ramps, doors, places, stations).
    pub fn truth(&self) -> &BuildingTruth {
        &self.truth
    }

    /// Every solid of the building.
    pub fn solids(&self) -> &[Solid] {
        &self.solids
    }

    /// The scanner stations [`scan`](Self::scan) uses.
    pub fn stations(&self) -> &[Station] {
        &self.stations
    }

    /// The angular pattern that makes all stations together return about
    /// `opts.target_points` points: a pilot scan measures which fraction of rays returns
    /// (rays escape through the entrance or exceed the range), then the steps are chosen.
    ///
    /// # Errors
    ///
    /// [`crate::Error::InvalidSpec`] when `opts` is out of range ([`ScanOptions::validate`]).
    pub fn plan_scan(&self, opts: &ScanOptions) -> Result<ScanPattern> {
        self.plan_scan_for(&self.stations, opts)
    }

    fn plan_scan_for(&self, stations: &[Station], opts: &ScanOptions) -> Result<ScanPattern> {
        opts.validate()?;
        let span = opts.elevation_span_rad();
        let n_st = stations.len().max(1) as f64;
        let want = opts.target_points as f64 / n_st;
        let pilot = ScanPattern::with_rays(want.min(PILOT_RAYS_PER_STATION), span);
        let scene = Scene { solids: &self.solids, grid: &self.grid };
        let returns = scanner::count_returns(&scene, stations, &pilot, opts);
        let cast = (pilot.rays_per_station() * stations.len()).max(1);
        let fraction = (returns as f64 / cast as f64).max(0.05);
        Ok(ScanPattern::with_rays(want / fraction, span))
    }

    /// Scans the building from all its stations, with about `opts.target_points` points
    /// in total (within a few per cent). Positions are f64 metres, Z up; intensity is
    /// attached when `opts.intensity`. Points are ordered by station, then elevation row,
    /// then azimuth.
    ///
    /// # Errors
    ///
    /// [`crate::Error::InvalidSpec`] when `opts` is out of range.
    pub fn scan(&self, opts: &ScanOptions) -> Result<PointCloud> {
        let pattern = self.plan_scan(opts)?;
        Ok(self.scan_with(&self.stations, &pattern, opts))
    }

    /// Scans from the given stations with a given pattern (`opts.target_points` is not
    /// used; noise, range, field of view, seed and intensity are). Use it to scan from one
    /// station, or from stations of your own.
    pub fn scan_with(
        &self,
        stations: &[Station],
        pattern: &ScanPattern,
        opts: &ScanOptions,
    ) -> PointCloud {
        let scene = Scene { solids: &self.solids, grid: &self.grid };
        scanner::scan(&scene, stations, pattern, opts)
    }

    /// The first solid `ray` enters within `max_range` metres.
    pub fn cast_ray(&self, ray: &Ray, max_range: f64) -> Option<Hit> {
        let mut mb = Mailbox::new(self.solids.len());
        self.grid.cast(&self.solids, ray, max_range, &mut mb)
    }

    /// Height (m) of the walk surface at `(x, y)` nearest to `near_z`; see
    /// [`BuildingTruth::walk_surface_height`].
    pub fn walk_surface_height(&self, x: f64, y: f64, near_z: f64) -> Option<f64> {
        truth::walk_surface_height(&self.solids, x, y, near_z)
    }

    /// Distance (m) from `p` to the nearest solid's surface; see
    /// [`Solid::boundary_distance`].
    pub fn distance_to_surface(&self, p: DVec3) -> f64 {
        truth::distance_to_surface(&self.solids, p)
    }
}

/// The reference office scanned with about `points` points and noise seed `seed`, with
/// its ground truth: the embedded default building of `scanwalk synth`.
///
/// # Errors
///
/// [`crate::Error::InvalidSpec`] when `points` is outside [`TARGET_POINTS_RANGE`].
///
/// # Example
///
/// ```
/// let (cloud, truth) = pointenv::synth::office(10_000, 1)?;
/// assert!(cloud.len() > 9_000 && cloud.len() < 11_000);
/// assert!(truth.places.contains_key("entrance"));
/// # Ok::<(), pointenv::Error>(())
/// ```
pub fn office(points: usize, seed: u64) -> Result<(PointCloud, BuildingTruth)> {
    let building = SyntheticBuilding::office(OfficeSpec::default())?;
    let cloud =
        building.scan(&ScanOptions { target_points: points, seed, ..ScanOptions::default() })?;
    Ok((cloud, building.truth))
}

/// The stair case of `spec` scanned with about `points` points and noise seed `seed`, with
/// its ground truth: what `scanwalk synth stair` writes.
///
/// # Errors
///
/// [`crate::Error::InvalidSpec`] when the spec is invalid or `points` is outside
/// [`TARGET_POINTS_RANGE`].
pub fn stair_case(
    spec: StairSpec,
    points: usize,
    seed: u64,
) -> Result<(PointCloud, BuildingTruth)> {
    let building = SyntheticBuilding::stair_case(spec)?;
    let cloud =
        building.scan(&ScanOptions { target_points: points, seed, ..ScanOptions::default() })?;
    Ok((cloud, building.truth))
}

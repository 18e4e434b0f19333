//! The report's 3D scene as binary glTF 2.0 (`.glb`): the building's points, and for each
//! evaluation its route, footprints, pins at the start, goal, stop and every finding, and
//! the digital human with its walk as a node animation. Opens in Blender and in any glTF
//! viewer; the report's `index.html` shows it (`crate::viewer`).
//!
//! # Frame
//!
//! Everything is written in this crate's frame (metres, Z up) under one root node,
//! `scanwalk`, whose rotation (−90° about X) turns it into glTF's Y up: a point `(x, y, z)`
//! is at glTF `(x, z, −y)`. Node translations inside are the model's coordinates, so a
//! finding's pin has exactly the finding's `location`.
//!
//! # Names (what the viewer looks up)
//!
//! Node names use `-` between parts: three.js's loader strips `/ . : [ ]` from names.
//!
//! * `environment`: Q, thinned to [`MAX_POINTS`], as two point primitives:
//!   `environment-walk` (walk surfaces in their regions' colours, obstacles dark grey) and
//!   `environment-other` (walls above head height, ceilings: light grey).
//! * `evaluation-{i}`: evaluation `i` of the report (its order in `report.json`), with
//!   children `…-route` (the target trajectory, a line), `…-refused` (for a refused route:
//!   the way the body would take without its step and slope limits), `…-footprints`,
//!   `…-start`, `…-goal`, `…-stop` (where a walk stopped short), `…-finding-{j}` (finding
//!   `j` of the evaluation's `findings`, at its location) and `…-human-pelvis` with the
//!   other joints below it (`…-human-knee_l`, …; a walking profile with a walk).
//! * Animation `evaluation-{i}-walk`: the walk's frames, keyed at `frame × frame_time`.

mod builder;
mod environment;
mod human;
mod marks;

use std::path::Path;

use glam::DVec3;
use gltf_json as json;
use json::mesh;

use accessibility::{Finding, Severity};
use dhm::Body;
use gait::Walk;
use pointenv::EnvironmentModel;
use routegraph::Plan;

use crate::evaluation_report::Traced;
use builder::{GltfBuilder, Use};
pub use environment::MAX_POINTS;

/// Height of a finding's pin (m).
const FINDING_PIN_M: f64 = 0.35;
/// Height of the start, goal and stop pins (m).
const PLACE_PIN_M: f64 = 0.8;
/// glTF is Y up (glTF 2.0 §3.4): −90° about X takes this crate's Z up to Y up.
const Z_UP_TO_Y_UP: [f32; 4] =
    [-std::f32::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f32::consts::FRAC_1_SQRT_2];

/// Errors building a scene.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The JSON chunk could not be serialized.
    #[error("glTF JSON: {0}")]
    Json(String),
    /// The scene is larger than a GLB can hold (4 GiB).
    #[error("the scene would be {0} bytes, more than a GLB holds")]
    TooLarge(usize),
    /// The file could not be written.
    #[error("{path}: {reason}")]
    Write {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
}

/// What goes into a scene besides the evaluations.
#[derive(Debug, Clone, Copy)]
pub struct SceneOptions {
    /// Points of the environment kept at most.
    pub max_points: usize,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions { max_points: MAX_POINTS }
    }
}

/// One trip in the scene: an evaluation's, or a bare walk's (no findings).
#[derive(Clone, Copy)]
pub struct Trip<'a> {
    /// Start as asked (m).
    pub from: DVec3,
    /// Goal as asked (m).
    pub to: DVec3,
    /// The findings, each pinned at its location.
    pub findings: &'a [Finding],
    /// The route and its trajectory, when there is one.
    pub plan: Option<&'a Plan>,
    /// For a refused route: the way the body would take without its limits.
    pub refused_way: Option<&'a Plan>,
    /// The walk, for a walking profile.
    pub walk: Option<&'a Walk>,
    /// The body that walked.
    pub body: Option<&'a Body>,
}

impl<'a> From<&Traced<'a>> for Trip<'a> {
    fn from(t: &Traced<'a>) -> Trip<'a> {
        let e = t.evaluation;
        Trip {
            from: DVec3::from_array(e.from),
            to: DVec3::from_array(e.to),
            findings: &e.findings,
            plan: t.plan,
            refused_way: t.refused_way,
            walk: t.walk,
            body: t.body,
        }
    }
}

/// The scene of `trips` in `model` as GLB bytes.
///
/// # Errors
/// [`SceneError::Json`] or [`SceneError::TooLarge`]; bad or empty walks are not errors:
/// a walk that did not start, a route that was refused, a profile that does not walk all
/// give a valid scene with what there is (start, goal, the stop point, the findings).
///
/// ```no_run
/// use scanwalk::accessibility::{Profile, RuleSet};
/// use scanwalk::evaluation_report::Traced;
/// use scanwalk::scenario::Building;
/// use scanwalk::scene::{scene_glb, SceneOptions, Trip};
/// let b = Building::synthetic(600_000, 1)?;
/// let (from, to) = (b.place("entrance")?, b.place("top")?);
/// let outcomes = b.evaluate(from, to, &[Profile::adult()], RuleSet::Ada2010)?;
/// let traced: Vec<Traced> = outcomes.iter().map(|(e, o)| Traced::of(e, o)).collect();
/// let trips: Vec<Trip> = traced.iter().map(Trip::from).collect();
/// let glb = scene_glb(&b.model, &trips, &SceneOptions::default())?;
/// assert_eq!(&glb[..4], b"glTF");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn scene_glb(
    model: &EnvironmentModel,
    trips: &[Trip],
    options: &SceneOptions,
) -> Result<Vec<u8>, SceneError> {
    let mut b = GltfBuilder::new(concat!("scanwalk ", env!("CARGO_PKG_VERSION")));
    let root = b.root.push(json::Node {
        name: Some("scanwalk".into()),
        rotation: Some(json::scene::UnitQuaternion(Z_UP_TO_Y_UP)),
        ..Default::default()
    });

    let (walk, other) = environment::thinned_points(model, options.max_points);
    let env = b.root.push(json::Node { name: Some("environment".into()), ..Default::default() });
    b.adopt(root, env);
    for (name, points) in [("environment-walk", walk), ("environment-other", other)] {
        let p = b.floats(&points.positions, Use::Vertices);
        let c = b.colours(&points.colours);
        let (Some(p), Some(c)) = (p, c) else { continue };
        let mesh = b.mesh(
            name,
            mesh::Mode::Points,
            &[(mesh::Semantic::Positions, p), (mesh::Semantic::Colors(0), c)],
            None,
            None,
        );
        let node = b.root.push(json::Node {
            name: Some(name.into()),
            mesh: Some(mesh),
            ..Default::default()
        });
        b.adopt(env, node);
    }

    let route = b.material("route", marks::ROUTE);
    let refused = b.material("refused way", marks::REFUSED);
    let feet = b.material("footprints", [1.0, 1.0, 1.0, 1.0]);
    let skin = b.material("body", [0.80, 0.55, 0.40, 1.0]);
    let start = b.material("start", [0.01, 0.40, 0.05, 1.0]);
    let goal = b.material("goal", [0.05, 0.05, 0.05, 1.0]);
    let pins =
        [Severity::Info, Severity::Warning, Severity::CannotTell, Severity::Violation].map(|s| {
            let m = b.material(&format!("finding {s:?}").to_lowercase(), marks::severity_colour(s));
            marks::pin_mesh(&mut b, &format!("finding {s:?}").to_lowercase(), FINDING_PIN_M, m)
        });
    let start_pin = marks::pin_mesh(&mut b, "start", PLACE_PIN_M, start);
    let goal_pin = marks::pin_mesh(&mut b, "goal", PLACE_PIN_M, goal);
    let stop_pin = marks::pin_mesh(&mut b, "stop", PLACE_PIN_M, refused);
    let cube = human::cube_mesh(&mut b, "body segment", skin);

    for (i, t) in trips.iter().enumerate() {
        let prefix = format!("evaluation-{i}");
        let group = b.root.push(json::Node { name: Some(prefix.clone()), ..Default::default() });
        b.adopt(root, group);
        let child = |b: &mut GltfBuilder, name: &str, mesh, at: DVec3| {
            let node = b.root.push(json::Node {
                name: Some(format!("{prefix}-{name}")),
                mesh,
                translation: Some(at.as_vec3().to_array()),
                ..Default::default()
            });
            b.adopt(group, node);
        };
        if let Some(p) = t.plan {
            let m =
                marks::line_mesh(&mut b, &format!("{prefix}-route"), &p.trajectory.points, route);
            if m.is_some() {
                child(&mut b, "route", m, DVec3::ZERO);
            }
        }
        if let Some(p) = t.refused_way {
            let pts = &p.trajectory.points;
            let m = marks::line_mesh(&mut b, &format!("{prefix}-refused"), pts, refused);
            if m.is_some() {
                child(&mut b, "refused", m, DVec3::ZERO);
            }
        }
        if let Some(w) = t.walk {
            let m = marks::footprints_mesh(
                &mut b,
                &format!("{prefix}-footprints"),
                &w.footprints,
                feet,
            );
            if m.is_some() {
                child(&mut b, "footprints", m, DVec3::ZERO);
            }
        }
        for (name, at, pin) in [("start", t.from, start_pin), ("goal", t.to, goal_pin)] {
            if at.is_finite() {
                child(&mut b, name, pin, at);
            }
        }
        if let Some(at) = stop_point(t) {
            child(&mut b, "stop", stop_pin, at);
        }
        for (j, f) in t.findings.iter().enumerate() {
            let at = DVec3::from_array(f.location);
            if at.is_finite() {
                let pin = pins[f.severity as usize];
                child(&mut b, &format!("finding-{j}"), pin, at);
            }
        }
        if let (Some(walk), Some(body), Some(cube)) = (t.walk, t.body, cube) {
            if let Some(first) = walk.motion.poses.first() {
                let nodes = human::add_human(&mut b, &format!("{prefix}-human"), body, first, cube);
                b.adopt(group, nodes[0]);
                human::add_walk_animation(&mut b, &format!("{prefix}-walk"), &nodes, &walk.motion);
            }
        }
    }
    let scene = b.root.push(json::Scene {
        name: Some("scanwalk report".into()),
        nodes: vec![root],
        extensions: None,
        extras: Default::default(),
    });
    b.root.scene = Some(scene);
    b.into_glb()
}

/// Where a walk stopped short: its last heel strike (the first standing heel when not one
/// step was taken). `None` for a walk that arrived or a profile that does not walk.
pub fn stop_point(t: &Trip) -> Option<DVec3> {
    let w = t.walk?;
    if w.reached {
        return None;
    }
    w.footprints.last().map(|f| f.position).filter(|p| p.is_finite())
}

/// [`scene_glb`] written to `path` (its folder created); returns the bytes written.
///
/// # Errors
/// As [`scene_glb`], and [`SceneError::Write`].
pub fn write_glb(
    path: &Path,
    model: &EnvironmentModel,
    trips: &[Trip],
    options: &SceneOptions,
) -> Result<Vec<u8>, SceneError> {
    let bytes = scene_glb(model, trips, options)?;
    let err = |e: std::io::Error| SceneError::Write {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(err)?;
    }
    std::fs::write(path, &bytes).map_err(err)?;
    Ok(bytes)
}

//! The report folder of an evaluation: `report.json`, `summary.txt`, a plan picture per
//! storey with the route, the footprints and every finding marked and numbered, and a
//! stick picture for each finding about the body, the 3D scene (`scene.glb`) and its
//! viewer page (`index.html`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::{DVec2, DVec3};

use accessibility::{
    text_summary, BuildingTable, Evaluation, Evaluator, Finding, Outcome, Pair, Row, Severity,
};
use dhm::{Body, Side};
use gait::Walk;
use pointenv::EnvironmentModel;
use routegraph::Plan as RoutePlan;

use crate::plan::{Plan, PlanError};
use crate::scene::{self, SceneError, SceneOptions, Trip};
use crate::stick;
use crate::viewer::{write_viewer, PageData, ViewerError};

/// Plan pictures: 4 cm a pixel shows a door's width in over 20 pixels.
const PLAN_PIXEL_M: f64 = 0.04;
/// Stick pictures per evaluation at most: one per body finding, the worst first.
const MAX_STICK_PICTURES: usize = 8;
/// Frames drawn in a stick picture, this many frames apart, ending at the chosen one.
const STICK_FRAMES: usize = 4;
const STICK_FRAME_GAP: usize = 25;

/// How much the model's colours are faded under the marks.
const FADE: f64 = 0.6;

const VIOLATION: [u8; 3] = [215, 25, 30];
const WARNING: [u8; 3] = [235, 140, 0];
/// Chosen: purple, as the scene's pins for findings the scan cannot decide.
const CANNOT_TELL: [u8; 3] = [120, 40, 170];
const ROUTE: [u8; 3] = [30, 90, 220];
const LEFT_FOOT: [u8; 3] = [20, 150, 60];
const RIGHT_FOOT: [u8; 3] = [150, 40, 170];
const NARROWEST: [u8; 3] = [0, 170, 200];

/// One evaluation with what it was computed from, for the pictures.
#[derive(Clone, Copy)]
pub struct Traced<'a> {
    /// The result.
    pub evaluation: &'a Evaluation,
    /// The route and its trajectory, when there is one.
    pub plan: Option<&'a RoutePlan>,
    /// For a refused route: the way the body would take with its step and slope limits
    /// lifted.
    pub refused_way: Option<&'a RoutePlan>,
    /// The walk, for a walking profile.
    pub walk: Option<&'a Walk>,
    /// The body that walked.
    pub body: Option<&'a Body>,
}

impl<'a> Traced<'a> {
    /// An outcome with the body of the evaluator that produced it.
    pub fn of(evaluator: &'a Evaluator, outcome: &'a Outcome) -> Traced<'a> {
        Traced {
            evaluation: &outcome.evaluation,
            plan: outcome.plan.as_ref(),
            refused_way: outcome.refused_way.as_ref(),
            walk: outcome.walk.as_ref(),
            body: evaluator.walker().map(|w| w.body()),
        }
    }
}

/// Errors writing a report.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file or folder could not be written.
    #[error("{path}: {reason}")]
    Write {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// A picture could not be drawn or written.
    #[error(transparent)]
    Picture(#[from] PlanError),
    /// The 3D scene could not be built or written.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The viewer page could not be written.
    #[error(transparent)]
    Viewer(#[from] ViewerError),
}

/// What a report holds besides `report.json`, `summary.txt` and the pictures.
#[derive(Debug, Clone, Copy)]
pub struct ReportOptions {
    /// Write the 3D scene (`scene.glb`) and its viewer page (`index.html`).
    pub scene: bool,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions { scene: true }
    }
}

/// Write the report of `evaluations` into `dir` (created if missing), with the 3D scene
/// and its viewer; returns the files written.
pub fn write_report(
    dir: &Path,
    model: &EnvironmentModel,
    evaluations: &[Traced],
) -> Result<Vec<PathBuf>, ReportError> {
    write_report_with(dir, model, evaluations, &ReportOptions::default())
}

/// [`write_report`] with options.
pub fn write_report_with(
    dir: &Path,
    model: &EnvironmentModel,
    evaluations: &[Traced],
    options: &ReportOptions,
) -> Result<Vec<PathBuf>, ReportError> {
    create_dir(dir)?;
    remove_old_pictures(dir, &["plan_", "stick_", "edge_", "place_"])?;
    let mut written = Vec::new();

    let all: Vec<&Evaluation> = evaluations.iter().map(|t| t.evaluation).collect();
    let json = serde_json::json!({ "evaluations": all });
    let path = dir.join("report.json");
    write_file(&path, serde_json::to_string_pretty(&json).unwrap_or_default().as_bytes())?;
    written.push(path);

    let mut text = String::new();
    for t in evaluations {
        text.push_str(&text_summary(t.evaluation));
        let marked = marked_findings(t.evaluation);
        if !marked.is_empty() {
            text.push_str("\nmarked on the plan:\n");
        }
        for (n, f) in marked.iter().enumerate() {
            let [x, y, z] = f.location;
            let _ = writeln!(
                text,
                "  {:>2}. [{}] {} at ({x:.2}, {y:.2}, {z:.2}): {}{}",
                n + 1,
                severity_name(f.severity),
                f.rule,
                f.message,
                f.uncertainty_note()
            );
        }
        text.push('\n');
    }
    let path = dir.join("summary.txt");
    write_file(&path, text.as_bytes())?;
    written.push(path);

    let storeys = storeys(model);
    let mut backgrounds = Backgrounds::new(model, &storeys);
    for t in evaluations {
        let name = file_stem(&t.evaluation.profile);
        for (k, &(lo, hi)) in storeys.iter().enumerate() {
            if !touches(t, lo, hi) {
                continue;
            }
            let mut plan = backgrounds.of(k)?;
            draw_evaluation(&mut plan, t, lo, hi);
            let path = dir.join(format!("plan_{name}_storey{k}.png"));
            plan.write_png(&path)?;
            written.push(path);
        }
        written.extend(write_stick_pictures(dir, &name, model, t)?);
        written.extend(write_edge_profiles(dir, &name, model, t)?);
        written.extend(write_place_pictures(dir, &name, model, t)?);
    }
    if options.scene {
        written.extend(write_scene_and_viewer(dir, model, evaluations, &storeys)?);
    }
    Ok(written)
}

/// `scene.glb` (every evaluation in one scene) and the viewer page `index.html` with what
/// it loads; `index.html` is the first file returned.
pub fn write_scene_and_viewer(
    dir: &Path,
    model: &EnvironmentModel,
    evaluations: &[Traced],
    storeys: &[(f64, f64)],
) -> Result<Vec<PathBuf>, ReportError> {
    let glb_path = dir.join("scene.glb");
    let trips: Vec<Trip> = evaluations.iter().map(Trip::from).collect();
    let glb = scene::write_glb(&glb_path, model, &trips, &SceneOptions::default())?;
    let title = match evaluations.first().map(|t| t.evaluation) {
        Some(e) => {
            let p = |v: [f64; 3]| format!("({:.1}, {:.1}, {:.1})", v[0], v[1], v[2]);
            format!("From {} to {} under {}", p(e.from), p(e.to), e.rules)
        }
        None => "No evaluation".to_string(),
    };
    let data = PageData {
        title: &title,
        evaluations: evaluations
            .iter()
            .map(|t| (t.evaluation, t.walk.is_some_and(|w| !w.motion.poses.is_empty())))
            .collect(),
        storeys,
    };
    let mut written = write_viewer(dir, &glb, &data)?;
    written.push(glb_path);
    Ok(written)
}

/// Findings drawn and numbered on the plan: violations, then warnings.
pub fn marked_findings(e: &Evaluation) -> Vec<&Finding> {
    let mut marked: Vec<&Finding> =
        e.findings.iter().filter(|f| f.severity >= Severity::Warning).collect();
    marked.sort_by_key(|f| std::cmp::Reverse(f.severity));
    marked
}

/// Height bands `(lo, hi)` of the storeys: the large flat walk surfaces clustered by
/// height, each band from half a metre below its floor to half a metre below the next.
pub fn storeys(model: &EnvironmentModel) -> Vec<(f64, f64)> {
    // A floor is a flat region of at least 10 m² (smaller ones are treads, landings,
    // table tops); floors within 1.2 m of each other are one storey (a platform, a
    // split level) since no storey is lower than that.
    let mut heights: Vec<f64> = model
        .regions()
        .iter()
        .filter(|r| r.area_m2 >= 10.0 && r.slope_deg < 2.0)
        .map(|r| r.height_m)
        .collect();
    heights.sort_by(f64::total_cmp);
    let mut floors: Vec<f64> = Vec::new();
    for h in heights {
        if floors.last().is_none_or(|&f| h - f > 1.2) {
            floors.push(h);
        }
    }
    if floors.is_empty() {
        return vec![(f64::NEG_INFINITY, f64::INFINITY)];
    }
    let mut bands = Vec::with_capacity(floors.len());
    for (i, &f) in floors.iter().enumerate() {
        let lo = if i == 0 { f64::NEG_INFINITY } else { f - 0.5 };
        let hi = floors.get(i + 1).map_or(f64::INFINITY, |n| n - 0.5);
        bands.push((lo, hi));
    }
    bands
}

/// The faded plan of each storey, drawn on first use and copied under each picture's
/// marks.
struct Backgrounds<'a> {
    model: &'a EnvironmentModel,
    storeys: &'a [(f64, f64)],
    drawn: Vec<Option<Plan>>,
}

impl<'a> Backgrounds<'a> {
    fn new(model: &'a EnvironmentModel, storeys: &'a [(f64, f64)]) -> Self {
        Backgrounds { model, storeys, drawn: vec![None; storeys.len()] }
    }

    fn of(&mut self, k: usize) -> Result<Plan, ReportError> {
        if let Some(plan) = &self.drawn[k] {
            return Ok(plan.clone());
        }
        let (lo, hi) = self.storeys[k];
        let mut plan = Plan::of_level(self.model, PLAN_PIXEL_M, lo, hi)?;
        plan.fade(FADE);
        self.drawn[k] = Some(plan.clone());
        Ok(plan)
    }
}

fn touches(t: &Traced, lo: f64, hi: f64) -> bool {
    let inside = |z: f64| z >= lo && z < hi;
    let e = t.evaluation;
    inside(e.from[2])
        || inside(e.to[2])
        || t.plan.is_some_and(|p| p.trajectory.points.iter().any(|q| inside(q.z)))
        || marked_findings(e).iter().any(|f| inside(f.location[2]))
}

fn draw_evaluation(plan: &mut Plan, t: &Traced, lo: f64, hi: f64) {
    let inside = |p: DVec3| p.z >= lo && p.z < hi;
    if let Some(p) = t.plan {
        for w in p.trajectory.points.windows(2) {
            if inside(w[0]) || inside(w[1]) {
                plan.thick_line(w[0].truncate(), w[1].truncate(), 3.0, ROUTE);
            }
        }
    }
    if let Some(walk) = t.walk {
        for f in walk.footprints.iter().filter(|f| inside(f.position)) {
            let colour = if f.side == Side::Left { LEFT_FOOT } else { RIGHT_FOOT };
            plan.disc(f.position.truncate(), 0.06, colour);
        }
    }
    let e = t.evaluation;
    for (p, colour) in [(e.from, LEFT_FOOT), (e.to, VIOLATION)] {
        let p = DVec3::from_array(p);
        if inside(p) {
            plan.ring(p.truncate(), 0.3, 3.0, colour);
        }
    }
    if let Some(at) = e.min_clear_width_at.map(DVec3::from_array).filter(|p| inside(*p)) {
        let half = e.min_clear_width_m.unwrap_or(0.5) / 2.0;
        plan.ring(at.truncate(), half.max(0.1), 2.0, NARROWEST);
    }
    for (n, f) in marked_findings(e).iter().enumerate() {
        let at = DVec3::from_array(f.location);
        if !inside(at) {
            continue;
        }
        let colour = match f.severity {
            Severity::Violation => VIOLATION,
            Severity::CannotTell => CANNOT_TELL,
            _ => WARNING,
        };
        plan.ring(at.truncate(), 0.25, 4.0, colour);
        plan.number(at.truncate() + DVec2::new(0.28, 0.28), n + 1, 3, colour);
    }
}

/// A side view at each finding about the body, at the frame whose pelvis passes nearest.
fn write_stick_pictures(
    dir: &Path,
    name: &str,
    model: &EnvironmentModel,
    t: &Traced,
) -> Result<Vec<PathBuf>, ReportError> {
    let (Some(walk), Some(body)) = (t.walk, t.body) else { return Ok(Vec::new()) };
    let poses = &walk.motion.poses;
    if poses.is_empty() {
        return Ok(Vec::new());
    }
    let mut written = Vec::new();
    let about_body = marked_findings(t.evaluation)
        .into_iter()
        .enumerate()
        .filter(|(_, f)| is_about_body(f))
        .take(MAX_STICK_PICTURES);
    for (n, f) in about_body {
        let at = DVec3::from_array(f.location);
        let Some(i) = (0..poses.len()).min_by(|&a, &b| {
            let d = |k: usize| poses[k].root_position.truncate().distance(at.truncate());
            d(a).total_cmp(&d(b))
        }) else {
            continue;
        };
        let frames: Vec<&dhm::Pose> = (0..STICK_FRAMES)
            .rev()
            .filter_map(|k| i.checked_sub(k * STICK_FRAME_GAP))
            .map(|k| &poses[k])
            .collect();
        let (a, b) = (
            poses[i.saturating_sub(10)].root_position,
            poses[(i + 10).min(poses.len() - 1)].root_position,
        );
        let heading = (b - a).truncate();
        let path = dir.join(format!("stick_{name}_{}.png", n + 1));
        stick::write_side_view(&path, body, &frames, heading, model)?;
        written.push(path);
    }
    Ok(written)
}

/// A height profile across the edge (`edge_<profile>_<n>.svg`, `n` the finding's number on
/// the plan) for each level-change finding the scan flags or cannot decide.
fn write_edge_profiles(
    dir: &Path,
    name: &str,
    model: &EnvironmentModel,
    t: &Traced,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut written = Vec::new();
    for (n, f) in marked_findings(t.evaluation).iter().enumerate() {
        if !is_level_change(f) || f.severity < Severity::CannotTell {
            continue;
        }
        let Some(fit) = crate::edge_profile::fit_across(model, DVec3::from_array(f.location))
        else {
            continue;
        };
        let title = format!("{}. [{}] {}", n + 1, severity_name(f.severity), f.message);
        let path = dir.join(format!("edge_{name}_{}.svg", n + 1));
        write_file(&path, crate::edge_profile::profile_svg(&fit, &title).as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// A level-change finding (a ramp's lip too): its picture is the profile across its edge.
fn is_level_change(f: &Finding) -> bool {
    match f.element.as_deref() {
        Some("threshold" | "level change" | "single step") => true,
        Some(e) => e.ends_with(" lip"),
        None => false,
    }
}

/// A picture of the place (`place_<profile>_<n>.svg`, `n` the finding's number on the
/// plan) for each other measured finding of the building that the scan flags or cannot
/// decide: the scan from above and a section, with its quality there.
fn write_place_pictures(
    dir: &Path,
    name: &str,
    model: &EnvironmentModel,
    t: &Traced,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut written = Vec::new();
    for (n, f) in marked_findings(t.evaluation).iter().enumerate() {
        let doubtful = matches!(f.severity, Severity::Violation | Severity::CannotTell);
        if !doubtful || f.uncertainty.is_none() || is_level_change(f) || is_about_body(f) {
            continue;
        }
        let title = format!(
            "{}. [{}] {}{}",
            n + 1,
            severity_name(f.severity),
            f.message,
            f.uncertainty_note()
        );
        let path = dir.join(format!("place_{name}_{}.svg", n + 1));
        write_file(&path, crate::place_picture::place_svg(model, f, &title).as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// Findings measured on the moving body rather than on the building.
fn is_about_body(f: &Finding) -> bool {
    use accessibility::rule_ids::{body, walk};
    [walk::TOE_CLEARANCE, walk::TOE_CLEARANCE_OVER_NOSINGS, body::CLEARANCE]
        .contains(&f.rule.as_str())
}

fn severity_name(s: Severity) -> &'static str {
    s.label()
}

/// A profile name as a file-name part: letters, digits and `_` only.
fn file_stem(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect()
}

/// Remove the PNG and SVG pictures of an earlier report (names starting with one of `prefixes`),
/// so a folder never mixes two runs' pictures; nothing else in the folder is touched.
fn remove_old_pictures(dir: &Path, prefixes: &[&str]) -> Result<(), ReportError> {
    let err = |e: std::io::Error| ReportError::Write {
        path: dir.display().to_string(),
        reason: e.to_string(),
    };
    for entry in std::fs::read_dir(dir).map_err(err)? {
        let path = entry.map_err(err)?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let picture = name.ends_with(".png") || name.ends_with(".svg");
        if picture && prefixes.iter().any(|p| name.starts_with(p)) {
            std::fs::remove_file(&path).map_err(err)?;
        }
    }
    Ok(())
}

fn create_dir(dir: &Path) -> Result<(), ReportError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| ReportError::Write { path: dir.display().to_string(), reason: e.to_string() })
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    std::fs::write(path, bytes)
        .map_err(|e| ReportError::Write { path: path.display().to_string(), reason: e.to_string() })
}

/// Write the whole-building report into `dir`: `building.json` (the table), `building.txt`
/// (pairs down, profiles across) and, per profile and storey, `map_<profile>_storey<k>.png`
/// with each pair's start green when reached and red when not, and a ring where the way
/// is blocked. Returns the files written.
pub fn write_building_report(
    dir: &Path,
    model: &EnvironmentModel,
    table: &BuildingTable,
    pairs: &[Pair],
) -> Result<Vec<PathBuf>, ReportError> {
    create_dir(dir)?;
    remove_old_pictures(dir, &["map_"])?;
    let mut written = Vec::new();
    let path = dir.join("building.json");
    write_file(&path, serde_json::to_string_pretty(table).unwrap_or_default().as_bytes())?;
    written.push(path);
    let path = dir.join("building.txt");
    write_file(&path, building_table_text(table).as_bytes())?;
    written.push(path);

    let storeys = storeys(model);
    let mut backgrounds = Backgrounds::new(model, &storeys);
    for profile in &table.profiles {
        let rows: Vec<(&Pair, &Row)> =
            pairs.iter().filter_map(|p| table.row(&p.name, profile).map(|r| (p, r))).collect();
        for (k, &(lo, hi)) in storeys.iter().enumerate() {
            let inside = |z: f64| z >= lo && z < hi;
            let mut plan = backgrounds.of(k)?;
            for (pair, row) in &rows {
                if inside(pair.from.z) {
                    let colour = if row.reachable { LEFT_FOOT } else { VIOLATION };
                    plan.disc(pair.from.truncate(), 0.2, colour);
                }
                if let Some(b) = row.blocking.as_ref().filter(|b| inside(b.location[2])) {
                    let colour = if row.reachable { WARNING } else { VIOLATION };
                    plan.ring(DVec3::from_array(b.location).truncate(), 0.3, 4.0, colour);
                }
            }
            let path = dir.join(format!("map_{}_storey{k}.png", file_stem(profile)));
            plan.write_png(&path)?;
            written.push(path);
        }
    }
    Ok(written)
}

/// The table as text: a line per pair, a column per profile (`ok`, the violations when
/// reached with some, or what blocks the way).
pub fn building_table_text(table: &BuildingTable) -> String {
    let width = table.pairs.iter().map(|p| p.chars().count()).max().unwrap_or(4).max(4);
    let mut text = format!("{:width$}", "pair");
    for p in &table.profiles {
        let _ = write!(text, "  {p:<12}");
    }
    text.push('\n');
    for pair in &table.pairs {
        let _ = write!(text, "{pair:width$}");
        for profile in &table.profiles {
            let cell = match table.row(pair, profile) {
                None => "-".to_string(),
                Some(r) if r.error.is_some() => "error".to_string(),
                Some(r) if !r.reachable => "blocked".to_string(),
                Some(r) if r.violations > 0 => format!("ok, {} viol.", r.violations),
                Some(_) => "ok".to_string(),
            };
            let _ = write!(text, "  {cell:<12}");
        }
        text.push('\n');
    }
    let _ = writeln!(text, "\nwhy blocked:");
    for r in table.rows.iter().filter(|r| !r.reachable) {
        let why = r
            .error
            .as_deref()
            .or(r.blocking.as_ref().map(|b| b.message.as_str()))
            .unwrap_or("not reachable");
        let _ = writeln!(text, "  {} / {}: {why}", r.pair, r.profile);
    }
    let _ = writeln!(
        text,
        "\nevery stair and ramp of the model: {} violations",
        table.audit_violations
    );
    for f in table.audit.iter().filter(|f| f.severity != Severity::Info) {
        let _ = writeln!(text, "  {}: {}", f.rule, f.message);
    }
    let _ = writeln!(
        text,
        "\n{} evaluations under {} in {:.2} s ({:.0} a minute)",
        table.rows.len(),
        table.rules,
        table.seconds,
        table.walks_per_minute
    );
    text
}

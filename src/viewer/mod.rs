//! The report's viewer page: `index.html` shows the report's glTF scene in three.js with
//! the findings of `report.json` beside it, opened straight from the folder (`file://`),
//! with no server and no network.
//!
//! A page from `file://` may not `fetch()` files beside it nor load ES modules in
//! Chromium, so everything it needs is a plain `<script src>` with a relative path:
//! `vendor/three/three-bundle.min.js` (three.js with its GLTFLoader and OrbitControls,
//! vendored from the npm package `three` with its licence, see `tests/browser/bundle.mjs`),
//! `report.js` (the evaluations as in `report.json`, and the storeys), `scene.js` (the
//! scene's GLB as base64) and `viewer.js`. The folder can be copied anywhere.

use std::path::{Path, PathBuf};

use base64::Engine as _;
use serde::Serialize;

use accessibility::Evaluation;

/// The page and its script (this crate's own).
const INDEX_HTML: &str = include_str!("index.html");
const VIEWER_JS: &str = include_str!("viewer.js");
/// three.js r187 (npm `three` 0.187.0), MIT licence (`vendor/three/LICENSE`).
const THREE_JS: &str = include_str!("vendor/three/three-bundle.min.js");
const THREE_LICENSE: &str = include_str!("vendor/three/LICENSE");

/// Errors writing the viewer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ViewerError {
    /// A file or folder could not be written.
    #[error("{path}: {reason}")]
    Write {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// The report could not be turned into JSON.
    #[error("report JSON: {0}")]
    Json(String),
}

/// One storey's height band, `null` for no bound (the lowest and the highest).
#[derive(Serialize)]
struct StoreyBand {
    lo: Option<f64>,
    hi: Option<f64>,
}

#[derive(Serialize)]
struct PageEvaluation<'a> {
    #[serde(flatten)]
    evaluation: &'a Evaluation,
    /// The scene holds this evaluation's walk (an animation).
    walked: bool,
}

#[derive(Serialize)]
struct PageReport<'a> {
    title: &'a str,
    evaluations: Vec<PageEvaluation<'a>>,
    storeys: Vec<StoreyBand>,
}

/// What the page shows: the evaluations (with whether each has a walk in the scene) and
/// the storeys' height bands `(lo, hi)` for the cut-away.
pub struct PageData<'a> {
    /// A line naming the building and the trip.
    pub title: &'a str,
    /// The evaluations, in the scene's order, each with whether it walked.
    pub evaluations: Vec<(&'a Evaluation, bool)>,
    /// Storey bands, lowest first (infinite bounds allowed).
    pub storeys: &'a [(f64, f64)],
}

/// Write `index.html` and what it loads into `dir` (created if missing), the scene given
/// as GLB bytes. Returns the files written; `dir/index.html` first.
///
/// # Errors
/// [`ViewerError::Write`], [`ViewerError::Json`].
pub fn write_viewer(dir: &Path, glb: &[u8], data: &PageData) -> Result<Vec<PathBuf>, ViewerError> {
    let finite = |v: f64| v.is_finite().then_some(v);
    let report = PageReport {
        title: data.title,
        evaluations: data
            .evaluations
            .iter()
            .map(|(evaluation, walked)| PageEvaluation { evaluation, walked: *walked })
            .collect(),
        storeys: data
            .storeys
            .iter()
            .map(|&(lo, hi)| StoreyBand { lo: finite(lo), hi: finite(hi) })
            .collect(),
    };
    let json = serde_json::to_string(&report).map_err(|e| ViewerError::Json(e.to_string()))?;
    let report_js = format!("window.SCANWALK_REPORT = {json};\n");
    let scene_js = format!(
        "window.SCANWALK_SCENE = \"{}\";\n",
        base64::engine::general_purpose::STANDARD.encode(glb)
    );
    let files: [(&str, &[u8]); 6] = [
        ("index.html", INDEX_HTML.as_bytes()),
        ("viewer.js", VIEWER_JS.as_bytes()),
        ("vendor/three/three-bundle.min.js", THREE_JS.as_bytes()),
        ("vendor/three/LICENSE", THREE_LICENSE.as_bytes()),
        ("report.js", report_js.as_bytes()),
        ("scene.js", scene_js.as_bytes()),
    ];
    let mut written = Vec::with_capacity(files.len());
    for (name, bytes) in files {
        let path = dir.join(name);
        let err = |e: std::io::Error| ViewerError::Write {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(err)?;
        }
        std::fs::write(&path, bytes).map_err(err)?;
        written.push(path);
    }
    Ok(written)
}

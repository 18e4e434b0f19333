//! The whole scenario: a building (a scanned cloud, or the default synthetic office) read
//! and modelled once, its route graph built, and then any number of evaluations.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use glam::DVec3;
use rayon::prelude::*;

use accessibility::{Evaluator, Outcome, Profile, RuleSet};
use pointenv::io::{self, ReadOptions};
use pointenv::{synth, EnvironmentBuilder, EnvironmentModel, PointCloud};
use routegraph::{GraphParams, RouteGraph};

/// Points of the default synthetic building: enough for every stair tread to be scanned
/// densely, small enough to generate and model in about two seconds here.
pub const DEFAULT_POINTS: usize = 3_000_000;
/// Seed of the default synthetic building.
pub const DEFAULT_SEED: u64 = 1;

/// Errors of the scenario.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Reading the cloud, or building the model or the synthetic building, failed.
    #[error(transparent)]
    Environment(#[from] pointenv::Error),
    /// Building the route graph failed.
    #[error(transparent)]
    Graph(#[from] routegraph::Error),
    /// An evaluation failed on bad input.
    #[error(transparent)]
    Evaluation(#[from] accessibility::Error),
    /// A start or goal is neither `X,Y,Z` nor a known place.
    #[error("{0}")]
    Place(String),
}

/// A modelled building, ready to evaluate.
pub struct Building {
    /// The environment model.
    pub model: EnvironmentModel,
    /// Its route graph G_N.
    pub graph: RouteGraph,
    /// Named places (the synthetic building's truth, or the truth file beside a cloud).
    pub places: BTreeMap<String, DVec3>,
    /// Seconds per stage, in order (`synth` for a synthetic building, the model's stages,
    /// `graph`); a file's reading is in its model's `bounds` and `voxel` stages.
    pub seconds: Vec<(String, f64)>,
    /// Records read from the file (points generated for a synthetic building).
    pub points_read: u64,
    /// Records the reader dropped (non-finite coordinates); 0 for a cloud in memory, whose
    /// non-finite points the model drops and counts in its own stats.
    pub points_dropped: u64,
}

impl Building {
    /// The default synthetic office of `points` points, scanned with `seed`, in memory.
    pub fn synthetic(points: usize, seed: u64) -> Result<Building, ScenarioError> {
        let t = Instant::now();
        let (cloud, truth) = synth::office(points, seed)?;
        let seconds = vec![("synth".to_string(), t.elapsed().as_secs_f64())];
        let places = truth.places.iter().map(|(k, v)| (k.clone(), DVec3::from_array(*v))).collect();
        Self::from_cloud(&cloud, &EnvironmentBuilder::default(), places, seconds, &mut |_| {})
    }

    /// Model the cloud file at `path` while it streams from disk (it is read twice, for
    /// its extent and to voxelize, and never held whole: memory follows Q, not the file;
    /// see [`EnvironmentBuilder::build_streamed`]); places come from `<path>.truth.json`
    /// when it exists. `progress` hears each stage's name, and `(done, total)` while
    /// each pass reads.
    pub fn read(
        path: &Path,
        options: &ReadOptions,
        builder: &EnvironmentBuilder,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Building, ScenarioError> {
        let reading = std::cell::RefCell::new(&mut *progress);
        let mut file = io::CloudFile::new(path, options)
            .with_progress(|done, total| (reading.borrow_mut())(Progress::Reading { done, total }));
        let model = builder
            .build_streamed(&mut file, &mut |s| (reading.borrow_mut())(Progress::Stage(s)))?;
        let (points_read, points_dropped) = (file.points_read(), file.points_dropped());
        drop(file);
        let places = places_beside(path);
        let mut b = Self::from_model(model, places, Vec::new(), progress)?;
        b.points_read = points_read;
        b.points_dropped = points_dropped;
        Ok(b)
    }

    /// Model `cloud`; `seconds` are the stages before (reading).
    pub fn from_cloud(
        cloud: &PointCloud,
        builder: &EnvironmentBuilder,
        places: BTreeMap<String, DVec3>,
        seconds: Vec<(String, f64)>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Building, ScenarioError> {
        let model = builder.build_with_progress(cloud, &mut |s| progress(Progress::Stage(s)))?;
        let mut b = Self::from_model(model, places, seconds, progress)?;
        b.points_read = cloud.len() as u64;
        Ok(b)
    }

    /// The route graph of `model`; `seconds` are the stages before the model's.
    fn from_model(
        model: EnvironmentModel,
        places: BTreeMap<String, DVec3>,
        mut seconds: Vec<(String, f64)>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Building, ScenarioError> {
        seconds.extend(model.stats().seconds.iter().cloned());
        progress(Progress::Stage("graph"));
        let t = Instant::now();
        let params = GraphParams::for_environment(model.params());
        let graph = RouteGraph::build(&model, &params)?;
        seconds.push(("graph".to_string(), t.elapsed().as_secs_f64()));
        Ok(Building { points_dropped: 0, points_read: 0, model, graph, places, seconds })
    }

    /// `X,Y,Z` in metres, or a named place.
    pub fn place(&self, spec: &str) -> Result<DVec3, ScenarioError> {
        resolve_place(&self.places, spec)
    }

    /// Evaluate the trip `from` → `to` for each profile under `rules`, profiles in
    /// parallel; the building's stages are put first in each evaluation's `seconds`.
    pub fn evaluate(
        &self,
        from: DVec3,
        to: DVec3,
        profiles: &[Profile],
        rules: RuleSet,
    ) -> Result<Vec<(Evaluator, Outcome)>, ScenarioError> {
        profiles
            .par_iter()
            .map(|p| {
                let evaluator = Evaluator::new(p.clone(), rules)?;
                let mut outcome = evaluator.evaluate_traced(&self.model, &self.graph, from, to)?;
                outcome.evaluation.seconds.prepend(self.seconds.iter().cloned());
                Ok((evaluator, outcome))
            })
            .collect()
    }
}

/// What a long build is doing, for progress displays.
#[derive(Debug, Clone, Copy)]
pub enum Progress {
    /// Reading the file: bytes done of total.
    Reading {
        /// Bytes read.
        done: u64,
        /// Bytes in all.
        total: u64,
    },
    /// A stage of the model or graph build starts.
    Stage(&'static str),
}

/// Two far-apart places where a body of half-width `min_radius` fits, for a cloud without
/// named places: the route graph nodes of the first connected part (component 0) with the
/// least and the greatest x + y. `None` when no node has that much room.
pub fn far_apart_roomy_places(graph: &RouteGraph, min_radius: f64) -> Option<(DVec3, DVec3)> {
    let roomy: Vec<DVec3> = graph
        .nodes()
        .iter()
        .filter(|n| n.component == 0 && n.radius_m > min_radius)
        .map(|n| n.position)
        .collect();
    let key = |p: &&DVec3| p.x + p.y;
    let lo = roomy.iter().min_by(|p, q| key(p).total_cmp(&key(q)))?;
    let hi = roomy.iter().max_by(|p, q| key(p).total_cmp(&key(q)))?;
    Some((*lo, *hi))
}

/// `X,Y,Z` in metres, or one of `places` by name.
pub fn resolve_place(places: &BTreeMap<String, DVec3>, spec: &str) -> Result<DVec3, ScenarioError> {
    let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
    if parts.len() == 3 {
        let v: Vec<f64> = parts.iter().filter_map(|p| p.parse().ok()).collect();
        if v.len() == 3 && v.iter().all(|x| x.is_finite()) {
            return Ok(DVec3::new(v[0], v[1], v[2]));
        }
        return Err(ScenarioError::Place(format!("`{spec}` is not a point X,Y,Z in metres")));
    }
    places.get(spec).copied().ok_or_else(|| {
        let names: Vec<&str> = places.keys().map(String::as_str).collect();
        ScenarioError::Place(if names.is_empty() {
            format!("`{spec}` is not X,Y,Z and no places are named (no truth file)")
        } else {
            format!("no place `{spec}` (places: {})", names.join(", "))
        })
    })
}

/// `b.ply` → `b.ply.truth.json`.
pub fn truth_path(cloud: &Path) -> PathBuf {
    let mut name = cloud.as_os_str().to_owned();
    name.push(".truth.json");
    PathBuf::from(name)
}

/// The places named in the truth file beside `cloud`; none when there is no such file or
/// it names none.
pub fn places_beside(cloud: &Path) -> BTreeMap<String, DVec3> {
    let Ok(text) = std::fs::read_to_string(truth_path(cloud)) else { return BTreeMap::new() };
    let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else {
        return BTreeMap::new();
    };
    let Some(places) = value.get("places").and_then(|p| p.as_object()) else {
        return BTreeMap::new();
    };
    places
        .iter()
        .filter_map(|(name, p)| {
            let v: Vec<f64> = p.as_array()?.iter().filter_map(|c| c.as_f64()).collect();
            (v.len() == 3 && v.iter().all(|c| c.is_finite()))
                .then(|| (name.clone(), DVec3::new(v[0], v[1], v[2])))
        })
        .collect()
}

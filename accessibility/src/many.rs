//! Whole-building mode: many routes × profiles on one model, in parallel.

use std::time::Instant;

use glam::DVec3;
use pointenv::Environment;
use rayon::prelude::*;
use routegraph::RouteGraph;
use serde::{Deserialize, Serialize};

use crate::audit::audit_stairs_and_ramps;
use crate::error::{Error, Result};
use crate::evaluation::{Evaluation, Evaluator};
use crate::finding::Finding;
use crate::profile::Profile;
use crate::rules::RuleSet;

/// A named route to evaluate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pair {
    /// Name for the table (`"entrance → room_s2"`).
    pub name: String,
    /// Start (m).
    pub from: DVec3,
    /// Goal (m).
    pub to: DVec3,
}

/// The first blocking (or first violating) finding of a row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Blocking {
    /// Its rule.
    pub rule: String,
    /// Where.
    pub location: [f64; 3],
    /// Its message.
    pub message: String,
}

/// One pair × profile of the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The pair's name.
    pub pair: String,
    /// The profile's name.
    pub profile: String,
    /// Reached.
    pub reachable: bool,
    /// Steps walked.
    pub steps: Option<usize>,
    /// Length of the way (m).
    pub path_length_m: Option<f64>,
    /// Violations found.
    pub violations: usize,
    /// Warnings found.
    pub warnings: usize,
    /// Findings the scan cannot decide.
    #[serde(default)]
    pub cannot_tell: usize,
    /// The first violation: what blocks the way when not reachable.
    pub blocking: Option<Blocking>,
    /// The evaluation failed on bad input (a point off every surface): why.
    pub error: Option<String>,
    /// Computing time of this evaluation (s).
    pub seconds: f64,
}

impl Row {
    fn of(pair: &Pair, profile: &str, r: Result<Evaluation>, seconds: f64) -> Row {
        match r {
            Ok(e) => Row {
                pair: pair.name.clone(),
                profile: profile.to_string(),
                reachable: e.reachable,
                steps: e.steps,
                path_length_m: e.path_length_m,
                violations: e.violations,
                warnings: e.warnings,
                cannot_tell: e.cannot_tell,
                blocking: e.first_violation().map(|f| Blocking {
                    rule: f.rule.clone(),
                    location: f.location,
                    message: f.message.clone(),
                }),
                error: None,
                seconds,
            },
            Err(err) => Row {
                pair: pair.name.clone(),
                profile: profile.to_string(),
                reachable: false,
                steps: None,
                path_length_m: None,
                violations: 0,
                warnings: 0,
                cannot_tell: 0,
                blocking: None,
                error: Some(err.to_string()),
                seconds,
            },
        }
    }
}

/// The whole-building table: pair × profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BuildingTable {
    /// The rule set's name.
    pub rules: String,
    /// The profiles' names, in column order.
    pub profiles: Vec<String>,
    /// The pairs' names, in row order.
    pub pairs: Vec<String>,
    /// Pair-major: all profiles of the first pair, then of the second, …
    pub rows: Vec<Row>,
    /// Wall-clock time of the whole table (s).
    pub seconds: f64,
    /// Evaluations a minute achieved (pairs × profiles / minutes).
    pub walks_per_minute: f64,
    /// Every stair and ramp of the model judged once, whether any route reaches it
    /// ([`audit_stairs_and_ramps`]).
    pub audit: Vec<Finding>,
    /// Violations among `audit`.
    pub audit_violations: usize,
}

impl BuildingTable {
    /// The row of `pair` and `profile`.
    pub fn row(&self, pair: &str, profile: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.pair == pair && r.profile == profile)
    }

    /// Rows with a violation or not reachable.
    pub fn failing(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| !r.reachable || r.violations > 0)
    }
}

/// Evaluates every pair for every profile under `rules`, in parallel (rayon), and judges
/// every stair and ramp of the model once ([`BuildingTable::audit`]). A pair that fails on
/// bad input gives a row with its `error`, not a failed table.
///
/// # Errors
/// [`Error::NothingToEvaluate`] without pairs or profiles; [`Error::InvalidProfile`] and
/// the walker's errors for a profile that cannot be set up; [`Error::NonFinitePoint`] for a
/// pair with a non-finite point.
pub fn evaluate_many(
    model: &dyn Environment,
    graph: &RouteGraph,
    pairs: &[Pair],
    profiles: &[Profile],
    rules: RuleSet,
) -> Result<BuildingTable> {
    if pairs.is_empty() {
        return Err(Error::NothingToEvaluate("no pairs"));
    }
    if profiles.is_empty() {
        return Err(Error::NothingToEvaluate("no profiles"));
    }
    for p in pairs {
        for (end, q) in [("start", p.from), ("goal", p.to)] {
            if !q.is_finite() {
                return Err(Error::NonFinitePoint {
                    which: format!("{end} of pair `{}`", p.name),
                    point: q.to_array(),
                });
            }
        }
    }
    let t = Instant::now();
    let evaluators: Vec<Evaluator> =
        profiles.iter().map(|p| Evaluator::new(p.clone(), rules)).collect::<Result<_>>()?;
    let jobs: Vec<(usize, usize)> =
        (0..pairs.len()).flat_map(|i| (0..evaluators.len()).map(move |j| (i, j))).collect();
    let rows: Vec<Row> = jobs
        .par_iter()
        .map(|&(i, j)| {
            let t = Instant::now();
            let (pair, ev) = (&pairs[i], &evaluators[j]);
            let r = ev.evaluate(model, graph, pair.from, pair.to);
            Row::of(pair, &ev.profile().name, r, t.elapsed().as_secs_f64())
        })
        .collect();
    let audit = audit_stairs_and_ramps(model, graph, rules);
    let audit_violations = audit.iter().filter(|f| f.is_violation()).count();
    let seconds = t.elapsed().as_secs_f64();
    let n = rows.len() as f64;
    Ok(BuildingTable {
        rules: rules.name().to_string(),
        profiles: profiles.iter().map(|p| p.name.clone()).collect(),
        pairs: pairs.iter().map(|p| p.name.clone()).collect(),
        rows,
        seconds,
        walks_per_minute: if seconds > 0.0 { n / seconds * 60.0 } else { f64::INFINITY },
        audit,
        audit_violations,
    })
}

//! Accessibility evaluation (SPEC §4): criteria with their numbers and sources, run over a
//! simulated walk and the environment model.
//!
//! * [`RuleSet`] (ADA 2010, the Japanese barrier-free standard) gives every limit with the
//!   clause it comes from ([`rules`]).
//! * [`Profile`] says who: adult, elderly, child, wheelchair user (body, gait speed,
//!   θ_turn^max, how it routes, whether it walks).
//! * A [`Criterion`] is one rule or measure; [`criteria`] holds one module each
//!   (reachability, walk figures, body and toe clearance, clear width and doors, level
//!   changes, slopes, ramps, stairs, turning space). Each appends [`Finding`]s: rule,
//!   source, severity, measured value, limit, location.
//! * [`Evaluator`] routes, walks and runs the criteria: an [`Evaluation`] (serde; the JSON
//!   schema is in the README), [`text_summary`] for people. [`evaluate_many`] does a whole
//!   building, pairs × profiles, in parallel, and judges every stair and ramp of the model
//!   once ([`audit_stairs_and_ramps`]).
//!
//! ```no_run
//! use accessibility::{text_summary, Evaluator, Profile, RuleSet};
//! use glam::DVec3;
//! use pointenv::EnvironmentBuilder;
//! use routegraph::{GraphParams, RouteGraph};
//!
//! let (cloud, truth) = pointenv::synth::office(1_000_000, 1)?;
//! let model = EnvironmentBuilder::default().build(&cloud)?;
//! let graph = RouteGraph::build(&model, &GraphParams::for_environment(model.params()))?;
//! let ev = Evaluator::new(Profile::wheelchair(), RuleSet::Ada2010)?;
//! let (a, b) = (truth.places["corridor_g"], truth.places["room_s2"]);
//! let e = ev.evaluate(&model, &graph, DVec3::from_array(a), DVec3::from_array(b))?;
//! assert!(!e.reachable); // the 0.75 m door
//! println!("{}", text_summary(&e));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod audit;
pub mod context;
pub mod criteria;
pub mod error;
pub mod evaluation;
pub mod finding;
pub mod many;
pub mod place;
pub mod profile;
pub mod report;
pub mod rule_ids;
pub mod rules;
pub mod seconds;
pub mod uncertainty;

pub use audit::audit_stairs_and_ramps;
pub use context::Context;
pub use criteria::{default_criteria, whole_building_criteria, Criterion};
pub use error::{Error, Result};
pub use evaluation::{evaluate, Evaluation, Evaluator, Outcome};
pub use finding::{Bound, Finding, Severity};
/// The glam whose `f64` types (`DVec3`, `DVec2`, ...) this crate's API takes and returns,
/// so that a user need not match its version by hand.
pub use glam;
pub use many::{evaluate_many, Blocking, BuildingTable, Pair, Row};
pub use place::PlaceUncertainty;
pub use profile::{Profile, ProfileKind, StairPattern};
pub use report::text_summary;
pub use rules::{Limit, Limits, RuleSet};
pub use seconds::Seconds;
pub use uncertainty::{verdict, Verdict, COVERAGE_K};

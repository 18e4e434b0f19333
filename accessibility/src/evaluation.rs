//! An evaluation: route, walk and criteria, and its serializable result.

use std::time::Instant;

use gait::{Walk, Walker};
use glam::DVec3;
use pointenv::Environment;
use routegraph::{plan_route, Plan, PlanOptions, RouteCost, RouteGraph};
use serde::{Deserialize, Serialize};

use crate::context::Context;
use crate::criteria::{blockers, default_criteria, refusal_reason, Criterion};
use crate::error::{Error, Result};
use crate::finding::{Finding, Severity};
use crate::profile::Profile;
use crate::rule_ids;
use crate::rules::RuleSet;
use crate::seconds::Seconds;

/// The result of one evaluation: the headline figures and every finding. This is the JSON
/// of `scanwalk evaluate` (schema field by field in the crate README).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The profile's name.
    pub profile: String,
    /// The rule set's name.
    pub rules: String,
    /// Start as asked, `[x, y, z]` (m).
    pub from: [f64; 3],
    /// Goal as asked.
    pub to: [f64; 3],
    /// The goal is reached: a route exists for the profile and, for a walking profile,
    /// the digital human arrived.
    pub reachable: bool,
    /// Why not, when not: the route planner's reason (naming what blocks the way) or where
    /// and why the walk stopped.
    pub reason: Option<String>,
    /// The walk's stop reason as gait reports it, when it stopped short.
    pub stop: Option<gait::StopReason>,
    /// Steps walked (`null` for a profile that does not walk, or without a route).
    pub steps: Option<usize>,
    /// Length of the way (m): the pelvis path walked, or for a profile that does not walk
    /// the target trajectory's length.
    pub path_length_m: Option<f64>,
    /// Simulated walking time (s).
    pub walk_time_s: Option<f64>,
    /// Narrowest clear width along the route (m).
    pub min_clear_width_m: Option<f64>,
    /// Where it is, `[x, y, z]`.
    pub min_clear_width_at: Option<[f64; 3]>,
    /// Smallest toe clearance of the swing foot (m).
    pub min_toe_clearance_m: Option<f64>,
    /// Smallest clearance between the body's capsules and an obstacle (m).
    pub min_body_clearance_m: Option<f64>,
    /// Largest turn of a step (degrees).
    pub max_turn_deg: Option<f64>,
    /// Steps turning more than 30°.
    pub turns_over_30: Option<usize>,
    /// Findings of severity violation.
    pub violations: usize,
    /// Findings of severity warning.
    pub warnings: usize,
    /// Findings the scan cannot decide (severity `cannot_tell`), counted apart.
    #[serde(default)]
    pub cannot_tell: usize,
    /// Every finding, in criterion order.
    pub findings: Vec<Finding>,
    /// Computing time per stage (s), in order: `route`, `walk`, `criteria`, then each
    /// criterion (`criteria.<name>`, part of `criteria`), and `evaluation` (route + walk +
    /// criteria); the CLI puts its own stages (`read`, `model`, `graph`) first.
    pub seconds: Seconds,
}

impl Evaluation {
    /// The first violation (the one that blocks, when the goal is not reachable).
    pub fn first_violation(&self) -> Option<&Finding> {
        self.findings.iter().find(|f| f.severity == Severity::Violation)
    }

    /// Findings of one rule (exact name).
    pub fn findings_of<'a>(&'a self, rule: &'a str) -> impl Iterator<Item = &'a Finding> + 'a {
        self.findings.iter().filter(move |f| f.rule == rule)
    }
}

/// An evaluation with the route and the walk it was made from.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The result.
    pub evaluation: Evaluation,
    /// The route and its trajectory, when one was found.
    pub plan: Option<Plan>,
    /// When the route was refused: the way the profile's body would take with its step and
    /// slope limits lifted ([`Context::refused_way`]).
    pub refused_way: Option<Plan>,
    /// The walk, for a walking profile with a route.
    pub walk: Option<Walk>,
}

/// Runs `criteria` over `ctx`: their findings in order.
pub fn evaluate(ctx: &Context, criteria: &[Box<dyn Criterion>]) -> Vec<Finding> {
    let mut out = Vec::new();
    for c in criteria {
        c.evaluate(ctx, &mut out);
    }
    out
}

/// An evaluator: a profile, a rule set, the criteria and the walker, ready to evaluate
/// any number of routes on a built model (`Send + Sync`: share it between threads).
///
/// ```no_run
/// use accessibility::{Evaluator, Profile, RuleSet};
/// # fn demo(model: &dyn pointenv::Environment, graph: &routegraph::RouteGraph) -> accessibility::Result<()> {
/// let ev = Evaluator::new(Profile::elderly(), RuleSet::Ada2010)?;
/// let e = ev.evaluate(model, graph, glam::DVec3::new(1.0, 9.0, 0.0), glam::DVec3::new(20.0, 9.0, 0.0))?;
/// println!("{}", accessibility::text_summary(&e));
/// # Ok(()) }
/// ```
pub struct Evaluator {
    profile: Profile,
    rules: RuleSet,
    criteria: Vec<Box<dyn Criterion>>,
    walker: Option<Walker>,
    walk_options: gait::WalkOptions,
    /// The route's cost model, when not the profile's own (see [`Evaluator::with_route_cost`]).
    route_cost: Option<Box<dyn RouteCost + Send + Sync>>,
    /// Options of the route search and trajectory.
    pub plan_options: PlanOptions,
}

impl std::fmt::Debug for Evaluator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Evaluator")
            .field("profile", &self.profile.name)
            .field("rules", &self.rules)
            .field("criteria", &self.criteria.iter().map(|c| c.name()).collect::<Vec<_>>())
            .finish()
    }
}

impl Evaluator {
    /// An evaluator with the default criteria.
    ///
    /// # Errors
    /// [`Error::InvalidProfile`], [`Error::Body`], [`Error::Gait`].
    pub fn new(profile: Profile, rules: RuleSet) -> Result<Evaluator> {
        profile.validate()?;
        let walker = if profile.walks { Some(profile.walker()?) } else { None };
        let walk_options = profile.walk_options();
        walk_options.validate()?;
        Ok(Evaluator {
            profile,
            rules,
            criteria: default_criteria(),
            walker,
            walk_options,
            route_cost: None,
            plan_options: PlanOptions::default(),
        })
    }

    /// Routes with `cost` instead of the profile's own route profile (a tool's own cost
    /// model: preferring lifts, avoiding a wing). The profile's body still walks the route
    /// and its limits still find the way audited when `cost` refuses one.
    pub fn with_route_cost(mut self, cost: Box<dyn RouteCost + Send + Sync>) -> Evaluator {
        self.route_cost = Some(cost);
        self
    }

    /// Walks with `walker` instead of the profile's own (for example one with its own IK
    /// solvers, [`gait::Walker::with_posture_solver`]); `None` makes the profile one that
    /// does not walk (routes and criteria only).
    pub fn with_walker(mut self, walker: Option<Walker>) -> Evaluator {
        self.walker = walker;
        self
    }

    /// The same with other criteria.
    pub fn with_criteria(mut self, criteria: Vec<Box<dyn Criterion>>) -> Evaluator {
        self.criteria = criteria;
        self
    }

    /// The profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// The rule set.
    pub fn rules(&self) -> RuleSet {
        self.rules
    }

    /// The walker (`None` for a profile that does not walk).
    pub fn walker(&self) -> Option<&Walker> {
        self.walker.as_ref()
    }

    /// Route from `from` to `to`, walk it, run the criteria.
    ///
    /// # Errors
    /// Bad input only: [`Error::NonFinitePoint`]; [`Error::Route`] for a point off every
    /// walk surface or bad parameters; [`Error::Gait`] when the walker refuses the route.
    /// An unreachable goal is not an error: see [`Evaluation::reachable`].
    pub fn evaluate(
        &self,
        model: &dyn Environment,
        graph: &RouteGraph,
        from: DVec3,
        to: DVec3,
    ) -> Result<Evaluation> {
        self.evaluate_traced(model, graph, from, to).map(|o| o.evaluation)
    }

    /// [`Evaluator::evaluate`], keeping the route and the walk (for pictures and
    /// animations of the evaluation).
    ///
    /// # Errors
    /// As [`Evaluator::evaluate`].
    pub fn evaluate_traced(
        &self,
        model: &dyn Environment,
        graph: &RouteGraph,
        from: DVec3,
        to: DVec3,
    ) -> Result<Outcome> {
        for (which, p) in [("start", from), ("goal", to)] {
            if !p.is_finite() {
                return Err(Error::NonFinitePoint { which: which.into(), point: p.to_array() });
            }
        }
        let t0 = Instant::now();
        let own = self.profile.route_profile();
        let cost: &dyn RouteCost = match &self.route_cost {
            Some(c) => c.as_ref(),
            None => &own,
        };
        let planned = plan_route(model, graph, from, to, cost, &self.plan_options);
        let (plan, refused_way, reason) = match planned {
            Ok(plan) => (Some(plan), None, None),
            Err(e @ routegraph::Error::NoRoute { .. }) => {
                let way = self.refused_way(model, graph, from, to);
                (None, way, Some(e.to_string()))
            }
            // No room for the body at an end: no way to audit, whatever its stairs.
            Err(e @ routegraph::Error::NoRoomAt { .. }) => (None, None, Some(e.to_string())),
            Err(e) => return Err(e.into()),
        };
        let route_s = t0.elapsed().as_secs_f64();
        let (mut e, walk) = self.evaluate_plan_traced(
            model,
            graph,
            from,
            to,
            plan.as_ref(),
            refused_way.as_ref(),
            reason.as_deref(),
        )?;
        e.seconds.prepend([("route".to_string(), route_s)]);
        e.seconds.push("evaluation", t0.elapsed().as_secs_f64());
        Ok(Outcome { evaluation: e, plan, refused_way, walk })
    }

    /// Walk a given plan (or none, with the reason) and run the criteria.
    ///
    /// # Errors
    /// [`Error::EmptyRoute`] for a plan without nodes; [`Error::Gait`] when the walker
    /// refuses the trajectory (non-finite points).
    pub fn evaluate_plan(
        &self,
        model: &dyn Environment,
        graph: &RouteGraph,
        from: DVec3,
        to: DVec3,
        plan: Option<&Plan>,
        route_error: Option<&str>,
    ) -> Result<Evaluation> {
        self.evaluate_plan_traced(model, graph, from, to, plan, None, route_error).map(|(e, _)| e)
    }

    /// [`Evaluator::evaluate_plan`] with the refused way (when the route was refused),
    /// keeping the walk. The reason of a refusal names what refuses the profile on the
    /// refused way.
    #[allow(clippy::too_many_arguments)]
    fn evaluate_plan_traced(
        &self,
        model: &dyn Environment,
        graph: &RouteGraph,
        from: DVec3,
        to: DVec3,
        plan: Option<&Plan>,
        refused_way: Option<&Plan>,
        route_error: Option<&str>,
    ) -> Result<(Evaluation, Option<Walk>)> {
        if let Some(p) = plan {
            if p.route.nodes.is_empty() {
                return Err(Error::EmptyRoute("the route has no nodes".into()));
            }
            if let Some((i, q)) =
                p.trajectory.points.iter().enumerate().find(|(_, q)| !q.is_finite())
            {
                return Err(Error::NonFinitePoint {
                    which: format!("trajectory point {i}"),
                    point: q.to_array(),
                });
            }
        }
        let mut seconds = Seconds::default();
        let t = Instant::now();
        let walk = match (plan, &self.walker) {
            (Some(p), Some(w)) if p.trajectory.points.len() >= 2 => {
                Some(w.walk(model, &p.trajectory.points, &self.walk_options)?)
            }
            _ => None,
        };
        seconds.push("walk", t.elapsed().as_secs_f64());
        let mut ctx = Context {
            model,
            graph,
            from,
            to,
            plan,
            route_error,
            refused_way: plan.is_none().then_some(refused_way).flatten(),
            walk: walk.as_ref(),
            body: self.walker.as_ref().map(|w| w.body()),
            profile: &self.profile,
            rules: self.rules,
        };
        // The planner's message, led by what on the refused way refuses the profile.
        let named = ctx.route_error.and_then(|planner| {
            let why = refusal_reason(&blockers(&ctx))?;
            Some(format!("{why}; {planner}"))
        });
        if let Some(named) = &named {
            ctx.route_error = Some(named);
        }
        let route_error = ctx.route_error;
        let t = Instant::now();
        let mut findings = Vec::new();
        let mut each = Vec::with_capacity(self.criteria.len());
        for c in &self.criteria {
            let tc = Instant::now();
            c.evaluate(&ctx, &mut findings);
            each.push((format!("criteria.{}", c.name()), tc.elapsed().as_secs_f64()));
        }
        seconds.push("criteria", t.elapsed().as_secs_f64());
        for (k, v) in each {
            seconds.push(k, v);
        }
        let figure = |rule: &str| findings.iter().find(|f| f.rule == rule);
        let reached = plan.is_some() && walk.as_ref().is_none_or(|w| w.reached);
        let reason = route_error.map(str::to_string).or_else(|| {
            walk.as_ref().filter(|w| !w.reached).map(|w| {
                w.stop.as_ref().map_or("the walk stopped short".to_string(), |s| {
                    crate::criteria::describe_stop(s, model).message
                })
            })
        });
        let count = |s: Severity| findings.iter().filter(|f| f.severity == s).count();
        let evaluation = Evaluation {
            profile: self.profile.name.clone(),
            rules: self.rules.name().to_string(),
            from: from.to_array(),
            to: to.to_array(),
            reachable: reached,
            reason,
            stop: walk.as_ref().and_then(|w| w.stop),
            steps: walk.as_ref().map(|w| w.steps.len()),
            path_length_m: walk
                .as_ref()
                .map(|w| w.path_length_m)
                .or_else(|| plan.map(|p| p.summary().length_m.unwrap_or(p.route.length_m))),
            walk_time_s: walk.as_ref().map(|w| w.walk_time_s),
            min_clear_width_m: figure(rule_ids::route::MIN_CLEAR_WIDTH).map(|f| f.measured),
            min_clear_width_at: figure(rule_ids::route::MIN_CLEAR_WIDTH).map(|f| f.location),
            min_toe_clearance_m: figure(rule_ids::walk::TOE_CLEARANCE).map(|f| f.measured),
            min_body_clearance_m: figure(rule_ids::body::CLEARANCE).map(|f| f.measured),
            max_turn_deg: walk.as_ref().map(|w| w.max_turn_rad.to_degrees()),
            turns_over_30: figure(rule_ids::walk::TURNS_OVER_30_DEG).map(|f| f.measured as usize),
            violations: count(Severity::Violation),
            warnings: count(Severity::Warning),
            cannot_tell: count(Severity::CannotTell),
            findings,
            seconds,
        };
        Ok((evaluation, walk))
    }

    /// The way the profile's body would take from `from` to `to` were its slope limit, and
    /// then also its step limit, lifted to the route graph's steepest edge and highest step: its own width and
    /// costs otherwise, so that the stairs and ramps that refuse it are the ones on its way.
    /// When a place too narrow for the body is on every such way (a stair between parapets
    /// the body brushes), its width is lifted too: the planner's message names the narrow
    /// place, and the stairs and ramps on the way are still audited. `None` when even
    /// that finds no way (the graph does not join start and goal).
    fn refused_way(
        &self,
        model: &dyn Environment,
        graph: &RouteGraph,
        from: DVec3,
        to: DVec3,
    ) -> Option<Plan> {
        let (step, grade) = graph
            .edges()
            .iter()
            .fold((0.0f64, 0.0f64), |(s, g), e| (s.max(e.step_m), g.max(e.grade)));
        let plan = |p: &routegraph::RouteProfile| {
            plan_route(model, graph, from, to, p, &self.plan_options)
        };
        // Slopes first, then steps too: a way by a ramp too steep is nearer what the body
        // can do than a way up a step (a wheelchair user refused by a 1:8 ramp is told of
        // the ramp, not of the platform's edge beside it).
        let mut lifted = self.profile.route_profile();
        // 100 (rise over run): the steepest grade routegraph's Profile::validate accepts.
        lifted.max_grade = lifted.max_grade.max(grade.min(100.0));
        let slopes = plan(&lifted).ok();
        lifted.max_step_m = lifted.max_step_m.max(step);
        slopes.or_else(|| plan(&lifted).ok()).or_else(|| {
            lifted.half_width_m = 0.0;
            lifted.comfort_half_width_m = 0.0;
            plan(&lifted).ok()
        })
    }
}

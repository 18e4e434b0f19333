//! What a criterion sees: the environment, the route, the walk, who and which rules.

use dhm::Body;
use gait::Walk;
use glam::DVec3;
use pointenv::Environment;
use routegraph::{Edge, Node, Plan, RouteGraph};

use crate::place::PlaceUncertainty;
use crate::profile::Profile;
use crate::rules::{Limits, RuleSet};

/// Everything one evaluation's criteria read. Built by the [`Evaluator`](crate::Evaluator);
/// build one yourself to run criteria over a route and walk of your own.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    /// The environment: a built model or any other implementor of the query traits.
    pub model: &'a (dyn Environment + 'a),
    /// The route graph built over it.
    pub graph: &'a RouteGraph,
    /// Start and goal as asked.
    pub from: DVec3,
    /// The goal.
    pub to: DVec3,
    /// The route and its trajectory, when one was found.
    pub plan: Option<&'a Plan>,
    /// Why no route was found, when none was (the route planner's message, extended by
    /// the evaluator with the stair or step that blocks the way when it knows it).
    pub route_error: Option<&'a str>,
    /// When the profile's route was refused: the way its body would take with its step and
    /// slope limits lifted (the route graph's highest step and steepest slope allowed), on
    /// which lie the stairs, steps and ramps that refuse it. Found for the profile, never
    /// for the rules: it decides which stairs and ramps are audited, not whether a route
    /// exists.
    pub refused_way: Option<&'a Plan>,
    /// The simulated walk, for profiles that walk and a route found.
    pub walk: Option<&'a Walk>,
    /// The walker's body (for body segments and clearances).
    pub body: Option<&'a Body>,
    /// Who.
    pub profile: &'a Profile,
    /// Which rules.
    pub rules: RuleSet,
}

impl<'a> Context<'a> {
    /// The rule set's limits.
    pub fn limits(&self) -> &'static Limits {
        self.rules.limits()
    }

    /// The standard uncertainties of measures at places of the model (see
    /// [`PlaceUncertainty`]).
    pub fn place(&self) -> PlaceUncertainty<'a, dyn Environment + 'a> {
        PlaceUncertainty::new(self.model)
    }

    /// The route's nodes in walking order (empty without a route).
    pub fn route_nodes(&self) -> impl Iterator<Item = &'a Node> + 'a {
        let graph = self.graph;
        self.plan.into_iter().flat_map(|p| p.route.nodes.iter()).filter_map(move |&n| graph.node(n))
    }

    /// The route's edges in walking order, each with the node it is walked from.
    pub fn route_edges(&self) -> Vec<(&'a Edge, u32)> {
        let Some(plan) = self.plan else { return Vec::new() };
        plan.route
            .edges
            .iter()
            .zip(plan.route.nodes.iter())
            .filter_map(|(&e, &from)| self.graph.edge(e).map(|e| (e, from)))
            .collect()
    }

    /// True when the route walks on region `r`.
    pub fn route_uses_region(&self, r: u32) -> bool {
        self.route_nodes().any(|n| n.region == r)
    }

    /// The way whose stairs and ramps are audited: the route, or when it was refused, the
    /// [refused way](Context::refused_way). Stairs and ramps are judged on it whatever the
    /// walk does.
    pub fn audited_way(&self) -> Option<&'a Plan> {
        self.plan.or(self.refused_way)
    }

    /// The audited way's nodes in walking order.
    pub fn audited_nodes(&self) -> impl Iterator<Item = &'a Node> + 'a {
        let graph = self.graph;
        self.audited_way()
            .into_iter()
            .flat_map(|p| p.route.nodes.iter())
            .filter_map(move |&n| graph.node(n))
    }

    /// The audited way's edges in walking order, each with its id and the node it is
    /// walked from.
    pub fn audited_edges(&self) -> Vec<(u32, &'a Edge, u32)> {
        let Some(plan) = self.audited_way() else { return Vec::new() };
        plan.route
            .edges
            .iter()
            .zip(plan.route.nodes.iter())
            .filter_map(|(&id, &from)| self.graph.edge(id).map(|e| (id, e, from)))
            .collect()
    }
}

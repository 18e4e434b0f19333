//! What a criterion reports: findings.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::rules::{tolerance, Limit};

/// How bad a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// A figure (steps, length, the narrowest place), no judgement.
    Info,
    /// A near miss (at a limit within the measurement tolerance), a guidance value missed,
    /// or a concern derived from the body (it brushes a wall).
    Warning,
    /// A rule broken.
    Violation,
}

/// One finding: a rule or measure, its measured value and limit, and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// Rule or measure, `"<rule set or family>/<clause> <what>"`, e.g.
    /// `"ada2010/405.2 ramp running slope"`, `"walk/steps"`.
    pub rule: String,
    /// The document and clause, or how the figure is measured.
    pub source: String,
    /// Info, warning or violation.
    pub severity: Severity,
    /// The measured value, in `unit`.
    pub measured: f64,
    /// The limit it is compared with, in `unit`; `null` for figures.
    pub limit: Option<f64>,
    /// Unit of `measured` and `limit`: `m`, `deg`, `s`, `count`, `bool`.
    pub unit: String,
    /// Where, `[x, y, z]` in the model's frame (m).
    pub location: [f64; 3],
    /// The building element, when known: `"stair 0 riser 5"`, `"ramp 1 run 2"`, `"door"`.
    pub element: Option<String>,
    /// One line for people.
    pub message: String,
}

impl Finding {
    /// A figure: severity info, no limit.
    pub fn info(
        rule: &str,
        source: &str,
        measured: f64,
        unit: &str,
        location: DVec3,
        message: String,
    ) -> Finding {
        Finding {
            rule: rule.to_string(),
            source: source.to_string(),
            severity: Severity::Info,
            measured,
            limit: None,
            unit: unit.to_string(),
            location: location.to_array(),
            element: None,
            message,
        }
    }

    /// A finding against a limit with the given severity.
    pub fn against(
        limit: &Limit,
        severity: Severity,
        measured: f64,
        limit_value: f64,
        unit: &str,
        location: DVec3,
        message: String,
    ) -> Finding {
        Finding {
            rule: limit.rule.to_string(),
            source: limit.source.to_string(),
            severity,
            measured,
            limit: Some(limit_value),
            unit: unit.to_string(),
            location: location.to_array(),
            element: None,
            message,
        }
    }

    /// Names the building element.
    pub fn with_element(mut self, element: impl Into<String>) -> Finding {
        self.element = Some(element.into());
        self
    }

    /// True for a violation.
    pub fn is_violation(&self) -> bool {
        self.severity == Severity::Violation
    }
}

/// Which way a limit bounds a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// The value must be at most the limit.
    AtMost,
    /// The value must be at least the limit.
    AtLeast,
}

/// Judges `measured` against `limit` (same unit) with a measurement tolerance `tol`:
/// `None` when it complies or misses by no more than `tol` (a scan cannot show a breach
/// smaller than its own error, so a value at the limit is not reported as a fault),
/// `Some(Violation)` beyond.
pub fn judge(measured: f64, limit: f64, bound: Bound, tol: f64) -> Option<Severity> {
    let excess = match bound {
        Bound::AtMost => measured - limit,
        Bound::AtLeast => limit - measured,
    };
    (excess.is_finite() && excess > tol).then_some(Severity::Violation)
}

/// A slope (rise over run) in degrees.
pub fn slope_deg(grade: f64) -> f64 {
    grade.atan().to_degrees()
}

/// `1:n` for a grade, for messages.
pub fn ratio(grade: f64) -> String {
    if grade > 1e-9 {
        format!("1:{:.1}", 1.0 / grade)
    } else {
        "level".to_string()
    }
}

/// Default slope tolerance, degrees (re-exported for criteria).
pub const SLOPE_TOL_DEG: f64 = tolerance::SLOPE_DEG;

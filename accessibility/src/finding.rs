//! What a criterion reports: findings.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::rules::{tolerance, Limit};

/// How bad a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// A figure (steps, length, the narrowest place), no judgement.
    Info,
    /// A near miss (at a limit within the measurement tolerance), a guidance value missed,
    /// or a concern derived from the body (it brushes a wall).
    Warning,
    /// Cannot tell at this scan quality: the measured value is within its expanded
    /// uncertainty of the limit ([`crate::uncertainty`]); the finding's
    /// `needed_uncertainty` says what resolution would decide it. Counted apart from
    /// violations and warnings.
    CannotTell,
    /// A rule broken: beyond the limit by more than the expanded uncertainty.
    Violation,
}

impl Severity {
    /// The word used in reports: `info`, `warning`, `cannot tell`, `violation`.
    pub fn label(self) -> &'static str {
        match self {
            Severity::Info => "info",
            Severity::Warning => "warning",
            Severity::CannotTell => "cannot tell",
            Severity::Violation => "violation",
        }
    }
}

/// One finding: a rule or measure, its measured value and limit, and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// Rule or measure, `"<rule set or family>/<clause> <what>"`, e.g.
    /// `"ada2010/405.2 ramp running slope"`, `"walk/steps"`.
    pub rule: String,
    /// The document and clause, or how the figure is measured.
    pub source: String,
    /// Info, warning, cannot tell or violation.
    pub severity: Severity,
    /// The measured value, in `unit`.
    pub measured: f64,
    /// Standard uncertainty of `measured` (one standard deviation, in `unit`), for
    /// measured values; `null` for counts and figures that are not measured on the scan.
    /// Verdicts use `COVERAGE_K` (2) times it; how each is estimated is in
    /// `docs/uncertainty.md`.
    #[serde(default)]
    pub uncertainty: Option<f64>,
    /// For a `cannot_tell` finding: the standard uncertainty a scan would need to decide it
    /// (`|measured − limit| / 2`, in `unit`).
    #[serde(default)]
    pub needed_uncertainty: Option<f64>,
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
    /// A figure: severity info, no limit. The rule may be built at run time
    /// (`format!("tool/{name}")`); the built-in ones are in [`crate::rule_ids`].
    pub fn info(
        rule: impl Into<String>,
        source: impl Into<String>,
        measured: f64,
        unit: &str,
        location: DVec3,
        message: String,
    ) -> Finding {
        Finding {
            rule: rule.into(),
            source: source.into(),
            severity: Severity::Info,
            measured,
            uncertainty: None,
            needed_uncertainty: None,
            limit: None,
            unit: unit.to_string(),
            location: location.to_array(),
            element: None,
            message,
        }
    }

    /// A finding against a limit of a rule set with the given severity; for a rule named at
    /// run time, [`Finding::info`] then [`Finding::against_limit`].
    pub fn against(
        limit: &Limit,
        severity: Severity,
        measured: f64,
        limit_value: f64,
        unit: &str,
        location: DVec3,
        message: String,
    ) -> Finding {
        Finding::info(limit.rule, limit.source, measured, unit, location, message)
            .against_limit(limit_value, severity)
    }

    /// Judges the finding against `limit` (in `unit`) with the given severity.
    pub fn against_limit(mut self, limit: f64, severity: Severity) -> Finding {
        self.limit = Some(limit);
        self.severity = severity;
        self
    }

    /// The [`element`](Self::element) of a finding about the simulated walk rather than
    /// the building (a body contact where the way had room for the body): kept as
    /// information, never a warning.
    pub const WALK_ELEMENT: &'static str = "walk";

    /// True for a finding about the simulated walk, not the building (see
    /// [`WALK_ELEMENT`](Self::WALK_ELEMENT)).
    pub fn is_about_the_walk(&self) -> bool {
        self.severity == Severity::Info && self.element.as_deref() == Some(Self::WALK_ELEMENT)
    }

    /// Names the building element.
    pub fn with_element(mut self, element: impl Into<String>) -> Finding {
        self.element = Some(element.into());
        self
    }

    /// Sets the standard uncertainty of the measured value (a non-finite one is left out).
    /// On a `cannot_tell` finding that does not say so yet, it also sets
    /// `needed_uncertainty` and says in the message why the scan cannot tell.
    pub fn with_uncertainty(mut self, u: f64) -> Finding {
        use crate::uncertainty::{needed_uncertainty, COVERAGE_K};
        self.uncertainty = u.is_finite().then_some(u.max(0.0));
        if let (Severity::CannotTell, None, Some(limit), Some(u)) =
            (self.severity, self.needed_uncertainty, self.limit, self.uncertainty)
        {
            let need = needed_uncertainty(self.measured, limit);
            self.needed_uncertainty = Some(need);
            // Degrees are judged to hundredths (a 1:12 ramp is 4.76°).
            let (scale, unit, d) =
                if self.unit == "m" { (1000.0, "mm", 1) } else { (1.0, self.unit.as_str(), 2) };
            self.message = format!(
                "{}: cannot tell at this scan quality (±{:.d$} {unit} at 2u of a limit {:.d$} {unit} away); deciding needs an uncertainty of {:.d$} {unit} or less",
                self.message,
                COVERAGE_K * u * scale,
                (self.measured - limit).abs() * scale,
                need * scale
            );
        }
        self
    }

    /// `measured ± k·u` in the finding's unit for messages: `12.0 ± 0.8 mm` for metres
    /// shown in millimetres (`scale` 1000, `unit` "mm").
    pub fn plus_minus(measured: f64, u: f64, scale: f64, unit: &str, decimals: usize) -> String {
        format!(
            "{:.*} ± {:.*} {unit}",
            decimals,
            measured * scale,
            decimals,
            crate::uncertainty::COVERAGE_K * u * scale
        )
    }

    /// ` (±X mm at 2u)` for a finding with an uncertainty whose message does not give it
    /// already, for summaries; empty otherwise.
    pub fn uncertainty_note(&self) -> String {
        match self.uncertainty {
            Some(u) if !self.message.contains('±') => {
                let (scale, unit, d) = match self.unit.as_str() {
                    "m" => (1000.0, "mm", 1),
                    "deg" => (1.0, "°", 2),
                    other => (1.0, other, 3),
                };
                format!(" (±{:.*} {unit} at 2u)", d, crate::uncertainty::COVERAGE_K * u * scale)
            }
            _ => String::new(),
        }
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

/// Judges `measured` against `limit` (same unit) with an expanded uncertainty `tol`
/// (`COVERAGE_K` standard uncertainties, see [`crate::uncertainty`]): `Some(Violation)`
/// beyond the limit by more than `tol`, `Some(CannotTell)` within `tol` of it on either
/// side (a scan cannot show a breach smaller than its own error, nor rule one out), `None`
/// when it complies by more than `tol`.
pub fn judge(measured: f64, limit: f64, bound: Bound, tol: f64) -> Option<Severity> {
    use crate::uncertainty::{verdict, Verdict, COVERAGE_K};
    match verdict(measured, tol / COVERAGE_K, limit, bound) {
        Verdict::Violation => Some(Severity::Violation),
        Verdict::CannotTell => Some(Severity::CannotTell),
        Verdict::Complies => None,
    }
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

/// Steeper than this (degrees), a walking surface is a ramp: 1:20 (ADA 2010 §402.2,
/// §405.1) plus the plane fits' slope tolerance.
pub(crate) fn ramp_threshold_deg() -> f64 {
    slope_deg(crate::rules::ada2010::RUNNING_SLOPE) + SLOPE_TOL_DEG
}

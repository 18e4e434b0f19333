//! A short text summary of an evaluation.

use std::fmt::Write;

use crate::evaluation::Evaluation;
use crate::finding::Severity;

/// A few lines for people: reachable or not (and why), the walk's figures, the narrowest
/// place, then each violation and warning.
///
/// ```
/// # let e: accessibility::Evaluation = serde_json::from_str(r#"{"profile":"adult","rules":"ada2010",
/// #   "from":[0,0,0],"to":[1,0,0],"reachable":true,"reason":null,"stop":null,"steps":3,
/// #   "path_length_m":1.9,"walk_time_s":1.6,"min_clear_width_m":0.74,"min_clear_width_at":[1,0,0],
/// #   "min_toe_clearance_m":0.012,"min_body_clearance_m":0.1,"max_turn_deg":2.0,"turns_over_30":0,
/// #   "violations":0,"warnings":0,"findings":[],"seconds":{"route":0.001}}"#).unwrap();
/// let text = accessibility::text_summary(&e);
/// assert!(text.starts_with("adult (ada2010): reachable"));
/// ```
pub fn text_summary(e: &Evaluation) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "{} ({}): {}",
        e.profile,
        e.rules,
        if e.reachable { "reachable" } else { "NOT reachable" }
    );
    if let Some(r) = &e.reason {
        let _ = write!(s, " — {r}");
    }
    s.push('\n');
    let mut figures = Vec::new();
    if let Some(n) = e.steps {
        figures.push(format!("{n} steps"));
    }
    if let Some(l) = e.path_length_m {
        figures.push(format!("{l:.1} m"));
    }
    if let Some(t) = e.walk_time_s {
        figures.push(format!("{t:.1} s"));
    }
    if let Some(t) = e.max_turn_deg {
        figures.push(format!("largest turn {t:.0}°"));
    }
    if let Some(w) = e.min_clear_width_m {
        figures.push(format!("narrowest {:.2} m", w));
    }
    if let Some(t) = e.min_toe_clearance_m {
        figures.push(format!("toe clearance {:.0} mm", (t * 1000.0).round() + 0.0));
    }
    if !figures.is_empty() {
        let _ = writeln!(s, "  {}", figures.join(", "));
    }
    let _ = write!(s, "  {} violations, {} warnings", e.violations, e.warnings);
    if e.cannot_tell > 0 {
        let _ = write!(s, ", {} cannot tell at this scan quality", e.cannot_tell);
    }
    s.push('\n');
    for f in e.findings.iter().filter(|f| f.severity >= Severity::Warning) {
        let tag = match f.severity {
            Severity::Violation => "VIOLATION",
            Severity::CannotTell => "CANNOT TELL",
            _ => "warning",
        };
        let [x, y, z] = f.location;
        let _ = writeln!(
            s,
            "  {tag} {}: {}{} at ({x:.2}, {y:.2}, {z:.2})",
            f.rule,
            f.message,
            f.uncertainty_note()
        );
    }
    // What the simulated walk did that says nothing about the building, so that a reader
    // sees why no warning was raised there.
    for f in e.findings.iter().filter(|f| f.is_about_the_walk()) {
        let [x, y, z] = f.location;
        let _ = writeln!(s, "  note {}: {} at ({x:.2}, {y:.2}, {z:.2})", f.rule, f.message);
    }
    s
}

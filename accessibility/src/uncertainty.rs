//! Three verdicts from a measurement and its uncertainty: complies, cannot tell at this scan
//! quality, violation.
//!
//! Every measured finding carries a standard uncertainty `u` (one standard deviation of
//! the measured value, in the finding's unit). A value is judged against its limit with the
//! expanded uncertainty `U = k·u`, [`COVERAGE_K`] = 2:
//!
//! * beyond the limit by more than `U`: a violation (the breach is shown by the scan);
//! * within `U` of the limit, on either side: cannot tell at this scan quality, with the
//!   standard uncertainty a scan would need to decide (`|measured − limit| / k`);
//! * inside the limit by more than `U`: complies.
//!
//! This is the guard-banded decision rule of ISO 14253-1:2017 (conformity and
//! non-conformity zones reduced by the expanded uncertainty) and of ILAC-G8:09/2019 §4.2.3,
//! with the coverage factor of the GUM (JCGM 100:2008, §6.2–6.3): k = 2 gives an interval
//! of about 95 % for a normal distribution. How each measure's `u` is estimated is in
//! `docs/uncertainty.md` and at each criterion.

use crate::finding::Bound;

/// Coverage factor: the expanded uncertainty is `COVERAGE_K · u` (GUM, JCGM 100:2008 §6.3:
/// k = 2 for about 95 % coverage; ILAC-G8 and ISO 14253-1 use this expanded uncertainty as
/// the guard band).
pub const COVERAGE_K: f64 = 2.0;

/// What a measurement says about a limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Inside the limit by more than the expanded uncertainty.
    Complies,
    /// Within the expanded uncertainty of the limit: the scan cannot tell.
    CannotTell,
    /// Beyond the limit by more than the expanded uncertainty.
    Violation,
}

/// Judges `measured ± u` (standard uncertainty) against `limit` bounding it as `bound`.
/// A non-finite measurement cannot tell; a non-finite or negative `u` is taken as zero.
///
/// ```
/// use accessibility::{verdict, Bound, Verdict};
/// assert_eq!(verdict(0.012, 0.001, 0.00635, Bound::AtMost), Verdict::Violation);
/// assert_eq!(verdict(0.007, 0.001, 0.00635, Bound::AtMost), Verdict::CannotTell);
/// assert_eq!(verdict(0.002, 0.001, 0.00635, Bound::AtMost), Verdict::Complies);
/// ```
pub fn verdict(measured: f64, u: f64, limit: f64, bound: Bound) -> Verdict {
    let excess = match bound {
        Bound::AtMost => measured - limit,
        Bound::AtLeast => limit - measured,
    };
    if !excess.is_finite() {
        return Verdict::CannotTell;
    }
    let band = COVERAGE_K * if u.is_finite() { u.max(0.0) } else { 0.0 };
    if excess > band {
        Verdict::Violation
    } else if excess >= -band {
        Verdict::CannotTell
    } else {
        Verdict::Complies
    }
}

/// The standard uncertainty a measurement would need for its verdict to be decided: the
/// distance to the limit over the coverage factor (0 at the limit itself).
pub fn needed_uncertainty(measured: f64, limit: f64) -> f64 {
    (measured - limit).abs() / COVERAGE_K
}

/// Combines independent standard uncertainties (root sum of squares, GUM §5.1.2 with unit
/// sensitivity coefficients).
pub fn combine(parts: &[f64]) -> f64 {
    parts.iter().filter(|p| p.is_finite()).map(|p| p * p).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_band_is_two_standard_uncertainties_on_both_sides() {
        let l = 0.9;
        assert_eq!(verdict(0.87, 0.01, l, Bound::AtLeast), Verdict::Violation);
        assert_eq!(verdict(0.885, 0.01, l, Bound::AtLeast), Verdict::CannotTell);
        assert_eq!(verdict(0.915, 0.01, l, Bound::AtLeast), Verdict::CannotTell);
        assert_eq!(verdict(0.93, 0.01, l, Bound::AtLeast), Verdict::Complies);
        assert_eq!(verdict(f64::NAN, 0.01, l, Bound::AtLeast), Verdict::CannotTell);
        assert_eq!(verdict(0.95, f64::NAN, l, Bound::AtLeast), Verdict::Complies);
        assert!((needed_uncertainty(0.88, l) - 0.01).abs() < 1e-12);
        assert!((combine(&[0.003, 0.004]) - 0.005).abs() < 1e-12);
    }
}

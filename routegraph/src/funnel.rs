//! String pulling through a chain of discs: the shortest polyline from a start to a goal
//! that passes through each pair of consecutive discs' common part.
//!
//! Consecutive discs meet in a lens; the lens's chord (across the way) is a *portal*.
//! The funnel algorithm ("simple stupid funnel", Mononen) pulls the string taut through
//! the portals. Every piece of the result between two portals lies in the disc they share,
//! so the whole line stays inside the union of the discs.

use glam::DVec2;

/// The portal between disc `(a, ra)` and disc `(b, rb)`: its `(left, right)` ends as seen
/// walking from `a` to `b`. Discs that do not meet give a single point on the segment.
pub(crate) fn portal(a: DVec2, ra: f64, b: DVec2, rb: f64) -> (DVec2, DVec2) {
    let d = a.distance(b);
    if !(d > 1e-12) {
        return (a, a);
    }
    let u = (b - a) / d;
    let n = u.perp();
    let (ra, rb) = (ra.max(0.0), rb.max(0.0));
    if ra + rb <= d {
        let x = if ra + rb > 0.0 { d * ra / (ra + rb) } else { d * 0.5 };
        let c = a + u * x;
        return (c, c);
    }
    // The radical line, kept between the centres.
    let x = ((d * d + ra * ra - rb * rb) / (2.0 * d)).clamp(0.0, d);
    let h = (ra * ra - x * x).max(0.0).sqrt().min((rb * rb - (d - x) * (d - x)).max(0.0).sqrt());
    let c = a + u * x;
    (c + n * h, c - n * h)
}

fn cross(u: DVec2, v: DVec2) -> f64 {
    u.perp_dot(v)
}

/// The taut string from `portals[0]` to the last portal (both degenerate: start and goal).
/// Returns the corner points, start and goal included.
pub(crate) fn pull(portals: &[(DVec2, DVec2)]) -> Vec<DVec2> {
    let n = portals.len();
    let Some(&(start, _)) = portals.first() else { return Vec::new() };
    let mut path = vec![start];
    if n < 2 {
        return path;
    }
    let (mut apex, mut left, mut right) = (start, start, start);
    let (mut apex_i, mut left_i, mut right_i) = (0usize, 0usize, 0usize);
    let mut i = 1;
    let mut guard = 0usize;
    let limit = 4 * n * n + 64;
    while i < n {
        guard += 1;
        if guard > limit {
            // Cannot happen for a well-formed chain; fall back to the portal middles.
            let mut out = vec![start];
            out.extend(portals[1..].iter().map(|&(l, r)| (l + r) * 0.5));
            return out;
        }
        let (l, r) = portals[i];
        // Tighten the right side.
        if cross(right - apex, r - apex) >= 0.0 {
            if apex == right || cross(left - apex, r - apex) < 0.0 || left_i == apex_i {
                right = r;
                right_i = i;
            } else {
                // The right side crossed the left: the left point is a corner.
                if path.last() != Some(&left) {
                    path.push(left);
                }
                apex = left;
                apex_i = left_i;
                (left, right, right_i) = (apex, apex, apex_i);
                i = apex_i + 1;
                continue;
            }
        }
        // Tighten the left side.
        if cross(left - apex, l - apex) <= 0.0 {
            if apex == left || cross(right - apex, l - apex) > 0.0 || right_i == apex_i {
                left = l;
                left_i = i;
            } else {
                if path.last() != Some(&right) {
                    path.push(right);
                }
                apex = right;
                apex_i = right_i;
                (left, right, left_i) = (apex, apex, apex_i);
                i = apex_i + 1;
                continue;
            }
        }
        i += 1;
    }
    if let Some(&(goal, _)) = portals.last() {
        if path.last() != Some(&goal) {
            path.push(goal);
        }
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain(centres: &[DVec2], r: f64) -> Vec<(DVec2, DVec2)> {
        let mut p = vec![(centres[0], centres[0])];
        for w in centres.windows(2) {
            p.push(portal(w[0], r, w[1], r));
        }
        let last = centres[centres.len() - 1];
        p.push((last, last));
        p
    }

    fn length(path: &[DVec2]) -> f64 {
        path.windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    #[test]
    fn portal_ends_are_in_both_discs_and_left_is_left() {
        let (a, b) = (DVec2::ZERO, DVec2::new(1.0, 0.0));
        let (l, r) = portal(a, 0.8, b, 0.6);
        for p in [l, r] {
            assert!(p.distance(a) <= 0.8 + 1e-9 && p.distance(b) <= 0.6 + 1e-9);
        }
        assert!(l.y > 0.0 && r.y < 0.0);
        let (l, r) = portal(a, 0.2, b, 0.3);
        assert_eq!(l, r);
    }

    #[test]
    fn a_straight_chain_pulls_straight() {
        let c: Vec<DVec2> = (0..10).map(|i| DVec2::new(i as f64 * 0.25, 0.0)).collect();
        let path = pull(&chain(&c, 0.4));
        assert_eq!(path.len(), 2);
        assert!((length(&path) - 2.25).abs() < 1e-9);
    }

    #[test]
    fn a_zigzag_chain_pulls_straight_when_the_discs_allow() {
        let c: Vec<DVec2> = (0..12)
            .map(|i| DVec2::new(i as f64 * 0.25, if i % 2 == 0 { 0.0 } else { 0.25 }))
            .collect();
        let path = pull(&chain(&c, 0.5));
        assert!(length(&path) < c[0].distance(c[11]) + 1e-6, "{path:?}");
    }

    #[test]
    fn an_l_turn_keeps_the_corner_either_way() {
        for sign in [1.0, -1.0] {
            let mut c: Vec<DVec2> = (0..9).map(|i| DVec2::new(i as f64 * 0.25, 0.0)).collect();
            c.extend((1..9).map(|i| DVec2::new(2.0, sign * i as f64 * 0.25)));
            let r = 0.3;
            let path = pull(&chain(&c, r));
            // Shorter than the node path, longer than the straight line, and through the
            // inner side of the corner.
            let straight = c[0].distance(c[c.len() - 1]);
            let nodes = length(&c);
            let l = length(&path);
            assert!(l < nodes - 0.1 && l > straight, "{l} {nodes} {straight}");
            assert!(path.len() >= 3);
            // Every piece stays within the discs' union: sample it.
            for w in path.windows(2) {
                for k in 0..=20 {
                    let q = w[0].lerp(w[1], k as f64 / 20.0);
                    let inside = c.iter().any(|p| p.distance(q) <= r + 1e-9);
                    assert!(inside, "{q} outside");
                }
            }
        }
    }
}

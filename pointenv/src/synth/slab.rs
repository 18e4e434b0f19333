//! The upper floor slab with its opening: rectangles of slab around the holes, and the
//! holes' edges that need a balustrade.

/// A rectangle `[x0, y0, x1, y1]` (m).
pub(crate) type Rect = [f64; 4];

/// One edge between a hole of the upper slab and the slab.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Edge {
    /// True when the edge runs along x (at y = `at`).
    pub(crate) along_x: bool,
    pub(crate) at: f64,
    pub(crate) from: f64,
    pub(crate) to: f64,
    /// True when the slab lies on the side of larger coordinates.
    pub(crate) slab_positive: bool,
}

/// A stretch of a hole's edge that people walk across (no balustrade there).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Exit {
    /// True when the stretch runs along x (at y = `at`).
    pub(crate) along_x: bool,
    pub(crate) at: f64,
    pub(crate) from: f64,
    pub(crate) to: f64,
}

fn inside(r: &Rect, x: f64, y: f64) -> bool {
    x > r[0] && x < r[2] && y > r[1] && y < r[3]
}

/// Splits `outer` minus `holes` into rectangles, and returns the hole edges that border
/// the slab (except where they cross an `exit`).
pub(crate) fn slab_with_holes(
    outer: Rect,
    holes: &[Rect],
    exits: &[Exit],
) -> (Vec<Rect>, Vec<Edge>) {
    let mut xs = vec![outer[0], outer[2]];
    let mut ys = vec![outer[1], outer[3]];
    for r in holes {
        xs.extend([r[0].clamp(outer[0], outer[2]), r[2].clamp(outer[0], outer[2])]);
        ys.extend([r[1].clamp(outer[1], outer[3]), r[3].clamp(outer[1], outer[3])]);
    }
    for e in exits {
        let v = if e.along_x { &mut xs } else { &mut ys };
        v.extend([e.from, e.to]);
    }
    let dedup = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    };
    dedup(&mut xs);
    dedup(&mut ys);
    let (nx, ny) = (xs.len() - 1, ys.len() - 1);
    let hole = |i: usize, j: usize| {
        let (cx, cy) = ((xs[i] + xs[i + 1]) / 2.0, (ys[j] + ys[j + 1]) / 2.0);
        holes.iter().any(|r| inside(r, cx, cy))
    };
    let mut pieces = Vec::new();
    for j in 0..ny {
        let mut i = 0;
        while i < nx {
            if hole(i, j) {
                i += 1;
                continue;
            }
            let start = i;
            while i < nx && !hole(i, j) {
                i += 1;
            }
            pieces.push([xs[start], ys[j], xs[i], ys[j + 1]]);
        }
    }
    let in_exit = |along_x: bool, at: f64, m: f64| {
        exits
            .iter()
            .any(|e| e.along_x == along_x && (e.at - at).abs() < 1e-6 && m >= e.from && m <= e.to)
    };
    let mut edges: Vec<Edge> = Vec::new();
    // Vertical grid lines (edges along y).
    for i in 1..nx {
        for j in 0..ny {
            let (l, r) = (hole(i - 1, j), hole(i, j));
            if l != r {
                let ym = (ys[j] + ys[j + 1]) / 2.0;
                if !in_exit(false, xs[i], ym) {
                    edges.push(Edge {
                        along_x: false,
                        at: xs[i],
                        from: ys[j],
                        to: ys[j + 1],
                        slab_positive: l,
                    });
                }
            }
        }
    }
    for j in 1..ny {
        for i in 0..nx {
            let (b, t) = (hole(i, j - 1), hole(i, j));
            if b != t {
                let xm = (xs[i] + xs[i + 1]) / 2.0;
                if !in_exit(true, ys[j], xm) {
                    edges.push(Edge {
                        along_x: true,
                        at: ys[j],
                        from: xs[i],
                        to: xs[i + 1],
                        slab_positive: b,
                    });
                }
            }
        }
    }
    (pieces, edges)
}

/// Joins collinear edges that touch end to end.
pub(crate) fn merge_edges(mut edges: Vec<Edge>) -> Vec<Edge> {
    edges.sort_by(|a, b| {
        (a.along_x, a.slab_positive)
            .cmp(&(b.along_x, b.slab_positive))
            .then(a.at.total_cmp(&b.at))
            .then(a.from.total_cmp(&b.from))
    });
    let mut out: Vec<Edge> = Vec::new();
    for e in edges {
        match out.last_mut() {
            Some(l)
                if l.along_x == e.along_x
                    && l.slab_positive == e.slab_positive
                    && (l.at - e.at).abs() < 1e-9
                    && (l.to - e.from).abs() < 1e-9 =>
            {
                l.to = e.to;
            }
            _ => out.push(e),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_minus_hole_has_four_edges_and_covers_the_rest() {
        let (pieces, edges) = slab_with_holes([0.0, 0.0, 10.0, 10.0], &[[2.0, 3.0, 5.0, 7.0]], &[]);
        let area: f64 = pieces.iter().map(|p| (p[2] - p[0]) * (p[3] - p[1])).sum();
        assert!((area - (100.0 - 12.0)).abs() < 1e-9);
        let merged = merge_edges(edges);
        assert_eq!(merged.len(), 4, "{merged:?}");
        let total: f64 = merged.iter().map(|e| e.to - e.from).sum();
        assert!((total - 14.0).abs() < 1e-9);
    }

    #[test]
    fn exits_remove_edges() {
        let (_, edges) = slab_with_holes(
            [0.0, 0.0, 10.0, 10.0],
            &[[2.0, 3.0, 5.0, 7.0]],
            &[Exit { along_x: false, at: 5.0, from: 4.0, to: 6.0 }],
        );
        let merged = merge_edges(edges);
        let east: f64 = merged
            .iter()
            .filter(|e| !e.along_x && (e.at - 5.0).abs() < 1e-9)
            .map(|e| e.to - e.from)
            .sum();
        assert!((east - 2.0).abs() < 1e-9, "{merged:?}");
    }
}

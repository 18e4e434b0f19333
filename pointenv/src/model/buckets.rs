//! A monotone bucket queue (Dial's algorithm) for shortest paths with small integer steps.
//!
//! Bridging runs Dijkstra over rasters of voxel columns with chamfer steps of 5 and 7 and
//! distances capped at a few hundred: a bucket per distance replaces the binary heap's
//! `log n` sift with a push and a pop on a `Vec`. Dijkstra's distances do not depend on the
//! order among entries of equal distance, so the result is the heap's.

/// Entries `(distance, item)` popped in ascending distance; distances pushed must not be
/// below the last one popped (true of Dijkstra with non-negative steps) and must be at
/// most the `limit` given to [`Buckets::new`].
pub(crate) struct Buckets {
    buckets: Vec<Vec<u32>>,
    /// The bucket being emptied.
    current: usize,
    len: usize,
}

impl Buckets {
    /// A queue for distances `0..=limit`.
    pub fn new(limit: u32) -> Self {
        Self { buckets: vec![Vec::new(); limit as usize + 1], current: 0, len: 0 }
    }

    /// Queue `item` at distance `d` (at most the limit, not below the last popped).
    #[inline]
    pub fn push(&mut self, d: u32, item: u32) {
        let d = (d as usize).max(self.current);
        if let Some(b) = self.buckets.get_mut(d) {
            b.push(item);
            self.len += 1;
        }
    }

    /// The next entry of the smallest distance, or `None` when empty.
    #[inline]
    pub fn pop(&mut self) -> Option<(u32, u32)> {
        if self.len == 0 {
            return None;
        }
        while self.current < self.buckets.len() {
            if let Some(item) = self.buckets[self.current].pop() {
                self.len -= 1;
                return Some((self.current as u32, item));
            }
            self.current += 1;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_ascending_distance_and_drops_nothing() {
        let mut q = Buckets::new(20);
        for (d, i) in [(7, 1), (0, 2), (5, 3), (20, 4), (5, 5)] {
            q.push(d, i);
        }
        let mut out = Vec::new();
        while let Some((d, i)) = q.pop() {
            out.push((d, i));
            if i == 3 {
                q.push(d + 7, 6);
            }
        }
        let ds: Vec<u32> = out.iter().map(|e| e.0).collect();
        assert_eq!(ds, vec![0, 5, 5, 7, 12, 20]);
        assert_eq!(out.len(), 6);
    }
}

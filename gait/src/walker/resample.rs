//! The target trajectory resampled before walking ([`super::Resample`]).

use glam::DVec3;

/// The polyline resampled every `spacing` metres (vertices kept); consecutive duplicates
/// dropped.
pub(super) fn resample(path: &[DVec3], spacing: Option<f64>) -> Vec<DVec3> {
    let mut out: Vec<DVec3> = Vec::with_capacity(path.len());
    for &p in path {
        if let Some(&last) = out.last() {
            let d: DVec3 = p - last;
            if d.length() < 1e-9 {
                continue;
            }
            if let Some(s) = spacing {
                let pieces = (d.length() / s).ceil().max(1.0) as usize;
                for i in 1..pieces {
                    out.push(last + d * (i as f64 / pieces as f64));
                }
            }
        }
        out.push(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_keeps_vertices() {
        let p = [DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
        let r = resample(&p, Some(0.3));
        assert_eq!(r.len(), 9);
        assert!(r.contains(&p[1]));
        assert_eq!(*r.last().unwrap(), p[2]);
        assert_eq!(resample(&p, None).len(), 3);
        assert_eq!(resample(&[DVec3::ZERO, DVec3::ZERO], Some(0.3)).len(), 1);
    }
}

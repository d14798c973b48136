//! The Betti and boundary check of a synthesis: whether `{G ≥ 1/2}` has the topology the
//! control polygons can carry and a boundary near the observation's.

use ndarray::Array2;
use neusoga_areaspline::Rings;
use neusoga_topo::{betti_numbers, Betti, Connectivity};

use crate::metrics;
use crate::observe::Observation;
use crate::stages::{same_mask, PartsGeometry};
use crate::PipelineOptions;

/// A candidate `{G ≥ 1/2}` that differs from the observation on more than one pixel in this
/// many is checked by a full labelling and a full comparison of the boundaries
/// ([`Check::passes`]).
const DIFFERENCE_LIMIT: usize = 64;

/// From this many differing pixels on, [`Check::passes`] runs its two checks concurrently.
const CONCURRENT_CHECKS: usize = 256;

/// What a synthesis is checked against: the observation, its Betti numbers, the Betti numbers
/// the control polygons can carry (`target`), the connectivity and the options (whether the
/// Betti check and the boundary check are on).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Check<'a> {
    /// Whether the Betti check and the boundary check are on.
    pub(crate) options: &'a PipelineOptions,
    /// The observation.
    pub(crate) obs: &'a Observation,
    /// Its Betti numbers.
    pub(crate) observed: Betti,
    /// The Betti numbers the control polygons can carry ([`achievable_betti`]).
    pub(crate) target: Betti,
    /// The connectivity of the Betti numbers.
    pub(crate) conn: Connectivity,
}

impl<'a> Check<'a> {
    /// The check of syntheses of `geometry` against `obs`, whose Betti numbers are `observed`.
    pub(crate) fn new(
        options: &'a PipelineOptions,
        obs: &'a Observation,
        (observed, conn): (Betti, Connectivity),
        geometry: &PartsGeometry,
    ) -> Check<'a> {
        Check {
            options,
            obs,
            observed,
            target: achievable_betti(observed, geometry),
            conn,
        }
    }

    /// Whether `mask` (a candidate `{G ≥ 1/2}`) passes: its Betti numbers are `target` and,
    /// with the boundary check on, its boundary and the observation's lie within the reach of
    /// each other. A mask equal to the observation has the observation's Betti numbers and
    /// boundary, so only `observed == target` is left to check.
    ///
    /// A candidate usually differs from the observation on a few hundred pixels along the
    /// boundary. Those are listed in one comparison ([`neusoga_topo::MaskDifference`]), the
    /// boundary check looks only around them, and the Betti numbers come from them where they
    /// can ([`neusoga_topo::MaskDifference::has_betti`]). Beyond [`DIFFERENCE_LIMIT`] of the
    /// pixels both checks are made in full.
    pub(crate) fn passes(&self, mask: &Array2<bool>) -> bool {
        let options = self.options;
        if same_mask(mask, &self.obs.mask) {
            return !options.betti_check || self.observed == self.target;
        }
        let limit = mask.len() / DIFFERENCE_LIMIT;
        let Some(d) = neusoga_topo::MaskDifference::new(self.obs.mask.view(), mask.view(), limit)
        else {
            return self.passes_in_full(mask);
        };
        let betti_ok = || {
            !options.betti_check || d.has_betti(mask.view(), self.conn, self.observed, self.target)
        };
        let boundary_ok = || {
            options.boundary_reach().is_none_or(|reach| {
                let far = metrics::far_boundary_among(
                    self.obs.mask.view(),
                    mask.view(),
                    reach,
                    d.differing(),
                );
                far.is_none()
            })
        };
        // concurrently when there is enough to do for both
        let (betti_ok, boundary_ok) = if d.differing().len() >= CONCURRENT_CHECKS {
            rayon::join(betti_ok, boundary_ok)
        } else {
            (betti_ok(), boundary_ok())
        };
        betti_ok && boundary_ok
    }

    /// [`Check::passes`] by a labelling of `mask` and a comparison of the whole masks'
    /// boundaries, concurrently.
    fn passes_in_full(&self, mask: &Array2<bool>) -> bool {
        let options = self.options;
        let (betti_ok, boundary_ok) = rayon::join(
            || !options.betti_check || betti_numbers(mask.view(), self.conn) == self.target,
            || {
                options.boundary_reach().is_none_or(|reach| {
                    metrics::far_boundary(self.obs.mask.view(), mask.view(), reach).is_none()
                })
            },
        );
        betti_ok && boundary_ok
    }

    /// Whether the control polygons themselves, sampled at the pixel centres (the union over
    /// the parts of [`metrics::rings_mask`], the limit of `{G ≥ 1/2}` as R → 0), pass.
    pub(crate) fn polygons_pass(&self, part_rings: &[Rings]) -> bool {
        let (rows, cols) = self.obs.mask.dim();
        let mut parts = part_rings
            .iter()
            .map(|r| metrics::rings_mask(r, rows, cols));
        let Some(mut mask) = parts.next() else {
            return self.passes(&Array2::from_elem((rows, cols), false));
        };
        for m in parts {
            mask.zip_mut_with(&m, |a, &b| *a |= b);
        }
        self.passes(&mask)
    }
}

/// The observation's Betti numbers less the rings that stage G dropped: reducing R cannot
/// bring those back.
pub(crate) fn achievable_betti(observed: Betti, geometry: &PartsGeometry) -> Betti {
    let mut b = observed;
    if let PartsGeometry::Separate(gs) = geometry {
        for g in gs {
            for d in &g.dropped {
                match g.contours.get(d.contour) {
                    Some(c) if c.is_hole => b.b1 = b.b1.saturating_sub(1),
                    Some(_) => b.b0 = b.b0.saturating_sub(1),
                    None => {}
                }
            }
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::{Check, DIFFERENCE_LIMIT};
    use crate::observe::Observation;
    use crate::PipelineOptions;
    use ndarray::Array2;
    use neusoga_topo::{betti_numbers, Connectivity};

    /// The check of a candidate by its differences (simple flips, the boundary around them)
    /// gives the answer of the full labelling and boundary comparison: candidates that move the
    /// boundary, punch holes, fill them, join or add components, or grow a spike, with targets
    /// that agree with the observation or not, for both connectivities.
    #[test]
    fn the_check_by_differences_agrees_with_the_full_check() {
        let (rows, cols) = (175, 225);
        let ring = |cr: f64, cc: f64, r0: f64, r1: f64| {
            Array2::from_shape_fn((rows, cols), move |(r, c)| {
                let d = ((r as f64 - cr).powi(2) + (c as f64 - cc).powi(2)).sqrt();
                d >= r0 && d <= r1
            })
        };
        let or = |a: &Array2<bool>, b: &Array2<bool>| {
            Array2::from_shape_fn((rows, cols), |i| a[i] || b[i])
        };
        let obs_mask = or(&ring(88.0, 75.0, 15.0, 50.0), &ring(75.0, 180.0, 0.0, 22.0));
        let mut candidates = vec![
            obs_mask.clone(),
            // the boundary moved by a pixel or two
            or(&ring(88.0, 75.0, 14.0, 51.5), &ring(75.0, 180.0, 0.0, 21.0)),
            or(&ring(88.3, 74.6, 16.0, 49.0), &ring(75.0, 180.0, 0.0, 23.0)),
            // the hole filled, the second component gone, the two joined
            or(&ring(88.0, 75.0, 0.0, 50.0), &ring(75.0, 180.0, 0.0, 22.0)),
            ring(88.0, 75.0, 15.0, 50.0),
            or(&ring(88.0, 75.0, 15.0, 50.0), &ring(75.0, 160.0, 0.0, 36.0)),
        ];
        // a hole punched, a speck added, a one-pixel spike of 8 px, a long slit
        let mut punched = obs_mask.clone();
        punched[[88, 40]] = false;
        candidates.push(punched);
        // and one two pixels inside the boundary (within the boundary check's reach)
        let mut pinhole = obs_mask.clone();
        pinhole[[88, 28]] = false;
        candidates.push(pinhole);
        let mut speck = obs_mask.clone();
        speck[[3, 3]] = true;
        candidates.push(speck.clone());
        // a speck added and a pinhole punched: the Euler number is kept, not the Betti numbers
        let mut both = speck.clone();
        both[[88, 28]] = false;
        candidates.push(both);
        let mut spike = obs_mask.clone();
        for c in 125..133 {
            spike[[88, c]] = true;
        }
        candidates.push(spike);
        let mut slit = obs_mask.clone();
        for r in 40..80 {
            slit[[r, 75]] = false;
        }
        candidates.push(slit);
        // noise along the boundary, sparse and dense
        for (seed, every) in [(7u64, 5u64), (11, 2), (13, 1)] {
            let mut st = seed;
            let mut m = obs_mask.clone();
            for r in 1..rows - 1 {
                for c in 1..cols - 1 {
                    st = st
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let edge = obs_mask[[r - 1, c]] != obs_mask[[r + 1, c]]
                        || obs_mask[[r, c - 1]] != obs_mask[[r, c + 1]];
                    if edge && (st >> 33) % every == 0 {
                        m[[r, c]] = !m[[r, c]];
                    }
                }
            }
            candidates.push(m);
        }
        let obs = Observation::from_mask(obs_mask.clone(), "rings");
        let options = PipelineOptions::default();
        // the paths taken: beyond the limit, a simple deformation, flips that are not simple
        // with a change of the Euler number, and without one
        let limit = obs_mask.len() / DIFFERENCE_LIMIT;
        let mut paths = [0usize; 4];
        for m in &candidates[1..] {
            paths[match neusoga_topo::MaskDifference::new(obs_mask.view(), m.view(), limit) {
                None => 0,
                Some(d) if d.deformation(Connectivity::Eight).simple => 1,
                Some(d) if d.deformation(Connectivity::Eight).euler_change != 0 => 2,
                Some(_) => 3,
            }] += 1;
        }
        assert!(paths.iter().all(|&n| n > 0), "{paths:?}");
        let mut verdicts = [0usize; 2];
        for conn in [Connectivity::Eight, Connectivity::Four] {
            let observed = betti_numbers(obs_mask.view(), conn);
            for target in [observed, neusoga_topo::Betti { b0: 1, b1: 1 }] {
                let check = Check {
                    options: &options,
                    obs: &obs,
                    observed,
                    target,
                    conn,
                };
                for (k, m) in candidates.iter().enumerate() {
                    let fast = check.passes(m);
                    assert_eq!(
                        fast,
                        check.passes_in_full(m),
                        "candidate {k}, {conn:?}, {target:?}"
                    );
                    verdicts[usize::from(fast)] += 1;
                }
            }
        }
        // both verdicts occur
        assert!(verdicts[0] > 0 && verdicts[1] > 0, "{verdicts:?}");
    }
}

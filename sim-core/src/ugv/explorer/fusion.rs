//! Victim estimates fused over repeated sightings, in information form (a static-target
//! Kalman filter: Thrun, Burgard & Fox 2005, ch. 3.5): each camera sighting is a ray from
//! the lens along the blob's bearing, whose perpendicular σ grows with the range it is
//! evaluated at (σ_bearing · range + an extent term, linearised at the estimate it joins),
//! and a bound on how far along it the victim can be (issue #37: the blob's size, and
//! where its lowest green row meets the floor — the shirt's lowest point is above the
//! floor, so that point is a *farthest*, not a range). The bound's range cue errs alike
//! from every view of one victim (the same shirt, the same height above the floor), so it
//! is never summed as independent evidence: each estimate keeps the tightest one as its
//! along-ray prior, and its range comes from triangulating the bearings of views apart.
//! A radioed position is a point fix, summed as it is.
//!
//! An estimate is *believed* (detected, [`VictimEstimate::believed`]) once it has
//! `min_sightings` and its largest σ is at most [`BELIEVE_SIGMA_M`].
//!
//! A sighting joins the estimate with the smallest Mahalanobis distance inside the
//! chi-squared gate (nearest-neighbour data association: Bar-Shalom & Fortmann 1988);
//! otherwise it starts a new one. Two estimates whose difference is inside the gate of
//! their summed covariances are the same victim and are merged. No fixed radius anywhere.

/// The largest area a victim's shirt shows the front camera, m²: a sitting victim of the
/// built-in scale 0.25 facing the lens (torso and arms 0.145 m wide, 0.125 m tall:
/// 0.018 m², rounded up). A blob of `px` reference pixels is no farther than
/// `focal · √(SHIRT_AREA_MAX_M2 / px)`.
pub const SHIRT_AREA_MAX_M2: f64 = 0.02;

/// The smallest area an unoccluded victim's shirt shows the front camera, m²: a lying
/// victim of scale 0.25 seen edge-on from the lens 0.037 m up shows about 0.0023 m²
/// (measured); half of it, for a shirt partly hidden. A blob of `px` reference pixels is
/// no nearer than `focal · √(SHIRT_AREA_MIN_M2 / px)`.
pub const SHIRT_AREA_MIN_M2: f64 = 0.001;

/// An estimate is believed once its largest σ is at most this, m: the 0.25 m within which
/// a robot reaches a victim, at two σ (issue #37: an estimate reported before it is
/// localised is metres off at range).
pub const BELIEVE_SIGMA_M: f64 = 0.125;

/// One sighting of a green blob, in the world frame of the robot's belief.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    /// The lens, m.
    pub origin: [f64; 2],
    /// Unit bearing from the lens towards the blob.
    pub dir: [f64; 2],
    /// A point fix (a radioed position): pinned with `sigma_perp` across and
    /// `sigma_along` along the ray.
    pub ground: Option<[f64; 2]>,
    /// Standard deviation across the ray at the lens (the extent term), m.
    pub sigma_perp: f64,
    /// Standard deviation along the ray of a point fix, or of the range prior, m.
    pub sigma_along: f64,
    /// The nearest and farthest along the ray the victim can be, m (camera sightings): the
    /// range prior is their midpoint with σ `sigma_along`, and an estimate outside them (by
    /// three of its own σ) is not this victim.
    pub range: Option<[f64; 2]>,
    /// The bearing's standard deviation, rad: σ across the ray grows by this per metre.
    pub bearing_sigma: f64,
    /// The victim it shows (renderer ground truth; for the record only).
    pub owner: usize,
}

/// The range prior of an estimate without a point fix: `point` ahead of the lens along `dir`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Prior {
    point: [f64; 2],
    dir: [f64; 2],
    info: f64,
}

/// A fused victim estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VictimEstimate {
    /// Information matrix [xx, xy, yy] of the sightings.
    info: [f64; 3],
    /// Information vector.
    vec: [f64; 2],
    /// The tightest range prior of its sightings (used until a point fix).
    prior: Option<Prior>,
    /// Has a ground-plane sighting (the prior is no longer used).
    ranged: bool,
    /// Estimated position, m.
    pub position: [f64; 2],
    /// Covariance [xx, xy, yy], m².
    pub cov: [f64; 3],
    /// Sightings fused.
    pub sightings: u32,
    /// The victim of its first sighting (renderer ground truth; for the record only).
    pub owner: usize,
    /// The controller has visited it.
    pub visited: bool,
    /// Given up as unreachable.
    pub failed: bool,
    /// Its detection has been recorded.
    pub reported: bool,
    /// Where it was when the controller visited it: an estimate that has since moved by
    /// more than [`REVISIT_M`] is no longer visited.
    pub visited_at: Option<[f64; 2]>,
    /// The look that last updated it (two blobs of one image are two victims).
    last_look: u64,
}

impl VictimEstimate {
    /// Believed: `min_sightings` fused and its largest σ at most [`BELIEVE_SIGMA_M`].
    pub fn believed(&self, min_sightings: u32) -> bool {
        self.sightings >= min_sightings && self.sigma_max() <= BELIEVE_SIGMA_M
    }
}

/// A visited estimate that moves farther than this from where it was visited must be
/// visited again, m.
pub const REVISIT_M: f64 = 0.1;

impl VictimEstimate {
    /// Largest standard deviation (the covariance's larger eigenvalue's root), m.
    pub fn sigma_max(&self) -> f64 {
        let [a, b, c] = self.cov;
        let m = 0.5 * (a + c);
        let d = (0.25 * (a - c).powi(2) + b * b).sqrt();
        (m + d).max(0.0).sqrt()
    }

    fn solve(&mut self) {
        let (mut a, mut v) = (self.info, self.vec);
        if let (false, Some(p)) = (self.ranged, self.prior) {
            let j = outer(p.dir, p.info);
            a = add(a, j);
            v = [
                v[0] + j[0] * p.point[0] + j[1] * p.point[1],
                v[1] + j[1] * p.point[0] + j[2] * p.point[1],
            ];
        }
        // A tiny isotropic term keeps the matrix invertible (σ = 10 m).
        a[0] += 0.01;
        a[2] += 0.01;
        let cov = inverse(a);
        self.cov = cov;
        self.position = [cov[0] * v[0] + cov[1] * v[1], cov[1] * v[0] + cov[2] * v[1]];
        if let Some(at) = self.visited_at
            && (at[0] - self.position[0]).hypot(at[1] - self.position[1]) > REVISIT_M
        {
            self.visited = false;
            self.visited_at = None;
        }
    }

    /// Mark it visited where it is now.
    pub fn visit(&mut self) {
        self.visited = true;
        self.visited_at = Some(self.position);
    }
}

/// A position radioed by another robot as a sighting: a ground point with σ `sigma` m
/// both ways, of no victim of this robot's own images.
fn radioed(position: [f64; 2], sigma: f64) -> Sighting {
    Sighting {
        origin: [position[0], position[1] - 1.0],
        dir: [0.0, 1.0],
        ground: Some(position),
        sigma_perp: sigma,
        sigma_along: sigma,
        range: None,
        bearing_sigma: 0.0,
        owner: usize::MAX,
    }
}

/// `w · d dᵀ` as [xx, xy, yy].
fn outer(d: [f64; 2], w: f64) -> [f64; 3] {
    [w * d[0] * d[0], w * d[0] * d[1], w * d[1] * d[1]]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn inverse(a: [f64; 3]) -> [f64; 3] {
    let det = a[0] * a[2] - a[1] * a[1];
    [a[2] / det, -a[1] / det, a[0] / det]
}

/// `rᵀ S⁻¹ r`.
fn mahalanobis2(r: [f64; 2], s: [f64; 3]) -> f64 {
    let i = inverse(s);
    r[0] * (i[0] * r[0] + i[1] * r[1]) + r[1] * (i[1] * r[0] + i[2] * r[1])
}

impl Sighting {
    /// Its σ across the ray at `range` m from the lens.
    fn sigma_across(&self, range: f64) -> f64 {
        self.sigma_perp + self.bearing_sigma * range.max(0.0)
    }

    /// The range at which a bearing is linearised against an estimate at `along` m down
    /// the ray (its prior's, half the bound, for a new one), within the bound.
    fn range_at(&self, along: Option<f64>) -> f64 {
        match (along, self.range) {
            (Some(a), Some([lo, hi])) => a.clamp(lo, hi),
            (Some(a), None) => a.max(0.0),
            (None, Some([lo, hi])) => 0.5 * (lo + hi),
            (None, None) => 0.0,
        }
    }

    /// Its information matrix and the point it pulls towards, linearised at `range`.
    fn information(&self, range: f64) -> ([f64; 3], [f64; 2]) {
        let perp = [-self.dir[1], self.dir[0]];
        let jp = outer(perp, self.sigma_across(range).powi(-2));
        match self.ground {
            Some(g) => (add(jp, outer(self.dir, self.sigma_along.powi(-2))), g),
            None => (jp, self.origin),
        }
    }

    /// How far down the ray estimate `e` lies, m.
    fn along(&self, e: &VictimEstimate) -> f64 {
        (e.position[0] - self.origin[0]) * self.dir[0]
            + (e.position[1] - self.origin[1]) * self.dir[1]
    }

    /// Its squared Mahalanobis distance from estimate `e`.
    fn distance2(&self, e: &VictimEstimate) -> f64 {
        let perp = [-self.dir[1], self.dir[0]];
        match self.ground {
            Some(g) => {
                let r = add(
                    outer(self.dir, self.sigma_along.powi(2)),
                    outer(perp, self.sigma_perp.powi(2)),
                );
                mahalanobis2([e.position[0] - g[0], e.position[1] - g[1]], add(r, e.cov))
            }
            None => {
                let along = self.along(e);
                if along <= 0.0 {
                    return f64::INFINITY; // behind the lens
                }
                let c = e.cov;
                let var_of = |u: [f64; 2]| {
                    u[0] * (c[0] * u[0] + c[1] * u[1]) + u[1] * (c[1] * u[0] + c[2] * u[1])
                };
                // Nearer or farther than this blob can be (by three of the estimate's own σ
                // along the ray): another victim on the same bearing.
                if let Some([lo, hi]) = self.range {
                    let slack = 3.0 * var_of(self.dir).sqrt();
                    if along > hi + slack || along < lo - slack {
                        return f64::INFINITY;
                    }
                }
                let rel = [
                    e.position[0] - self.origin[0],
                    e.position[1] - self.origin[1],
                ];
                let off = rel[0] * perp[0] + rel[1] * perp[1];
                let var = var_of(perp) + self.sigma_across(self.range_at(Some(along))).powi(2);
                off * off / var
            }
        }
    }
}

/// The fused estimates, with room for `capacity` of them (no allocation after).
#[derive(Debug, Clone)]
pub struct VictimFusion {
    /// The estimates, in the order they began.
    pub estimates: Vec<VictimEstimate>,
    capacity: usize,
    gate: f64,
    prior_m: f64,
    prior_sigma: f64,
}

impl VictimFusion {
    /// Fusion with a chi-squared `gate` and the bearing-only range prior (`prior_m` ahead,
    /// σ `prior_sigma`).
    pub fn new(capacity: usize, gate: f64, prior_m: f64, prior_sigma: f64) -> Self {
        Self {
            estimates: Vec::with_capacity(capacity),
            capacity,
            gate,
            prior_m,
            prior_sigma,
        }
    }

    /// Fuse one sighting of look `look` (two blobs of one look never join one estimate);
    /// returns the index of the estimate it joined or began (`None` when a new one was
    /// needed and there was no room).
    pub fn add(&mut self, s: &Sighting, look: u64) -> Option<usize> {
        let best = self
            .estimates
            .iter()
            .enumerate()
            .filter(|(_, e)| e.last_look != look || look == 0)
            .map(|(k, e)| (k, s.distance2(e)))
            .filter(|&(_, d)| d < self.gate)
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        let joined = best.map(|(k, _)| k);
        let k = match best {
            Some((k, _)) => k,
            None => {
                if self.estimates.len() >= self.capacity {
                    return None;
                }
                self.estimates.push(VictimEstimate {
                    info: [0.0; 3],
                    vec: [0.0; 2],
                    prior: None,
                    ranged: false,
                    position: s.origin,
                    cov: [0.0; 3],
                    sightings: 0,
                    owner: s.owner,
                    visited: false,
                    failed: false,
                    reported: false,
                    visited_at: None,
                    last_look: look,
                });
                self.estimates.len() - 1
            }
        };
        let along = joined.map(|k| s.along(&self.estimates[k]));
        let (j, m) = s.information(s.range_at(along));
        let e = &mut self.estimates[k];
        e.info = add(e.info, j);
        e.vec = [
            e.vec[0] + j[0] * m[0] + j[1] * m[1],
            e.vec[1] + j[1] * m[0] + j[2] * m[1],
        ];
        e.sightings += 1;
        e.last_look = look;
        if s.ground.is_some() {
            e.ranged = true;
        } else {
            // The range cue: half the bound, σ `sigma_along` (without a bound, the
            // `prior_m` ahead with σ `prior_sigma`). The tightest one is kept: the cues of
            // one victim err alike, so they are not summed.
            let (ahead, sigma) = match s.range {
                Some([lo, hi]) => (0.5 * (lo + hi), s.sigma_along),
                None => (self.prior_m, self.prior_sigma),
            };
            let prior = Prior {
                point: [
                    s.origin[0] + ahead * s.dir[0],
                    s.origin[1] + ahead * s.dir[1],
                ],
                dir: s.dir,
                info: sigma.max(1e-3).powi(-2),
            };
            if e.prior.is_none_or(|p| prior.info >= p.info) {
                e.prior = Some(prior);
            }
        }
        e.solve();
        Some(self.merge_into(k))
    }

    /// A victim a teammate has found and will visit, at `position` (σ `sigma` m): joins
    /// an estimate of this robot's own that is not yet believed, or begins one; either is
    /// held as visited. An estimate this robot already believes is left to it (both robots
    /// then go: a duplicate visit, never a victim left out).
    pub fn add_teammates(&mut self, position: [f64; 2], sigma: f64, min_sightings: u32) {
        if let Some(k) = self.add(&radioed(position, sigma), 0) {
            let e = &mut self.estimates[k];
            if !e.reported {
                e.visit();
                e.reported = true;
                e.sightings = e.sightings.max(min_sightings);
            }
        }
    }

    /// A victim another robot (a drone) reports at `position` (σ `sigma` m) for this robot
    /// to drive to: joins an estimate of this robot's own, or begins one; either is
    /// believed (at least `min_sightings`) and left unvisited. Its detection is the
    /// reporter's, so it is marked recorded.
    pub fn add_report(&mut self, position: [f64; 2], sigma: f64, min_sightings: u32) {
        if let Some(k) = self.add(&radioed(position, sigma), 0) {
            let e = &mut self.estimates[k];
            e.reported = true;
            e.sightings = e.sightings.max(min_sightings);
        }
    }

    /// Merge every estimate the same as estimate `k` into it (or it into an older one);
    /// returns where `k`'s sightings ended up.
    fn merge_into(&mut self, mut k: usize) -> usize {
        let mut i = 0;
        while i < self.estimates.len() {
            if i == k {
                i += 1;
                continue;
            }
            let (a, b) = (&self.estimates[i], &self.estimates[k]);
            let r = [a.position[0] - b.position[0], a.position[1] - b.position[1]];
            let same_look = a.last_look == b.last_look && a.last_look != 0;
            if same_look || mahalanobis2(r, add(a.cov, b.cov)) >= self.gate {
                i += 1;
                continue;
            }
            // Keep the older estimate (lower index); the newer one is removed.
            let (keep, gone) = if i < k { (i, k) } else { (k, i) };
            let g = self.estimates.remove(gone);
            let e = &mut self.estimates[keep];
            e.info = add(e.info, g.info);
            e.vec = [e.vec[0] + g.vec[0], e.vec[1] + g.vec[1]];
            e.sightings += g.sightings;
            e.ranged |= g.ranged;
            if !e.visited && g.visited {
                e.visited_at = g.visited_at;
            }
            e.visited |= g.visited;
            e.reported |= g.reported;
            e.last_look = e.last_look.max(g.last_look);
            if let Some(p) = g.prior
                && e.prior.is_none_or(|q| p.info > q.info)
            {
                e.prior = Some(p);
            }
            e.solve();
            k = keep;
            i = 0;
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ranged(origin: [f64; 2], dir: [f64; 2], ground: [f64; 2]) -> Sighting {
        Sighting {
            origin,
            dir,
            ground: Some(ground),
            sigma_perp: 0.05,
            sigma_along: 0.2,
            range: None,
            bearing_sigma: 0.0,
            owner: 0,
        }
    }

    /// A bearing-only sighting of `target` from `o` (σ 0.03 m across, no range).
    fn bearing(o: [f64; 2], target: [f64; 2]) -> Sighting {
        let (dx, dy) = (target[0] - o[0], target[1] - o[1]);
        let l = dx.hypot(dy);
        Sighting {
            origin: o,
            dir: [dx / l, dy / l],
            ground: None,
            sigma_perp: 0.03,
            sigma_along: f64::INFINITY,
            range: None,
            bearing_sigma: 0.0,
            owner: 0,
        }
    }

    /// A camera sighting of `target` from `o`: its bearing, and the range interval
    /// `[lo, hi]` a blob gives.
    fn camera(o: [f64; 2], target: [f64; 2], range: [f64; 2], owner: usize) -> Sighting {
        Sighting {
            sigma_perp: 0.05,
            sigma_along: 0.25 * (range[1] - range[0]),
            range: Some(range),
            bearing_sigma: 0.03,
            owner,
            ..bearing(o, target)
        }
    }

    #[test]
    fn a_far_blob_on_the_bearing_of_a_near_estimate_is_another_victim() {
        // Issue #37: victim A 0.6 m ahead, well localised; victim B 2.6 m ahead on almost
        // the same bearing makes a small blob whose range interval (1.7–4 m) excludes A.
        // Before the range interval a bearing-only sighting joined whatever estimate lay on
        // its ray, and B was recorded at A's position, 2 m off.
        let mut f = VictimFusion::new(8, 9.21, 0.6, 1.0);
        let a = [1.6, 1.0];
        for k in 0..4u32 {
            let o = [1.0 + 0.01 * f64::from(k), 0.8 - 0.1 * f64::from(k)];
            f.add(&camera(o, a, [0.3, 0.9], 0), u64::from(k) + 1);
        }
        assert_eq!(f.estimates.len(), 1);
        let b = [3.6, 1.05];
        let k = f.add(&camera([1.0, 1.0], b, [1.7, 4.0], 1), 10).unwrap();
        assert_eq!((k, f.estimates.len()), (1, 2), "a new estimate for B");
        // and B's estimate lies within its interval, on its bearing
        let e = f.estimates[1];
        let r = (e.position[0] - 1.0).hypot(e.position[1] - 1.0);
        assert!((1.7..=4.0).contains(&r), "{r}");
    }

    #[test]
    fn an_estimate_is_believed_only_once_triangulated() {
        // One view after another from the same place: the bearings pin the victim across
        // the ray, but only the range interval (0.5–3 m, σ 0.6 m) along it — not believed,
        // however many. Views up to 2 m to the side triangulate it: believed, within 0.1 m.
        let mut f = VictimFusion::new(8, 9.21, 0.6, 1.0);
        let target = [2.0, 3.0];
        for k in 0..20 {
            f.add(&camera([2.0, 1.0], target, [0.5, 3.0], 0), k + 1);
        }
        assert_eq!(f.estimates.len(), 1);
        assert!(
            !f.estimates[0].believed(2),
            "σ {}",
            f.estimates[0].sigma_max()
        );
        for k in 0..10 {
            let x = 2.2 + 0.2 * k as f64;
            f.add(&camera([x, 1.0], target, [0.5, 3.0], 0), 30 + k);
        }
        assert_eq!(f.estimates.len(), 1);
        let e = f.estimates[0];
        assert!(e.believed(2), "σ {}", e.sigma_max());
        let err = (e.position[0] - target[0]).hypot(e.position[1] - target[1]);
        assert!(err < 0.1, "{:?}", e.position);
    }

    #[test]
    fn a_fused_estimate_from_two_sightings() {
        // Two ground sightings of one point (1, 1) from perpendicular views, each 0.1 m
        // off along its own ray: seen from the south (along +y) it reads (1, 1.1), from
        // the west (along +x) it reads (1.1, 1). Each pins its cross direction (σ 0.05)
        // and leaves its along direction loose (σ 0.2): the fusion is, per axis,
        // (1/0.05²·1 + 1/0.2²·1.1) / (1/0.05² + 1/0.2²) = 1 + 0.1/17 = 1.00588, and the
        // variance 1/(400 + 25) = 0.002353 m² (plus the 10 m regulariser's 1e-2).
        let mut f = VictimFusion::new(8, 9.21, 0.6, 1.0);
        f.add(&ranged([1.0, 0.0], [0.0, 1.0], [1.0, 1.1]), 0);
        let k = f
            .add(&ranged([0.0, 1.0], [1.0, 0.0], [1.1, 1.0]), 0)
            .unwrap();
        assert_eq!((k, f.estimates.len()), (0, 1));
        let e = f.estimates[0];
        let expect = 1.0 + 0.1 / 17.0;
        let var = 1.0 / (425.0 + 0.01);
        assert!((e.position[0] - expect).abs() < 1e-4 && (e.position[1] - expect).abs() < 1e-4);
        assert!((e.cov[0] - var).abs() < 1e-9 && e.cov[1].abs() < 1e-12);
        assert_eq!(e.sightings, 2);
    }

    #[test]
    fn a_duplicate_is_merged_and_a_near_pair_kept_apart() {
        // Two well-localised victims 0.3 m apart (each seen from crossing views, σ 0.05
        // both ways): d² = 0.3² / (2 · 0.05²/2) ≈ 36 > 9.21, kept apart.
        let mut f = VictimFusion::new(8, 9.21, 0.6, 1.0);
        for p in [[1.0, 1.0], [1.3, 1.0]] {
            f.add(&ranged([p[0], 0.0], [0.0, 1.0], p), 0);
            f.add(&ranged([0.0, p[1]], [1.0, 0.0], p), 0);
        }
        assert_eq!(f.estimates.len(), 2, "kept apart");
        // One victim seen twice with loose ranges, from the south at (1, 1) and from the
        // west at (1, 1.3) (σ along 0.5, across 0.05), held as two estimates: their summed
        // covariance is 0.2525 m² per axis, d² = 0.3² / 0.2525 = 0.36 < 9.21 — merged.
        let loose = |o: [f64; 2], d: [f64; 2], g: [f64; 2]| Sighting {
            sigma_along: 0.5,
            ..ranged(o, d, g)
        };
        let mut a = VictimFusion::new(8, 9.21, 0.6, 1.0);
        a.add(&loose([1.0, 0.0], [0.0, 1.0], [1.0, 1.0]), 0);
        let mut b = VictimFusion::new(8, 9.21, 0.6, 1.0);
        b.add(&loose([0.0, 1.3], [1.0, 0.0], [1.0, 1.3]), 0);
        a.estimates.push(b.estimates[0]);
        assert_eq!(a.merge_into(1), 0);
        assert_eq!(a.estimates.len(), 1);
        let e = a.estimates[0];
        assert_eq!(e.sightings, 2);
        // each pins its cross axis: x from the first (1.0), y from the second (1.3)
        assert!((e.position[0] - 1.0).abs() < 0.01 && (e.position[1] - 1.3).abs() < 0.01);
        // and a bearing-only view through an estimate joins it instead of starting another
        let through = Sighting {
            origin: [1.0, 3.0],
            dir: [0.0, -1.0],
            ground: None,
            sigma_perp: 0.02,
            sigma_along: f64::INFINITY,
            range: None,
            bearing_sigma: 0.0,
            owner: 0,
        };
        assert_eq!(f.add(&through, 0), Some(0));
        assert_eq!(f.estimates.len(), 2);
    }

    #[test]
    fn bearing_only_sightings_triangulate_a_raised_victim() {
        let mut f = VictimFusion::new(8, 9.21, 0.6, 1.0);
        let target = [2.0, 2.0];
        let from = |o: [f64; 2]| bearing(o, target);
        f.add(&from([1.0, 1.0]), 0);
        // one bearing: the estimate sits on the ray at the prior's 0.6 m
        let e = f.estimates[0];
        let along = (e.position[0] - 1.0).hypot(e.position[1] - 1.0);
        assert!((along - 0.6).abs() < 0.05, "{along}");
        f.add(&from([2.0, 0.8]), 0);
        f.add(&from([1.0, 2.0]), 0);
        assert_eq!(f.estimates.len(), 1);
        let e = f.estimates[0];
        let err = (e.position[0] - 2.0).hypot(e.position[1] - 2.0);
        assert!(err < 0.05, "triangulated: {:?}", e.position);
    }
}

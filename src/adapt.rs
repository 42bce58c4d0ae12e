//! Adaptive refinement: splitting an edge in two (model.md §9).
//!
//! On a split of edge `j` at fraction `theta` of its length:
//! - the new vertex's position and velocity come from a cubic (4th-order) Lagrange
//!   interpolation through `r_{j-1} .. r_{j+2}` parametrised by arc length (lower
//!   order at the ends of the thread);
//! - the parent's volume `V` is conserved exactly and shared according to a linear
//!   area profile `A(s) = Abar + k (s - l/2)` of mean `Abar = V/l` (second-order
//!   accurate): `V_upper = theta l Abar - k theta (1 - theta) l^2 / 2`. The slope `k`
//!   comes from the neighbours' mean areas (central difference), or from the caller
//!   (the nozzle knows the area at the exit), and is limited so that both ends of the
//!   profile keep at least `1 - SLOPE_LIMIT` of the mean area — no child ever gets a
//!   tiny or negative volume. An equal split (`k = 0`) would leave permanent odd-even
//!   stripes in the radius;
//! - the spin is shared the same way (linear profile, central slope);
//! - the Lagrangian coordinate follows the volume exactly: `lag_new = lag_j - V_upper`
//!   (it decreases downstream); the new vertex takes a fresh identity.

use crate::math::Vec3;
use crate::thread::Thread;
use serde::{Deserialize, Serialize};

/// Largest relative deviation of the interpolated area from the mean at an edge end.
pub const SLOPE_LIMIT: f64 = 0.8;

/// Area slope `dA/ds` at edge `j` from the neighbours' mean areas (zero at the ends).
pub fn central_area_slope(th: &Thread, j: usize) -> f64 {
    let ne = th.n_edges();
    if j == 0 || j + 1 >= ne {
        return 0.0;
    }
    let len = |k: usize| (th.pos[k + 1] - th.pos[k]).norm();
    let a = |k: usize| th.vol[k] / len(k);
    let ds = 0.5 * len(j - 1) + len(j) + 0.5 * len(j + 1);
    (a(j + 1) - a(j - 1)) / ds
}

/// Cubic Lagrange interpolation of `f` at abscissa `s` through up to four points.
fn lagrange(xs: &[f64], fs: &[Vec3], s: f64) -> Vec3 {
    let mut out = Vec3::ZERO;
    for (a, fa) in fs.iter().enumerate() {
        let mut w = 1.0;
        for (b, xb) in xs.iter().enumerate() {
            if a != b {
                w *= (s - xb) / (xs[a] - xb);
            }
        }
        out += *fa * w;
    }
    out
}

/// Split edge `j` of `th` at fraction `theta` (0 < theta < 1), with area slope `k`
/// (`dA/ds` along the edge, downstream positive). `vel_override` replaces the
/// velocities of the given vertices in the interpolation (the nozzle's exit vertices
/// carry the fluid velocity). `step` stamps the two children's birth.
pub fn split_edge(
    th: &mut Thread,
    j: usize,
    theta: f64,
    k: f64,
    vel_override: &[(usize, Vec3)],
    step: u64,
) {
    let n = th.n_vertices();
    let lo = j.saturating_sub(1);
    let hi = (j + 2).min(n - 1);
    let mut xs = [0.0; 4];
    let mut ps = [Vec3::ZERO; 4];
    let mut us = [Vec3::ZERO; 4];
    let m = hi - lo + 1;
    for (a, i) in (lo..=hi).enumerate() {
        if a > 0 {
            xs[a] = xs[a - 1] + (th.pos[i] - th.pos[i - 1]).norm();
        }
        ps[a] = th.pos[i];
        us[a] = vel_override
            .iter()
            .find(|(v, _)| *v == i)
            .map_or(th.vel[i], |(_, u)| *u);
    }
    let l = (th.pos[j + 1] - th.pos[j]).norm();
    let s = xs[j - lo] + theta * l;
    let r_new = lagrange(&xs[..m], &ps[..m], s);
    let u_new = lagrange(&xs[..m], &us[..m], s);

    let v = th.vol[j];
    let abar = v / l;
    let kmax = SLOPE_LIMIT * 2.0 * abar / l;
    let k = k.clamp(-kmax, kmax);
    let v_up = theta * l * abar - k * theta * (1.0 - theta) * l * l * 0.5;
    let v_dn = v - v_up;

    // Spin: linear profile with a central slope.
    let w = th.spin[j];
    let kw = if j > 0 && j + 1 < th.n_edges() {
        let l_prev = (th.pos[j] - th.pos[j - 1]).norm();
        let l_next = (th.pos[j + 2] - th.pos[j + 1]).norm();
        (th.spin[j + 1] - th.spin[j - 1]) / (0.5 * l_prev + l + 0.5 * l_next)
    } else {
        0.0
    };
    let w_up = w - kw * l * (1.0 - theta) * 0.5;
    let w_dn = w + kw * l * theta * 0.5;

    let lag_new = th.lag[j] - v_up;
    th.pos.insert(j + 1, r_new);
    th.vel.insert(j + 1, u_new);
    th.lag.insert(j + 1, lag_new);
    if th.id.len() + 1 == th.pos.len() {
        let id = th.new_id();
        th.id.insert(j + 1, id);
    }
    th.vol[j] = v_up;
    th.vol.insert(j + 1, v_dn);
    th.spin[j] = w_up;
    th.spin.insert(j + 1, w_dn);
    th.born[j] = step;
    th.born.insert(j + 1, step);
    let on_belt = th.landed[j] && th.landed[j + 1];
    th.landed.insert(j + 1, on_belt);
}

/// Nominal edge length as a function of the height `z` above the belt:
/// `l_nom(z) = l_near + (l_far - l_near) (1 - exp(-z / decay))`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RefineProfile {
    /// Nominal length far from the belt (default: twice the emission length).
    pub l_far: f64,
    /// Nominal length at the belt.
    pub l_near: f64,
    /// e-folding height of the decrease near the belt.
    pub decay: f64,
    /// Edges holding less volume than this are never split (0: no limit). A neck
    /// thinning towards pinch-off (the draining start-up thread) would otherwise be
    /// refined without end, each split shrinking the volumes further.
    #[serde(default)]
    pub min_volume: f64,
}

impl RefineProfile {
    /// A uniform nominal length.
    pub fn uniform(l: f64) -> Self {
        RefineProfile {
            l_far: l,
            l_near: l,
            decay: 1.0,
            min_volume: 0.0,
        }
    }

    /// Nominal length at height `z` above the belt.
    pub fn nominal(&self, z: f64) -> f64 {
        let z = z.max(0.0);
        self.l_near + (self.l_far - self.l_near) * (1.0 - (-z / self.decay).exp())
    }
}

/// Split every edge in `edges` (a range of edge indices allowed to split) whose
/// length exceeds the nominal length at its mid-height `z - z_belt`, unless it was
/// created less than two steps ago. Returns the number of splits.
pub fn refine(
    th: &mut Thread,
    profile: &RefineProfile,
    z_belt: f64,
    edges: std::ops::Range<usize>,
    step: u64,
) -> usize {
    let mut count = 0;
    let len: Vec<f64> = (0..th.n_edges())
        .map(|j| (th.pos[j + 1] - th.pos[j]).norm())
        .collect();
    // Descending order keeps the indices of the edges still to visit valid.
    for j in edges.rev() {
        if j >= th.n_edges() || th.born[j] + 2 > step || th.vol[j] < profile.min_volume {
            continue;
        }
        let zmid = 0.5 * (th.pos[j].z() + th.pos[j + 1].z()) - z_belt;
        if len[j] > profile.nominal(zmid) {
            let k = central_area_slope(th, j);
            split_edge(th, j, 0.5, k, &[], step);
            count += 1;
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thread() -> Thread {
        let pos = (0..6)
            .map(|i| Vec3::new(0.01 * (i * i) as f64, 0.0, -0.1 * i as f64))
            .collect();
        Thread::from_polyline(pos, 1e-3)
    }

    #[test]
    fn the_lagrangian_coordinate_decreases_downstream_by_the_edge_volumes() {
        let mut th = thread();
        split_edge(&mut th, 2, 0.3, 0.0, &[], 1);
        for j in 0..th.n_edges() {
            let d = th.lag[j] - th.lag[j + 1];
            assert!(
                (d - th.vol[j]).abs() <= 1e-15 * th.vol[j].max(1.0),
                "edge {j}"
            );
            assert!(d > 0.0);
        }
    }

    #[test]
    fn vertices_keep_their_identity_through_splits_removals_and_truncation() {
        let mut th = thread();
        assert_eq!(th.id, [0, 1, 2, 3, 4, 5]);
        split_edge(&mut th, 2, 0.5, 0.0, &[], 1);
        assert_eq!(
            th.id,
            [0, 1, 2, 6, 3, 4, 5],
            "the new vertex takes a fresh id"
        );
        th.remove_vertex(1);
        assert_eq!(th.id, [0, 2, 6, 3, 4, 5]);
        th.truncate_after(3);
        assert_eq!(th.id, [0, 2, 6, 3]);
        assert_eq!(th.index_of(6), Some(2));
        assert_eq!(th.index_of(4), None);
        split_edge(&mut th, 0, 0.5, 0.0, &[], 2);
        assert_eq!(th.id, [0, 7, 2, 6, 3], "identities are never reused");
        // A thread without identities (an old checkpoint) is numbered afresh.
        th.id.clear();
        th.ensure_ids();
        assert_eq!(th.id, [0, 1, 2, 3, 4]);
        assert_eq!(th.next_id, 5);
    }
}

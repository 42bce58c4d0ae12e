//! Adaptive mesh: splitting an edge in two, and merging two edges into one
//! (docs/model.md, Adaptive refinement; seed Section II.D).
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
//!
//! Coarsening merges an edge that a compression has made shorter than
//! `merge_fraction` times its nominal length with its shorter neighbour ([`coarsen`]):
//! a retracting thread end or a pile above the belt would otherwise crush its edges
//! without bound (lengths down to 1e-7 with radii 1e-2, a step matrix too
//! ill-conditioned to factor). On a merge of edges `j`, `j+1` (vertex `j+1` removed):
//! - the volume `V = V^j + V^{j+1}` is conserved exactly, and so are the positions
//!   and Lagrangian coordinates of the other vertices (the coordinate drops by each
//!   edge's volume, so `lag_j - lag_{j+2} = V` still holds), and their identities;
//! - the merged edge's mean area `V / l` is the length-weighted mean of its parents'
//!   (up to the chord being shorter than the two edges on a curved thread), and a
//!   merge undoes a split exactly in positions, volumes, spins and coordinates;
//! - the spin is the length-weighted mean of the two;
//! - momentum `sum_i m_i u_i` (lumped masses `m_i = rho (V^{i-1} + V^i) / 2`) is
//!   conserved exactly: the removed vertex's momentum minus what the neighbours' new
//!   masses carry at their old velocities, `dP = V^{j+1}/2 (u_{j+1} - u_j) + V^j/2
//!   (u_{j+1} - u_{j+2})`, is shared by the free neighbours as one velocity change
//!   `dP / (m_j' + m_{j+2}')`. `dP` vanishes when the velocity is linear in the
//!   Lagrangian coordinate, so the change is of second order in the edge length.
//!
//! Hysteresis: an edge is split above its nominal length (children of at least half
//! of it) and merged below `merge_fraction < 1/2` of it; a merge that would give an
//! edge longer than nominal re-splits it at once in the middle (the net effect is to
//! move the shared vertex), so that no merge is undone by the next refinement; no
//! edge is split or merged within two steps of its creation.

use crate::math::Vec3;
use crate::thread::{Past, Thread};
use serde::{Deserialize, Serialize};

/// Largest relative deviation of the interpolated area from the mean at an edge end.
pub const SLOPE_LIMIT: f64 = 0.8;

/// Default [`RefineProfile::merge_fraction`]: an edge shorter than a quarter of its
/// nominal length is merged. Steady coiling and dragged threads keep their edges
/// above 0.49 nominal lengths (emitted edges start at one half), so they never merge.
pub const MERGE_FRACTION: f64 = 0.25;

fn default_merge_fraction() -> f64 {
    MERGE_FRACTION
}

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

/// Weights of the cubic Lagrange interpolation at abscissa `s` through the points
/// `xs` (up to four).
fn lagrange_weights(xs: &[f64], s: f64) -> [f64; 4] {
    let mut w = [0.0; 4];
    for a in 0..xs.len() {
        let mut wa = 1.0;
        for (b, xb) in xs.iter().enumerate() {
            if a != b {
                wa *= (s - xb) / (xs[a] - xb);
            }
        }
        w[a] = wa;
    }
    w
}

/// `sum_a w_a f_a`, in the order of the points.
fn combine(w: &[f64; 4], fs: &[Vec3]) -> Vec3 {
    let mut out = Vec3::ZERO;
    for (a, fa) in fs.iter().enumerate() {
        out += *fa * w[a];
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
    let wts = lagrange_weights(&xs[..m], s);
    let r_new = combine(&wts, &ps[..m]);
    let u_new = combine(&wts, &us[..m]);
    // The two-step scheme's history: the same interpolation of the stencil's past
    // (the new vertex is a material point between material points), when every
    // vertex of the stencil has one (docs/model.md, Time step).
    let past_new = if th.keeps_history() {
        let mut pp = [Vec3::ZERO; 4];
        let mut pu = [Vec3::ZERO; 4];
        let mut all = true;
        for (a, i) in (lo..=hi).enumerate() {
            match th.prev[i] {
                Some(p) => {
                    pp[a] = p.pos;
                    pu[a] = vel_override
                        .iter()
                        .find(|(v, _)| *v == i)
                        .map_or(p.vel, |(_, u)| *u);
                }
                None => all = false,
            }
        }
        all.then(|| Past {
            pos: combine(&wts, &pp[..m]),
            vel: combine(&wts, &pu[..m]),
        })
    } else {
        None
    };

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
    if th.keeps_history() {
        th.prev.insert(j + 1, past_new);
    }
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
    /// Edges shorter than this fraction of their nominal length are merged with a
    /// neighbour (0: never; below 1/2, default [`MERGE_FRACTION`]).
    #[serde(default = "default_merge_fraction")]
    pub merge_fraction: f64,
}

impl RefineProfile {
    /// A uniform nominal length.
    pub fn uniform(l: f64) -> Self {
        RefineProfile {
            l_far: l,
            l_near: l,
            decay: 1.0,
            min_volume: 0.0,
            merge_fraction: MERGE_FRACTION,
        }
    }

    /// Nominal length at height `z` above the belt.
    pub fn nominal(&self, z: f64) -> f64 {
        if self.l_far == self.l_near {
            // Uniform (the default): `l_near + 0 (1 - e)` is `l_near` exactly.
            return self.l_near;
        }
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
    // Descending order keeps the indices of the edges still to visit valid (and
    // their lengths: a split only moves the edges below it).
    for j in edges.rev() {
        if j >= th.n_edges() || th.born[j] + 2 > step || th.vol[j] < profile.min_volume {
            continue;
        }
        let zmid = 0.5 * (th.pos[j].z() + th.pos[j + 1].z()) - z_belt;
        if (th.pos[j + 1] - th.pos[j]).norm() > profile.nominal(zmid) {
            let k = central_area_slope(th, j);
            split_edge(th, j, 0.5, k, &[], step);
            count += 1;
        }
    }
    count
}

/// Merge edges `j` and `j + 1` of `th` into one by removing vertex `j + 1` (see the
/// module documentation for what is conserved). A landed neighbour keeps its
/// velocity (the belt takes its share of the momentum, as on landing).
/// `step` stamps the merged edge's birth.
pub fn merge_edges(th: &mut Thread, j: usize, step: u64) {
    let k = j + 1;
    assert!(
        k + 1 < th.n_vertices(),
        "merge of edge {j}: no edge below it"
    );
    let (va, vb) = (th.vol[j], th.vol[k]);
    let (la, lb) = (
        (th.pos[k] - th.pos[j]).norm(),
        (th.pos[k + 1] - th.pos[k]).norm(),
    );
    let v = va + vb;
    // Momentum defect at unchanged velocities, shared by the free neighbours.
    let dp = (th.vel[k] - th.vel[j]) * (0.5 * vb) + (th.vel[k] - th.vel[k + 1]) * (0.5 * va);
    let m_up = 0.5 * (if j > 0 { th.vol[j - 1] } else { 0.0 } + v);
    let m_dn = 0.5 * (v + th.vol.get(k + 1).copied().unwrap_or(0.0));
    let free_up = !th.landed[j];
    let free_dn = !th.landed[k + 1];
    let m_free = if free_up { m_up } else { 0.0 } + if free_dn { m_dn } else { 0.0 };
    if m_free > 0.0 {
        let du = dp * (1.0 / m_free);
        for (i, free) in [(j, free_up), (k + 1, free_dn)] {
            if !free {
                continue;
            }
            th.vel[i] += du;
            // The two-step scheme's history gets the same share of momentum, so
            // that the remeshing is read as little as possible as an acceleration
            // (docs/model.md, Time step).
            if let Some(Some(p)) = th.prev.get_mut(i) {
                p.vel += du;
            }
        }
    }
    th.spin[j] = (la * th.spin[j] + lb * th.spin[k]) / (la + lb);
    th.born[j] = step;
    // Volumes added; the removed vertex's position, velocity, coordinate and
    // identity go with it.
    th.remove_vertex(k);
}

/// What [`coarsen`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Coarsened {
    /// Vertices removed by merges.
    pub merges: usize,
    /// Merges re-split at once because the merged edge exceeded its nominal length
    /// (a vertex moved rather than removed; included in `merges`).
    pub resplits: usize,
}

/// Merge every edge in `edges` shorter than `merge_fraction` times the nominal
/// length at its mid-height `z - z_belt` with its shorter neighbour, unless it was
/// created less than two steps ago. Both merged edges lie in `edges` (the caller
/// leaves out the nozzle's and inflow edges), the removed vertex has not landed, and
/// edges lying on the belt (both ends landed) never merge. A merged edge longer than
/// nominal is split again in the middle.
pub fn coarsen(
    th: &mut Thread,
    profile: &RefineProfile,
    z_belt: f64,
    edges: std::ops::Range<usize>,
    step: u64,
) -> Coarsened {
    let mut out = Coarsened::default();
    if profile.merge_fraction <= 0.0 {
        return out;
    }
    let len = |th: &Thread, j: usize| (th.pos[j + 1] - th.pos[j]).norm();
    let zmid = |th: &Thread, j: usize| 0.5 * (th.pos[j].z() + th.pos[j + 1].z()) - z_belt;
    let on_belt = |th: &Thread, j: usize| th.landed[j] && th.landed[j + 1];
    let lo = edges.start;
    // The end of the range, moved as merges and re-splits renumber the edges below.
    let mut end = edges.end.min(th.n_edges());
    let mut j = end;
    while j > lo {
        j -= 1;
        if j >= th.n_edges() || th.born[j] + 2 > step || on_belt(th, j) {
            continue;
        }
        let l = len(th, j);
        if l >= profile.merge_fraction * profile.nominal(zmid(th, j)) {
            continue;
        }
        // Candidate partners: the edge above (removes vertex j), the edge below
        // (removes vertex j + 1).
        let above = (j > lo && !th.landed[j] && !on_belt(th, j - 1)).then(|| len(th, j - 1));
        let below =
            (j + 1 < end && !th.landed[j + 1] && !on_belt(th, j + 1)).then(|| len(th, j + 1));
        let first = match (above, below) {
            (Some(a), Some(b)) => {
                if a < b {
                    j - 1
                } else {
                    j
                }
            }
            (Some(_), None) => j - 1,
            (None, Some(_)) => j,
            (None, None) => continue,
        };
        merge_edges(th, first, step);
        out.merges += 1;
        end -= 1;
        if len(th, first) > profile.nominal(zmid(th, first)) {
            let k = central_area_slope(th, first);
            split_edge(th, first, 0.5, k, &[], step);
            out.resplits += 1;
            end += 1;
        }
        // Continue above the merged edge (its neighbours below are done).
        j = first;
    }
    out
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

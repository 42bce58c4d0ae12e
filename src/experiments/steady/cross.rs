//! The continuation's steady coil placed into the DVT as its initial state.
//!
//! The solution of the rotating frame is the laboratory state at `t = 0`: vertices
//! along the centre-line from the nozzle exit to the contact point, spaced as the
//! DVT's refinement profile wants (`numerics.refine_profile().nominal(z)`; the inflow edge
//! `top_fraction + 1/2` emission lengths long), edge volumes `int A ds`, vertex
//! velocities `U d3 + Omega e_z x x`, edge spins `omega . t` with
//! `omega = Omega e_z + omega_r` the angular velocity of the cross-sections; the
//! fluid laid before `t = 0` lies at rest on the belt along the circle of radius
//! `R` behind the contact point (landed vertices, spacing `l_near`, area that of the
//! contact point). A stable coil stays put; an unstable one leaves its branch.

use crate::analysis::ContactRecord;
use crate::analysis::coil;
use crate::continuation::equations::{IP, IQ, IW, IX, rotation, to_lab};
use crate::continuation::error::Result;
use crate::continuation::{Discrete, Setting, Tableau};
use crate::drive::runner::sample;
use crate::math::Vec3;
use crate::scenario::{FluidSpec, Scenario, Setup};
use crate::sim::Numerics as NumericsSpec;
use crate::sim::Simulation;
use crate::thread::Thread;
use serde::Serialize;
use std::f64::consts::PI;

/// Laid vertices put on the belt behind the contact point.
pub const LAID_VERTICES: usize = 8;

/// Position, velocity and angular velocity (laboratory) at `sigma`.
fn lab_state(sol: &Discrete, tab: &Tableau, sigma: f64) -> (Vec3, Vec3, Vec3, f64) {
    let y = sol.eval(tab, sigma);
    let r = rotation([y[IQ], y[IQ + 1], y[IQ + 2], y[IQ + 3]]);
    let x = Vec3::new(y[IX], y[IX + 1], y[IX + 2]);
    let u = y[IW].exp();
    let d3 = Vec3::new(r[0][2], r[1][2], r[2][2]);
    let v = d3 * u + Vec3::EZ.cross(x) * sol.omega;
    let wr = to_lab(&r, [y[IP], y[IP + 1], y[IP + 2]]);
    let w = Vec3(wr) + Vec3::EZ * sol.omega;
    (x, v, w, u)
}

/// The volume the DVT's inflow edge holds in a steady emission cycle when its lower
/// end is `(top_fraction + 1/2) l_e` below the exit, its lower end moving at the
/// speed `U(s)` of the steady solution. Emission splits the inflow edge at length
/// `(1 + f) l_e` (`f` the top fraction) with the linear area profile `A0 + k s`,
/// `k = 2 (V1 / l1 - A0) / l1` (docs/model.md, Nozzle): the lower child gets
/// `A0 l_e + (V1 / l1 - A0) (2 f + 1) l_e / (1 + f)`. In the periodic cycle that is
/// the volume `Q T` emitted per period `T = int_{f l_e}^{(1+f) l_e} ds / U`, which
/// fixes `V1` before the split; at the phase wanted, `V1` is `Q int ds / U` less.
/// This is not the integral of the steady area over the edge: the single inflow
/// edge stretches uniformly, and an inflow edge of the continuum's volume (0.8% less
/// at `H^ = 0.86`) makes the first emitted edge too thin, a defect that the
/// stretching tail amplifies into a neck on its way down (docs/model.md, Steady coiling).
fn inflow_volume(sol: &Discrete, tab: &Tableau, q: f64, a0: f64, le: f64, f: f64) -> f64 {
    let inv_u = |a: f64, b: f64| -> f64 {
        let n = 64;
        (0..n)
            .map(|k| {
                let sg = (a + (b - a) * (k as f64 + 0.5) / n as f64) / sol.length;
                1.0 / sol.eval(tab, sg)[IW].exp()
            })
            .sum::<f64>()
            * (b - a)
            / n as f64
    };
    let period = inv_u(f * le, (1.0 + f) * le);
    let l1 = (1.0 + f) * le;
    let before = l1 * (a0 + (q * period - a0 * le) * (1.0 + f) / ((2.0 * f + 1.0) * le));
    before - q * inv_u((f + 0.5) * le, l1)
}

/// The DVT simulation whose initial state is the steady solution `sol` at
/// `setting` (fluid, height), with the numerics `numerics`.
pub fn dvt_state(
    sol: &Discrete,
    tab: &Tableau,
    setting: &Setting,
    numerics: &NumericsSpec,
) -> Result<Simulation> {
    let sc = Scenario {
        fluid: FluidSpec::from_groups(setting.pi1, setting.pi2, setting.pi3),
        setup: Setup {
            height: setting.height,
            ..Setup::default()
        },
        numerics: numerics.clone(),
        ..Scenario::default()
    };
    let mut sim = sc.build()?;
    let q = setting.coefficients().flow_rate;
    let len = sol.length;
    let noz = sim.nozzle.clone();
    let refine = sim.numerics.refine_profile();
    // Arclengths of the free vertices below the exit: edges holding the volume of an
    // emitted edge, A0 l_e, halved as often as needed to be shorter than the
    // nominal length (what emission and refinement leave in a steady DVT coil).
    let area = |sg: f64| q / lab_state(sol, tab, sg / len).3;
    let v_emit = noz.area() * noz.emission_length;
    let mut s_list = vec![0.0];
    let mut s = (noz.top_fraction + 0.5) * noz.emission_length;
    while s < len {
        s_list.push(s);
        let z = lab_state(sol, tab, s / len).0.z();
        let nominal = refine.nominal(z);
        let mut l = v_emit / area(s);
        while l > nominal {
            l *= 0.5;
        }
        s += l;
    }
    let mut pos = vec![noz.top()];
    let mut vel = vec![noz.fluid_velocity()];
    let mut omega_at = Vec::new();
    for (k, &sk) in s_list.iter().enumerate() {
        let (x, v, _, _) = lab_state(sol, tab, sk / len);
        pos.push(if k == 0 { noz.exit } else { x });
        vel.push(if k == 0 || k + 1 == s_list.len() {
            if k == 0 {
                noz.fluid_velocity()
            } else {
                Vec3::ZERO
            }
        } else {
            v
        });
    }
    let mut vol = vec![noz.area() * noz.emission_length];
    let mut spin = vec![0.0];
    for w in s_list.windows(2) {
        let (a, b) = (w[0], w[1]);
        let m = 0.5 * (a + b);
        vol.push((b - a) * (area(a) + 4.0 * area(m) + area(b)) / 6.0);
        let (_, _, om, _) = lab_state(sol, tab, m / len);
        omega_at.push(om);
    }
    vol[1] = inflow_volume(
        sol,
        tab,
        q,
        noz.area(),
        noz.emission_length,
        noz.top_fraction,
    );
    for (j, om) in omega_at.iter().enumerate() {
        let t = (pos[j + 2] - pos[j + 1]).normalized();
        spin.push(om.dot(t));
    }
    // The laid thread: on the circle behind the contact point, at rest.
    let c = pos[pos.len() - 1];
    let radius = c.x().hypot(c.y());
    let phi = c.y().atan2(c.x());
    let a_c = q / lab_state(sol, tab, 1.0).3;
    let dl = refine.l_near;
    let sense = sol.omega.signum();
    for k in 1..=LAID_VERTICES {
        let ang = phi - sense * dl * k as f64 / radius;
        pos.push(Vec3::new(radius * ang.cos(), radius * ang.sin(), 0.0));
        vel.push(Vec3::ZERO);
        let l = (pos[pos.len() - 1] - pos[pos.len() - 2]).norm();
        vol.push(a_c * l);
        spin.push(0.0);
    }
    let n = pos.len();
    let first_landed = n - 1 - LAID_VERTICES;
    let mut th = Thread::from_polyline(pos, 1.0);
    th.vel = vel;
    th.vol = vol;
    th.spin = spin;
    th.lag[0] = th.vol[0];
    th.lag[1] = 0.0;
    for j in 1..th.n_edges() {
        th.lag[j + 1] = th.lag[j] - th.vol[j];
    }
    for i in first_landed..n {
        th.landed[i] = true;
    }
    sim.thread = th;
    sim.time = 0.0;
    Ok(sim)
}

/// The coil measured over one window of a DVT run.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Window {
    /// Middle of the window.
    pub time: f64,
    /// Coiling frequency over the window (rad per unit time).
    pub omega: f64,
    /// Mean coil radius over the window.
    pub radius: f64,
    /// Relative standard deviation of the coil radius over the window.
    pub radius_scatter: f64,
}

/// What the DVT did from the steady solution.
#[derive(Debug)]
pub struct CrossResult {
    /// The contact point over the whole run.
    pub record: ContactRecord,
    /// Consecutive windows of `window_periods` turns.
    pub windows: Vec<Window>,
    /// The simulation where it stopped.
    pub sim: Simulation,
    /// The error that stopped the run early, if any.
    pub failure: Option<String>,
}

/// Run `sim` for `periods` turns of the steady coil (frequency `omega`), measuring
/// the coil over consecutive windows of `window_periods` turns.
pub fn run(mut sim: Simulation, omega: f64, periods: f64, window_periods: f64) -> CrossResult {
    let period = 2.0 * PI / omega.abs();
    let steps = (periods * period / sim.numerics.h).round() as u64;
    let mut record = ContactRecord::default();
    let mut failure = None;
    for _ in 0..steps {
        if let Err(e) = sim.step() {
            failure = Some(e.to_string());
            break;
        }
        sample(&sim, &mut record);
    }
    let mut windows = Vec::new();
    let span = window_periods * period;
    let mut t0 = 0.0;
    while t0 + span <= sim.time + 1e-9 {
        let i0 = record.t.partition_point(|&t| t < t0);
        let i1 = record.t.partition_point(|&t| t < t0 + span);
        if let Some(m) = coil::measure(&record.t[i0..i1], &record.x[i0..i1], &record.y[i0..i1]) {
            windows.push(Window {
                time: t0 + 0.5 * span,
                omega: m.omega,
                radius: m.radius,
                radius_scatter: m.radius_scatter,
            });
        }
        t0 += span;
    }
    CrossResult {
        record,
        windows,
        sim,
        failure,
    }
}

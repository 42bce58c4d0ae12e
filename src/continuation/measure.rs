//! What a steady solution says about the coil: frequency, radius, thread radius and
//! speed at the contact point, and the same at the DVT's contact height `z_c`
//! (docs/model.md, Contact point: the DVT's contact point is where the centre-line, followed
//! from the nozzle, first comes down to `z_c`); profiles along the thread.

use super::discrete::Discrete;
use super::equations::{IW, IX, NY};
use super::problem::Setting;
use super::tableau::Tableau;
use serde::Serialize;
use std::f64::consts::PI;

/// The DVT's default contact height.
pub const DVT_CONTACT_HEIGHT: f64 = 0.005;

/// The coil of a steady solution.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Coil {
    /// Coiling frequency `Omega^`.
    pub omega: f64,
    /// Coil radius `R^` at the contact point (`z = 0`).
    pub radius: f64,
    /// Thread length from the nozzle to the contact point.
    pub length: f64,
    /// Axial speed at the contact point (`= Omega R`).
    pub u_contact: f64,
    /// Thread radius at the contact point, `sqrt(Q / (pi U))`.
    pub a_contact: f64,
    /// Distance from the axis where the centre-line first comes down to `z_c`.
    pub radius_zc: f64,
    /// Thread radius there.
    pub a_zc: f64,
    /// Arclength of that point.
    pub s_zc: f64,
}

/// Measure the coil of `d`; `z_c` the contact height of the DVT.
pub fn coil(d: &Discrete, tab: &Tableau, setting: &Setting, z_c: f64) -> Coil {
    let q = setting.coefficients().flow_rate;
    let last = d.nodes.last().expect("non-empty mesh");
    let radius = last[IX].hypot(last[IX + 1]);
    let u_contact = last[IW].exp();
    let (sig, y) = first_crossing(d, tab, z_c);
    Coil {
        omega: d.omega,
        radius,
        length: d.length,
        u_contact,
        a_contact: (q / (PI * u_contact)).sqrt(),
        radius_zc: y[IX].hypot(y[IX + 1]),
        a_zc: (q / (PI * y[IW].exp())).sqrt(),
        s_zc: sig * d.length,
    }
}

/// The first `sigma` (from the nozzle) where `z = z_c`, and the state there; the
/// contact point itself if the thread never rises above `z_c` ... or never gets
/// down to it.
pub fn first_crossing(d: &Discrete, tab: &Tableau, z_c: f64) -> (f64, [f64; NY]) {
    let n = d.intervals();
    let z = |sg: f64| d.eval(tab, sg)[IX + 2];
    // Scan on a fine grid of each interval, then bisect.
    for j in 0..n {
        let (a, b) = (d.mesh[j], d.mesh[j + 1]);
        let k = 8;
        for i in 0..k {
            let (s0, s1) = (
                a + (b - a) * i as f64 / k as f64,
                a + (b - a) * (i + 1) as f64 / k as f64,
            );
            if z(s0) > z_c && z(s1) <= z_c {
                let (mut lo, mut hi) = (s0, s1);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if z(mid) > z_c {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let sg = 0.5 * (lo + hi);
                return (sg, d.eval(tab, sg));
            }
        }
    }
    (1.0, *d.nodes.last().expect("non-empty mesh"))
}

/// One point of a profile along the thread.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ProfilePoint {
    /// Arclength from the nozzle.
    pub s: f64,
    /// Position in the turning frame (the contact point on the `x` axis).
    pub x: f64,
    /// Position in the turning frame.
    pub y: f64,
    /// Height above the plate.
    pub z: f64,
    /// Distance from the axis.
    pub r: f64,
    /// Thread radius.
    pub a: f64,
    /// Axial speed.
    pub u: f64,
}

/// The thread at `samples + 1` equally spaced arclengths.
pub fn profile(
    d: &Discrete,
    tab: &Tableau,
    setting: &Setting,
    samples: usize,
) -> Vec<ProfilePoint> {
    let q = setting.coefficients().flow_rate;
    (0..=samples)
        .map(|k| {
            let sg = k as f64 / samples as f64;
            let y = d.eval(tab, sg);
            let u = y[IW].exp();
            ProfilePoint {
                s: sg * d.length,
                x: y[IX],
                y: y[IX + 1],
                z: y[IX + 2],
                r: y[IX].hypot(y[IX + 1]),
                a: (q / (PI * u)).sqrt(),
                u,
            }
        })
        .collect()
}

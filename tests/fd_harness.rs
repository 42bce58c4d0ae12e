//! Finite-difference harness: every physical term against the derivatives of its
//! own potential, on random configurations with N from 3 to 50.

mod common;
use common::*;
use rand::Rng;

// Tolerances: MEASURED worst values over the cases below, margin in brackets. The
// finite differences (central, step 1e-6) are limited by rounding, ~1e-16 / 1e-6.
/// Viscous forces against -dD/dq: 1.7e-9 (x12).
const FORCE_TOL: f64 = 2e-8;
/// Assembled matrix against the dense Hessian of D, relative to its largest
/// diagonal entry: 5.3e-16, rounding (x19).
const MATRIX_TOL: f64 = 1e-14;
/// Capillary force against -dE/dr, both areas, lumpy threads included: 3.0e-9 (x7).
const CAPILLARY_FORCE_TOL: f64 = 2e-8;
/// Capillary stiffness against -dF/dr, relative to its largest diagonal entry:
/// 3.4e-10 (x15).
const CAPILLARY_STIFFNESS_TOL: f64 = 5e-9;
/// Smallest eigenvalue of the transverse capillary stiffness, relative to its
/// largest: -3.6e-16, rounding (x28).
const PSD_TOL: f64 = 1e-14;
/// Gravity force against -dE/dr: 1.1e-9 (x17).
const GRAVITY_FORCE_TOL: f64 = 2e-8;
/// Total weight against rho g V: 1.1e-16 (x90).
const WEIGHT_TOL: f64 = 1e-14;
use stitch::linalg::SymBanded;
use stitch::model::surface_tension::Part;
use stitch::model::{CapillaryArea, bend_twist, gravity, stretch, surface_tension};
use stitch::thread::{DofMap, Geometry, Thread};

type Dfn<'a> = dyn Fn(&Thread, &Geometry, &[f64]) -> f64 + 'a;
type Afn<'a> = dyn Fn(&Thread, &Geometry, &mut SymBanded) + 'a;

/// Check one dissipative term: force = -dD/dq (central differences) and the
/// assembled matrix equals the dense Hessian of D; prints the worst errors.
fn check_viscous_term(name: &str, d: &Dfn, assemble: &Afn) {
    let (mut worst_force, mut worst_matrix) = (0.0f64, 0.0f64);
    for (case, n) in [3usize, 4, 7, 20, 50].into_iter().enumerate() {
        let th = random_thread(n, 100 + case as u64);
        let g = Geometry::new(&th);
        let dm = th.dofs();
        let nd = dm.len();
        let mut band = SymBanded::new(nd, DofMap::BANDWIDTH);
        assemble(&th, &g, &mut band);
        let q = random_vec(nd, 7 + case as u64);
        // Force from the matrix.
        let mut hq = vec![0.0; nd];
        band.mul_vec(&q, &mut hq);
        let f_mat: Vec<f64> = hq.iter().map(|v| -v).collect();
        // Force by central differences of D.
        let eps = 1e-6;
        let mut f_fd = vec![0.0; nd];
        let mut qq = q.clone();
        for a in 0..nd {
            qq[a] = q[a] + eps;
            let dp = d(&th, &g, &qq);
            qq[a] = q[a] - eps;
            let dmn = d(&th, &g, &qq);
            qq[a] = q[a];
            f_fd[a] = -(dp - dmn) / (2.0 * eps);
        }
        let e = rel_err(&f_mat, &f_fd);
        worst_force = worst_force.max(e);
        assert!(e < FORCE_TOL, "{name} N={n}: force error {e:e}");
        // Dense Hessian: D is quadratic, so H_ab = D(e_a + e_b) - D(e_a) - D(e_b)
        // exactly (up to rounding), and H_aa = 2 D(e_a).
        let mut unit = vec![0.0; nd];
        let mut da = vec![0.0; nd];
        for a in 0..nd {
            unit[a] = 1.0;
            da[a] = d(&th, &g, &unit);
            unit[a] = 0.0;
        }
        let scale = (0..nd)
            .map(|a| band.get(a, a).abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for a in 0..nd {
            for b in 0..=a {
                let h_ab = if a == b {
                    2.0 * da[a]
                } else {
                    unit[a] = 1.0;
                    unit[b] = 1.0;
                    let v = d(&th, &g, &unit) - da[a] - da[b];
                    unit[a] = 0.0;
                    unit[b] = 0.0;
                    v
                };
                let m = band.get(a, b);
                worst_matrix = worst_matrix.max((h_ab - m).abs() / scale);
                assert!(
                    (h_ab - m).abs() <= MATRIX_TOL * scale,
                    "{name} N={n}: H[{a},{b}] = {m:e}, dense Hessian {h_ab:e}"
                );
            }
        }
    }
    within(
        &format!("{name}: force vs -dD/dq, rel. error"),
        worst_force,
        FORCE_TOL,
    );
    within(
        &format!("{name}: matrix vs dense Hessian / max diagonal"),
        worst_matrix,
        MATRIX_TOL,
    );
}

#[test]
fn stretching_force_and_matrix() {
    check_viscous_term(
        "stretching",
        &|th, g, q| stretch::dissipation(1.3, th, g, q),
        &|th, g, b| stretch::assemble(1.3, th, g, b),
    );
}

#[test]
fn bending_twisting_force_and_matrix() {
    for (ct, eps) in [(1.0, 0.0), (1e-3, 0.0), (0.0, 0.0), (0.0, 1e-3), (0.5, 0.2)] {
        check_viscous_term(
            "bend_twist",
            &|th, g, q| {
                let (b, t) = bend_twist::dissipation(0.7, ct, eps, th, g, q);
                b + t
            },
            &|th, g, b| bend_twist::assemble(0.7, ct, eps, th, g, b),
        );
    }
}

/// Positions as a flat vector over the velocity unknowns of the DofMap.
fn with_positions(th: &Thread, x: &[f64]) -> Thread {
    let mut t = th.clone();
    let d = th.dofs();
    for (i, p) in t.pos.iter_mut().enumerate() {
        for k in 0..3 {
            p.0[k] = x[d.u(i, k)];
        }
    }
    t
}

fn positions(th: &Thread) -> Vec<f64> {
    let d = th.dofs();
    let mut x = vec![0.0; d.len()];
    for (i, p) in th.pos.iter().enumerate() {
        for k in 0..3 {
            x[d.u(i, k)] = p.0[k];
        }
    }
    x
}

/// A random thread whose radii jump by up to a factor 3 between neighbours (the
/// frustum area's gradient terms matter) and vary over `[0.3, 3]` times the mean.
fn lumpy_thread(n: usize, seed: u64) -> Thread {
    let mut th = random_thread(n, seed);
    let mut r = rng(seed + 1);
    for v in th.vol.iter_mut() {
        *v *= r.random_range(0.3f64..3.0).powi(2);
    }
    th
}

#[test]
fn surface_tension_force_is_minus_energy_gradient_and_stiffness_its_jacobian() {
    let gamma = 0.8;
    for area in [
        CapillaryArea::Cylinders,
        CapillaryArea::Frustums,
        CapillaryArea::FrustumsCentred,
        CapillaryArea::FrustumsRadius,
    ] {
        let mut worst = [0.0f64; 4];
        for (case, n) in [2usize, 3, 5, 20, 50, 8, 20].into_iter().enumerate() {
            let mut th = if case % 2 == 0 {
                random_thread(n, 300 + case as u64)
            } else {
                lumpy_thread(n, 300 + case as u64)
            };
            if case >= 5 {
                // Thick threads (radius about the edge length, as below the
                // nozzle): the spans of `FrustumsRadius` reach their floor.
                th.vol.iter_mut().for_each(|v| *v *= 60.0);
            }
            let e = check_surface_tension(gamma, area, &th);
            for (w, e) in worst.iter_mut().zip(e) {
                *w = w.max(e);
            }
        }
        within(
            &format!("surface tension {area:?}: force vs -dE/dr"),
            worst[0],
            CAPILLARY_FORCE_TOL,
        );
        within(
            &format!("surface tension {area:?}: stiffness vs -dF/dr / max diagonal"),
            worst[1],
            CAPILLARY_STIFFNESS_TOL,
        );
        within(
            &format!("surface tension {area:?}: -(smallest eigenvalue) / largest of K_t"),
            worst[2],
            PSD_TOL,
        );
        within(
            &format!("surface tension {area:?}: -(smallest eigenvalue) / largest of K_s"),
            worst[3],
            PSD_TOL,
        );
    }
}

/// Surface-tension force against -dE/dr, full stiffness against -dF/dr (relative
/// to its largest diagonal entry) and -(smallest eigenvalue)/largest of the
/// transverse and the stable parts, which must be positive semi-definite (dense,
/// nalgebra).
fn check_surface_tension(gamma: f64, area: CapillaryArea, th: &Thread) -> [f64; 4] {
    let n = th.n_vertices();
    let d = th.dofs();
    let nd = d.len();
    let x0 = positions(th);
    let energy = |x: &[f64]| {
        let t = with_positions(th, x);
        surface_tension::energy(gamma, area, &t, &Geometry::new(&t))
    };
    let force = |x: &[f64]| {
        let t = with_positions(th, x);
        let mut f = vec![0.0; nd];
        surface_tension::add_force(gamma, area, &t, &Geometry::new(&t), &mut f);
        f
    };
    let f0 = force(&x0);
    let eps = 1e-6;
    let mut fd = vec![0.0; nd];
    let mut x = x0.clone();
    for i in 0..n {
        for k in 0..3 {
            let a = d.u(i, k);
            x[a] = x0[a] + eps;
            let ep = energy(&x);
            x[a] = x0[a] - eps;
            let em = energy(&x);
            x[a] = x0[a];
            fd[a] = -(ep - em) / (2.0 * eps);
        }
    }
    let force_err = rel_err(&f0, &fd);
    // Full stiffness (h = 1) equals -dF/dr.
    let g0 = Geometry::new(th);
    let mut band = SymBanded::new(nd, DofMap::BANDWIDTH);
    surface_tension::add_stiffness(gamma, area, th, &g0, 1.0, Part::Full, &mut band);
    let scale = (0..nd).map(|a| band.get(a, a).abs()).fold(0.0, f64::max);
    let mut stiff_err = 0.0f64;
    for i in 0..n {
        for k in 0..3 {
            let b = d.u(i, k);
            x[b] = x0[b] + eps;
            let fp = force(&x);
            x[b] = x0[b] - eps;
            let fm = force(&x);
            x[b] = x0[b];
            for a in 0..nd {
                let kab = -(fp[a] - fm[a]) / (2.0 * eps);
                stiff_err = stiff_err.max((kab - band.get(a, b)).abs() / scale);
            }
        }
    }
    let definiteness = |part: Part| {
        let mut tb = SymBanded::new(nd, DofMap::BANDWIDTH);
        surface_tension::add_stiffness(gamma, area, th, &g0, 1.0, part, &mut tb);
        let dense = nalgebra::DMatrix::from_fn(nd, nd, |a, b| tb.get(a, b));
        let eig = dense.symmetric_eigen().eigenvalues;
        let (lo, hi) = (eig.min(), eig.max());
        eprintln!("  {area:?} N = {n}: {part:?} eigenvalues in [{lo:.3e}, {hi:.3e}]");
        (-lo / hi).max(0.0)
    };
    eprintln!("  {area:?} N = {n}: force {force_err:.2e}, stiffness {stiff_err:.2e}");
    [
        force_err,
        stiff_err,
        definiteness(Part::Transverse),
        definiteness(Part::Stable),
    ]
}

#[test]
fn the_two_capillary_areas_agree_on_a_uniform_thread_and_frustums_resist_beading() {
    use stitch::math::Vec3;
    let gamma = 1.0;
    let straight = |vols: &dyn Fn(usize) -> f64| {
        let pos = (0..21)
            .map(|i| Vec3::new(0.0, 0.0, -0.01 * i as f64))
            .collect();
        let mut th = Thread::from_polyline(pos, 1e-3);
        for (j, v) in th.vol.iter_mut().enumerate() {
            *v = vols(j);
        }
        th
    };
    // Edges of length 0.01 and radius 0.0178: l < 2a, where the frustums' odd-even
    // mode is stable (the continuum's is for l < pi a).
    let uniform = straight(&|_| 1e-5);
    let g = Geometry::new(&uniform);
    let ec = surface_tension::energy(gamma, CapillaryArea::Cylinders, &uniform, &g);
    let ef = surface_tension::energy(gamma, CapillaryArea::Frustums, &uniform, &g);
    assert!((ec - ef).abs() < 1e-15 * ec, "{ec} vs {ef}");
    let tc = surface_tension::tensions(gamma, CapillaryArea::Cylinders, &uniform, &g);
    let tf = surface_tension::tensions(gamma, CapillaryArea::Frustums, &uniform, &g);
    assert!(rel_err(&tf, &tc) < 1e-14, "tensions {tf:?} vs {tc:?}");
    // Odd-even beading at fixed volume: the cylinders' area falls (capillary
    // instability at the mesh scale), the frustums' rises.
    let beads = straight(&|j| 1e-5 * if j % 2 == 0 { 1.2 } else { 0.8 });
    let gb = Geometry::new(&beads);
    let ec_b = surface_tension::energy(gamma, CapillaryArea::Cylinders, &beads, &gb);
    let ef_b = surface_tension::energy(gamma, CapillaryArea::Frustums, &beads, &gb);
    assert!(
        ec_b < ec && ef_b > ef,
        "cylinders {ec} -> {ec_b}, frustums {ef} -> {ef_b}"
    );
}

#[test]
fn gravity_force_is_minus_energy_gradient() {
    let th = random_thread(12, 5);
    let d = th.dofs();
    let nd = d.len();
    let gv = stitch::math::Vec3::new(0.1, -0.2, -1.0);
    let mut f = vec![0.0; nd];
    gravity::add_force(1.5, gv, &th, &mut f);
    let x0 = positions(&th);
    let eps = 1e-6;
    let mut x = x0.clone();
    let mut fd = vec![0.0; nd];
    for i in 0..th.n_vertices() {
        for k in 0..3 {
            let a = d.u(i, k);
            x[a] = x0[a] + eps;
            let ep = gravity::energy(1.5, gv, &with_positions(&th, &x));
            x[a] = x0[a] - eps;
            let em = gravity::energy(1.5, gv, &with_positions(&th, &x));
            x[a] = x0[a];
            fd[a] = -(ep - em) / (2.0 * eps);
        }
    }
    within(
        "gravity: force vs -dE/dr",
        rel_err(&f, &fd),
        GRAVITY_FORCE_TOL,
    );
    // Total weight equals rho g times the total volume.
    let fz: f64 = (0..th.n_vertices()).map(|i| f[d.u(i, 2)]).sum();
    within(
        "gravity: total weight / (rho g V) + 1",
        (fz / (1.5 * th.total_volume()) + 1.0).abs(),
        WEIGHT_TOL,
    );
}

/// The two-step scheme's capillary product `c K x` (`surface_tension::
/// add_stiffness_product`) equals the matrix of `add_stiffness` times `x`, for every
/// part and area, on lumpy random threads. MEASURED: 1e-16 of the
/// largest entry of the product (rounding; asserted below 1e-12).
#[test]
fn capillary_stiffness_product_is_the_matrix_times_the_vector() {
    use stitch::math::Vec3;
    let mut worst = 0.0f64;
    for case in 0..6 {
        let th = lumpy_thread(8 + 3 * case, 700 + case as u64);
        let g = Geometry::new(&th);
        let d = th.dofs();
        let nd = d.len();
        let mut r = rng(900 + case as u64);
        let x: Vec<Vec3> = (0..th.n_vertices())
            .map(|_| {
                Vec3::new(
                    r.random_range(-1.0..1.0),
                    r.random_range(-1.0..1.0),
                    r.random_range(-1.0..1.0),
                )
            })
            .collect();
        let mut xf = vec![0.0; nd];
        for (i, v) in x.iter().enumerate() {
            for k in 0..3 {
                xf[d.u(i, k)] = v.0[k];
            }
        }
        for area in [
            CapillaryArea::Cylinders,
            CapillaryArea::Frustums,
            CapillaryArea::FrustumsCentred,
            CapillaryArea::FrustumsRadius,
        ] {
            for part in [Part::Transverse, Part::Stable, Part::Full] {
                let c = 0.37;
                let mut band = SymBanded::new(nd, DofMap::BANDWIDTH);
                surface_tension::add_stiffness(1.3, area, &th, &g, c, part, &mut band);
                let mut want = vec![0.0; nd];
                band.mul_vec(&xf, &mut want);
                let mut got = vec![0.0; nd];
                surface_tension::add_stiffness_product(1.3, area, &th, &g, c, part, &x, &mut got);
                let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let err = want
                    .iter()
                    .zip(&got)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                    / scale;
                worst = worst.max(err);
            }
        }
    }
    eprintln!("capillary product against the matrix: {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
}

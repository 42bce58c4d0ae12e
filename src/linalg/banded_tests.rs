//! Tests of the banded solver (against nalgebra's dense Cholesky).

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random banded SPD matrix: random band plus a dominant diagonal.
fn random_spd(n: usize, w: usize, seed: u64) -> SymBanded {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut a = SymBanded::new(n, w);
    for i in 0..n {
        for j in i.saturating_sub(w)..i {
            a.add(i, j, rng.random_range(-1.0..1.0));
        }
    }
    for i in 0..n {
        // Gershgorin: row sum of |off-diagonals| is below 2w.
        a.add(i, i, 2.0 * w as f64 + rng.random_range(0.1..1.0));
    }
    a
}

#[test]
fn matches_dense_solver_for_many_sizes() {
    for (s, &n) in [10usize, 37, 200, 1000, 2000].iter().enumerate() {
        let w = 10;
        let a = random_spd(n, w, 7 + s as u64);
        let mut rng = ChaCha8Rng::seed_from_u64(99 + s as u64);
        let b: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut x = b.clone();
        let mut f = a.clone();
        f.factor().unwrap();
        f.solve_in_place(&mut x);
        // Residual of our solution.
        let mut ax = vec![0.0; n];
        a.mul_vec(&x, &mut ax);
        let res: f64 = ax
            .iter()
            .zip(&b)
            .map(|(p, q)| (p - q).powi(2))
            .sum::<f64>()
            .sqrt();
        let bn: f64 = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(res / bn < 1e-10, "n={n}: residual {}", res / bn);
        // Against nalgebra's dense Cholesky.
        if n <= 1000 {
            let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| a.get(i, j));
            let chol = dense.cholesky().expect("dense SPD");
            let xd = chol.solve(&nalgebra::DVector::from_vec(b.clone()));
            let err: f64 = xd
                .iter()
                .zip(&x)
                .map(|(p, q)| (p - q).powi(2))
                .sum::<f64>()
                .sqrt();
            let xn: f64 = xd.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!(
                err / xn < 1e-10,
                "n={n}: differs from dense by {}",
                err / xn
            );
        }
    }
}

#[test]
fn partial_refactorisation_is_bit_identical() {
    let n = 300;
    let a = random_spd(n, 10, 3);
    let mut full = a.clone();
    full.factor().unwrap();
    let mut rows = a.clone();
    rows.factor_from(0).unwrap();
    assert_eq!(full.data, rows.data);
    // Change the lower rows (prescribe an unknown there), refactor only those.
    let (p, r) = (270, 270);
    let mut b = a.clone();
    let mut rhs = vec![0.0; n];
    b.prescribe(p, 0.0, &mut rhs);
    let mut fb = b.clone();
    fb.factor().unwrap();
    let mut part = full.clone();
    part.copy_rows_from(&a, r);
    part.prescribe_rows(p, r);
    part.factor_from(r).unwrap();
    assert_eq!(fb.data, part.data);
    assert_eq!(fb.lt, part.lt);
}

#[test]
fn non_positive_pivot_is_a_typed_error() {
    let mut a = SymBanded::new(5, 2);
    for i in 0..5 {
        a.add(i, i, 1.0);
    }
    a.add(3, 3, -2.0);
    match a.factor() {
        Err(LinalgError::NonPositivePivot { row, .. }) => assert_eq!(row, 3),
        other => panic!("expected NonPositivePivot, got {other:?}"),
    }
}

#[test]
fn prescribe_imposes_value_and_keeps_symmetry() {
    let a0 = random_spd(30, 4, 3);
    let mut a = a0.clone();
    let mut b = vec![1.0; 30];
    a.prescribe(12, 0.5, &mut b);
    a.factor().unwrap();
    a.solve_in_place(&mut b);
    assert!((b[12] - 0.5).abs() < 1e-14);
    // The other rows of the original system hold.
    let mut ax = vec![0.0; 30];
    a0.mul_vec(&b, &mut ax);
    for i in (0..30).filter(|&i| i != 12) {
        assert!((ax[i] - 1.0).abs() < 1e-10, "row {i}");
    }
}

/// The factorisation fused with the forward substitution gives the factor and the
/// solution of `factor` then `solve_in_place`, bit for bit, at the fast bandwidth
/// and at another one, down to orders below the bandwidth.
#[test]
fn factor_solve_is_factor_then_solve() {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (s, &(n, w)) in [
        (1, 10),
        (5, 10),
        (10, 10),
        (11, 10),
        (12, 10),
        (357, 10),
        (40, 3),
    ]
    .iter()
    .enumerate()
    {
        let a = random_spd(n, w, 41 + s as u64);
        let mut rng = ChaCha8Rng::seed_from_u64(5 + s as u64);
        let b: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let (mut f, mut x) = (a.clone(), b.clone());
        f.factor().unwrap();
        f.solve_in_place(&mut x);
        let (mut g, mut y) = (a.clone(), b.clone());
        g.factor_solve(&mut y).unwrap();
        assert_eq!(bits(&f.data), bits(&g.data), "n = {n}, w = {w}: factors");
        assert_eq!(bits(&x), bits(&y), "n = {n}, w = {w}: solutions");
        // And it solves: against nalgebra's dense Cholesky.
        let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| a.get(i, j));
        let xd = dense
            .cholesky()
            .unwrap()
            .solve(&nalgebra::DVector::from_vec(b));
        let err = xd
            .iter()
            .zip(&y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        let xn = xd.iter().fold(0.0f64, |m, p| m.max(p.abs()));
        assert!(
            err < 1e-14 * xn,
            "n = {n}, w = {w}: differs from dense by {err:e}"
        );
    }
}

/// The factor at the fast bandwidth, `A = U D^-1 U^T`, is nalgebra's dense
/// Cholesky factor `L = U D^-1/2` to rounding (entry by entry, relative to the
/// largest).
#[test]
fn factor_matches_the_dense_cholesky_factor() {
    let n = 120;
    let a = random_spd(n, 10, 77);
    let mut f = a.clone();
    f.factor().unwrap();
    let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| a.get(i, j));
    let l = dense.cholesky().unwrap().unpack();
    let scale = l.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut worst: f64 = 0.0;
    for i in 0..n {
        for j in 0..=i {
            // L[i,j] = U[i,j] / sqrt(D_j), L[j,j] = sqrt(D_j); 1 / D_j stored.
            let sd = (1.0 / f.data[f.idx(j, j)]).sqrt();
            let ours = match i - j {
                0 => sd,
                d if d <= 10 => f.data[f.idx(i, j)] / sd,
                _ => 0.0,
            };
            worst = worst.max((ours - l[(i, j)]).abs());
        }
    }
    assert!(worst < 1e-15 * scale, "largest difference {worst:e}");
}

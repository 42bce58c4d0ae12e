//! Cost of one time step against the number of vertices (must grow linearly), and
//! the banded solver against a dense Cholesky.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stitch::experiments::falling::FallingThread;
use stitch::linalg::SymBanded;

fn step_cost(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for n in [50usize, 100, 200, 400, 800, 1600, 3200] {
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            let mut sim = FallingThread::new(n, 0.01).unwrap();
            b.iter(|| sim.step().unwrap());
        });
    }
    g.finish();
}

fn solver(c: &mut Criterion) {
    let mut g = c.benchmark_group("solve");
    for n in [200usize, 800] {
        let w = 10;
        let mut a = SymBanded::new(n, w);
        for i in 0..n {
            for j in i.saturating_sub(w)..i {
                a.add(i, j, ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.5);
            }
            a.add(i, i, 2.0 * w as f64 + 1.0);
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        g.bench_with_input(BenchmarkId::new("banded", n), &n, |bch, _| {
            bch.iter(|| {
                let mut f = a.clone();
                f.factor().unwrap();
                let mut x = b.clone();
                f.solve_in_place(&mut x);
                x
            })
        });
        let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| a.get(i, j));
        g.bench_with_input(BenchmarkId::new("dense_nalgebra", n), &n, |bch, _| {
            bch.iter(|| {
                let ch = dense.clone().cholesky().unwrap();
                ch.solve(&nalgebra::DVector::from_vec(b.clone()))
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // No HTML plots: criterion's plotting needs a system font, and this crate's
    // plotters build uses embedded fonts only.
    config = Criterion::default().without_plots();
    targets = step_cost, solver
}
criterion_main!(benches);

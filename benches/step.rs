//! Cost of one time step against the number of vertices (must grow linearly), the
//! production step of a settled steady coil, and the banded solver against a dense
//! Cholesky. The scenes are those of `stitch bench` (`experiments::falling`).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stitch::experiments::falling::{FallingThread, cpu_model, settled_coil};
use stitch::linalg::SymBanded;

/// The hanging thread, every timed step from the same state (N constant).
fn step_cost(c: &mut Criterion) {
    eprintln!("machine: {}", cpu_model());
    let mut g = c.benchmark_group("step");
    for n in [50usize, 100, 200, 400, 800, 1600, 3200] {
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            let mut sim = FallingThread::new(n, 0.01).unwrap();
            let (thread, nozzle) = (sim.thread.clone(), sim.nozzle.clone());
            b.iter_custom(|iters| {
                let mut total = std::time::Duration::ZERO;
                for _ in 0..iters {
                    sim.thread.clone_from(&thread);
                    sim.nozzle.clone_from(&nozzle);
                    let t0 = std::time::Instant::now();
                    std::hint::black_box(sim.step().unwrap());
                    total += t0.elapsed();
                }
                total
            });
        });
    }
    g.finish();
}

/// Steady coiling at H^ = 0.86, settled, stepped on (roll-back, emission,
/// refinement, truncation); prints the vertex count over the timed steps.
fn coil_step(c: &mut Criterion) {
    let mut sim = settled_coil().unwrap();
    let (mut sum, mut count, mut min, mut max) = (0usize, 0usize, usize::MAX, 0usize);
    c.bench_function("coil_step", |b| {
        b.iter(|| {
            let n = sim.thread.n_vertices();
            (sum, count, min, max) = (sum + n, count + 1, min.min(n), max.max(n));
            sim.step().unwrap()
        })
    });
    eprintln!(
        "coil_step: N mean {:.1}, min {min}, max {max} over {count} steps",
        sum as f64 / count as f64
    );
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
    targets = step_cost, coil_step, solver
}
criterion_main!(benches);

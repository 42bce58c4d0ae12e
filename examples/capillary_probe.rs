//! Diagnostic for a failing start with surface tension (docs/model.md, External forces:
//! Surface tension, and Time step): run the vertical start until a step fails, then
//! dissect the step matrix of the last good state. It prints whether the matrix factors
//! without the capillary stiffness, with its transverse part and with the full
//! (indefinite) one; the vertex and component of the failing row and the shape of the
//! edges near it (crushed edges have `a/l >> 1`); the three smallest eigenvalues of
//! each matrix with the row where their eigenvector peaks; and the last 20 states of
//! the edges around the failing row.
//!
//! `cargo run --release --example capillary_probe -- H [PI3] [extra numerics toml]`
//!
//! e.g. `-- 0.86 1.84 'merge_fraction = 0.0'` (default H = 0.86, PI3 = 1.84, at
//! Pi1 = 610, Pi2 = 0.37); prints `no failure` when the run reaches t = 1500.
use nalgebra::{DMatrix, SymmetricEigen};
use stitch::StitchError;
use stitch::error::{LinalgError, SolveError, StepCause, StepError};
use stitch::linalg::SymBanded;
use stitch::scenario::Scenario;
use stitch::sim::Simulation;
use stitch::stepper::Constraints;
use stitch::thread::{DofMap, Geometry};

fn dense(b: &SymBanded) -> DMatrix<f64> {
    let n = b.order();
    DMatrix::from_fn(n, n, |i, j| b.get(i, j))
}

/// The step matrix of `sim`'s state: viscous + mass/h + (optionally) capillary
/// stiffness (`cap`: 0 none, 1 transverse, 2 full), with the nozzle and belt rows
/// replaced by identity rows.
fn step_matrix(sim: &Simulation, cap: u8, h: f64) -> SymBanded {
    let th = &sim.thread;
    let g = Geometry::new(th);
    let n = th.dofs().len();
    let mut b = SymBanded::new(n, DofMap::BANDWIDTH);
    sim.model.assemble_viscous(th, &g, &mut b);
    let mut m = Vec::new();
    sim.model.masses(th, &mut m);
    let d = th.dofs();
    for i in 0..th.n_vertices() {
        for k in 0..3 {
            b.add(d.u(i, k), d.u(i, k), m[i] / h);
        }
    }
    if cap > 0 {
        stitch::model::surface_tension::add_stiffness(
            sim.model.gamma,
            sim.model.capillary_area,
            th,
            &g,
            h,
            if cap == 2 {
                stitch::model::surface_tension::Part::Full
            } else {
                stitch::model::surface_tension::Part::Transverse
            },
            &mut b,
        );
    }
    let mut cons = Constraints::default();
    sim.nozzle.constrain(th, &mut cons);
    sim.belt.constrain(th, &mut cons);
    let mut rhs = vec![0.0; n];
    for &(p, v) in &cons.fixed {
        b.prescribe(p, v, &mut rhs);
    }
    b
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let height: f64 = args.first().map_or(0.86, |s| s.parse().unwrap());
    let pi3: f64 = args.get(1).map_or(1.84, |s| s.parse().unwrap());
    let extra = args.get(2).cloned().unwrap_or_default();
    let sc = Scenario::from_toml(
        &format!(
            "[fluid]\npi1 = 610.0\npi2 = 0.37\npi3 = {pi3}\n[setup]\nheight = {height}\nduration = 1500.0\n[numerics]\n{extra}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "probe",
    )
    .unwrap();
    let mut sim = sc.build().unwrap();
    let h = sim.numerics.h;
    let mut history: Vec<Simulation> = Vec::new();
    let mut step = 0u64;
    let err = loop {
        if step.is_multiple_of(100) {
            let th = &sim.thread;
            let g = Geometry::new(th);
            let lmin = g.len[2..].iter().cloned().fold(f64::INFINITY, f64::min);
            let amin = g.area[2..].iter().cloned().fold(f64::INFINITY, f64::min);
            let vmin = th.vol[2..].iter().cloned().fold(f64::INFINITY, f64::min);
            println!(
                "t={:7.1} N={:4} lmin={:.3e} Amin={:.3e} Vmin={:.3e} landed={}",
                sim.time,
                th.n_vertices(),
                lmin,
                amin,
                vmin,
                th.landed.iter().filter(|&&l| l).count()
            );
        }
        history.push(sim.clone());
        if history.len() > 20 {
            history.remove(0);
        }
        match sim.step() {
            Ok(_) => {}
            Err(e) => break e,
        }
        step += 1;
        if sim.time > 1500.0 {
            println!("no failure");
            return;
        }
    };
    println!("FAILED: {err}");
    let prev = history.last().unwrap();
    let th = &prev.thread;
    let g = Geometry::new(th);
    let gamma = prev.model.gamma;
    println!(
        "state at t = {:.2}: N = {}, gamma = {:.4e}, capillary = {:?}",
        prev.time,
        th.n_vertices(),
        gamma,
        prev.model.capillary
    );
    // Factor the reconstructed matrices.
    for (cap, name) in [(0u8, "M/h + H"), (1, "+ transverse K"), (2, "+ full K")] {
        let mut b = step_matrix(prev, cap, h);
        match b.factor() {
            Ok(()) => println!("{name:16}: factors"),
            Err(e) => println!("{name:16}: {e}"),
        }
    }
    // Which row fails in the real matrix (includes landing constraints)?
    let row = match &err {
        StitchError::Step(StepError {
            cause:
                StepCause::Solve(SolveError::Factor {
                    source: LinalgError::NonPositivePivot { row, .. },
                    ..
                }),
            ..
        }) => Some(*row),
        _ => None,
    };
    if let Some(r) = row {
        let (i, k) = (r / 4, r % 4);
        println!(
            "row {r}: vertex {i}, {}",
            if k < 3 {
                ["u_x", "u_y", "u_z"][k].to_string()
            } else {
                format!("spin of edge {i}")
            }
        );
        let lo = i.saturating_sub(6);
        let hi = (i + 6).min(th.n_edges() - 1);
        println!(
            " j     l          V          A          a/l       z          T_gamma    3muV/l^2   landed born"
        );
        for j in lo..=hi {
            let t = stitch::model::surface_tension::tension(gamma, th.vol[j], g.len[j]);
            println!(
                "{j:4} {:.3e} {:.3e} {:.3e} {:.3e} {:+.3e} {:.3e} {:.3e} {} {}",
                g.len[j],
                th.vol[j],
                g.area[j],
                g.radius(j) / g.len[j],
                th.pos[j].z(),
                t,
                3.0 * th.vol[j] / (g.len[j] * g.len[j]),
                th.landed[j] as u8,
                th.born[j]
            );
        }
    }
    // Eigen-analysis of the whole matrix.
    for (cap, name) in [(0u8, "M/h + H"), (1, "+ transverse K"), (2, "+ full K")] {
        let a = dense(&step_matrix(prev, cap, h));
        let e = SymmetricEigen::new(a.clone());
        let mut idx: Vec<usize> = (0..e.eigenvalues.len()).collect();
        idx.sort_by(|&x, &y| e.eigenvalues[x].partial_cmp(&e.eigenvalues[y]).unwrap());
        let lmax = e.eigenvalues[*idx.last().unwrap()];
        print!("{name:16}: lambda_max {lmax:.3e}, smallest");
        for &m in idx.iter().take(3) {
            let v = e.eigenvectors.column(m);
            let (p, _) = v.iter().enumerate().fold((0, 0.0), |acc, (p, x)| {
                if x.abs() > acc.1 { (p, x.abs()) } else { acc }
            });
            print!(" {:.3e} (peak row {p})", e.eigenvalues[m]);
        }
        println!();
    }
    // Time series of the failing neighbourhood over the last steps.
    if let Some(r) = row {
        let i = r / 4;
        println!("history around vertex {i}:");
        for s in &history {
            let th = &s.thread;
            let g = Geometry::new(th);
            let lo = i.saturating_sub(3).min(th.n_edges() - 1);
            let hi = (i + 3).min(th.n_edges() - 1);
            let ls: Vec<String> = (lo..=hi).map(|j| format!("{:.2e}", g.len[j])).collect();
            let zs: Vec<String> = (lo..=hi)
                .map(|j| format!("{:.2e}", th.pos[j].z()))
                .collect();
            println!(
                "t={:.1} N={} l=[{}] z=[{}]",
                s.time,
                th.n_vertices(),
                ls.join(" "),
                zs.join(" ")
            );
        }
    }
}

use stitch::sim::{start, Numerics};
use stitch::units::{Dimensionless, Groups};
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (hh, tend) = (args[0], args[1]);
    let fluid = Dimensionless::from_groups(Groups { pi1: 610.0, pi2: 0.37, pi3: 0.0 }).unwrap();
    let mut num = Numerics::default();
    num.refine.l_far = 0.0;
    let mut sim = start::vertical(&fluid, hh, 0.0, &Default::default(), None, num, Default::default()).unwrap();
    let t0 = std::time::Instant::now();
    let steps = (tend / sim.numerics.h) as usize;
    let mut tot_sub = 0;
    for k in 0..steps {
        let r = sim.step().unwrap_or_else(|e| panic!("{e}"));
        tot_sub += r.substeps;
        if k % (steps / 40).max(1) == 0 {
            let c = sim.contact();
            let (x, y, a) = c.map_or((f64::NAN, f64::NAN, f64::NAN), |c| (c.point.x(), c.point.y(), c.radius));
            println!("t={:.1} N={} contact=({:+.4},{:+.4}) r={:.4} a1={:.4} sub={} rb={} acc={:.3e}", sim.time, r.vertices, x, y, (x*x+y*y).sqrt(), a, r.substeps, r.rollbacks, r.max_low_acceleration);
        }
    }
    println!("wall {:.2}s, substeps {}", t0.elapsed().as_secs_f64(), tot_sub);
}

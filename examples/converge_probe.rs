use stitch::analysis::coil;
use stitch::sim::{Numerics, start};
use stitch::units::{Dimensionless, Groups};
fn run(hh: f64, le: f64, h: f64, lfar: f64, lnear: f64, tend: f64) -> String {
    let fluid = Dimensionless::from_groups(Groups {
        pi1: 610.0,
        pi2: 0.37,
        pi3: 0.0,
    })
    .unwrap();
    let mut num = Numerics::default();
    num.h = h;
    num.refine.l_far = lfar;
    num.refine.l_near = lnear;
    let mut sim = start::vertical(
        &fluid,
        hh,
        0.0,
        &Default::default(),
        Some(le),
        1.0,
        num,
        Default::default(),
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    let steps = (tend / h) as usize;
    let (mut t, mut x, mut y) = (vec![], vec![], vec![]);
    let mut nsum = 0usize;
    for _ in 0..steps {
        let r = match sim.step() {
            Ok(r) => r,
            Err(e) => return format!("FAILED {e}"),
        };
        if let Some(c) = sim.contact() {
            t.push(sim.time);
            x.push(c.point.x());
            y.push(c.point.y());
        }
        nsum += r.vertices;
    }
    let i0 = t.len() * 2 / 3;
    let m = coil::measure(&t[i0..], &x[i0..], &y[i0..]);
    match m {
        Some(m) => format!(
            "omega={:.4} R={:.4} scatter={:.3} N={:.0} wall={:.1}s",
            m.omega,
            m.radius,
            m.radius_scatter,
            nsum as f64 / steps as f64,
            t0.elapsed().as_secs_f64()
        ),
        None => "no coil".into(),
    }
}
fn main() {
    let hh: f64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let tend: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let (le, h, lfar, lnear) = (0.0025, 0.1, 0.005, 0.005);
    println!("H={hh} base       : {}", run(hh, le, h, lfar, lnear, tend));
    println!(
        "H={hh} h/2        : {}",
        run(hh, le, h / 2.0, lfar, lnear, tend)
    );
    println!(
        "H={hh} lengths/2  : {}",
        run(hh, le, h, lfar / 2.0, lnear / 2.0, tend)
    );
    println!(
        "H={hh} emission/2 : {}",
        run(hh, le / 2.0, h, lfar, lnear, tend)
    );
}

use stitch::analysis::coil;
use stitch::sim::{Numerics, start};
use stitch::units::{Dimensionless, Groups};
fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (hh, tend, le_factor, h, lnear) = (args[0], args[1], args[2], args[3], args[4]);
    let fluid = Dimensionless::from_groups(Groups {
        pi1: 610.0,
        pi2: 0.37,
        pi3: 0.0,
    })
    .unwrap();
    let mut num = Numerics::default();
    num.h = h;
    num.refine.l_far = 0.0;
    num.refine.l_near = lnear;
    let le = 0.86 / 172.0 * le_factor;
    let mut sim = start::vertical(
        &fluid,
        hh,
        0.0,
        &Default::default(),
        Some(le),
        std::env::var("TOP")
            .map(|v| v.parse().unwrap())
            .unwrap_or(1.0),
        num,
        Default::default(),
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    let steps = (tend / h) as usize;
    let (mut t, mut x, mut y, mut a1s) = (vec![], vec![], vec![], vec![]);
    let mut nsum = 0usize;
    for _ in 0..steps {
        let r = sim.step().unwrap_or_else(|e| panic!("{e}"));
        if let Some(c) = sim.contact() {
            t.push(sim.time);
            x.push(c.point.x());
            y.push(c.point.y());
            a1s.push(c.radius);
        }
        nsum += r.vertices;
    }
    let wall = t0.elapsed().as_secs_f64();
    for frac in [0.5, 0.75] {
        let i0 = (t.len() as f64 * frac) as usize;
        if let Some(m) = coil::measure(&t[i0..], &x[i0..], &y[i0..]) {
            println!(
                "from t={:.0}: omega={:.4} R={:.4} scatter={:.3} periods={:.1}",
                t[i0], m.omega, m.radius, m.radius_scatter, m.periods
            );
        }
    }
    let st = coil::steady(&t, &x, &y, 5.0, 0.01);
    println!(
        "steady5: {:?}",
        st.map(|m| (m.omega, m.radius, m.radius_scatter))
    );
    let n = a1s.len();
    println!(
        "a1={:.4} N_mean={:.0} wall={:.2}s le={:.4}",
        a1s[n - 100..].iter().sum::<f64>() / 100.0,
        nsum as f64 / steps as f64,
        wall,
        le
    );
}

use stitch::adapt::{self, RefineProfile};
use stitch::bc::{Nozzle, TakeUp};
use stitch::math::Vec3;
use stitch::model::Model;
use stitch::stepper::{Constraints, Stepper, advance_positions};
fn main() {
    let model = Model::default();
    let big_l = 6f64.sqrt();
    let height = 2.0 * big_l;
    let u_h = 9.0;
    let l_e = height / (1.45 * 25.0);
    let mut nozzle = Nozzle {
        exit: Vec3::ZERO,
        velocity: Vec3::ZERO,
        diameter: 0.05 * big_l,
        u0: 1.0,
        emission_length: l_e,
        emitted: 0.0,
        emissions: 0,
    };
    let n0 = (height / (1.5 * l_e)).ceil() as usize;
    let mut th = nozzle.vertical_thread(height, n0, nozzle.area());
    let mut take = TakeUp::new(-height, u_h);
    let profile = RefineProfile::uniform(2.0 * l_e);
    let h = 0.25 * l_e;
    let mut st = Stepper::new();
    let mut cons = Constraints::default();
    for step in 1..200u64 {
        cons.clear();
        nozzle.constrain(&th, &mut cons);
        take.constrain(&th, &mut cons);
        st.solve(&model, &mut th, &cons, h, false).unwrap();
        let n = th.n_vertices();
        advance_positions(&mut th, h, 2..n - 1);
        nozzle.after_step(&mut th, h, step);
        take.after_step(&mut th, h);
        let ne = th.n_edges();
        let s = adapt::refine(&mut th, &profile, -height, 2..ne - 1, step);
        if step % 10 == 0 || s > 0 {
            let zs: Vec<String> = th
                .pos
                .iter()
                .take(6)
                .map(|p| format!("{:.3}", p.z()))
                .collect();
            let us: Vec<String> = th
                .vel
                .iter()
                .take(6)
                .map(|p| format!("{:.3}", p.z()))
                .collect();
            println!(
                "step {step} n={} splits={s} last z={:.3} l_out={:.4} z:{:?} u:{:?}",
                th.n_vertices(),
                th.pos[th.n_vertices() - 2].z(),
                (th.pos[th.n_vertices() - 1] - th.pos[th.n_vertices() - 2]).norm(),
                zs,
                us
            );
        }
    }
}

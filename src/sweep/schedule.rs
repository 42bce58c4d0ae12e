//! The order a sweep runs its jobs in: longest first, by an estimate of each job's
//! cost, so that the cores stay busy until the end (a short job last fills the gap a
//! long one would leave). The order changes no result: every job is independent and
//! deterministic, and the outputs are assembled by job number.
//!
//! The estimate weights each step by the cost of a step at the job's height,
//! `exp(H^ / H_COST)` ([`H_COST`]): a step costs more with a longer thread (more
//! vertices, more landings per step). For an `H^` ramp the weight is averaged over the
//! ramp. Only the order matters, so the scale is arbitrary.

use super::config::{Job, SweepConfig, Vary};

/// Height over which the cost of a step grows by a factor e: a fit of the per-step
/// cost of the `V^` ramps of `sweeps/pi3_0.toml` (0.32, 0.45, 0.95 and 2.4 ms per
/// step at `H^` = 0.6, 1.0, 1.6 and 2.3 with 0.2.0; BENCHMARKS.md, Sweeps).
pub const H_COST: f64 = 0.85;

/// Mean of `exp(H^ / H_COST)` over `a..b` (its value at `a` when `a == b`).
fn mean_weight(a: f64, b: f64) -> f64 {
    if (b - a).abs() < 1e-12 {
        return (a / H_COST).exp();
    }
    H_COST * ((b / H_COST).exp() - (a / H_COST).exp()) / (b - a)
}

/// Estimated cost of `job` of `cfg` (arbitrary units: steps weighted by
/// `exp(H^ / H_COST)`).
pub fn estimated_cost(cfg: &SweepConfig, job: &Job) -> f64 {
    let h = cfg.base.numerics.h;
    let (h0, _) = job.start();
    let settle = cfg.settle / h * mean_weight(h0, h0);
    let ramp = job.duration() / h
        * match job.vary {
            Vary::H => mean_weight(job.from, job.to),
            Vary::V => mean_weight(job.at, job.at),
        };
    settle + ramp
}

/// Positions in `jobs` in the order to start them: longest estimated cost first
/// (ties by job number).
pub fn longest_first(cfg: &SweepConfig, jobs: &[Job]) -> Vec<usize> {
    let cost: Vec<f64> = jobs.iter().map(|j| estimated_cost(cfg, j)).collect();
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| {
        cost[b]
            .total_cmp(&cost[a])
            .then(jobs[a].index.cmp(&jobs[b].index))
    });
    order
}

/// Wall time of running jobs of these `costs` on `cores` cores, each job started on
/// the first core to fall free, in the order given (greedy list scheduling; with the
/// costs sorted longest first, the longest-first schedule, within 4/3 of the best).
pub fn makespan(costs: &[f64], cores: usize) -> f64 {
    let mut free = vec![0.0f64; cores.max(1)];
    for &c in costs {
        let k = (0..free.len())
            .min_by(|&a, &b| free[a].total_cmp(&free[b]))
            .unwrap_or(0);
        free[k] += c;
    }
    free.into_iter().fold(0.0, f64::max)
}

/// Wall time of the longest-first schedule of `costs` on `cores` cores.
pub fn longest_first_makespan(costs: &[f64], cores: usize) -> f64 {
    let mut c = costs.to_vec();
    c.sort_by(|a, b| b.total_cmp(a));
    makespan(&c, cores)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pi3_0_sweep_starts_with_its_highest_jobs() {
        let cfg = SweepConfig::from_file(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/sweeps/pi3_0.toml"
        )))
        .unwrap();
        let jobs = cfg.jobs();
        let order: Vec<usize> = longest_first(&cfg, &jobs)
            .into_iter()
            .map(|i| jobs[i].index)
            .collect();
        // V^ ramps at H^ = 2.4, 2.2, 2.0 (1500 + 10,000 time units high up), then the
        // H^ ramps (17,200 time units, mean weight that of H^ ~ 1.7) in file order,
        // then the V^ ramps downwards in H^.
        assert_eq!(&order[..3], &[16, 15, 14]);
        assert_eq!(&order[3..10], &[0, 1, 2, 3, 4, 5, 6]);
        assert_eq!(&order[10..], &[13, 12, 11, 10, 9, 8, 7]);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..17).collect::<Vec<_>>());
    }

    #[test]
    fn makespans_of_list_schedules() {
        // Longest first: 3 | 3, then 2 + 2 on one core and 2 on the other (the best
        // schedule is 6: longest first is within 4/3 of it).
        assert_eq!(longest_first_makespan(&[2.0, 3.0, 2.0, 3.0, 2.0], 2), 7.0);
        // In the given order: 2 | 3, 2 -> 4 | 3, 3 -> 4 | 6, 2 -> 6 | 6.
        assert_eq!(makespan(&[2.0, 3.0, 2.0, 3.0, 2.0], 2), 6.0);
        // The longest job bounds the wall time.
        assert_eq!(longest_first_makespan(&[10.0, 1.0, 1.0], 2), 10.0);
        // The classic case where the order matters: 1, 1, 2 on two cores.
        assert_eq!(makespan(&[1.0, 1.0, 2.0], 2), 3.0);
        assert_eq!(longest_first_makespan(&[1.0, 1.0, 2.0], 2), 2.0);
        assert_eq!(longest_first_makespan(&[], 2), 0.0);
    }
}

//! CPU time of the calling thread (or of the process), so that the cost of a run can be
//! judged on a shared machine, where its wall-clock time also counts the time other
//! processes held the cores. A run steps on one thread, so its thread's CPU time is
//! its cost.

/// CPU time consumed so far by the calling thread (s), or `None` where the platform
/// does not report it.
pub fn thread_seconds() -> Option<f64> {
    #[cfg(unix)]
    return clock(libc::CLOCK_THREAD_CPUTIME_ID);
    #[cfg(not(unix))]
    return None;
}

/// CPU time consumed so far by the whole process, every thread (s), or `None` where
/// the platform does not report it.
pub fn process_seconds() -> Option<f64> {
    #[cfg(unix)]
    return clock(libc::CLOCK_PROCESS_CPUTIME_ID);
    #[cfg(not(unix))]
    return None;
}

#[cfg(unix)]
fn clock(id: libc::clockid_t) -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `clock_gettime` writes one `timespec` through the pointer, which points
    // to a live local of that type.
    let rc = unsafe { libc::clock_gettime(id, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

/// CPU time of the calling thread since it was started (s; 0 where the platform does
/// not report it).
#[derive(Clone, Copy, Debug)]
pub struct ThreadTimer(Option<f64>);

impl ThreadTimer {
    /// Start counting.
    pub fn start() -> Self {
        ThreadTimer(thread_seconds())
    }

    /// CPU seconds of this thread since [`ThreadTimer::start`] (0 when unknown).
    pub fn seconds(&self) -> f64 {
        match (self.0, thread_seconds()) {
            (Some(a), Some(b)) => (b - a).max(0.0),
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_time_counts_work_and_not_sleep() {
        let t = ThreadTimer::start();
        std::thread::sleep(std::time::Duration::from_millis(200));
        let slept = t.seconds();
        let mut x = 1.0f64;
        let w = std::time::Instant::now();
        while w.elapsed().as_secs_f64() < 0.2 {
            x = (x * 1.000_000_1).sin() + 1.0;
        }
        std::hint::black_box(x);
        let worked = t.seconds() - slept;
        assert!(slept < 0.05, "sleeping cost {slept} s of CPU");
        // On a loaded machine the thread may get less than the wall time it spun.
        assert!(worked > 0.02 && worked < 0.25, "{worked}");
    }
}

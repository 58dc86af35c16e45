//! The calling thread's CPU time, for the timings a run prints: a thread
//! waiting for a core (three threads on two cores, or a busy host) spends
//! wall time but no CPU time.

/// This thread's CPU time so far (s), where the system tells it.
pub fn thread_cpu_seconds() -> Option<f64> {
    #[cfg(unix)]
    {
        let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: a valid out-pointer; CLOCK_THREAD_CPUTIME_ID is POSIX.
        let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
        (rc == 0).then_some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9)
    }
    #[cfg(not(unix))]
    None
}

/// A moment on this thread's clock: its CPU time where the system tells
/// it, else the wall clock.
#[derive(Debug, Clone, Copy)]
pub enum Stamp {
    Cpu(f64),
    Wall(std::time::Instant),
}

impl Stamp {
    pub fn now() -> Stamp {
        thread_cpu_seconds().map_or_else(|| Stamp::Wall(std::time::Instant::now()), Stamp::Cpu)
    }

    /// Seconds on this thread's clock since the stamp (taken on this thread).
    pub fn elapsed(&self) -> f64 {
        match self {
            Stamp::Cpu(s) => thread_cpu_seconds().map_or(0.0, |now| (now - s).max(0.0)),
            Stamp::Wall(t) => t.elapsed().as_secs_f64(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Busy work counts; sleeping does not, where the CPU clock exists.
    #[test]
    fn the_clock_counts_work_not_waiting() {
        let s = Stamp::now();
        let mut x = 0u64;
        let t = std::time::Instant::now();
        while t.elapsed().as_millis() < 60 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
        }
        std::hint::black_box(x);
        let (busy, wall) = (s.elapsed(), t.elapsed().as_secs_f64());
        // Other tests may hold the cores: the work counts, never more than the wall.
        assert!(busy > 0.0 && busy <= wall + 0.01, "60 ms of work: {busy} s on the clock, {wall} s of wall");
        let s = Stamp::now();
        std::thread::sleep(std::time::Duration::from_millis(100));
        let slept = s.elapsed();
        if matches!(s, Stamp::Cpu(_)) {
            assert!(slept < 0.05, "a thread asleep spends no CPU time: {slept}");
        } else {
            assert!(slept >= 0.1);
        }
    }
}

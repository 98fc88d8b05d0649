//! Worker pools for the parallel verbs (grids, stability maps, Monte Carlo flights,
//! studies), built in one place so that every front end checks a thread count the
//! same way.
//!
//! A thread count is `0` (rayon's default: one worker per core) or `1..=`
//! [`MAX_THREADS`]. The limit exists because a pool of, say, 100 000 workers is
//! almost certainly a typo, and building it takes minutes, reserves a stack per
//! worker (tens of GiB of address space) and cannot be interrupted: measured before
//! the check, `tailsit stability --threads 100000` ran out of stack guard pages after
//! ~16 000 threads and ignored SIGTERM while it built them.

/// The largest worker count a pool accepts: well above the cores of any one machine
/// (oversubscribing cores never speeds these CPU-bound loops), small enough to build
/// in milliseconds.
pub const MAX_THREADS: usize = 1024;

/// A worker pool that could not be made.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum PoolError {
    /// The thread count is above [`MAX_THREADS`].
    #[error("threads {threads} must be 0 (one per core) or 1..={max}", max = MAX_THREADS)]
    TooMany {
        /// The count asked for.
        threads: usize,
    },
    /// The operating system refused the threads.
    #[error("thread pool of {threads} workers: {cause}")]
    Build {
        /// The count asked for.
        threads: usize,
        /// rayon's message.
        cause: String,
    },
}

/// Checks a worker count: `0` (one per core) or `1..=MAX_THREADS`.
pub fn check_threads(threads: usize) -> Result<(), PoolError> {
    if threads > MAX_THREADS {
        return Err(PoolError::TooMany { threads });
    }
    Ok(())
}

/// A rayon pool of `threads` workers (`0`: one per core), after [`check_threads`].
pub fn pool(threads: usize) -> Result<rayon::ThreadPool, PoolError> {
    check_threads(threads)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PoolError::Build {
            threads,
            cause: e.to_string(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_above_the_limit_are_refused_before_any_thread_starts() {
        let e = pool(MAX_THREADS + 1).unwrap_err();
        assert_eq!(
            e,
            PoolError::TooMany {
                threads: MAX_THREADS + 1
            }
        );
        assert!(e.to_string().contains("threads 1025"), "{e}");
        assert!(check_threads(100_000).is_err());
    }

    #[test]
    fn zero_means_one_worker_per_core_and_small_counts_are_kept() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        assert_eq!(pool(0).unwrap().current_num_threads(), cores);
        assert_eq!(pool(3).unwrap().current_num_threads(), 3);
        assert!(check_threads(MAX_THREADS).is_ok());
    }
}

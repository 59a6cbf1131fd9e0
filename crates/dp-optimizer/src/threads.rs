//! The thread pool of a design (`search.threads`).
use crate::{DesignConfig, DesignError};

/// Runs `run` on `search.threads` threads (0: rayon's global pool).
pub(crate) fn with_threads<T: Send>(
    cfg: &DesignConfig,
    run: impl FnOnce() -> Result<T, DesignError> + Send,
) -> Result<T, DesignError> {
    if cfg.search.threads > 0 {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(cfg.search.threads).build().map_err(|e| {
            DesignError::Infeasible { reason: format!("cannot start {} threads: {e}", cfg.search.threads) }
        })?;
        pool.install(run)
    } else {
        run()
    }
}

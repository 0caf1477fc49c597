//! Use cases over the store, between the pure domain below and the edges above (HTTP
//! handlers, the CLI, the workers): what needs both a validated plan and what is stored.
//!
//! # Layout
//! - [`scenarios`]: a scenario by name (built-in, then stored), and the scenario a mission
//!   runs in.
//! - [`submit`]: a mission or batch request planned against the stored scenarios.
//! - [`sweeps`]: a sweep request planned, its points' scenarios resolved.
//! - [`reports`]: a site report planned, its site resolved; the picture of its site.
//! - [`cancel`]: a mission, or every mission of a batch or sweep, cancelled.
//! - [`control`]: batch control (retry, extend) and the growth of adaptive batches.
//!
//! Each refuses with [`Error`]: the domain's refusal, or the store's failure.

pub mod cancel;
pub mod control;
pub mod reports;
pub mod scenarios;
pub mod submit;
pub mod sweeps;

use crate::domain::error::DomainError;
use crate::store::StoreError;

/// Why a use case did not complete.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The request was refused: a wrong field, an unknown resource, a conflict.
    #[error(transparent)]
    Domain(#[from] DomainError),
    /// The store failed (or refused: a full queue, a changed batch).
    #[error(transparent)]
    Store(#[from] StoreError),
}

impl Error {
    /// The same failure, a refusal of the domain reworded by `f` (a store failure as it
    /// is): for a field path that the caller knows better, such as a sweep's axis.
    pub fn map_domain(self, f: impl FnOnce(DomainError) -> DomainError) -> Self {
        match self {
            Self::Domain(e) => Self::Domain(f(e)),
            other => other,
        }
    }
}

use thiserror::Error;

/// Everything that can be wrong with an input; each message names the argument.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    #[error("{arg} is empty: a trajectory needs at least one row")]
    Empty { arg: String },
    #[error("{arg} has no columns: a frame needs at least one value")]
    NoColumns { arg: String },
    #[error("{arg} has {found} columns but {reference} has {expected}: all frames must have the same dimension")]
    DimMismatch {
        arg: String,
        found: usize,
        reference: String,
        expected: usize,
    },
    #[error("{arg} has {value} at row {row}, column {col}: values must be finite")]
    NonFinite {
        arg: String,
        row: usize,
        col: usize,
        value: f64,
    },
    #[error("xs has {xs} trajectories but ys has {ys}: pairs needs two lists of the same length")]
    PairCount { xs: usize, ys: usize },
    #[error("local must be 'euclidean' or 'sqeuclidean', got {0:?}")]
    UnknownLocal(String),
    #[error("{arg}: {reason}")]
    Invalid { arg: String, reason: String },
}

impl Error {
    pub(crate) fn invalid(arg: &str, reason: impl Into<String>) -> Self {
        Error::Invalid {
            arg: arg.to_string(),
            reason: reason.into(),
        }
    }
}

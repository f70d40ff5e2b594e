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
    #[error("{what} needs {cells} values, more memory than can be allocated")]
    TooLarge { what: String, cells: u128 },
    #[error(
        "{x} and {y}: their DTW cost overflows {dtype} (largest |value| {largest:e}); scale the trajectories down"
    )]
    Overflow {
        x: String,
        y: String,
        largest: f64,
        dtype: &'static str,
    },
    #[error("interrupted")]
    Interrupted,
    #[error("{arg}: {reason}")]
    Invalid { arg: String, reason: String },
}

/// A vector of `rows * cols` copies of `value`, or `TooLarge` instead of aborting the process.
pub(crate) fn try_filled<T: Clone>(
    rows: usize,
    cols: usize,
    value: T,
    what: impl Fn() -> String,
) -> Result<Vec<T>, Error> {
    let too_large = || Error::TooLarge {
        what: what(),
        cells: rows as u128 * cols as u128,
    };
    let len = rows.checked_mul(cols).ok_or_else(too_large)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| too_large())?;
    v.resize(len, value);
    Ok(v)
}

impl Error {
    pub(crate) fn invalid(arg: &str, reason: impl Into<String>) -> Self {
        Error::Invalid {
            arg: arg.to_string(),
            reason: reason.into(),
        }
    }
}

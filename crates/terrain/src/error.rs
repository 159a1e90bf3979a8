//! Typed parameter-validation errors shared by every soil model.

/// A parameter outside its valid range. The message names the field, the value and the range,
/// so that a caller reading a file can prefix the file name and be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A value is NaN or infinite.
    #[error("field `{field}`: value {value} is not finite")]
    NonFinite {
        /// Name of the parameter as it appears in the parameter file.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A finite value outside the admissible range.
    #[error("field `{field}`: value {value} is outside the valid range {range}")]
    OutOfRange {
        /// Name of the parameter as it appears in the parameter file.
        field: &'static str,
        /// The offending value (in the file's unit).
        value: f64,
        /// Human-readable description of the valid range, with its unit.
        range: &'static str,
    },
}

impl ParamError {
    /// The field the error is about, as it appears in the parameter file (a dotted
    /// `table.key` for a nested table).
    pub fn field(&self) -> &'static str {
        match self {
            Self::NonFinite { field, .. } | Self::OutOfRange { field, .. } => field,
        }
    }
}

/// Checks that `value` is finite and satisfies `ok`, reporting `range` otherwise: the
/// validation helper of every parameter set here, public so that users' models (and the
/// `tire` crate) report ranges the same way.
pub fn check_param(
    field: &'static str,
    value: f64,
    range: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, ParamError> {
    if !value.is_finite() {
        return Err(ParamError::NonFinite { field, value });
    }
    if !ok(value) {
        return Err(ParamError::OutOfRange {
            field,
            value,
            range,
        });
    }
    Ok(value)
}

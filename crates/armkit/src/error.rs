//! Errors of the core library.

/// What can go wrong in the core library. Every variant carries the data needed to say what
/// to fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A vector has the wrong number of entries.
    #[error("{what} has {actual} entries, expected {expected}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        actual: usize,
    },
    /// An input contains NaN or infinity.
    #[error("{what} contains a non-finite value (NaN or infinity)")]
    NotFinite {
        /// Which input.
        what: &'static str,
    },
    /// A matrix meant to be a rigid transform is not one.
    #[error("not a rigid transform: {reason}")]
    NotRigid {
        /// What is wrong with it.
        reason: String,
    },
    /// No frame of that name exists in the model.
    #[error("unknown frame '{name}'")]
    UnknownFrame {
        /// The name asked for.
        name: String,
    },
    /// No joint of that name exists in the model.
    #[error("unknown joint '{name}'")]
    UnknownJoint {
        /// The name asked for.
        name: String,
    },
    /// A model description is inconsistent.
    #[error("invalid model: {reason}")]
    InvalidModel {
        /// What is wrong.
        reason: String,
    },
    /// A link's inertial parameters are not physically consistent.
    #[error("link '{link}' has invalid inertia: {reason}")]
    InvalidInertia {
        /// The link.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// A joint value lies outside its limits.
    #[error("joint '{joint}' value {value} is outside its limits [{min}, {max}]")]
    JointLimit {
        /// The joint.
        joint: String,
        /// The value given.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A parameter is out of its admissible range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
}

/// Checks that `values` has `expected` finite entries.
pub(crate) fn check_vector(
    what: &'static str,
    values: &[f64],
    expected: usize,
) -> Result<(), Error> {
    if values.len() != expected {
        return Err(Error::DimensionMismatch {
            what,
            expected,
            actual: values.len(),
        });
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(Error::NotFinite { what });
    }
    Ok(())
}

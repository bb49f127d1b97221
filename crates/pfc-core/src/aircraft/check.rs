//! [`DefinitionError`] and the field checks of [`AircraftDef::validate`](super::AircraftDef::validate):
//! each check names the field's path (`surfaces[3].chord`) and says what is wrong with its value.
//! A leaf module, so that the definition and its parts (colliders) share one checker.

use alloc::format;
use alloc::string::String;
use core::fmt;

use crate::math::{self, Real};

/// A definition that cannot fly: the field's path and the reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DefinitionError {
    /// Path of the offending field, e.g. `surfaces[3].chord`.
    pub path: String,
    /// What is wrong, e.g. `must be > 0, got -1.0`.
    pub reason: String,
}

impl DefinitionError {
    /// An error at `path` with `reason`.
    pub fn new(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            reason: reason.into(),
        }
    }
}

impl fmt::Display for DefinitionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.reason)
    }
}

impl core::error::Error for DefinitionError {}

/// The checks, each producing a [`DefinitionError`] at a path.
pub(super) struct Check<'a> {
    pub(super) prefix: &'a str,
}

pub(super) type Checked = Result<(), DefinitionError>;

impl Check<'_> {
    pub(super) fn err(&self, field: &str, reason: String) -> DefinitionError {
        DefinitionError::new(format!("{}{}", self.prefix, field), reason)
    }
    pub(super) fn finite(&self, field: &str, v: Real) -> Checked {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(field, format!("must be finite, got {v:?}")))
        }
    }
    pub(super) fn finite3(&self, field: &str, v: &[Real; 3]) -> Checked {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *x)?;
        }
        Ok(())
    }
    pub(super) fn positive(&self, field: &str, v: Real) -> Checked {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("must be > 0, got {v:?}")))
        }
    }
    pub(super) fn non_negative(&self, field: &str, v: Real) -> Checked {
        self.finite(field, v)?;
        if v >= 0.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("must be >= 0, got {v:?}")))
        }
    }
    pub(super) fn at_most(&self, field: &str, v: Real, hi: Real) -> Checked {
        if v <= hi {
            Ok(())
        } else {
            Err(self.err(field, format!("must be at most {hi:?}, got {v:?}")))
        }
    }
    pub(super) fn at_least(&self, field: &str, v: Real, lo: Real) -> Checked {
        if v >= lo {
            Ok(())
        } else {
            Err(self.err(field, format!("must be at least {lo:?}, got {v:?}")))
        }
    }
    /// Each component finite and within ±`limit`.
    pub(super) fn bounded3(&self, field: &str, v: &[Real; 3], limit: Real) -> Checked {
        self.finite3(field, v)?;
        for (i, x) in v.iter().enumerate() {
            if math::abs(*x) > limit {
                return Err(self.err(
                    &format!("{field}[{i}]"),
                    format!("must be within ±{limit:?}, got {x:?}"),
                ));
            }
        }
        Ok(())
    }
    pub(super) fn within(&self, field: &str, v: Real, lo: Real, hi: Real) -> Checked {
        self.finite(field, v)?;
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(self.err(field, format!("must be in [{lo:?}, {hi:?}], got {v:?}")))
        }
    }
}

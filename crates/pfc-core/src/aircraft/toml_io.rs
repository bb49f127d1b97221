//! Reading and writing an [`AircraftDef`] as TOML (feature `toml`).

use alloc::format;
use alloc::string::{String, ToString};

use super::{AircraftDef, DefinitionError};

impl AircraftDef {
    /// Parse a TOML definition. Omitted fields take their defaults; an unknown field is an error that
    /// names it. The result is not yet validated: call [`AircraftDef::validate`].
    pub fn from_toml_str(text: &str) -> Result<Self, DefinitionError> {
        toml::from_str(text).map_err(|e| {
            let reason = e.message().to_string();
            let path = toml_error_path(text, &e).unwrap_or_else(|| String::from("<toml>"));
            DefinitionError::new(path, reason)
        })
    }

    /// This definition as TOML, which [`AircraftDef::from_toml_str`] reads back to the same value.
    ///
    /// Fails (path `<toml>`, with the serializer's reason) only where TOML cannot hold a value, e.g.
    /// a non-finite number the serializer refuses.
    pub fn to_toml_string(&self) -> Result<String, DefinitionError> {
        toml::to_string(self).map_err(|e| DefinitionError::new("<toml>", e.to_string()))
    }
}

/// The `line N` location of a TOML error, for the error path.
fn toml_error_path(text: &str, e: &toml::de::Error) -> Option<String> {
    let span = e.span()?;
    let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
    Some(format!("line {line}"))
}

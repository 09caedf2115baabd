//! A name that is none of those a setting takes (a coupling function, a renderer, an
//! objective, a column label), for every `FromStr` of a named choice.

/// `got` is none of the names of `what`; `expected` lists them.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{what} `{got}` is none of {expected}")]
pub struct UnknownName {
    pub what: &'static str,
    pub got: String,
    pub expected: String,
}

impl UnknownName {
    pub fn new(what: &'static str, got: &str, expected: impl Into<String>) -> Self {
        UnknownName { what, got: got.to_string(), expected: expected.into() }
    }
}

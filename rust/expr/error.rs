//! The compile error of an expression, positioned in its source.

use std::fmt;

use crate::error::CoreError;

/// A compile error, with the byte offset of the offending character in `source`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    pub source: String,
    pub pos: usize,
    pub message: String,
}

impl ExprError {
    pub(crate) fn new(source: &str, pos: usize, message: String) -> Self {
        ExprError {
            source: source.to_string(),
            pos,
            message,
        }
    }

    /// 1-based character column of the error (what an editor shows).
    pub fn column(&self) -> usize {
        let pos = self.pos.min(self.source.len());
        self.source[..pos].chars().count() + 1
    }

    /// As a core error about `field`.
    pub fn into_core(self, field: &str) -> CoreError {
        CoreError::Invalid {
            field: field.to_string(),
            reason: self.to_string(),
        }
    }
}

/// Longest source quoted whole in a message; a longer one is quoted around the error.
const QUOTE: usize = 120;

impl ExprError {
    /// The source, or for a long one the part around the error (`…` marks the cuts).
    fn excerpt(&self) -> String {
        if self.source.len() <= QUOTE {
            return format!("{:?}", self.source);
        }
        let floor = |mut i: usize| {
            while !self.source.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let pos = self.pos.min(self.source.len());
        let a = floor(pos.saturating_sub(QUOTE / 2));
        let b = floor((pos + QUOTE / 2).min(self.source.len()));
        let pre = if a > 0 { "…" } else { "" };
        let post = if b < self.source.len() { "…" } else { "" };
        format!("{pre}{:?}{post}", &self.source[a..b])
    }
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} at column {} of {}",
            self.message,
            self.column(),
            self.excerpt()
        )
    }
}

impl std::error::Error for ExprError {}

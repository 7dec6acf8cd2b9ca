//! One error type for the whole crate. Every message is one line that names the input (a file, a
//! command-line option, a scene key) and says what is wrong with it; `main` prints it and exits
//! non-zero. Nothing in woven panics on bad input.

use std::fmt::Display;
use std::path::Path;

/// What went wrong, always with the name of the input it concerns.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file that woven reads (scene, mesh, golden manifest) is missing, unreadable or malformed.
    #[error("{path}: {msg}")]
    Input { path: String, msg: String },
    /// A value (option, scene key, parameter) is unknown or out of its range.
    #[error("{what}: {msg}")]
    Invalid { what: String, msg: String },
    /// An output file could not be written; nothing was left behind.
    #[error("cannot write {path}: {msg}")]
    Output { path: String, msg: String },
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn input(path: impl AsRef<Path>, msg: impl Display) -> Self {
        Error::Input {
            path: path.as_ref().display().to_string(),
            msg: one_line(msg),
        }
    }

    pub fn invalid(what: impl Display, msg: impl Display) -> Self {
        Error::Invalid {
            what: what.to_string(),
            msg: one_line(msg),
        }
    }

    pub fn output(path: impl AsRef<Path>, msg: impl Display) -> Self {
        Error::Output {
            path: path.as_ref().display().to_string(),
            msg: one_line(msg),
        }
    }
}

/// Folds a message onto one line: library errors (toml, io) sometimes carry newlines.
fn one_line(msg: impl Display) -> String {
    let s = msg.to_string();
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

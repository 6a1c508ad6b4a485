//! Errors. Input problems are collected (all of them, not only the first) and each names
//! the file, the line, the key and what is allowed; physics failures of one case are data
//! (a status in a result), not errors.

use std::fmt;

/// One problem found in an input.
#[derive(Debug, Clone, PartialEq)]
pub struct InputIssue {
    /// File path, or `--set` for a command-line override.
    pub file: String,
    /// 1-based line of the key in the file, when known.
    pub line: Option<usize>,
    /// Dotted key path (`wing.area`).
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for InputIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: `{}`: {}", self.file, l, self.key, self.message),
            None => write!(f, "{}: `{}`: {}", self.file, self.key, self.message),
        }
    }
}

/// The model's error: problems in an input (an aircraft file's text or an override). Physics
/// that fails for one condition is not an error but an
/// [`analysis::Failure`](crate::analysis::Failure), which a study stores as a case's status.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// One or more problems in an input file or override; nothing was computed.
    #[error("{}", issues_text(.0))]
    Input(Vec<InputIssue>),
}

/// The text of a list of input problems: one a line, then their count when there are several.
pub fn issues_text(issues: &[InputIssue]) -> String {
    let mut s = String::new();
    for (i, issue) in issues.iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        s.push_str(&issue.to_string());
    }
    if issues.len() > 1 {
        s.push_str(&format!(
            "\n({} problems; nothing was computed)",
            issues.len()
        ));
    }
    s
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

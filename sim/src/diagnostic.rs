//! One problem found in a scene file, naming the file, the position or the item.

use std::fmt;

use serde::Serialize;

/// A problem in a scene file. Printed as `file:line:col: item: message`, where the position
/// is given for syntax errors and the item (e.g. `objects[12] "Mug_3"`) for everything else.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Diagnostic {
    /// The file, as the user named it.
    pub file: String,
    /// 1-based line and column, for syntax errors.
    pub line_col: Option<(usize, usize)>,
    /// The item the problem concerns, e.g. `furniture[3] "Fridge_1"`.
    pub item: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.file)?;
        if let Some((line, col)) = self.line_col {
            write!(f, ":{line}:{col}")?;
        }
        if let Some(item) = &self.item {
            write!(f, ": {item}")?;
        }
        write!(f, ": {}", self.message)
    }
}

//! Turning the RON parser's complaints into what a scene author needs: a truncated file is
//! called one, a quoted room type gets the allowed names, and a missing field names the list
//! item (`objects[3]`) instead of a Rust struct.

use crate::scene::RoomType;

/// The file format's names for the structs the parser names.
const STRUCT_NAMES: [(&str, &str); 6] = [
    ("`ItemDesc`", "a furniture or objects item"),
    ("`RoomDesc`", "a room"),
    ("`DoorwayDesc`", "a doorway"),
    ("`LightDesc`", "a light"),
    ("`AgentStartDesc`", "the agent"),
    ("`SceneFile`", "the Scene"),
];

/// The parser's message with the file format's names in place of Rust's.
fn said(code: &ron::Error) -> String {
    STRUCT_NAMES
        .iter()
        .fold(code.to_string(), |m, (rust, ours)| m.replace(rust, ours))
}

/// A RON error on `text` at 1-based (line, column), rephrased for a scene author.
pub fn explain(text: &str, code: &ron::Error, line_col: (usize, usize)) -> String {
    let offset = byte_offset(text, line_col);
    // A complete scene closes every bracket it opens; one that does not was cut short (or lost
    // a bracket, which the same words describe).
    let open = open_brackets(text);
    if open > 0 {
        return format!(
            "the file ends before the scene does ({open} bracket{} still open): is it truncated? \
             (the parser stopped at: {})",
            if open == 1 { "" } else { "s" },
            said(code)
        );
    }
    let item = list_item_at(text, offset);
    match code {
        ron::Error::ExpectedIdentifier if text[offset.min(text.len())..].starts_with('"') => {
            let field = field_before(text, offset);
            if field.as_deref() == Some("room_type") {
                let names: Vec<String> = RoomType::ALL.iter().map(|r| format!("{r:?}")).collect();
                format!(
                    "room_type must be one of {} (a name, without quotes)",
                    names.join(", ")
                )
            } else {
                format!("{}: write this value as a name, without quotes", said(code))
            }
        }
        ron::Error::MissingStructField { field, .. } => match item {
            Some(item) => format!("{item}: missing field `{field}`"),
            None => format!("missing field `{field}`"),
        },
        _ => match item {
            Some(item) => format!("{item}: {}", said(code)),
            None => said(code),
        },
    }
}

/// The byte offset of 1-based (line, column), clamped to the text.
fn byte_offset(text: &str, (line, col): (usize, usize)) -> usize {
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            let chars: usize = l
                .char_indices()
                .nth(col.saturating_sub(1))
                .map_or(l.len(), |(b, _)| b);
            return offset + chars;
        }
        offset += l.len();
    }
    text.len()
}

/// Calls `f(offset, char)` for every character outside strings and `//` comments.
fn code_chars(text: &str, mut f: impl FnMut(usize, char)) {
    let mut in_string = false;
    let mut escaped = false;
    let mut comment = false;
    let mut prev = '\0';
    for (i, c) in text.char_indices() {
        if comment {
            comment = c != '\n';
        } else if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
        } else if c == '"' {
            in_string = true;
        } else if c == '/' && prev == '/' {
            comment = true;
        } else {
            f(i, c);
        }
        prev = c;
    }
}

/// Brackets still open at the end of the text.
fn open_brackets(text: &str) -> usize {
    let mut depth: i64 = 0;
    code_chars(text, |_, c| match c {
        '(' | '[' | '{' => depth += 1,
        ')' | ']' | '}' => depth -= 1,
        _ => {}
    });
    depth.max(0) as usize
}

/// The list items (`objects[3]`, `rooms[1].outline[4]`) that enclose `offset`, if any.
fn list_item_at(text: &str, offset: usize) -> Option<String> {
    // A stack of open brackets: for a list, its field name and how many items it has opened.
    let mut stack: Vec<(char, Option<String>, usize)> = Vec::new();
    let mut word = String::new();
    let mut last_field: Option<String> = None;
    code_chars(&text[..offset.min(text.len())], |_, c| {
        if c.is_alphanumeric() || c == '_' {
            word.push(c);
            return;
        }
        if c == ':' && !word.is_empty() {
            last_field = Some(std::mem::take(&mut word));
            return;
        }
        if !c.is_whitespace() {
            word.clear();
        }
        match c {
            '[' => stack.push(('[', last_field.take(), 0)),
            '(' | '{' => {
                if let Some(top) = stack.last_mut().filter(|t| t.0 == '[') {
                    top.2 += 1;
                }
                stack.push((c, None, 0));
                last_field = None;
            }
            ')' | ']' | '}' => {
                stack.pop();
            }
            ',' => last_field = None,
            _ => {}
        }
    });
    // Every named list with one of its items open, outermost first.
    let path: Vec<String> = stack
        .iter()
        .enumerate()
        .filter(|(k, (b, _, n))| *b == '[' && *n > 0 && k + 1 < stack.len())
        .filter_map(|(_, (_, name, n))| name.as_ref().map(|name| format!("{name}[{}]", n - 1)))
        .collect();
    (!path.is_empty()).then(|| path.join("."))
}

/// The field name just before `offset` (`room_type` in `room_type: "Bathroom"`).
fn field_before(text: &str, offset: usize) -> Option<String> {
    let before = text[..offset.min(text.len())].trim_end();
    let before = before.strip_suffix(':')?.trim_end();
    let start = before
        .rfind(|c: char| !(c.is_alphanumeric() || c == '_'))
        .map_or(0, |i| i + 1);
    Some(before[start..].to_string()).filter(|w| !w.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn list_items_are_named_by_their_place() {
        let text = "Scene(furniture: [(type: \"A\"), (type: \"B\")], objects: [(type: \"C\"), (type: \"D\", position: (1, 2, 3))])";
        let at = text.find("position").unwrap();
        assert_eq!(list_item_at(text, at).as_deref(), Some("objects[1]"));
        let at = text.find("\"B\"").unwrap();
        assert_eq!(list_item_at(text, at).as_deref(), Some("furniture[1]"));
        assert_eq!(list_item_at(text, 3), None);
        assert_eq!(open_brackets("a: [(b: \"(\"), // (\n"), 1);
        assert_eq!(
            field_before("x, room_type: \"Bath", 14).as_deref(),
            Some("room_type")
        );
    }
}

//! Turn serde_json's error position (line, column) into a JSON path such as
//! `obstacles[0].scael`, so a parse error names the field like a validation error does.
//!
//! A small scanner walks the text up to the error position keeping a stack of open
//! objects (with the current key) and arrays (with the current index). If the position is
//! just after a closed container (serde reports errors of internally tagged enums, e.g. a
//! rock's unknown field, at the end of the buffered object) the path of that container is
//! returned.

enum Frame {
    /// An object; `key` is the last key read, `want_key` while a key is expected.
    Object { key: Option<String>, want_key: bool },
    /// An array and the index of the current element.
    Array { index: usize },
}

fn render(stack: &[Frame]) -> String {
    let mut out = String::new();
    for f in stack {
        match f {
            Frame::Object { key: Some(k), .. } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Frame::Object { key: None, .. } => {}
            Frame::Array { index } => {
                out.push('[');
                out.push_str(&index.to_string());
                out.push(']');
            }
        }
    }
    out
}

/// The byte offset of a 1-based (line, column) position, clamped to the text.
fn offset(text: &str, line: usize, column: usize) -> usize {
    let mut start = 0;
    for _ in 1..line.max(1) {
        match text[start..].find('\n') {
            Some(n) => start += n + 1,
            None => return text.len(),
        }
    }
    (start + column).min(text.len())
}

/// The JSON path of the innermost field open at (`line`, `column`) in `text`; empty for
/// the root.
pub fn path_at(text: &str, line: usize, column: usize) -> String {
    let mut end = offset(text, line, column);
    let all = text.as_bytes();
    // An internally tagged enum at the end of an array is reported after the array's `]`:
    // step back onto the element's `}`.
    let last_non_ws = |upto: usize| all[..upto].iter().rposition(|b| !b.is_ascii_whitespace());
    if let Some(k) = last_non_ws(end)
        && all[k] == b']'
        && last_non_ws(k).is_some_and(|j| all[j] == b'}')
    {
        end = k;
    }
    let bytes = &all[..end];
    let mut stack: Vec<Frame> = Vec::new();
    let mut last_closed: Option<String> = None;
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        // serde_json may report a position one token past the end of a buffered object
        // (a comma or whitespace); keep the closed container's path across those.
        if !b.is_ascii_whitespace() && b != b',' {
            last_closed = None;
        }
        match b {
            b'{' => stack.push(Frame::Object {
                key: None,
                want_key: true,
            }),
            b'[' => stack.push(Frame::Array { index: 0 }),
            b'}' | b']' => {
                stack.pop();
                last_closed = Some(render(&stack));
            }
            b',' => match stack.last_mut() {
                Some(Frame::Object { want_key, .. }) => *want_key = true,
                Some(Frame::Array { index }) => *index += 1,
                None => {}
            },
            b':' => {
                if let Some(Frame::Object { want_key, .. }) = stack.last_mut() {
                    *want_key = false;
                }
            }
            b'"' => {
                let start = i + 1;
                let mut j = start;
                while j < bytes.len() && bytes[j] != b'"' {
                    j += if bytes[j] == b'\\' { 2 } else { 1 };
                }
                let s = String::from_utf8_lossy(&bytes[start..j.min(bytes.len())]).into_owned();
                if let Some(Frame::Object {
                    key,
                    want_key: true,
                }) = stack.last_mut()
                {
                    *key = Some(s);
                }
                i = j;
            }
            _ => {}
        }
        i += 1;
    }
    last_closed.unwrap_or_else(|| render(&stack))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths() {
        let t = "{\"a\": [1, {\"b\": 2}], \"c\": 3}";
        // just after `2`
        let col = t.find('2').unwrap() + 1;
        assert_eq!(path_at(t, 1, col), "a[1].b");
        let col = t.find('3').unwrap() + 1;
        assert_eq!(path_at(t, 1, col), "c");
        // just after the inner object closed
        let col = t.find('}').unwrap() + 1;
        assert_eq!(path_at(t, 1, col), "a[1]");
        assert_eq!(path_at("{\n\"x\":\n [0,\n5]}", 4, 1), "x[1]");
        assert_eq!(path_at("", 1, 0), "");
        // one token past a closed object: still that object
        let t = "{\"o\": [{\"a\": 1}, {\"b\": 2}]}";
        let col = t.find(", {").unwrap() + 1;
        assert_eq!(path_at(t, 1, col), "o[0]");
        let col = t.find("}]").unwrap() + 2;
        assert_eq!(path_at(t, 1, col), "o[1]");
    }
}

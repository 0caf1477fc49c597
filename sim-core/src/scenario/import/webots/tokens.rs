//! The tokens of a Webots world file (VRML-like syntax): words, numbers, strings and
//! brackets, each with its line number, for the node-tree parser in `webots.rs`.

use super::super::ParseError;

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok {
    Word(String),
    Num(f64),
    Str(String),
    Open,
    Close,
    OpenList,
    CloseList,
}

pub(super) fn tokenize(file: &str, text: &str) -> Result<Vec<(Tok, usize)>, ParseError> {
    let mut out = Vec::new();
    let b = text.as_bytes();
    let (mut k, mut line) = (0, 1);
    while k < b.len() {
        let c = b[k];
        match c {
            b'\n' => {
                line += 1;
                k += 1;
            }
            b'#' => {
                while k < b.len() && b[k] != b'\n' {
                    k += 1;
                }
            }
            b'{' | b'}' | b'[' | b']' => {
                out.push((
                    match c {
                        b'{' => Tok::Open,
                        b'}' => Tok::Close,
                        b'[' => Tok::OpenList,
                        _ => Tok::CloseList,
                    },
                    line,
                ));
                k += 1;
            }
            b'"' => {
                let start_line = line;
                let mut s = Vec::new();
                k += 1;
                loop {
                    match b.get(k) {
                        None => {
                            return Err(ParseError::new(file, "unterminated string").at(start_line));
                        }
                        Some(b'"') => break,
                        Some(b'\\') if k + 1 < b.len() => {
                            s.push(b[k + 1]);
                            k += 2;
                            continue;
                        }
                        Some(&ch) => {
                            if ch == b'\n' {
                                line += 1;
                            }
                            s.push(ch);
                        }
                    }
                    k += 1;
                }
                k += 1;
                out.push((
                    Tok::Str(String::from_utf8_lossy(&s).into_owned()),
                    start_line,
                ));
            }
            c if c.is_ascii_whitespace() || c == b',' => k += 1,
            _ => {
                let start = k;
                while k < b.len() && !b[k].is_ascii_whitespace() && !b"{}[]\"#,".contains(&b[k]) {
                    k += 1;
                }
                let word = &text[start..k];
                let first = word.as_bytes()[0];
                if first.is_ascii_digit() || first == b'-' || first == b'+' || first == b'.' {
                    let v: f64 = word.parse().map_err(|_| {
                        ParseError::new(file, format!("'{word}' is not a number")).at(line)
                    })?;
                    out.push((Tok::Num(v), line));
                } else {
                    out.push((Tok::Word(word.to_string()), line));
                }
            }
        }
    }
    Ok(out)
}

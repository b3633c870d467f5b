//! From script text to words.
//!
//! The rules are those of LAMMPS/LIGGGHTS input scripts:
//!
//! 1. A line whose last non-blank character is `&` continues on the next line
//!    (the `&` is replaced by a space).
//! 2. `#` starts a comment unless it is inside quotes.
//! 3. `$x` (one character), `${name}` and `$(expression)` outside quotes are
//!    replaced by the variable's value *before* the line is split into words,
//!    so a substituted value may hold several words.
//! 4. Words are separated by blanks; `"..."`, `'...'` and `"""..."""` group
//!    blanks into one word and the quotes are removed.
//!
//! Every word remembers the column where it was written, so errors can point at
//! it even after substitution shifted the text.
//!
//! A line may grow to [`MAX_LINE_CHARS`] characters by substitution: a string
//! variable that doubles itself in a loop would otherwise take all memory (the
//! split keeps about 20 bytes a character).

use crate::error::{InputError, Result, Span};
use std::sync::Arc;

/// The most characters a line may hold after its variables are substituted
/// (64 Mi: LIGGGHTS scripts' lines are thousands at most).
pub const MAX_LINE_CHARS: usize = 1 << 26;

/// One logical line of a script (continuations joined), not yet split.
#[derive(Clone, Debug)]
pub struct RawLine {
    /// File name as given by the user.
    pub file: Arc<str>,
    /// 1-based number of the first physical line.
    pub line: usize,
    /// The text, continuation lines joined by a space.
    pub text: Arc<str>,
}

/// A word of a command line with its location.
#[derive(Clone, Debug)]
pub struct Word {
    /// The word after substitution and quote removal.
    pub text: String,
    /// Where the word was written.
    pub span: Span,
}

/// A parsed command line: the words and the raw line they came from.
#[derive(Clone, Debug)]
pub struct Line {
    /// The line as written.
    pub raw: RawLine,
    /// Words after substitution; the first is the command name.
    pub words: Vec<Word>,
}

impl Word {
    /// The span of `len` characters from char `offset` of the word's text,
    /// where the word was written as is or inside one pair of quotes; else
    /// (a substituted or partly quoted word) the span of the whole word.
    pub fn span_of(&self, offset: usize, len: usize) -> Span {
        inner_span(&self.span, &self.text, offset, len).unwrap_or_else(|| self.span.clone())
    }
}

/// The span of chars `offset..offset + len` of `text`, which was written at
/// `span` as is or inside one pair of quotes (`"`, `'` or `"""`); None when
/// the written form is anything else (a substitution, a partly quoted word).
pub fn inner_span(span: &Span, text: &str, offset: usize, len: usize) -> Option<Span> {
    let written: String = span
        .text
        .chars()
        .skip(span.col.saturating_sub(1))
        .take(span.len)
        .collect();
    let n = text.chars().count();
    let open = if written == text {
        Some(0)
    } else {
        ["\"\"\"", "\"", "'"].iter().find_map(|q| {
            let inner = written.strip_prefix(q)?.strip_suffix(q)?;
            (inner == text).then_some(q.len())
        })
    };
    match open {
        Some(k) if offset <= n => {
            let mut s = span.clone();
            s.col += k + offset;
            s.len = len.min(n - offset).max(1);
            Some(s)
        }
        _ => None,
    }
}

impl RawLine {
    /// Span covering `len` characters from 1-based column `col`.
    pub fn span(&self, col: usize, len: usize) -> Span {
        Span {
            file: self.file.clone(),
            line: self.line,
            col: col.max(1),
            len: len.max(1),
            text: self.text.clone(),
        }
    }

    /// Span of the whole line (used when no word is to blame).
    pub fn whole(&self) -> Span {
        let n = self.text.trim_end().chars().count();
        let lead = self.text.chars().take_while(|c| c.is_whitespace()).count();
        self.span(lead + 1, n.saturating_sub(lead))
    }
}

/// Split script text into logical lines, joining `&` continuations. A last line that
/// continues with `&` is kept without it (a script file goes through [`script_lines`], for
/// which that is an error).
pub fn logical_lines(file: &str, src: &str) -> Vec<RawLine> {
    join_continuations(file, src).0
}

/// The logical lines of a script file: as [`logical_lines`], but a `&` on the last line, which
/// has no line to continue on, is an error at the `&`.
pub fn script_lines(file: &str, src: &str) -> Result<Vec<RawLine>> {
    match join_continuations(file, src) {
        (lines, None) => Ok(lines),
        (_, Some(ampersand)) => Err(InputError::at(
            ampersand,
            "the line continues with '&' but the file ends here: remove the '&' or add the line it continues on",
        )),
    }
}

/// The logical lines of `src`, and the span of the `&` of its last line when that line
/// continues (None when it does not).
fn join_continuations(file: &str, src: &str) -> (Vec<RawLine>, Option<Span>) {
    let file: Arc<str> = file.into();
    let mut out = Vec::new();
    let mut pending: Option<(usize, String)> = None;
    let mut last_ampersand = None;
    // a byte-order mark (editors on Windows write one) is not part of the first command
    let src = src.strip_prefix('\u{feff}').unwrap_or(src);
    for (i, phys) in src.lines().enumerate() {
        let phys = phys.strip_suffix('\r').unwrap_or(phys);
        let trimmed = phys.trim_end();
        let (body, cont) = match trimmed.strip_suffix('&') {
            Some(b) => (b, true),
            None => (phys, false),
        };
        last_ampersand = cont.then(|| Span {
            file: file.clone(),
            line: i + 1,
            col: trimmed.chars().count(),
            len: 1,
            text: phys.into(),
        });
        match pending.as_mut() {
            Some((_, acc)) => {
                acc.push(' ');
                acc.push_str(body);
            }
            None => pending = Some((i + 1, body.to_string())),
        }
        if !cont {
            let (line, text) = pending.take().unwrap_or_default();
            out.push(RawLine {
                file: file.clone(),
                line,
                text: text.into(),
            });
        }
    }
    if let Some((line, text)) = pending {
        out.push(RawLine {
            file,
            line,
            text: text.into(),
        });
    }
    (out, last_ampersand)
}

/// The text of a script file read as `bytes`. Scripts are UTF-8 text: a byte that is not
/// (a Latin-1 `é` in a comment) is an error at its line and column, the line shown with the
/// byte as `\u{fffd}`.
pub fn script_text(file: &str, bytes: Vec<u8>) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        let bad = e.utf8_error();
        not_utf8_error(file, e.as_bytes(), bad.valid_up_to(), bad.error_len())
    })
}

/// The error for `bytes[at..]` not being UTF-8 (`len` bytes, None: cut off by the end).
fn not_utf8_error(file: &str, bytes: &[u8], at: usize, len: Option<usize>) -> InputError {
    const BOM: &[u8] = "\u{feff}".as_bytes();
    let line_start = bytes[..at]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |k| k + 1);
    let line_end = bytes[at..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |k| at + k);
    let mut before = &bytes[line_start..at];
    let mut line = &bytes[line_start..line_end];
    if line_start == 0 {
        before = before.strip_prefix(BOM).unwrap_or(before);
        line = line.strip_prefix(BOM).unwrap_or(line);
    }
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    let text = String::from_utf8_lossy(line);
    // `before` is valid UTF-8: it ends where the first bad byte starts
    let col = String::from_utf8_lossy(before).chars().count() + 1;
    let span = Span {
        file: file.into(),
        line: 1 + bytes[..line_start].iter().filter(|&&b| b == b'\n').count(),
        col,
        len: 1,
        text: text.into(),
    };
    let seq = &bytes[at..at + len.unwrap_or(bytes.len() - at)];
    let hex: Vec<String> = seq.iter().map(|b| format!("0x{b:02X}")).collect();
    let here = match seq.len() {
        1 => format!("the byte {} here is", hex[0]),
        _ => format!("the bytes {} here are", hex.join(" ")),
    };
    let cut_off = match len {
        None => " (or a character cut off by the end of the file)",
        Some(_) => "",
    };
    let what = format!("{here} not UTF-8{cut_off}");
    InputError::at(
        span,
        format!("{file} is not UTF-8 text: {what} (Latin-1 or another 8-bit encoding?): save the file as UTF-8"),
    )
}

/// What a `$` refers to: a variable name or an immediate expression `$(...)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Substitution<'a> {
    /// `$x` or `${name}`.
    Variable(&'a str),
    /// `$(expression)`, evaluated now.
    Expression(&'a str),
}

/// Strip the comment, substitute variables and split into words.
///
/// `subst` is asked for the text of each `$` reference; its error gets the
/// location of the reference.
pub fn parse_line(
    raw: &RawLine,
    subst: &mut dyn FnMut(Substitution<'_>) -> Result<String>,
) -> Result<Line> {
    parse_line_spanned(raw, &mut |s, _| subst(s))
}

/// [`parse_line`] whose `subst` also gets the span of the reference's name or
/// expression text (inside `${...}` or `$(...)`), so an error can point at
/// the exact character of a formula.
pub fn parse_line_spanned(
    raw: &RawLine,
    subst: &mut dyn FnMut(Substitution<'_>, &Span) -> Result<String>,
) -> Result<Line> {
    let chars: Vec<char> = raw.text.chars().collect();
    let mut quote_col = 0;
    // Expanded text with, for each char, the 1-based column it came from.
    let mut text: Vec<char> = Vec::with_capacity(chars.len());
    let mut cols: Vec<usize> = Vec::with_capacity(chars.len());
    // for each char, the last column of what it came from (a whole `${...}` for substituted text)
    let mut ends: Vec<usize> = Vec::with_capacity(chars.len());
    let mut quote: Option<char> = None;
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match quote {
            Some(q) => {
                if c == q {
                    quote = None;
                }
            }
            None => {
                if c == '#' {
                    break;
                }
                if c == '"' || c == '\'' {
                    quote = Some(c);
                    quote_col = i + 1;
                } else if c == '$' {
                    let (sub, end) = substitution_at(raw, &chars, i)?;
                    let name: String = sub.1.clone();
                    // `$x` names start one character after the `$`, `${x}` and `$(x)` two
                    let skip = if end - i == 2 { 1 } else { 2 };
                    let inner = raw.span(i + 1 + skip, name.chars().count());
                    let reference = match sub.0 {
                        SubKind::Var => Substitution::Variable(&name),
                        SubKind::Expr => Substitution::Expression(&name),
                    };
                    let value =
                        subst(reference, &inner).map_err(|e| e.or_at(&raw.span(i + 1, end - i)))?;
                    let grown = text.len() + value.chars().count() + (chars.len() - end);
                    if grown > MAX_LINE_CHARS {
                        return Err(InputError::at(
                            raw.span(i + 1, end - i),
                            format!(
                                "with this value ({} characters) the line would be {grown} characters long, \
                                 more than granroast reads ({MAX_LINE_CHARS}): does a variable grow without end?",
                                value.chars().count()
                            ),
                        ));
                    }
                    for vc in value.chars() {
                        text.push(vc);
                        cols.push(i + 1);
                        ends.push(end);
                    }
                    i = end;
                    continue;
                }
            }
        }
        text.push(c);
        cols.push(i + 1);
        ends.push(i + 1);
        i += 1;
    }
    if let Some(q) = quote {
        return Err(InputError::at(
            raw.span(quote_col, 1),
            format!("unterminated quote: the {q} here has no closing {q}"),
        ));
    }
    let words = split_words(raw, &text, &cols, &ends)?;
    Ok(Line {
        raw: raw.clone(),
        words,
    })
}

enum SubKind {
    Var,
    Expr,
}

/// Parse the reference starting at `chars[i] == '$'`; returns it and the index after it.
fn substitution_at(raw: &RawLine, chars: &[char], i: usize) -> Result<((SubKind, String), usize)> {
    let next = chars.get(i + 1).copied();
    match next {
        Some('{') => {
            let close = chars[i + 2..]
                .iter()
                .position(|&c| c == '}')
                .ok_or_else(|| InputError::at(raw.span(i + 1, 2), "'${' without a closing '}'"))?;
            let name: String = chars[i + 2..i + 2 + close].iter().collect();
            if name.is_empty() {
                return Err(InputError::at(
                    raw.span(i + 1, 3),
                    "empty variable name in '${}'",
                ));
            }
            Ok(((SubKind::Var, name), i + 3 + close))
        }
        Some('(') => {
            let mut depth = 0usize;
            for (k, &c) in chars.iter().enumerate().skip(i + 1) {
                if c == '(' {
                    depth += 1;
                } else if c == ')' {
                    depth -= 1;
                    if depth == 0 {
                        let expr: String = chars[i + 2..k].iter().collect();
                        return Ok(((SubKind::Expr, expr), k + 1));
                    }
                }
            }
            Err(InputError::at(
                raw.span(i + 1, 2),
                "'$(' without a matching ')'",
            ))
        }
        Some(c) if !c.is_whitespace() => Ok(((SubKind::Var, c.to_string()), i + 2)),
        _ => Err(InputError::at(
            raw.span(i + 1, 1),
            "'$' must be followed by a variable name: $x, ${name} or $(expression)",
        )),
    }
}

fn split_words(raw: &RawLine, text: &[char], cols: &[usize], ends: &[usize]) -> Result<Vec<Word>> {
    let mut words = Vec::new();
    let mut i = 0;
    let n = text.len();
    while i < n {
        if text[i].is_whitespace() {
            i += 1;
            continue;
        }
        let start_col = cols[i];
        let mut word = String::new();
        let mut last_col = start_col;
        while i < n && !text[i].is_whitespace() {
            let c = text[i];
            if c == '"' || c == '\'' {
                let triple = c == '"' && i + 2 < n && text[i + 1] == '"' && text[i + 2] == '"';
                let (open_len, close): (usize, &[char]) = if triple {
                    (3, &['"', '"', '"'])
                } else if c == '"' {
                    (1, &['"'])
                } else {
                    (1, &['\''])
                };
                let mut k = i + open_len;
                let end = loop {
                    if k + close.len() > n {
                        return Err(InputError::at(
                            raw.span(cols[i], 1),
                            "unterminated quote: every opening quote needs a closing one",
                        ));
                    }
                    if &text[k..k + close.len()] == close {
                        break k;
                    }
                    k += 1;
                };
                word.extend(&text[i + open_len..end]);
                last_col = ends[end + close.len() - 1];
                i = end + close.len();
            } else {
                word.push(c);
                last_col = ends[i];
                i += 1;
            }
        }
        let len = last_col + 1 - start_col;
        words.push(Word {
            text: word,
            span: raw.span(start_col, len),
        });
    }
    Ok(words)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(src: &str) -> Vec<String> {
        let lines = logical_lines("t", src);
        let mut none = |_s: Substitution<'_>| -> Result<String> { Ok("SUB".into()) };
        parse_line(&lines[0], &mut none)
            .unwrap()
            .words
            .into_iter()
            .map(|w| w.text)
            .collect()
    }

    #[test]
    fn a_line_grown_past_the_limit_by_a_substitution_is_an_error_there() {
        let lines = logical_lines("in.x", "print ${big} done");
        let big = "a".repeat(MAX_LINE_CHARS - 10);
        let mut sub = |_s: Substitution<'_>| -> Result<String> { Ok(big.clone()) };
        let e = parse_line(&lines[0], &mut sub).expect_err("too long");
        let span = e.span.expect("located");
        assert_eq!((span.line, span.col, span.len), (1, 7, 6), "{}", e.message);
        assert!(
            e.message.starts_with(&format!(
                "with this value ({} characters) the line would be {} characters long, more than granroast reads ({MAX_LINE_CHARS})",
                MAX_LINE_CHARS - 10,
                MAX_LINE_CHARS + 1
            )),
            "{}",
            e.message
        );
        // a long value under it: read
        let long = "a".repeat(100_000);
        let mut sub = |_s: Substitution<'_>| -> Result<String> { Ok(long.clone()) };
        let line = parse_line(&lines[0], &mut sub).expect("under the limit");
        assert_eq!(line.words[1].text.len(), 100_000);
    }

    #[test]
    fn comments_quotes_continuation() {
        assert_eq!(words("fix a all  # comment"), ["fix", "a", "all"]);
        assert_eq!(words("print \"a # b\" 'c d'"), ["print", "a # b", "c d"]);
        assert_eq!(words("a b &\n c"), ["a", "b", "c"]);
        assert_eq!(words("x \"\"\"tri ple\"\"\""), ["x", "tri ple"]);
        assert_eq!(words("x ab\"c d\"e"), ["x", "abc de"]);
    }

    #[test]
    fn substitution_forms() {
        let lines = logical_lines("t", "a $x ${long} $(1+2) '$y'");
        let mut seen = Vec::new();
        let mut s = |r: Substitution<'_>| -> Result<String> {
            seen.push(format!("{r:?}"));
            Ok("v w".into())
        };
        let l = parse_line(&lines[0], &mut s).unwrap();
        let texts: Vec<_> = l.words.iter().map(|w| w.text.as_str()).collect();
        assert_eq!(texts, ["a", "v", "w", "v", "w", "v", "w", "$y"]);
        assert_eq!(seen.len(), 3);
        // the words of a substitution point at the '$'
        assert_eq!(l.words[1].span.col, 3);
        assert_eq!(l.words[3].span.col, 6);
    }

    #[test]
    fn columns_are_one_based() {
        let lines = logical_lines("t", "  units   si");
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        let l = parse_line(&lines[0], &mut s).unwrap();
        assert_eq!(l.words[0].span.col, 3);
        assert_eq!(l.words[1].span.col, 11);
        assert_eq!(l.words[1].span.len, 2);
    }

    #[test]
    fn a_byte_order_mark_is_not_part_of_the_first_command() {
        assert_eq!(words("\u{feff}units si"), ["units", "si"]);
        let lines = logical_lines("t", "\u{feff}units si");
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        assert_eq!(parse_line(&lines[0], &mut s).unwrap().words[0].span.col, 1);
    }

    #[test]
    fn a_last_line_that_continues_is_an_error_at_its_ampersand() {
        let e = script_lines("in.x", "print a\nprint \"end\" &  \r\n").unwrap_err();
        let span = e.span.expect("located");
        assert_eq!((span.line, span.col, span.len), (2, 13, 1));
        assert_eq!(&*span.text, "print \"end\" &  ");
        assert!(e
            .message
            .contains("continues with '&' but the file ends here"));
        // also after other continuation lines, and on a first line after a byte-order mark
        let span = script_lines("f", "a &\n b &\n  c&")
            .unwrap_err()
            .span
            .unwrap();
        assert_eq!((span.line, span.col, &*span.text), (3, 4, "  c&"));
        let span = script_lines("f", "\u{feff}a &").unwrap_err().span.unwrap();
        assert_eq!((span.line, span.col), (1, 3));
        // a continuation onto a last line (even an empty one) is fine
        assert_eq!(script_lines("f", "a &\nb").unwrap().len(), 1);
        assert_eq!(&*script_lines("f", "a &\n\n").unwrap()[0].text, "a  ");
    }

    #[test]
    fn bytes_that_are_not_utf8_are_an_error_at_their_column() {
        let e = script_text(
            "in.x",
            b"units si\r\n# caf\xe9 au lait\r\nprint ok\n".to_vec(),
        )
        .unwrap_err();
        let span = e.span.clone().expect("located");
        assert_eq!((span.line, span.col, span.len), (2, 6, 1));
        assert_eq!(&*span.text, "# caf\u{fffd} au lait");
        assert!(
            e.message
                .starts_with("in.x is not UTF-8 text: the byte 0xE9 here is not UTF-8"),
            "{}",
            e.message
        );
        assert!(
            e.to_string()
                .ends_with("\n  # caf\u{fffd} au lait\n       ^"),
            "{e}"
        );
        // columns count characters, a byte-order mark does not count; a cut-off character
        let span = script_text("f", b"\xef\xbb\xbf\xc3\xa9t\xff".to_vec())
            .unwrap_err()
            .span
            .unwrap();
        assert_eq!(
            (span.line, span.col, &*span.text),
            (1, 3, "\u{e9}t\u{fffd}")
        );
        let e = script_text("f", b"ok\n\xe2\x82".to_vec()).unwrap_err();
        assert!(e.message.contains("the bytes 0xE2 0x82 here are not UTF-8 (or a character cut off by the end of the file)"), "{}", e.message);
        assert_eq!(e.span.unwrap().line, 2);
        assert_eq!(script_text("f", "caf\u{e9}".into()).unwrap(), "caf\u{e9}");
    }

    #[test]
    fn unterminated_quote_is_an_error() {
        let lines = logical_lines("t", "print \"abc");
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        assert!(parse_line(&lines[0], &mut s).is_err());
    }
}

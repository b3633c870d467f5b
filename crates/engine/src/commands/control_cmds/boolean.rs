//! The Boolean of `if` and `elif` (LAMMPS `Variable::evaluate_boolean`).
//!
//! The text has been substituted already (`${a} > 3` reads `5 > 3`). Grammar, lowest
//! precedence first, every binary level left-associative (the precedence of LAMMPS, the
//! same as that of equal-style formulas in [`crate::script::expr`]):
//!
//! ```text
//! or      := and  { "||" and }
//! and     := eq   { "&&" eq }
//! eq      := rel  { ("==" | "!=") rel }
//! rel     := not  { ("<" | "<=" | ">" | ">=") not }
//! not     := "!" not | operand
//! operand := "(" or ")" | number | word
//! number  := ("-" | "." | digit) { digit | "." } [ ("e" | "E") ["+" | "-"] { digit } ]
//! word    := letter { letter | digit | "_" }
//! ```
//!
//! Operators give 1 or 0; `&&`, `||` and `!` take any non-zero number as true, and the
//! whole is true when its value is not 0. A word is a string: `==` and `!=` compare two
//! words character by character (as current LAMMPS does; LIGGGHTS 3.8.0 knows numbers
//! only), every other use of a word is an error, and so is comparing a word with a number.
//! There is no arithmetic (`$a + 1 > 3` is an error, as in LAMMPS): `$(...)` computes
//! a value before the comparison.
//!
//! This is not the formula evaluator of equal-style variables: there a name is a thermo
//! keyword or a reference (`step`, `v_a`), here a word is text to compare (`${mode} ==
//! restart`), and the formula evaluator has no strings.

/// An error at chars `offset..offset + len` of the Boolean text.
#[derive(Debug, PartialEq)]
pub struct BoolError {
    /// 0-based char offset.
    pub offset: usize,
    /// Length in chars (at least 1 when shown).
    pub len: usize,
    /// What is wrong.
    pub message: String,
}

/// A value: a number or a word.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    Number(f64),
    Word(String),
}

/// Where a value came from (chars), for errors about it.
type At = (usize, usize);

/// Evaluate `text`: true when its value is a number other than 0.
pub fn evaluate(text: &str) -> Result<bool, BoolError> {
    let chars: Vec<char> = text.chars().collect();
    let mut p = Parser { s: &chars, pos: 0 };
    p.skip_blanks();
    if p.pos == chars.len() {
        return Err(err(
            0,
            1,
            "empty Boolean: expected a comparison such as \"${a} > 3\"",
        ));
    }
    let (v, at) = p.or(0)?;
    p.skip_blanks();
    if p.pos < chars.len() {
        let c = chars[p.pos];
        let msg = if c == ')' {
            "')' without a matching '('".to_string()
        } else if "+*/%^".contains(c) || (c == '-' && p.pos > 0) {
            format!("'{c}': a Boolean has no arithmetic (only == != < <= > >= && || !): compute the value with $(...) first")
        } else {
            format!("expected an operator (== != < <= > >= && ||) here, found '{c}'")
        };
        return Err(err(p.pos, 1, msg));
    }
    Ok(number(&v, at, "the Boolean")? != 0.0)
}

fn err(offset: usize, len: usize, message: impl Into<String>) -> BoolError {
    BoolError {
        offset,
        len,
        message: message.into(),
    }
}

/// The number of `v`, or an error: a word is not true or false.
fn number(v: &Value, at: At, role: &str) -> Result<f64, BoolError> {
    match v {
        Value::Number(x) => Ok(*x),
        Value::Word(w) => Err(err(
            at.0,
            at.1,
            format!("'{w}' is a word, not a number, and cannot be {role}: words can only be compared with == or != to other words"),
        )),
    }
}

/// Most levels of parentheses and `!` inside one another.
const MAX_DEPTH: usize = 100;

struct Parser<'a> {
    s: &'a [char],
    pos: usize,
}

impl Parser<'_> {
    fn skip_blanks(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos].is_whitespace() {
            self.pos += 1;
        }
    }

    /// The operator at the current position among `ops` (longest first), consumed.
    fn operator(&mut self, ops: &[&'static str]) -> Option<(&'static str, usize)> {
        self.skip_blanks();
        for op in ops {
            let n = op.chars().count();
            // the longer operators come first: `<` does not take the `<` of `<=`
            if self.pos + n <= self.s.len()
                && self.s[self.pos..self.pos + n]
                    .iter()
                    .copied()
                    .eq(op.chars())
            {
                let start = self.pos;
                self.pos += n;
                return Some((op, start));
            }
        }
        None
    }

    fn or(&mut self, depth: usize) -> Result<(Value, At), BoolError> {
        let (mut v, mut at) = self.and(depth)?;
        while self.operator(&["||"]).is_some() {
            let (r, rat) = self.and(depth)?;
            let a = number(&v, at, "an operand of ||")? != 0.0;
            let b = number(&r, rat, "an operand of ||")? != 0.0;
            v = truth(a || b);
            at = (at.0, rat.0 + rat.1 - at.0);
        }
        Ok((v, at))
    }

    fn and(&mut self, depth: usize) -> Result<(Value, At), BoolError> {
        let (mut v, mut at) = self.eq(depth)?;
        while self.operator(&["&&"]).is_some() {
            let (r, rat) = self.eq(depth)?;
            let a = number(&v, at, "an operand of &&")? != 0.0;
            let b = number(&r, rat, "an operand of &&")? != 0.0;
            v = truth(a && b);
            at = (at.0, rat.0 + rat.1 - at.0);
        }
        Ok((v, at))
    }

    fn eq(&mut self, depth: usize) -> Result<(Value, At), BoolError> {
        let (mut v, mut at) = self.rel(depth)?;
        while let Some((op, op_at)) = self.operator(&["==", "!="]) {
            let (r, rat) = self.rel(depth)?;
            let same = match (&v, &r) {
                (Value::Number(a), Value::Number(b)) => a == b,
                (Value::Word(a), Value::Word(b)) => a == b,
                _ => {
                    return Err(err(
                        op_at,
                        2,
                        format!("{op} compares a word with a number: both sides must be numbers or both words"),
                    ))
                }
            };
            v = truth(if op == "==" { same } else { !same });
            at = (at.0, rat.0 + rat.1 - at.0);
        }
        Ok((v, at))
    }

    fn rel(&mut self, depth: usize) -> Result<(Value, At), BoolError> {
        let (mut v, mut at) = self.not(depth)?;
        while let Some((op, _)) = self.operator(&["<=", ">=", "<", ">"]) {
            let (r, rat) = self.not(depth)?;
            let role = format!("an operand of {op}");
            let a = number(&v, at, &role)?;
            let b = number(&r, rat, &role)?;
            v = truth(match op {
                "<" => a < b,
                "<=" => a <= b,
                ">" => a > b,
                _ => a >= b,
            });
            at = (at.0, rat.0 + rat.1 - at.0);
        }
        Ok((v, at))
    }

    fn not(&mut self, depth: usize) -> Result<(Value, At), BoolError> {
        if depth > MAX_DEPTH {
            return Err(err(
                self.pos,
                1,
                format!("the Boolean is nested too deeply (more than {MAX_DEPTH} levels of parentheses and !)"),
            ));
        }
        self.skip_blanks();
        // `!` but not `!=`
        if self.s.get(self.pos) == Some(&'!') && self.s.get(self.pos + 1) != Some(&'=') {
            let start = self.pos;
            self.pos += 1;
            let (v, at) = self.not(depth + 1)?;
            let x = number(&v, at, "an operand of !")?;
            return Ok((truth(x == 0.0), (start, at.0 + at.1 - start)));
        }
        self.operand(depth)
    }

    fn operand(&mut self, depth: usize) -> Result<(Value, At), BoolError> {
        self.skip_blanks();
        let start = self.pos;
        let Some(&c) = self.s.get(start) else {
            return Err(err(start, 1, "missing operand at the end of the Boolean"));
        };
        if c == '(' {
            self.pos += 1;
            let (v, _) = self.or(depth + 1)?;
            self.skip_blanks();
            if self.s.get(self.pos) != Some(&')') {
                return Err(err(start, 1, "'(' without a matching ')'"));
            }
            self.pos += 1;
            return Ok((v, (start, self.pos - start)));
        }
        if c.is_ascii_digit() || c == '.' || c == '-' {
            let mut i = start + 1;
            while i < self.s.len() && (self.s[i].is_ascii_digit() || self.s[i] == '.') {
                i += 1;
            }
            if i < self.s.len() && (self.s[i] == 'e' || self.s[i] == 'E') {
                i += 1;
                if i < self.s.len() && (self.s[i] == '+' || self.s[i] == '-') {
                    i += 1;
                }
                while i < self.s.len() && self.s[i].is_ascii_digit() {
                    i += 1;
                }
            }
            let text: String = self.s[start..i].iter().collect();
            self.pos = i;
            return match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok((Value::Number(x), (start, i - start))),
                Ok(_) => Err(err(
                    start,
                    i - start,
                    format!("the number {text} is too large"),
                )),
                Err(_) => Err(err(start, i - start, format!("'{text}' is not a number"))),
            };
        }
        if c.is_alphabetic() {
            let mut i = start + 1;
            while i < self.s.len() && (self.s[i].is_alphanumeric() || self.s[i] == '_') {
                i += 1;
            }
            self.pos = i;
            let w: String = self.s[start..i].iter().collect();
            return Ok((Value::Word(w), (start, i - start)));
        }
        let msg = match c {
            ')' => "')' without an operand before it".to_string(),
            '"' | '\'' => format!("unexpected quote {c}: the Boolean is one word, quote it as a whole"),
            _ if "=<>&|".contains(c) => format!("missing operand before '{c}'"),
            _ => format!("'{c}' cannot start an operand: expected a number, a word (letters, digits and _), '(' or '!'"),
        };
        Err(err(start, 1, msg))
    }
}

fn truth(b: bool) -> Value {
    Value::Number(if b { 1.0 } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_precedence() {
        for (text, want) in [
            ("5 > 3", true),
            ("5 > 3 == 0", false),
            ("1 < 2 == 1", true),
            ("-1 < 0", true),
            ("1.5e0 <= 2 && !0", true),
            ("(1 > 2) || (3 == 3)", true),
            ("0 || 0 && 1", false),
            ("1 || 0 && 0", true),
            ("!1 == 0", true),
            ("!!2", true),
            ("2.5 != 2.5", false),
            (".5 >= 0.5", true),
            ("1e-3 > 0", true),
            ("0", false),
            ("-0.0", false),
            ("3", true),
            ("(((1)))", true),
        ] {
            assert_eq!(evaluate(text), Ok(want), "{text}");
        }
    }

    #[test]
    fn words_compare_with_eq_and_ne() {
        assert_eq!(evaluate("abc == abc"), Ok(true));
        assert_eq!(evaluate("abc == abd"), Ok(false));
        assert_eq!(evaluate("abc != abd && 1"), Ok(true));
        assert_eq!(evaluate("run_2 == run_2"), Ok(true));
        let e = evaluate("abc == 3").unwrap_err();
        assert_eq!((e.offset, e.len), (4, 2));
        assert!(e.message.contains("word with a number"), "{}", e.message);
        let e = evaluate("abc < abd").unwrap_err();
        assert_eq!(e.offset, 0);
        assert!(e.message.contains("'abc' is a word"), "{}", e.message);
        assert!(evaluate("abc").is_err());
        assert!(evaluate("!abc").is_err());
    }

    #[test]
    fn syntax_errors_point_at_their_character() {
        for (text, offset) in [
            ("", 0),
            ("5 >", 3),
            ("5 + 1 > 3", 2),
            ("5 3", 2),
            ("(1 > 2", 0),
            ("1 > 2)", 5),
            ("1 = 1", 2),
            ("1 & 1", 2),
            ("1..2 > 0", 0),
            ("- 5 > 0", 0),
            ("dump.txt == a", 4),
            ("== 1", 0),
            ("1e400 > 0", 0),
        ] {
            let e = evaluate(text).unwrap_err();
            assert_eq!(e.offset, offset, "{text}: {}", e.message);
        }
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let deep = format!("{}1{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(evaluate(&deep)
            .unwrap_err()
            .message
            .contains("nested too deeply"));
        assert!(evaluate(&"!".repeat(10_000)).is_err());
    }
}

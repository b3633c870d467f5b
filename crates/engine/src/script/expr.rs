//! Equal-style variable formulas (`variable NAME equal FORMULA`), as LAMMPS/LIGGGHTS read them.
//!
//! A formula is parsed once into an [`Expr`] and evaluated as often as needed; names are looked
//! up through an [`ExprContext`] at every evaluation. Grammar, lowest precedence first (every
//! binary level is left-associative, exactly as in LAMMPS `Variable::evaluate`):
//!
//! ```text
//! expr    := and   { ("||" | "|^") and }         logical or / xor     -> 1.0 or 0.0
//! and     := eq    { "&&" eq }
//! eq      := cmp   { ("==" | "!=") cmp }
//! cmp     := add   { ("<" | "<=" | ">" | ">=") add }
//! add     := mul   { ("+" | "-") mul }
//! mul     := pow   { ("*" | "/" | "%") pow }       % is C fmod
//! pow     := unary { "^" unary }                   LEFT-assoc: 2^3^2 = (2^3)^2 = 64
//! unary   := ("-" | "!") unary | primary           binds tighter than ^: -2^2 = (-2)^2 = 4
//! primary := number | "(" expr ")" | name | name "(" args ")"
//! name    := letter { letter | digit | "_" } { "[" digits "]" }    e.g. v_a, c_ID[2], f_ID[1][3]
//! ```
//!
//! Numbers: `1`, `1.5`, `.5`, `1e-5`, `2.5E+3`. Constants: `PI`, `true`/`yes`/`on` (1) and
//! `false`/`no`/`off` (0). Every other name goes to [`ExprContext::value`] (thermo keywords,
//! `v_`, `c_`, `f_` references; brackets are part of the name; `version` too).
//! Math functions: `sqrt exp ln log abs sin cos tan asin acos atan floor ceil round` (one
//! argument), `atan2(y,x)`, `min(a,b,..)` and `max(a,b,..)` (two or more). Any other call, and
//! `min`/`max` with a single argument (the LAMMPS special function over a vector, `max(c_ID)`),
//! goes to [`ExprContext::group_function`] with its raw, trimmed, comma-separated arguments
//! (top-level commas only, so nested calls stay whole). Whitespace may appear between tokens.
//!
//! As in LAMMPS: `round` rounds halves up (`round(-2.5) = -2`), `log` is base 10 and `ln`
//! natural, `&&`/`||` evaluate both sides, and domain errors are errors, never NaN: divide or
//! modulo by 0, sqrt of a negative, ln/log of <= 0, asin/acos outside [-1,1], 0 to a negative
//! power and a negative base to a non-integer power. `x^0` is 1 as in current LAMMPS (LIGGGHTS
//! 3.x stops with "Power by 0"). Unary `+` is a syntax error, as in LAMMPS.
//!
//! Every value is a finite number, unlike LAMMPS (which goes on with inf and NaN): a number
//! written too large (`1e400`), an operation or function whose result overflows (`1e308*10`,
//! `10^400`, `exp(1000)`) and a name or group function whose value is not finite are errors.
//!
//! A formula is parsed into a postfix program (operands before their operation), so evaluating,
//! copying and dropping it never recurse, however long the formula: `1+1+...+1` with a million
//! terms is a loop. Parsing recurses once per level of parentheses, unary operator and function
//! call, at most [`MAX_DEPTH`] deep; parentheses nested deeper, even inside the raw arguments
//! of a group function (which the context may parse again), are a syntax error.
//!
//! Errors carry the char offset and length of the offending token: syntax errors come from
//! [`Expr::parse`] (unknown character, bad number or `[index]`, missing operand or `)`, trailing
//! text, wrong argument count: the whole call, nesting deeper than [`MAX_DEPTH`]), the rest from
//! [`Expr::eval`] (context errors at the name, domain errors and overflow at the operator or
//! function name).

use std::fmt;

/// What the evaluator asks its caller for.
pub trait ExprContext {
    /// Value of a name that is not a number, constant or function: thermo keywords such as
    /// `step`, `time`, `dt`, `atoms`, `ke`, `vol`, `cpu`, and references `v_name`, `c_ID`,
    /// `c_ID[2]`, `f_ID`, `f_ID[3]` (the whole token including the brackets is passed).
    /// Err(message) if unknown.
    fn value(&mut self, name: &str) -> Result<f64, String>;
    /// Group/region functions such as `count(all)`, `mass(group)`, `xcm(group,dim)`: func name
    /// and the raw comma-separated argument strings, trimmed.
    fn group_function(&mut self, func: &str, args: &[&str]) -> Result<f64, String>;
}

/// An error with the position (char offset, 0-based, and length in chars) inside the formula.
#[derive(Clone, Debug, PartialEq)]
pub struct ExprError {
    /// 0-based char offset of the offending token in the formula.
    pub offset: usize,
    /// Its length in chars (0 at the end of the formula).
    pub len: usize,
    /// What went wrong, in LAMMPS wording where LAMMPS has one.
    pub message: String,
}

impl ExprError {
    fn new(offset: usize, len: usize, message: impl Into<String>) -> Self {
        let message = message.into();
        ExprError {
            offset,
            len,
            message,
        }
    }

    /// A line of spaces and carets to print under the formula text (at least one caret).
    pub fn caret_line(&self) -> String {
        format!("{}{}", " ".repeat(self.offset), "^".repeat(self.len.max(1)))
    }
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at character {})", self.message, self.offset + 1)
    }
}

impl std::error::Error for ExprError {}

/// A parsed formula (parse once, evaluate many times): a postfix program, run by [`Expr::eval`]
/// with a stack of numbers.
#[derive(Clone, Debug)]
pub struct Expr {
    ops: Vec<Op>,
    /// Most numbers on the stack at once while the program runs.
    stack_need: usize,
}

impl Expr {
    /// Parse a formula; syntax errors are reported here, value and domain errors by `eval`.
    pub fn parse(src: &str) -> Result<Expr, ExprError> {
        let chars: Vec<char> = src.chars().collect();
        check_nesting(&chars)?;
        let mut p = Parser {
            s: &chars,
            pos: 0,
            end: chars.len(),
            depth: 0,
            code: Program::default(),
        };
        p.formula()?;
        Ok(Expr {
            ops: p.code.ops,
            stack_need: p.code.most,
        })
    }

    /// Evaluate against `ctx`; every name and group function is looked up again.
    pub fn eval(&self, ctx: &mut dyn ExprContext) -> Result<f64, ExprError> {
        // the stack lives on the machine stack for usual formulas: no allocation
        const ON_STACK: usize = 32;
        if self.stack_need <= ON_STACK {
            run(&self.ops, &mut [0.0; ON_STACK], ctx)
        } else {
            run(&self.ops, &mut vec![0.0; self.stack_need], ctx)
        }
    }
}

/// Parse and evaluate in one go.
pub fn evaluate(src: &str, ctx: &mut dyn ExprContext) -> Result<f64, ExprError> {
    Expr::parse(src)?.eval(ctx)
}

/// (offset, len) in chars.
type Span = (usize, usize);

/// Most levels of parentheses, unary operators and function calls inside one another.
pub const MAX_DEPTH: usize = 100;
const ONE_CHAR_OPS: &str = "+-*/%^<>";

/// The error for a formula nested deeper than [`MAX_DEPTH`], at chars `at`.
fn too_deep(at: Span) -> ExprError {
    let msg = format!("Variable formula is nested too deeply (more than {MAX_DEPTH} levels of parentheses, unary operators and function calls)");
    ExprError::new(at.0, at.1, msg)
}

/// Parentheses nested deeper than [`MAX_DEPTH`] anywhere in the text, also where the parser
/// does not look (the raw arguments of group functions), are an error at the first `(` too many.
fn check_nesting(chars: &[char]) -> Result<(), ExprError> {
    let mut depth = 0usize;
    for (i, &c) in chars.iter().enumerate() {
        match c {
            '(' => depth += 1,
            ')' => depth = depth.saturating_sub(1),
            _ => {}
        }
        if depth > MAX_DEPTH {
            return Err(too_deep((i, 1)));
        }
    }
    Ok(())
}

/// Precedence level of a binary operator (1 lowest); all levels are left-associative.
fn level(op: &str) -> u8 {
    match op {
        "||" | "|^" => 1,
        "&&" => 2,
        "==" | "!=" => 3,
        "<" | "<=" | ">" | ">=" => 4,
        "+" | "-" => 5,
        "*" | "/" | "%" => 6,
        _ => 7, // "^"
    }
}

/// The math functions evaluated here, with their argument counts (min, max).
const MATH_FUNCTIONS: &[(&str, usize, usize)] = &[
    ("sqrt", 1, 1),
    ("exp", 1, 1),
    ("ln", 1, 1),
    ("log", 1, 1),
    ("abs", 1, 1),
    ("sin", 1, 1),
    ("cos", 1, 1),
    ("tan", 1, 1),
    ("asin", 1, 1),
    ("acos", 1, 1),
    ("atan", 1, 1),
    ("floor", 1, 1),
    ("ceil", 1, 1),
    ("round", 1, 1),
    ("atan2", 2, 2),
    ("min", 2, usize::MAX),
    ("max", 2, usize::MAX),
];

/// The math function `name` (its static name and argument counts); None: not one of them.
fn math_function(name: &str) -> Option<(&'static str, usize, usize)> {
    MATH_FUNCTIONS.iter().copied().find(|(n, _, _)| *n == name)
}

fn constant(name: &str) -> Option<f64> {
    match name {
        "PI" => Some(std::f64::consts::PI),
        "true" | "yes" | "on" => Some(1.0),
        "false" | "no" | "off" => Some(0.0),
        _ => None,
    }
}

/// One operation of a formula's postfix program.
#[derive(Clone, Debug)]
enum Op {
    /// Push a number.
    Num(f64),
    /// Push the value of a name (thermo keyword, reference).
    Name(String, Span),
    /// Negate the top number.
    Neg,
    /// Replace the top number by 1 if it is 0, else by 0.
    Not,
    /// Replace the two top numbers `x y` by `x op y`.
    Bin(&'static str, Span),
    /// Replace the `n` top numbers by the math function of them.
    Math(&'static str, Span, usize),
    /// Push the value of a group or special function of raw arguments.
    Group(String, Span, Vec<String>),
}

impl Op {
    /// How many numbers the operation adds to the stack (negative: takes away).
    fn stack_change(&self) -> isize {
        match self {
            Op::Num(_) | Op::Name(..) | Op::Group(..) => 1,
            Op::Neg | Op::Not => 0,
            Op::Bin(..) => -1,
            Op::Math(_, _, n) => 1 - *n as isize,
        }
    }
}

/// The program being written by the parser, and how deep its stack gets.
#[derive(Default)]
struct Program {
    ops: Vec<Op>,
    height: usize,
    most: usize,
}

impl Program {
    fn push(&mut self, op: Op) {
        self.height = self.height.saturating_add_signed(op.stack_change());
        self.most = self.most.max(self.height);
        self.ops.push(op);
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    /// Identifier; the flag says it carries `[..]` (and so cannot be a function).
    Ident(String, bool),
    LParen,
    RParen,
    Comma,
    Not,
    Op(&'static str),
    End,
}

/// Recursive-descent parser over `s[pos..end]` that writes the postfix program (a function's
/// arguments are parsed by narrowing `end`, so offsets are always those of the whole formula).
struct Parser<'a> {
    s: &'a [char],
    pos: usize,
    end: usize,
    depth: usize,
    code: Program,
}

impl Parser<'_> {
    fn at(&self, i: usize) -> char {
        if i < self.end {
            self.s[i]
        } else {
            '\0'
        }
    }

    fn text(&self, a: usize, b: usize) -> String {
        self.s[a..b].iter().collect()
    }

    /// The next token after `pos` (not consumed) with its start and end.
    fn lex(&self) -> Result<(Tok, usize, usize), ExprError> {
        let mut i = self.pos;
        while i < self.end && self.s[i].is_whitespace() {
            i += 1;
        }
        let start = i;
        let c = self.at(i);
        if i >= self.end {
            return Ok((Tok::End, i, i));
        } else if c.is_ascii_digit() || c == '.' {
            return self.number(start);
        } else if c.is_ascii_alphabetic() {
            return self.identifier(start);
        }
        let next = self.at(i + 1);
        let op = match (c, next) {
            ('=', '=') => Some("=="),
            ('!', '=') => Some("!="),
            ('<', '=') => Some("<="),
            ('>', '=') => Some(">="),
            ('&', '&') => Some("&&"),
            ('|', '|') => Some("||"),
            ('|', '^') => Some("|^"),
            _ => ONE_CHAR_OPS.find(c).map(|k| &ONE_CHAR_OPS[k..k + 1]),
        };
        let tok = match (op, c) {
            (Some(op), _) => Tok::Op(op),
            (_, '(') => Tok::LParen,
            (_, ')') => Tok::RParen,
            (_, ',') => Tok::Comma,
            (_, '!') => Tok::Not,
            (_, '=' | '&' | '|') => {
                let msg = format!("Invalid operator '{c}' in variable formula (use '{c}{c}')");
                return Err(ExprError::new(start, 1, msg));
            }
            _ => {
                let msg = format!("Invalid character '{c}' in variable formula");
                return Err(ExprError::new(start, 1, msg));
            }
        };
        let len = op.map_or(1, str::len);
        Ok((tok, start, start + len))
    }

    /// The number starting at `start`: digits and dots, then maybe an exponent.
    fn number(&self, start: usize) -> Result<(Tok, usize, usize), ExprError> {
        let mut i = start;
        while self.at(i).is_ascii_digit() || self.at(i) == '.' {
            i += 1;
        }
        if matches!(self.at(i), 'e' | 'E') {
            i += 1;
            if matches!(self.at(i), '+' | '-') {
                i += 1;
            }
            while self.at(i).is_ascii_digit() {
                i += 1;
            }
        }
        let text = self.text(start, i);
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok((Tok::Num(v), start, i)),
            Ok(_) => Err(ExprError::new(
                start,
                i - start,
                format!("Number {text} is too large in variable formula ({LARGEST})"),
            )),
            Err(_) => Err(ExprError::new(
                start,
                i - start,
                format!("Invalid number '{text}' in variable formula"),
            )),
        }
    }

    /// The identifier starting at `start`, with its `[index]` brackets.
    fn identifier(&self, start: usize) -> Result<(Tok, usize, usize), ExprError> {
        let mut i = start;
        while self.at(i).is_ascii_alphanumeric() || self.at(i) == '_' {
            i += 1;
        }
        let mut bracketed = false;
        while self.at(i) == '[' {
            let open = i;
            i += 1;
            while self.at(i).is_ascii_digit() {
                i += 1;
            }
            if self.at(i) != ']' || i == open + 1 {
                let len = i - open + usize::from(i < self.end);
                return Err(ExprError::new(
                    open,
                    len,
                    "Invalid index in brackets in variable formula",
                ));
            }
            i += 1;
            bracketed = true;
        }
        Ok((Tok::Ident(self.text(start, i), bracketed), start, i))
    }

    /// A whole (sub)formula: an expression followed by the end of the text.
    fn formula(&mut self) -> Result<(), ExprError> {
        self.binary(1)?;
        let (tok, a, b) = self.lex()?;
        if tok == Tok::End {
            return Ok(());
        }
        let msg = format!("Unexpected '{}' in variable formula", self.text(a, b));
        Err(ExprError::new(a, b - a, msg))
    }

    /// Operands joined by the operators of level `lvl` or above; each operator is written
    /// after its right operand, so a chain of any length is a flat run of operations.
    fn binary(&mut self, lvl: u8) -> Result<(), ExprError> {
        if lvl > 7 {
            return self.unary();
        }
        self.binary(lvl + 1)?;
        loop {
            match self.lex()? {
                (Tok::Op(op), a, b) if level(op) == lvl => {
                    self.pos = b;
                    self.binary(lvl + 1)?;
                    self.code.push(Op::Bin(op, (a, b - a)));
                }
                _ => return Ok(()),
            }
        }
    }

    fn unary(&mut self) -> Result<(), ExprError> {
        let (tok, a, b) = self.lex()?;
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(too_deep((a, b - a)));
        }
        match tok {
            Tok::Op("-") => {
                self.pos = b;
                self.unary()?;
                self.code.push(Op::Neg);
            }
            Tok::Not => {
                self.pos = b;
                self.unary()?;
                self.code.push(Op::Not);
            }
            _ => self.primary()?,
        }
        self.depth -= 1;
        Ok(())
    }

    fn primary(&mut self) -> Result<(), ExprError> {
        let (tok, a, b) = self.lex()?;
        match tok {
            Tok::Num(v) => {
                self.pos = b;
                self.code.push(Op::Num(v));
                Ok(())
            }
            Tok::LParen => {
                self.pos = b;
                self.binary(1)?;
                let (tok, c, d) = self.lex()?;
                if tok != Tok::RParen {
                    return Err(ExprError::new(c, d - c, "Missing ')' in variable formula"));
                }
                self.pos = d;
                Ok(())
            }
            Tok::Ident(name, bracketed) => {
                self.pos = b;
                if !bracketed {
                    if let (Tok::LParen, _, d) = self.lex()? {
                        self.pos = d;
                        return self.call(name, (a, b - a));
                    }
                }
                self.code.push(match constant(&name) {
                    Some(v) => Op::Num(v),
                    None => Op::Name(name, (a, b - a)),
                });
                Ok(())
            }
            _ => Err(ExprError::new(
                a,
                b - a,
                "Missing operand in variable formula",
            )),
        }
    }

    /// The arguments of a call, `pos` just after its `(`: the (start, end) of each, split at
    /// top-level commas, and the offset of the closing `)` (the call's `pos` is not moved).
    fn call_arguments(&self) -> Result<(Vec<(usize, usize)>, usize), ExprError> {
        let (mut depth, mut start, mut i) = (0usize, self.pos, self.pos);
        let mut args: Vec<(usize, usize)> = Vec::new();
        loop {
            if i >= self.end {
                return Err(ExprError::new(
                    self.end,
                    0,
                    "Missing ')' in variable formula",
                ));
            }
            match self.s[i] {
                '(' => depth += 1,
                ')' if depth == 0 => break,
                ')' => depth -= 1,
                ',' if depth == 0 => {
                    args.push((start, i));
                    start = i + 1;
                }
                _ => {}
            }
            i += 1;
        }
        args.push((start, i));
        if args.len() == 1 && self.s[start..i].iter().all(|c| c.is_whitespace()) {
            args.clear();
        }
        Ok((args, i))
    }

    /// A call `name(...)`; `pos` is just after the `(`.
    fn call(&mut self, name: String, span: Span) -> Result<(), ExprError> {
        let (args, close) = self.call_arguments()?;
        let n = args.len();
        // one-argument min/max is the LAMMPS special function over a vector: the context's job
        let math = math_function(&name).filter(|_| !(n == 1 && (name == "min" || name == "max")));
        let Some((static_name, lo, hi)) = math else {
            let args = args
                .iter()
                .map(|&(a, b)| self.text(a, b).trim().to_string());
            self.code.push(Op::Group(name, span, args.collect()));
            self.pos = close + 1;
            return Ok(());
        };
        if n < lo || n > hi {
            let want = match (lo, hi) {
                (1, 1) => "1 argument".to_string(),
                _ if lo == hi => format!("{lo} arguments"),
                _ => format!("at least {lo} arguments"),
            };
            let msg = format!("{name}() takes {want} in variable formula, got {n}");
            return Err(ExprError::new(span.0, close + 1 - span.0, msg));
        }
        let end = self.end;
        for &(a, b) in &args {
            (self.pos, self.end) = (a, b);
            self.formula()?;
        }
        (self.pos, self.end) = (close + 1, end);
        self.code.push(Op::Math(static_name, span, n));
        Ok(())
    }
}

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

/// Run a postfix program with `stack` (long enough for it) as the stack of numbers.
fn run(ops: &[Op], stack: &mut [f64], ctx: &mut dyn ExprContext) -> Result<f64, ExprError> {
    let mut top = 0; // numbers on the stack
    for op in ops {
        let at = |(o, l): Span, m: String| ExprError::new(o, l, m);
        let value = match op {
            Op::Num(v) => *v,
            Op::Name(name, span) => {
                let v = ctx.value(name).map_err(|m| at(*span, m))?;
                finite_value(v, || name.clone()).map_err(|m| at(*span, m))?
            }
            Op::Group(name, span, args) => {
                let args: Vec<&str> = args.iter().map(String::as_str).collect();
                let v = ctx.group_function(name, &args).map_err(|m| at(*span, m))?;
                let call = || format!("{name}({})", args.join(","));
                finite_value(v, call).map_err(|m| at(*span, m))?
            }
            Op::Neg => -stack[top - 1],
            Op::Not => truth(stack[top - 1] == 0.0),
            Op::Bin(op, span) => {
                let (x, y) = (stack[top - 2], stack[top - 1]);
                binary(op, x, y).map_err(|m| at(*span, m))?
            }
            Op::Math(f, span, n) => math(f, &stack[top - n..top]).map_err(|m| at(*span, m))?,
        };
        top = top.saturating_add_signed(op.stack_change());
        stack[top - 1] = value;
    }
    Ok(stack[0])
}

/// The largest number, as the overflow messages say it.
const LARGEST: &str = "numbers are at most about 1.8e308 in size";

/// A number as messages show it: plain when short, else with an exponent (`1e308`).
fn show(v: f64) -> String {
    if v == 0.0 || (1e-5..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `v` if finite, else the error for the name or group function call `what` whose value it is.
fn finite_value(v: f64, what: impl FnOnce() -> String) -> Result<f64, String> {
    if v.is_finite() {
        return Ok(v);
    }
    Err(format!(
        "{} is {v}, not a finite number, in variable formula",
        what()
    ))
}

/// `v` if finite; else the overflow (or NaN) error naming the operation. `describe` gives the
/// operation (`'*'`, `exp()`) and the operation as it was done (`1e308 * 10`, `exp(1000)`).
fn finite_result(v: f64, describe: impl FnOnce() -> (String, String)) -> Result<f64, String> {
    if v.is_finite() {
        return Ok(v);
    }
    let (operation, done) = describe();
    if v.is_nan() {
        Err(format!(
            "{operation} gives NaN (not a number) in variable formula: {done}"
        ))
    } else {
        Err(format!(
            "Overflow of {operation} in variable formula: {done} is too large ({LARGEST})"
        ))
    }
}

fn binary(op: &'static str, x: f64, y: f64) -> Result<f64, String> {
    let v = match op {
        "+" => x + y,
        "-" => x - y,
        "*" => x * y,
        "/" if y == 0.0 => return Err("Divide by 0 in variable formula".into()),
        "/" => x / y,
        "%" if y == 0.0 => return Err("Modulo 0 in variable formula".into()),
        "%" => x % y,
        "^" if y == 0.0 => 1.0,
        "^" if (x == 0.0 && y < 0.0) || (x < 0.0 && y.fract() != 0.0) => {
            return Err("Invalid power expression in variable formula".into());
        }
        "^" => x.powf(y),
        "==" => truth(x == y),
        "!=" => truth(x != y),
        "<" => truth(x < y),
        "<=" => truth(x <= y),
        ">" => truth(x > y),
        ">=" => truth(x >= y),
        "&&" => truth(x != 0.0 && y != 0.0),
        "||" => truth(x != 0.0 || y != 0.0),
        "|^" => truth((x != 0.0) != (y != 0.0)),
        _ => unreachable!("unknown operator {op}"),
    };
    finite_result(v, || {
        (format!("'{op}'"), format!("{} {op} {}", show(x), show(y)))
    })
}

fn math(f: &'static str, v: &[f64]) -> Result<f64, String> {
    let x = v[0];
    let result = match f {
        "sqrt" if x < 0.0 => return Err("Sqrt of negative value in variable formula".into()),
        "ln" | "log" if x <= 0.0 => {
            return Err("Log of zero/negative value in variable formula".into())
        }
        "asin" if !(-1.0..=1.0).contains(&x) => {
            return Err("Arcsin of invalid value in variable formula".into());
        }
        "acos" if !(-1.0..=1.0).contains(&x) => {
            return Err("Arccos of invalid value in variable formula".into());
        }
        "sqrt" => x.sqrt(),
        "exp" => x.exp(),
        "ln" => x.ln(),
        "log" => x.log10(),
        "abs" => x.abs(),
        "sin" => x.sin(),
        "cos" => x.cos(),
        "tan" => x.tan(),
        "asin" => x.asin(),
        "acos" => x.acos(),
        "atan" => x.atan(),
        "atan2" => x.atan2(v[1]),
        "floor" => x.floor(),
        "ceil" => x.ceil(),
        "round" if x - x.floor() >= 0.5 => x.ceil(), // LAMMPS MYROUND: halves round up
        "round" => x.floor(),
        "min" => v.iter().copied().fold(x, f64::min),
        "max" => v.iter().copied().fold(x, f64::max),
        _ => unreachable!("MATH_FUNCTIONS and math disagree on {f}"),
    };
    finite_result(result, || {
        let args: Vec<String> = v.iter().map(|&a| show(a)).collect();
        (format!("{f}()"), format!("{f}({})", args.join(", ")))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct Mock {
        calls: Vec<String>,
        step: f64,
    }

    impl ExprContext for Mock {
        fn value(&mut self, name: &str) -> Result<f64, String> {
            match name {
                "step" => Ok(self.step),
                "dt" => Ok(1e-4),
                "v_a" => Ok(2.0),
                "v_b" => Ok(3.0),
                "c_thermo_press[2]" => Ok(7.0),
                "f_ts[1][3]" => Ok(9.0),
                "c_huge" => Ok(f64::INFINITY),
                "c_undefined" => Ok(f64::NAN),
                _ => Err(format!(
                    "Invalid thermo keyword '{name}' in variable formula"
                )),
            }
        }
        fn group_function(&mut self, func: &str, args: &[&str]) -> Result<f64, String> {
            self.calls.push(format!("{func}({})", args.join("|")));
            match (func, args) {
                ("count", ["all"]) => Ok(500.0),
                ("xcm", ["all", "x"]) => Ok(0.25),
                ("max", ["c_v"]) => Ok(-1.0),
                ("bound", ["none", "xmin"]) => Ok(f64::INFINITY),
                ("ramp", [a, b]) => Ok(evaluate(a, self).map_err(|e| e.message)? + b.len() as f64),
                _ => Err(format!("Invalid math/group/special function '{func}'")),
            }
        }
    }

    fn run(s: &str) -> Result<f64, ExprError> {
        evaluate(s, &mut Mock::default())
    }

    /// `formula => value` cases separated by `;`, compared to 1e-12 relative.
    fn check_values(table: &str) {
        for case in table.split(';').filter(|c| !c.trim().is_empty()) {
            let (src, want) = case.split_once("=>").unwrap();
            let want: f64 = want.trim().parse().unwrap();
            let got = run(src.trim()).unwrap_or_else(|e| panic!("{src}: {e}"));
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{src}: {got} != {want}"
            );
        }
    }

    /// `formula @ offset len` cases separated by `;` (the formula is trimmed).
    fn check_errors(table: &str) {
        for case in table.split(';').filter(|c| !c.trim().is_empty()) {
            let (src, pos) = case.split_once(" @ ").unwrap();
            let e = run(src.trim()).expect_err(src);
            let pos: Vec<usize> = pos.split_whitespace().map(|n| n.parse().unwrap()).collect();
            assert_eq!(vec![e.offset, e.len], pos, "{src}: {}", e.message);
        }
    }

    #[test]
    fn precedence_follows_lammps() {
        // LAMMPS: every binary level is left-assoc and unary -/! bind tighter than ^
        check_values(
            "2+3*4 => 14; (2+3)*4 => 20; 2^3^2 => 64; -2^2 => 4; -(2^2) => -4; 2^-1 => 0.5;
             2*-3 => -6; --2 => 2; 7%3 => 1; -7%3 => -1; 5.5%2 => 1.5; 2-3-4 => -5; 8/2/2 => 2;
             1<2&&3>2 => 1; 1||0&&0 => 1; 0&&1||1 => 1; 1==1<2 => 1; 1+1==2 => 1; 1!=2 => 1;
             3>=3 => 1; 3<=2 => 0; 3>2>0 => 1; !0 => 1; !5 => 0; !1+1 => 1; 1|^1 => 0;
             1|^0 => 1; 1 +	2 => 3; ((1)) => 1; 2^0.5^2 => 2; 0^0+(-2)^3 => -7",
        );
    }

    #[test]
    fn numbers_constants_functions() {
        check_values(
            ".5 => 0.5; 1. => 1; 1e-5 => 1e-5; 2.5E+3 => 2500; 2e3*2 => 4000;
             PI => 3.141592653589793; true+yes+on => 3; false+no+off => 0;
             sqrt(16) => 4; sqrt (4) => 2; exp(0) => 1; ln(exp(2)) => 2; log(1000) => 3;
             abs(-3) => 3; sin(0)+cos(0)+tan(0) => 1; asin(1) => 1.5707963267948966;
             acos(1) => 0; atan(1) => 0.7853981633974483; atan2(1,1) => 0.7853981633974483;
             atan2(0,-1) => 3.141592653589793; floor(-1.5) => -2; ceil(1.2) => 2;
             round(2.5) => 3; round(-2.5) => -2; round(1.4) => 1; min(3,2) => 2;
             max(1, 5, 3) => 5; sqrt(max(16,min(4,9))) => 4",
        );
    }

    #[test]
    fn names_go_to_context() {
        check_values("v_a*v_b => 6; c_thermo_press[2]+f_ts[1][3] => 16");
        let expr = Expr::parse("step*10 + 1").unwrap();
        let mut ctx = Mock::default();
        for s in 0..3 {
            ctx.step = s as f64;
            assert_eq!(expr.eval(&mut ctx).unwrap(), s as f64 * 10.0 + 1.0);
        }
    }

    #[test]
    fn group_functions_get_raw_args() {
        let mut ctx = Mock::default();
        assert_eq!(evaluate("count(all)/2", &mut ctx), Ok(250.0));
        assert_eq!(evaluate("xcm( all , x )", &mut ctx), Ok(0.25));
        assert_eq!(evaluate("max(c_v)", &mut ctx), Ok(-1.0));
        // nested commas stay inside one argument; the context may evaluate it itself
        assert_eq!(evaluate("ramp(min(1,2)*v_a, ab)", &mut ctx), Ok(4.0));
        let calls = [
            "count(all)",
            "xcm(all|x)",
            "max(c_v)",
            "ramp(min(1,2)*v_a|ab)",
        ];
        assert_eq!(ctx.calls, calls);
        let mut ctx = Mock::default();
        assert!(evaluate("foo()", &mut ctx).is_err());
        assert_eq!(ctx.calls, ["foo()"]);
    }

    #[test]
    fn syntax_errors_point_at_token() {
        check_errors(
            "1 $ 2 @ 2 1; 1+é @ 2 1; (1+2 @ 4 0; (1+2 3 @ 5 1; (1,2) @ 2 1; sqrt(2 @ 6 0;
             1+2) @ 3 1; 1 2 @ 2 1; 2x @ 1 1; 1+ @ 2 0; 1+*2 @ 2 1; () @ 1 1; +1 @ 0 1;
             1 = 2 @ 2 1; 1 & 2 @ 2 1; 1 | 2 @ 2 1; 1.2.3 @ 0 5; 2e+ @ 0 3; . @ 0 1;
             c_a[x] @ 3 2; c_a[] @ 3 2; 1+c_a[1 @ 5 2; c_a[1](2) @ 6 1",
        );
        assert_eq!(run("").unwrap_err().len, 0);
        assert_eq!(run("   ").unwrap_err().offset, 3);
        let deep = format!("{}1{}", "(".repeat(200), ")".repeat(200));
        assert!(run(&deep)
            .unwrap_err()
            .message
            .contains("nested too deeply"));
        assert!(run("1 = 2").unwrap_err().message.contains("'=='"));
    }

    #[test]
    fn arity_errors_cover_the_call() {
        check_errors(
            "atan2(1) @ 0 8; 1+sqrt(1,2) @ 2 9; sqrt() @ 0 6; min() @ 0 5; atan2(1,) @ 8 0;
             max(1, 2 3) @ 9 1",
        );
        assert!(run("atan2(1)").unwrap_err().message.contains("2 arguments"));
    }

    #[test]
    fn evaluation_errors() {
        // context errors at the name; domain errors at the operator or function name
        check_errors(
            "2*v_zz @ 2 4; 1 + c_p[3] @ 4 6; foo(all) @ 0 3; 1+count(none) @ 2 5; 1/0 @ 1 1;
             5 % (1-1) @ 2 1; 1 + sqrt(-1) @ 4 4; ln(0) @ 0 2; log(-1) @ 0 3; asin(2) @ 0 4;
             acos(-1.5) @ 0 4; (-8)^(1/3) @ 4 1; 0^-1 @ 1 1; min(1, sqrt(-1)) @ 7 4;
             0 && 1/0 @ 6 1",
        );
        assert!(run("2*v_zz").unwrap_err().message.contains("'v_zz'"));
        assert!(run("1/0").unwrap_err().message.contains("Divide by 0"));
    }

    /// Run `f` on a thread with a small stack: what it does must not recurse per term.
    fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
        std::thread::Builder::new()
            .stack_size(128 * 1024)
            .spawn(f)
            .expect("spawn")
            .join()
            .expect("no stack overflow")
    }

    #[test]
    fn long_chains_of_operators_do_not_recurse() {
        let n = 200_000;
        let chains = [
            (vec!["1"; n].join("+"), n as f64),
            (vec!["1"; n].join("*"), 1.0),
            (format!("2{}", "^1".repeat(n)), 2.0),
            (vec!["1"; n].join(" && "), 1.0),
            (format!("0{}", "-1+1".repeat(n)), 0.0),
            (vec!["1+2*3"; n].join("<"), 1.0),
        ];
        for (src, want) in chains {
            let got = on_small_stack(move || {
                let expr = Expr::parse(&src).unwrap();
                let copy = expr.clone();
                drop(expr);
                copy.eval(&mut Mock::default())
            });
            assert_eq!(got, Ok(want));
        }
        // so do a deep stack of pending operands and long argument lists
        let right = format!("{}1{}", "1+(".repeat(90), ")".repeat(90));
        assert_eq!(run(&right), Ok(91.0));
        let args = vec!["3"; 10_000].join(",");
        assert_eq!(
            on_small_stack(move || run(&format!("max({args})"))),
            Ok(3.0)
        );
    }

    #[test]
    fn deep_nesting_is_a_syntax_error() {
        let deep_at = |src: String| {
            let e = on_small_stack(move || run(&src)).unwrap_err();
            assert!(e.message.contains("nested too deeply"), "{}", e.message);
            e.offset
        };
        assert_eq!(deep_at("-".repeat(50_000) + "1"), MAX_DEPTH);
        assert_eq!(deep_at("!".repeat(50_000) + "1"), MAX_DEPTH);
        assert_eq!(
            deep_at(format!("{}1{}", "(".repeat(50_000), ")".repeat(50_000))),
            MAX_DEPTH
        );
        // nesting inside a group function's raw arguments counts too: the context may parse them
        let ramps = format!("{}1,2{}", "ramp(".repeat(50_000), ")".repeat(50_000));
        assert_eq!(deep_at(ramps), MAX_DEPTH * 5 + 4);
        let sqrts = format!(
            "{}4{}",
            "sqrt(".repeat(MAX_DEPTH / 2),
            ")".repeat(MAX_DEPTH / 2)
        );
        assert!(run(&sqrts).is_ok());
    }

    #[test]
    fn overflow_and_non_finite_values_are_errors() {
        check_errors(
            "exp(1000) @ 0 3; 10^400 @ 2 1; 1e308*10 @ 5 1; 2^1024 @ 1 1; 1/1e-320 @ 1 1;
             -1e308-1e308 @ 6 1; 1e400 @ 0 5; 1+2e999*0 @ 2 5; exp(800)*0 @ 0 3;
             1+c_huge*0 @ 2 6; c_undefined @ 0 11; 2*bound(none,xmin) @ 2 5;
             max(1, exp(710)) @ 7 3",
        );
        let message = |src: &str| run(src).unwrap_err().message;
        assert_eq!(
            message("1e308*10"),
            "Overflow of '*' in variable formula: 1e308 * 10 is too large (numbers are at most about 1.8e308 in size)"
        );
        assert!(
            message("exp(1000)").starts_with("Overflow of exp() in variable formula: exp(1000)")
        );
        assert!(message("10^400").contains("10 ^ 400 is too large"));
        assert!(message("1e400").starts_with("Number 1e400 is too large in variable formula"));
        assert!(message("c_huge").starts_with("c_huge is inf, not a finite number"));
        assert!(message("c_undefined").starts_with("c_undefined is NaN, not a finite number"));
        assert!(message("bound(none,xmin)").starts_with("bound(none,xmin) is inf"));
        // large but finite is fine, and so is underflow to 0
        check_values("1e308*1.5 => 1.5e308; exp(709) => 8.218407461554972e307; exp(-1000) => 0; 1e-320/1e10 => 0");
    }

    #[test]
    fn error_display_and_caret() {
        let e = run("1 + $").unwrap_err();
        assert_eq!(e.caret_line(), "    ^");
        assert!(e.to_string().contains("at character 5"));
        assert_eq!(ExprError::new(0, 3, "x").caret_line(), "^^^");
    }
}

//! The expression parser of the model files: the inverse of [`Exprs::to_text`].
//!
//! ```text
//! expr     := term (('+' | '-') term)*
//! term     := signed (('*' | '/') signed)*
//! signed   := ('-' | '+')* power
//! power    := atom ('^' signed)?              right-associative, tighter than unary minus
//! atom     := number | name | name '(' expr ')' | '(' expr ')'
//! number   := digits ('.' digits?)? exponent? | '.' digits exponent?
//! exponent := ('e' | 'E') ('+' | '-')? digits
//! name     := [A-Za-z_][A-Za-z0-9_]*
//! ```
//!
//! Functions: `sin cos tan exp ln sqrt dot ddot`. Results are built with the canonical
//! constructors; the factors of one product and the terms of one sum go to a single
//! [`Exprs::mul`] / [`Exprs::add`] call, which is what makes printed text parse back to
//! the very same node.

use std::ops::Range;

use crate::{Exprs, Func, Id, Rational, SymError, SymbolKind};

/// Deepest nesting of parentheses, function calls and exponents.
const MAX_DEPTH: usize = 256;

/// Highest time-derivative order `dot`/`ddot` may build.
const MAX_ORDER: u8 = 8;

/// The largest expression (distinct nodes) `dot`/`ddot` differentiate. A model's positions
/// and definitions have tens of nodes (the tip of a 64-link chain about 200); each time
/// derivative of a product of symbolic powers roughly doubles it and distributes numbers
/// over its sums, so nested derivatives of a few hundred bytes of text could otherwise
/// build millions of nodes.
const MAX_DERIVATIVE_NODES: usize = 2_000;

/// The largest expression `dot`/`ddot` differentiate counted by operands (every child of
/// every distinct node): the work of a derivative is in its products and sums, and a few
/// hundred nodes that are each a product of many factors cost as much as many nodes.
const MAX_DERIVATIVE_OPERANDS: usize = 4_000;

/// The largest number (bits of numerator and denominator) in an expression `dot`/`ddot`
/// differentiate: each derivative of a power multiplies by its exponent, so nested
/// derivatives of `sin(phi)^(666666^66)` build rationals of thousands of digits whose gcds
/// take seconds (the parse fuzzer). A model's numbers have a few digits.
const MAX_DERIVATIVE_NUMBER_BITS: u64 = 512;

/// The names that are functions, in the order the error hint lists them.
const FUNCTIONS: [&str; 8] = ["sin", "cos", "tan", "exp", "ln", "sqrt", "dot", "ddot"];

impl Exprs {
    /// Parses an expression whose names are symbols declared in this store.
    ///
    /// An undeclared name is a [`SymError::UnknownSymbol`]; a syntax error is a
    /// [`SymError::Parse`] with the byte span of the offending text.
    ///
    /// ```
    /// use eom_sym::Exprs;
    ///
    /// let mut ex = Exprs::new();
    /// ex.parameter("m");
    /// ex.coordinate("x");
    /// let e = ex.parse("m*dot(x)^2/2").unwrap();
    /// assert_eq!(ex.to_text(e), "m*dot(x)^2/2");
    /// assert!(ex.parse("m*y").is_err());
    /// ```
    pub fn parse(&mut self, text: &str) -> Result<Id, SymError> {
        self.parse_with(text, &mut |ex, name| {
            let s = ex.lookup(name)?;
            Some(ex.sym(s))
        })
    }

    /// Parses an expression, asking `resolve` what each name stands for (any expression,
    /// e.g. a named definition of a model). `None` from `resolve` is a
    /// [`SymError::UnknownSymbol`]. Function names never reach `resolve`.
    pub fn parse_with(
        &mut self,
        text: &str,
        resolve: &mut dyn FnMut(&mut Exprs, &str) -> Option<Id>,
    ) -> Result<Id, SymError> {
        let toks = lex(text);
        let mut p = Parser { ex: self, text, toks, pos: 0, depth: 0, resolve };
        let e = p.expr()?;
        let t = p.peek();
        match &t.kind {
            Tok::End => Ok(e),
            Tok::Bad(message) => Err(p.error_at(t.span.clone(), message.clone())),
            Tok::RParen => Err(p.error_at(t.span.clone(), "unexpected `)` with no matching `(`")),
            _ => {
                let found = p.describe(t);
                let hint = match t.kind {
                    Tok::Ident | Tok::Num(_) | Tok::LParen => " (write `*` for a product)",
                    _ => "",
                };
                Err(p.error_at(
                    t.span.clone(),
                    format!("unexpected {found} after a complete expression{hint}"),
                ))
            }
        }
    }

    /// Parses an expression, declaring every unknown name as a [`SymbolKind::Plain`]
    /// symbol (for a calculator). Names are declared as they are met, so a parse that
    /// fails may still have declared some.
    pub fn parse_declaring(&mut self, text: &str) -> Result<Id, SymError> {
        self.parse_with(text, &mut |ex, name| {
            let s = match ex.lookup(name) {
                Some(s) => s,
                None => ex.declare(name, SymbolKind::Plain).ok()?,
            };
            Some(ex.sym(s))
        })
    }
}

/// A token kind; the text of a token is its span in the input.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(Rational),
    Ident,
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    End,
    /// A lexical error, reported when the parser reaches it.
    Bad(String),
}

#[derive(Debug, Clone)]
struct Token {
    kind: Tok,
    span: Range<usize>,
}

fn is_name_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_name_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Splits `text` into tokens, ending with [`Tok::End`] or, at the first lexical error,
/// with a [`Tok::Bad`].
fn lex(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut toks = Vec::new();
    let mut i = 0;
    loop {
        while let Some(c) = text[i..].chars().next().filter(|c| c.is_whitespace()) {
            i += c.len_utf8();
        }
        let Some(&b) = bytes.get(i) else {
            toks.push(Token { kind: Tok::End, span: i..i });
            return toks;
        };
        let start = i;
        let single = match b {
            b'+' => Some(Tok::Plus),
            b'-' => Some(Tok::Minus),
            b'*' => Some(Tok::Star),
            b'/' => Some(Tok::Slash),
            b'^' => Some(Tok::Caret),
            b'(' => Some(Tok::LParen),
            b')' => Some(Tok::RParen),
            b',' => Some(Tok::Comma),
            _ => None,
        };
        if let Some(kind) = single {
            toks.push(Token { kind, span: i..i + 1 });
            i += 1;
            continue;
        }
        let digit_at = |j: usize| bytes.get(j).is_some_and(u8::is_ascii_digit);
        if b.is_ascii_digit() || (b == b'.' && digit_at(i + 1)) {
            match lex_number(text, start) {
                Ok((r, end)) => {
                    toks.push(Token { kind: Tok::Num(r), span: start..end });
                    i = end;
                    continue;
                }
                Err((message, end)) => {
                    toks.push(Token { kind: Tok::Bad(message), span: start..end });
                    return toks;
                }
            }
        }
        if is_name_start(b) {
            while bytes.get(i).copied().is_some_and(is_name_char) {
                i += 1;
            }
            toks.push(Token { kind: Tok::Ident, span: start..i });
            continue;
        }
        let c = text[i..].chars().next().expect("not at the end");
        let end = i + c.len_utf8();
        let message = if c.is_alphabetic() {
            format!("unexpected character `{c}`: names use ASCII letters, digits and `_`")
        } else {
            format!("unexpected character `{c}`")
        };
        toks.push(Token { kind: Tok::Bad(message), span: start..end });
        return toks;
    }
}

/// Reads the number starting at `start`: its value and end, or an error message and the
/// end of the malformed text.
fn lex_number(text: &str, start: usize) -> Result<(Rational, usize), (String, usize)> {
    let bytes = text.as_bytes();
    let digits_from = |mut j: usize| {
        while bytes.get(j).is_some_and(u8::is_ascii_digit) {
            j += 1;
        }
        j
    };
    let mut i = digits_from(start);
    if bytes.get(i) == Some(&b'.') {
        i = digits_from(i + 1);
    }
    if let Some(b'e' | b'E') = bytes.get(i) {
        let mut j = i + 1;
        let signed = matches!(bytes.get(j), Some(b'+' | b'-'));
        if signed {
            j += 1;
        }
        if bytes.get(j).is_some_and(u8::is_ascii_digit) {
            i = digits_from(j);
        } else if signed || !bytes.get(j).copied().is_some_and(is_name_char) {
            // `1e`, `1e+`, `1e-x`: an exponent without digits. (`2exp(x)` is left to the
            // parser, which asks for a `*`.)
            let end = j;
            return Err((
                format!("malformed number `{}`: the exponent needs digits", &text[start..end]),
                end,
            ));
        }
    }
    if bytes.get(i) == Some(&b'.') {
        let mut end = i;
        while bytes.get(end).is_some_and(|&c| c == b'.' || c.is_ascii_digit()) {
            end += 1;
        }
        return Err((format!("malformed number `{}`", &text[start..end]), end));
    }
    let literal = &text[start..i];
    match Rational::parse_decimal(literal) {
        Some(r) => Ok((r, i)),
        None => Err((format!("number `{literal}` is out of range"), i)),
    }
}

struct Parser<'a, 'r> {
    ex: &'a mut Exprs,
    text: &'a str,
    toks: Vec<Token>,
    pos: usize,
    depth: usize,
    resolve: &'r mut dyn FnMut(&mut Exprs, &str) -> Option<Id>,
}

impl Parser<'_, '_> {
    fn peek(&self) -> &Token {
        &self.toks[self.pos]
    }

    fn bump(&mut self) -> Token {
        let t = self.toks[self.pos].clone();
        if !matches!(t.kind, Tok::End | Tok::Bad(_)) {
            self.pos += 1;
        }
        t
    }

    fn eat(&mut self, kind: &Tok) -> Option<Token> {
        (self.peek().kind == *kind).then(|| self.bump())
    }

    fn slice(&self, span: &Range<usize>) -> &str {
        &self.text[span.clone()]
    }

    /// How a token is named in "found …".
    fn describe(&self, t: &Token) -> String {
        match t.kind {
            Tok::End => "end of input".to_string(),
            _ => format!("`{}`", self.slice(&t.span)),
        }
    }

    fn error_at(&self, span: Range<usize>, message: impl Into<String>) -> SymError {
        SymError::Parse { message: message.into(), span }
    }

    /// The error for the current token when it is not what the grammar needs; a lexical
    /// error wins over the expectation.
    fn unexpected(&self, expected: &str) -> SymError {
        let t = self.peek();
        if let Tok::Bad(message) = &t.kind {
            return self.error_at(t.span.clone(), message.clone());
        }
        let found = self.describe(t);
        self.error_at(t.span.clone(), format!("expected {expected}, found {found}"))
    }

    /// Enters one level of nesting (a group, a call, an exponent) opened by `span`.
    fn enter(&mut self, span: &Range<usize>) -> Result<(), SymError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error_at(
                span.clone(),
                format!("expression nested too deeply (more than {MAX_DEPTH} levels)"),
            ));
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.depth -= 1;
    }

    /// `term (('+' | '-') term)*`, summed by one [`Exprs::add`].
    fn expr(&mut self) -> Result<Id, SymError> {
        let mut terms = vec![self.term()?];
        loop {
            let negative = match self.peek().kind {
                Tok::Plus => false,
                Tok::Minus => true,
                _ => break,
            };
            self.bump();
            let t = self.term()?;
            terms.push(if negative { self.ex.neg(t) } else { t });
        }
        Ok(if terms.len() == 1 { terms[0] } else { self.ex.add(&terms) })
    }

    /// `signed (('*' | '/') signed)*`, multiplied by one [`Exprs::mul`]; the signs of the
    /// factors become one factor −1, so `-(a + b)*(c + d)` stays a product.
    fn term(&mut self) -> Result<Id, SymError> {
        let (mut negative, first) = self.signed()?;
        let mut factors = vec![first];
        loop {
            let divide = match self.peek().kind {
                Tok::Star => false,
                Tok::Slash => true,
                _ => break,
            };
            let op = self.bump();
            if !divide && self.peek().kind == Tok::Star && self.peek().span.start == op.span.end {
                let span = op.span.start..self.peek().span.end;
                return Err(self.error_at(span, "`**` is not an operator; write `^` for powers"));
            }
            let (neg, f) = self.signed()?;
            negative ^= neg;
            factors.push(if divide {
                let m1 = self.ex.int(-1);
                self.ex.pow(f, m1)
            } else {
                f
            });
        }
        if negative {
            factors.insert(0, self.ex.int(-1));
        }
        Ok(if factors.len() == 1 { factors[0] } else { self.ex.mul(&factors) })
    }

    /// `('-' | '+')* power`, as (odd number of minus signs, the power).
    fn signed(&mut self) -> Result<(bool, Id), SymError> {
        let mut negative = false;
        loop {
            match self.peek().kind {
                Tok::Minus => negative = !negative,
                Tok::Plus => {}
                _ => break,
            }
            self.bump();
        }
        Ok((negative, self.power()?))
    }

    /// `atom ('^' signed)?`: `-x^2` is `-(x^2)`, `2^-1` is `1/2`, `a^b^c` is `a^(b^c)`.
    fn power(&mut self) -> Result<Id, SymError> {
        let base = self.atom()?;
        let Some(caret) = self.eat(&Tok::Caret) else { return Ok(base) };
        self.enter(&caret.span)?;
        let (negative, e) = self.signed()?;
        self.leave();
        let e = if negative { self.ex.neg(e) } else { e };
        Ok(self.ex.pow(base, e))
    }

    fn atom(&mut self) -> Result<Id, SymError> {
        let t = self.peek().clone();
        match t.kind {
            Tok::Num(r) => {
                self.bump();
                Ok(self.ex.num(r))
            }
            Tok::Ident => {
                self.bump();
                self.name(t.span)
            }
            Tok::LParen => {
                self.bump();
                self.enter(&t.span)?;
                let e = self.expr()?;
                self.close(&t.span, None)?;
                self.leave();
                Ok(e)
            }
            _ => Err(self.unexpected("an expression")),
        }
    }

    /// Expects the `)` that closes the `(` at `open`; `call` names the function whose
    /// argument list it closes.
    fn close(&mut self, open: &Range<usize>, call: Option<&str>) -> Result<(), SymError> {
        if self.eat(&Tok::RParen).is_some() {
            return Ok(());
        }
        if let (Some(f), Tok::Comma) = (call, &self.peek().kind) {
            let span = self.peek().span.clone();
            return Err(self.error_at(span, format!("`{f}` takes one argument, found `,`")));
        }
        Err(self.unexpected(&format!("`)` to close `(` opened at byte {}", open.start)))
    }

    /// A name just read: a function call, or a symbol the resolver knows.
    fn name(&mut self, span: Range<usize>) -> Result<Id, SymError> {
        let text = self.text;
        let name = &text[span.clone()];
        let is_function = FUNCTIONS.contains(&name);
        if self.peek().kind != Tok::LParen {
            if is_function {
                let found = self.describe(self.peek());
                return Err(self.error_at(
                    span,
                    format!("expected `(` after function `{name}`, found {found}"),
                ));
            }
            return match (self.resolve)(&mut *self.ex, name) {
                Some(id) => Ok(id),
                None => Err(SymError::UnknownSymbol { name: name.to_string(), span }),
            };
        }
        if !is_function {
            return Err(self.error_at(
                span,
                format!("unknown function `{name}` (the functions are {})", FUNCTIONS.join(", ")),
            ));
        }
        let open = self.bump();
        self.enter(&open.span)?;
        let arg_start = self.peek().span.start;
        let arg = self.expr()?;
        let arg_end = self.toks[self.pos - 1].span.end;
        self.close(&open.span, Some(name))?;
        self.leave();
        let call_span = span.start..self.toks[self.pos - 1].span.end;
        Ok(match name {
            "sqrt" => self.ex.sqrt(arg),
            "dot" => self.derivative(name, 1, arg, arg_start..arg_end, call_span)?,
            "ddot" => self.derivative(name, 2, arg, arg_start..arg_end, call_span)?,
            _ => {
                let f = Func::from_name(name).expect("a function name");
                self.ex.call(f, arg)
            }
        })
    }

    /// `dot(arg)` (`order` 1) or `ddot(arg)` (2) for a coordinate or a derivative of one.
    fn derivative(
        &mut self,
        f: &str,
        order: u8,
        arg: Id,
        arg_span: Range<usize>,
        call_span: Range<usize>,
    ) -> Result<Id, SymError> {
        let found = match self.ex.as_sym(arg) {
            Some(s) => match self.ex.symbol_kind(s) {
                SymbolKind::Coordinate | SymbolKind::Speed | SymbolKind::Derivative { .. } => {
                    let had = match self.ex.symbol_kind(s) {
                        SymbolKind::Derivative { order, .. } => order,
                        _ => 0,
                    };
                    if had + order > MAX_ORDER {
                        return Err(self.error_at(
                            call_span,
                            format!(
                                "time derivative of order {} is above the limit of {MAX_ORDER}",
                                had + order
                            ),
                        ));
                    }
                    let d = self.ex.derivative(s, order).expect("order checked");
                    return Ok(self.ex.sym(d));
                }
                SymbolKind::Parameter => format!("the parameter `{}`", self.ex.symbol_name(s)),
                SymbolKind::Input => format!("the input `{}`", self.ex.symbol_name(s)),
                SymbolKind::Plain => format!("the plain symbol `{}`", self.ex.symbol_name(s)),
            },
            None => {
                // The time derivative of an expression of the coordinates, e.g. of a
                // definition: dot(psi) with psi = -x/r is -dot(x)/r.
                let mut moving = false;
                let mut had = 0u8;
                for s in self.ex.free_symbols(arg) {
                    match self.ex.symbol_kind(s) {
                        SymbolKind::Coordinate | SymbolKind::Speed => moving = true,
                        SymbolKind::Derivative { order, .. } => {
                            moving = true;
                            had = had.max(order);
                        }
                        _ => {}
                    }
                }
                if moving {
                    if had + order > MAX_ORDER {
                        return Err(self.error_at(
                            call_span,
                            format!(
                                "time derivative of order {} is above the limit of {MAX_ORDER}",
                                had + order
                            ),
                        ));
                    }
                    // Each order is checked: `ddot` differentiates the first derivative,
                    // which can be many times the argument.
                    let mut e = arg;
                    for _ in 0..order {
                        let m = self.ex.dag_measures(e);
                        let over = if m.nodes > MAX_DERIVATIVE_NODES {
                            Some(format!(
                                "{f}() of an expression of {} distinct nodes is above the limit of {MAX_DERIVATIVE_NODES}",
                                m.nodes
                            ))
                        } else if m.number_bits > MAX_DERIVATIVE_NUMBER_BITS {
                            Some(format!(
                                "{f}() of an expression holding a number of {} bits is above the limit of {MAX_DERIVATIVE_NUMBER_BITS}",
                                m.number_bits
                            ))
                        } else if m.operands > MAX_DERIVATIVE_OPERANDS {
                            Some(format!(
                                "{f}() of an expression of {} operands is above the limit of {MAX_DERIVATIVE_OPERANDS}",
                                m.operands
                            ))
                        } else {
                            None
                        };
                        if let Some(message) = over {
                            return Err(self.error_at(call_span, message));
                        }
                        e = self.ex.dt(e);
                    }
                    return Ok(e);
                }
                format!("`{}`, which does not change in time", self.slice(&arg_span).trim())
            }
        };
        Err(self.error_at(
            arg_span,
            format!("{f}() takes a coordinate or an expression of the coordinates, found {found}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// A store with parameters `m g l`, coordinates `x phi`, input `u`.
    fn store() -> Exprs {
        let mut ex = Exprs::new();
        for p in ["m", "g", "l"] {
            ex.parameter(p);
        }
        ex.coordinate("x");
        ex.coordinate("phi");
        ex.input("u");
        ex
    }

    /// Parses `input` and checks the printed result.
    fn check(input: &str, expected: &str) {
        let mut ex = store();
        let e = ex.parse(input).unwrap_or_else(|err| panic!("{input:?}: {err}"));
        assert_eq!(ex.to_text(e), expected, "parsing {input:?}");
        let again = ex.parse(expected).unwrap_or_else(|err| panic!("{expected:?}: {err}"));
        assert_eq!(again, e, "{expected:?} does not parse back to the same node");
    }

    /// Parses `input`, expecting an error with this message and span.
    fn check_err(input: &str, message: &str, span: Range<usize>) {
        let mut ex = store();
        match ex.parse(input) {
            Ok(e) => panic!("{input:?} parsed as {}", ex.to_text(e)),
            Err(SymError::Parse { message: m, span: s }) => {
                assert_eq!((m.as_str(), s), (message, span), "parsing {input:?}");
            }
            Err(other) => panic!("{input:?}: unexpected error {other:?}"),
        }
    }

    #[test]
    fn numbers_are_exact() {
        check("12", "12");
        check("0.15", "3/20");
        check(".5", "1/2");
        check("5.", "5");
        check("1e-3", "1/1000");
        check("2.5E+2", "250");
        check("1E2", "100");
        check("-0.15", "-3/20");
        check("123456789012345678901234567890", "123456789012345678901234567890");
        check("2^-1", "1/2");
        check("4^(1/2)", "2");
        check("2^(1/2)", "sqrt(2)");
        check("8^(-2/3)", "1/4");
        check("0/5", "0");
    }

    #[test]
    fn precedence_and_associativity() {
        check("x - m - g", "-g - m + x");
        check("x/m/g", "x/(g*m)");
        check("x/(m/g)", "g*x/m");
        check("-x^2", "-x^2");
        check("(-x)^2", "x^2");
        check("(-x)^3", "-x^3");
        check("x^2^3", "x^8");
        check("(x^2)^3", "x^6");
        check("m^g^l", "m^(g^l)");
        check("m^-g", "m^(-g)");
        check("--x", "x");
        check("-+-x", "x");
        check("+x", "x");
        check("2*-x", "-2*x");
        check("x/-m", "-x/m");
        check("1 + 2*3", "7");
        check("(1 + 2)*3", "9");
        check("m*g*l*x", "g*l*m*x");
        check("x*x*x", "x^3");
        check("x/x", "1");
        check("x - x", "0");
        check("m*(x + 1)", "m*(x + 1)");
        check("2*(x + 1)", "2*x + 2");
        check("-(m + g)*(x + l)", "-(g + m)*(l + x)");
        check("x - (m + g)*(x + l)", "x - (g + m)*(l + x)");
    }

    #[test]
    fn calls_and_derivatives() {
        check("sin(phi)", "sin(phi)");
        check("sin(-phi)", "-sin(phi)");
        check("cos(-phi)", "cos(phi)");
        check("tan(x)^2", "tan(x)^2");
        check("exp(ln(x))", "x");
        check("ln(exp(x))", "x");
        check("exp(x)^2", "exp(2*x)");
        check("sqrt(x)", "sqrt(x)");
        check("sqrt(x^2)", "sqrt(x^2)");
        check("1/sqrt(m*g)", "1/sqrt(g*m)");
        check("dot(x)", "dot(x)");
        check("ddot(x)", "ddot(x)");
        check("dot(dot(x))", "ddot(x)");
        check("dot(ddot(x))", "dot(ddot(x))");
        check("ddot(ddot(ddot(ddot(x))))", "ddot(ddot(ddot(ddot(x))))");
        check("dot((phi))", "dot(phi)");
        check("m*l^2*dot(phi)^2/2 + m*g*l*cos(phi)", "g*l*m*cos(phi) + l^2*m*dot(phi)^2/2");
        check("sin (  x )", "sin(x)");
        check(" \t\n x\n", "x");
        check("u*x", "u*x");
    }

    /// Nodes whose printed text once did not parse back, or parsed back only through
    /// needless parentheses.
    #[test]
    fn printer_round_trips() {
        let mut ex = store();
        let (m, x) = (ex.parse("m").unwrap(), ex.parse("x").unwrap());
        let half = ex.num(Rational::frac(1, 2).unwrap());
        let sum = ex.add2(m, x);
        let inv = ex.powi(sum, -1);
        let zero = ex.zero();
        let sqrt_m = ex.sqrt(m);
        let sqrt_x = ex.sqrt(x);
        let mx = ex.mul2(m, x);
        let cases = [
            (ex.mul(&[half, m, inv]), "m/(m + x)/2"),
            (ex.mul(&[half, inv]), "1/(m + x)/2"),
            (ex.powi(zero, -2), "0^(-2)"),
            (ex.div(x, zero), "0^(-1)*x"),
            (ex.pow(x, sqrt_m), "x^sqrt(m)"),
            (ex.pow(sqrt_x, m), "sqrt(x)^m"),
            (ex.pow(mx, half), "sqrt(m*x)"),
            (ex.div(x, sqrt_m), "x/sqrt(m)"),
        ];
        let mut more = vec![];
        let sqrt_mx = ex.sqrt(mx);
        more.push((ex.div(x, sqrt_mx), "x/sqrt(m*x)"));
        let third = ex.num(Rational::frac(-1, 3).unwrap());
        let root = ex.pow(m, third);
        more.push((root, "1/m^(1/3)"));
        let m8 = ex.int(-8);
        let r = ex.pow(m8, third);
        more.push((ex.mul2(x, r), "x/(-8)^(1/3)"));
        for (e, text) in cases.into_iter().chain(more) {
            assert_eq!(ex.to_text(e), text);
            assert_eq!(ex.parse(text), Ok(e), "{text}");
        }
    }

    #[test]
    fn syntax_errors() {
        check_err("", "expected an expression, found end of input", 0..0);
        check_err("   ", "expected an expression, found end of input", 3..3);
        check_err("x +", "expected an expression, found end of input", 3..3);
        check_err("(x + )", "expected an expression, found `)`", 5..6);
        check_err("x )", "unexpected `)` with no matching `(`", 2..3);
        check_err("x * * m", "expected an expression, found `*`", 4..5);
        check_err("x ** 2", "`**` is not an operator; write `^` for powers", 2..4);
        check_err(
            "x m",
            "unexpected `m` after a complete expression (write `*` for a product)",
            2..3,
        );
        check_err(
            "2x",
            "unexpected `x` after a complete expression (write `*` for a product)",
            1..2,
        );
        check_err(
            "x(m)",
            "unknown function `x` (the functions are sin, cos, tan, exp, ln, sqrt, dot, ddot)",
            0..1,
        );
        check_err(
            "foo(x)",
            "unknown function `foo` (the functions are sin, cos, tan, exp, ln, sqrt, dot, ddot)",
            0..3,
        );
        check_err("sin + 1", "expected `(` after function `sin`, found `+`", 0..3);
        check_err("m*sqrt", "expected `(` after function `sqrt`, found end of input", 2..6);
        check_err("sin(x, m)", "`sin` takes one argument, found `,`", 5..6);
        check_err("sin()", "expected an expression, found `)`", 4..5);
        check_err(
            "1 + (x*(m",
            "expected `)` to close `(` opened at byte 7, found end of input",
            9..9,
        );
        check_err("(x + 1", "expected `)` to close `(` opened at byte 0, found end of input", 6..6);
        check_err("(x m)", "expected `)` to close `(` opened at byte 0, found `m`", 3..4);
        check_err("sin(x m)", "expected `)` to close `(` opened at byte 3, found `m`", 6..7);
        check_err("x # 2", "unexpected character `#`", 2..3);
        check_err(
            "2 * φ",
            "unexpected character `φ`: names use ASCII letters, digits and `_`",
            4..6,
        );
        check_err("x + 1e", "malformed number `1e`: the exponent needs digits", 4..6);
        check_err("1e+", "malformed number `1e+`: the exponent needs digits", 0..3);
        check_err("1.2.3", "malformed number `1.2.3`", 0..5);
        check_err("1e99999", "number `1e99999` is out of range", 0..7);
        check_err(".", "unexpected character `.`", 0..1);
        // A lexical error is reported only where the parser reaches it.
        check_err(") #", "expected an expression, found `)`", 0..1);
    }

    #[test]
    fn derivative_errors() {
        let c = "takes a coordinate or an expression of the coordinates, found";
        check_err("dot(m)", &format!("dot() {c} the parameter `m`"), 4..5);
        check_err("ddot(u)", &format!("ddot() {c} the input `u`"), 5..6);
        check_err("dot( 2*m )", &format!("dot() {c} `2*m`, which does not change in time"), 5..8);
        check_err("dot(1)", &format!("dot() {c} `1`, which does not change in time"), 4..5);
        check_err(
            "ddot(ddot(ddot(ddot(dot(x^2)))))",
            "time derivative of order 9 is above the limit of 8",
            0..32,
        );
        // Of an expression: the total time derivative.
        let mut ex = store();
        let e = ex.parse("dot(2*x) + ddot(sin(x))").unwrap();
        assert_eq!(ex.to_text(e), "cos(x)*ddot(x) - sin(x)*dot(x)^2 + 2*dot(x)");
        check_err(
            "dot(ddot(ddot(ddot(ddot(x)))))",
            "time derivative of order 9 is above the limit of 8",
            0..30,
        );
        // An expression too large to differentiate at parse time.
        let big: Vec<String> = (1..=1100).map(|k| format!("x^{k}")).collect();
        let text = format!("dot({})", big.join(" + "));
        let mut ex = store();
        match ex.parse(&text) {
            Err(SymError::Parse { message, .. }) => {
                assert!(message.contains("distinct nodes is above the limit of 2000"), "{message}")
            }
            other => panic!("{other:?}"),
        }
        let mut ex = store();
        ex.plain("k");
        let err = ex.parse("dot(k)").unwrap_err();
        assert_eq!(
            err.to_string(),
            "dot() takes a coordinate or an expression of the coordinates, found the plain symbol `k`"
        );
    }

    #[test]
    fn unknown_symbols() {
        let mut ex = store();
        assert_eq!(
            ex.parse("m*g + mass"),
            Err(SymError::UnknownSymbol { name: "mass".into(), span: 6..10 })
        );
        let err = ex.parse("dot(q)").unwrap_err();
        assert_eq!(err, SymError::UnknownSymbol { name: "q".into(), span: 4..5 });
        assert_eq!(err.to_string(), "unknown symbol `q`");
    }

    #[test]
    fn nesting_is_bounded() {
        let mut ex = store();
        let deep =
            |open: &str, close: &str, n: usize| format!("{}x{}", open.repeat(n), close.repeat(n));
        let x = ex.parse("x").unwrap();
        assert_eq!(ex.parse(&deep("(", ")", 255)), Ok(x));
        let sins = ex.parse(&deep("sin(", ")", 200)).unwrap();
        assert!(ex.to_text(sins).starts_with("sin(sin("));
        for text in [
            deep("(", ")", 10_000),
            deep("sin(", ")", 10_000),
            deep("dot(", ")", 10_000),
            "x^".repeat(10_000) + "x",
        ] {
            match ex.parse(&text) {
                Err(SymError::Parse { message, .. }) => {
                    assert_eq!(message, "expression nested too deeply (more than 256 levels)");
                }
                other => panic!("{other:?}"),
            }
        }
        // Signs and flat operator chains are loops, not nesting.
        assert_eq!(ex.parse(&("-".repeat(10_000) + "x")), Ok(x));
        let long = vec!["x"; 10_000].join(" + ");
        let sum = ex.parse(&long).unwrap();
        assert_eq!(ex.to_text(sum), "10000*x");
    }

    #[test]
    fn resolver_and_declaring() {
        let mut ex = store();
        let x = ex.parse("x").unwrap();
        let two_x = ex.parse("2*x").unwrap();
        let mut seen = Vec::new();
        let e = ex
            .parse_with("k + y + dot(y)", &mut |ex, name| {
                seen.push(name.to_string());
                match name {
                    "k" => Some(two_x),
                    "y" => Some(x),
                    _ => ex.lookup(name).map(|s| ex.sym(s)),
                }
            })
            .unwrap();
        assert_eq!(ex.to_text(e), "3*x + dot(x)");
        assert_eq!(seen, ["k", "y", "y"]);
        let mut none = |_: &mut Exprs, _: &str| None;
        assert_eq!(
            ex.parse_with("x", &mut none),
            Err(SymError::UnknownSymbol { name: "x".into(), span: 0..1 })
        );
        // A name that stands for an expression of the coordinates has a time derivative.
        let d = ex.parse_with("dot(k)", &mut |_, _| Some(two_x)).unwrap();
        assert_eq!(ex.to_text(d), "2*dot(x)");

        let before = ex.symbol_count();
        let e = ex.parse_declaring("a*b + x + sin(a)").unwrap();
        assert_eq!(ex.to_text(e), "a*b + x + sin(a)");
        assert_eq!(ex.symbol_count(), before + 2);
        let a = ex.lookup("a").unwrap();
        assert_eq!(ex.symbol_kind(a), SymbolKind::Plain);
        assert_eq!(ex.parse_declaring("a + a").unwrap(), ex.parse("2*a").unwrap());
    }

    /// A random expression tree, built with the constructors.
    #[derive(Debug, Clone)]
    enum Tree {
        Param,
        Coord,
        Dot,
        Ddot,
        Coord2,
        Int(i64),
        Frac(i64, i64),
        Add(Box<Tree>, Box<Tree>),
        Sub(Box<Tree>, Box<Tree>),
        Mul(Box<Tree>, Box<Tree>),
        Div(Box<Tree>, Box<Tree>),
        Neg(Box<Tree>),
        Pow(Box<Tree>, Box<Tree>),
        Powi(Box<Tree>, i64),
        Powq(Box<Tree>, i64, i64),
        Sqrt(Box<Tree>),
        Call(Func, Box<Tree>),
        Dt(Box<Tree>),
        Canonical(Box<Tree>),
    }

    fn tree() -> impl Strategy<Value = Tree> {
        let leaf = prop_oneof![
            3 => Just(Tree::Param),
            3 => Just(Tree::Coord),
            2 => Just(Tree::Dot),
            1 => Just(Tree::Ddot),
            1 => Just(Tree::Coord2),
            2 => (-3i64..=5).prop_map(Tree::Int),
            1 => (-5i64..=5, 1i64..=4).prop_map(|(p, q)| Tree::Frac(p, q)),
        ];
        let func = prop_oneof![
            Just(Func::Sin),
            Just(Func::Cos),
            Just(Func::Tan),
            Just(Func::Exp),
            Just(Func::Ln)
        ];
        leaf.prop_recursive(6, 64, 3, move |inner| {
            let b = move || inner.clone().prop_map(Box::new);
            prop_oneof![
                (b(), b()).prop_map(|(x, y)| Tree::Add(x, y)),
                (b(), b()).prop_map(|(x, y)| Tree::Sub(x, y)),
                (b(), b()).prop_map(|(x, y)| Tree::Mul(x, y)),
                (b(), b()).prop_map(|(x, y)| Tree::Div(x, y)),
                b().prop_map(Tree::Neg),
                (b(), b()).prop_map(|(x, y)| Tree::Pow(x, y)),
                (b(), -3i64..=3).prop_map(|(x, n)| Tree::Powi(x, n)),
                (b(), -3i64..=3, 2i64..=3).prop_map(|(x, p, q)| Tree::Powq(x, p, q)),
                b().prop_map(Tree::Sqrt),
                (func.clone(), b()).prop_map(|(f, x)| Tree::Call(f, x)),
                b().prop_map(Tree::Dt),
                b().prop_map(Tree::Canonical),
            ]
        })
    }

    fn build(ex: &mut Exprs, t: &Tree) -> Id {
        match t {
            Tree::Param => ex.parameter("m"),
            Tree::Coord => ex.coordinate("x"),
            Tree::Dot => {
                let x = ex.coordinate("x");
                ex.dot(x).expect("a coordinate")
            }
            Tree::Ddot => {
                let x = ex.coordinate("x");
                ex.ddot(x).expect("a coordinate")
            }
            Tree::Coord2 => ex.coordinate("theta_1"),
            Tree::Int(n) => ex.int(*n),
            Tree::Frac(p, q) => ex.num(Rational::frac(*p, *q).expect("q > 0")),
            Tree::Add(a, b) => {
                let (a, b) = (build(ex, a), build(ex, b));
                ex.add2(a, b)
            }
            Tree::Sub(a, b) => {
                let (a, b) = (build(ex, a), build(ex, b));
                ex.sub(a, b)
            }
            Tree::Mul(a, b) => {
                let (a, b) = (build(ex, a), build(ex, b));
                ex.mul2(a, b)
            }
            Tree::Div(a, b) => {
                let (a, b) = (build(ex, a), build(ex, b));
                ex.div(a, b)
            }
            Tree::Neg(a) => {
                let a = build(ex, a);
                ex.neg(a)
            }
            Tree::Pow(a, b) => {
                let (a, b) = (build(ex, a), build(ex, b));
                ex.pow(a, b)
            }
            Tree::Powi(a, n) => {
                let a = build(ex, a);
                ex.powi(a, *n)
            }
            Tree::Powq(a, p, q) => {
                let a = build(ex, a);
                let e = ex.num(Rational::frac(*p, *q).expect("q > 0"));
                ex.pow(a, e)
            }
            Tree::Sqrt(a) => {
                let a = build(ex, a);
                ex.sqrt(a)
            }
            Tree::Call(f, a) => {
                let a = build(ex, a);
                ex.call(*f, a)
            }
            Tree::Dt(a) => {
                let a = build(ex, a);
                ex.dt(a)
            }
            Tree::Canonical(a) => {
                let a = build(ex, a);
                ex.canonical(a)
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 512,
            failure_persistence: None,
            rng_seed: proptest::test_runner::RngSeed::Fixed(1),
            ..ProptestConfig::default()
        })]

        #[test]
        fn text_round_trips(t in tree()) {
            let mut ex = Exprs::new();
            let e = build(&mut ex, &t);
            let text = ex.to_text(e);
            let back = ex.parse(&text);
            prop_assert_eq!(back.clone(), Ok(e), "{} parsed as {:?}", text,
                back.map(|b| ex.to_text(b)));
        }
    }
}

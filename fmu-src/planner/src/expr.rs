//! User expressions of one variable (`x` for profiles, `t` for flat-output trajectories).
//!
//! Grammar (whitespace ignored, `^` binds tighter than unary minus and is right-associative, so
//! `-x^2 = -(x^2)` and `2^3^2 = 2^9`):
//!
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := ('-' | '+') unary | power
//! power   := primary ('^' unary)?
//! primary := number | VAR | 'pi' | func '(' expr ')' | '(' expr ')'
//! func    := 'exp' | 'ln' | 'log' | 'sin' | 'cos' | 'sqrt'
//! ```
//!
//! Numbers: `1`, `2.5`, `.5`, `1e-3`. `log` is the natural logarithm. An expression evaluates
//! on `f64` ([`Expr::eval`]) and on jets ([`Expr::eval_jet`]), so every derivative of a user
//! function is exact to rounding.

use crate::jet::Jet;
use std::sync::Arc;

/// Why an expression did not parse; `position` is the 0-based character index in the source.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExprError {
    /// A character that starts no token.
    #[error("unexpected character {found:?} at position {position} in {source_text:?}")]
    UnexpectedChar {
        found: char,
        position: usize,
        source_text: String,
    },
    /// A token where another was required.
    #[error("expected {expected} at position {position} in {source_text:?}, found {found}")]
    Expected {
        expected: &'static str,
        found: String,
        position: usize,
        source_text: String,
    },
    /// An identifier that is neither the variable, `pi` nor a known function.
    #[error("unknown name {name:?} at position {position} in {source_text:?} (the variable is {var:?}; functions: exp, ln, log, sin, cos, sqrt; constant: pi)")]
    UnknownName {
        name: String,
        var: String,
        position: usize,
        source_text: String,
    },
    /// A malformed number literal.
    #[error("malformed number {text:?} at position {position} in {source_text:?}")]
    BadNumber {
        text: String,
        position: usize,
        source_text: String,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Func {
    Exp,
    Ln,
    Sin,
    Cos,
    Sqrt,
}

#[derive(Debug, Clone, PartialEq)]
enum Node {
    Const(f64),
    Var,
    Neg(Box<Node>),
    Add(Box<Node>, Box<Node>),
    Sub(Box<Node>, Box<Node>),
    Mul(Box<Node>, Box<Node>),
    Div(Box<Node>, Box<Node>),
    /// `base ^ exponent` with a constant exponent.
    PowConst(Box<Node>, f64),
    /// `base ^ exponent` with a variable exponent: `exp(exponent * ln(base))`.
    Pow(Box<Node>, Box<Node>),
    Call(Func, Box<Node>),
}

impl Node {
    fn is_const(&self) -> Option<f64> {
        match self {
            Node::Const(v) => Some(*v),
            _ => None,
        }
    }

    fn eval(&self, v: f64) -> f64 {
        match self {
            Node::Const(c) => *c,
            Node::Var => v,
            Node::Neg(a) => -a.eval(v),
            Node::Add(a, b) => a.eval(v) + b.eval(v),
            Node::Sub(a, b) => a.eval(v) - b.eval(v),
            Node::Mul(a, b) => a.eval(v) * b.eval(v),
            Node::Div(a, b) => a.eval(v) / b.eval(v),
            Node::PowConst(a, p) => {
                let x = a.eval(v);
                if p.fract() == 0.0 && p.abs() <= 1024.0 {
                    x.powi(*p as i32)
                } else {
                    x.powf(*p)
                }
            }
            Node::Pow(a, b) => a.eval(v).powf(b.eval(v)),
            Node::Call(f, a) => {
                let x = a.eval(v);
                match f {
                    Func::Exp => x.exp(),
                    Func::Ln => x.ln(),
                    Func::Sin => x.sin(),
                    Func::Cos => x.cos(),
                    Func::Sqrt => x.sqrt(),
                }
            }
        }
    }

    fn eval_jet(&self, v: &Jet) -> Jet {
        match self {
            Node::Const(c) => Jet::constant(*c, v.order()),
            Node::Var => *v,
            Node::Neg(a) => -a.eval_jet(v),
            Node::Add(a, b) => a.eval_jet(v) + b.eval_jet(v),
            Node::Sub(a, b) => a.eval_jet(v) - b.eval_jet(v),
            Node::Mul(a, b) => match (a.is_const(), b.is_const()) {
                (Some(c), _) => b.eval_jet(v) * c,
                (_, Some(c)) => a.eval_jet(v) * c,
                _ => a.eval_jet(v) * b.eval_jet(v),
            },
            Node::Div(a, b) => match b.is_const() {
                Some(c) => a.eval_jet(v) / c,
                None => a.eval_jet(v) / b.eval_jet(v),
            },
            Node::PowConst(a, p) => a.eval_jet(v).powf(*p),
            Node::Pow(a, b) => (b.eval_jet(v) * a.eval_jet(v).ln()).exp(),
            Node::Call(f, a) => {
                let x = a.eval_jet(v);
                match f {
                    Func::Exp => x.exp(),
                    Func::Ln => x.ln(),
                    Func::Sin => x.sin(),
                    Func::Cos => x.cos(),
                    Func::Sqrt => x.sqrt(),
                }
            }
        }
    }
}

/// A parsed expression of one variable. Cheap to clone (shared tree).
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    source: Arc<str>,
    var: Arc<str>,
    root: Arc<Node>,
}

impl Expr {
    /// Parses `src` as a function of the variable named `var` (e.g. `"x"` or `"t"`).
    pub fn parse(src: &str, var: &str) -> Result<Expr, ExprError> {
        let mut p = Parser {
            chars: src.chars().collect(),
            pos: 0,
            src,
            var,
        };
        let root = p.expr()?;
        if let Some(c) = p.peek() {
            if !(c.is_alphanumeric() || "._+-*/^()".contains(c)) {
                return Err(ExprError::UnexpectedChar {
                    found: c,
                    position: p.pos,
                    source_text: src.to_string(),
                });
            }
            return Err(p.expected("an operator or the end of the expression"));
        }
        Ok(Expr {
            source: Arc::from(src),
            var: Arc::from(var),
            root: Arc::new(root),
        })
    }

    /// A constant expression (its source is the number's shortest round-trip form).
    pub fn constant(v: f64, var: &str) -> Expr {
        Expr {
            source: Arc::from(format!("{v:?}").as_str()),
            var: Arc::from(var),
            root: Arc::new(Node::Const(v)),
        }
    }

    /// Value at `v`.
    pub fn eval(&self, v: f64) -> f64 {
        self.root.eval(v)
    }

    /// Jet of the expression composed with the jet `v` (same order as `v`).
    pub fn eval_jet(&self, v: &Jet) -> Jet {
        self.root.eval_jet(v)
    }

    /// The source text as given.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The variable name.
    pub fn var(&self) -> &str {
        &self.var
    }

    /// `Some(c)` when the expression is the constant `c` (after folding constant subtrees).
    pub fn as_constant(&self) -> Option<f64> {
        self.root.is_const()
    }
}

struct Parser<'a> {
    chars: Vec<char>,
    pos: usize,
    src: &'a str,
    var: &'a str,
}

/// Builds a node, folding it to a constant when all operands are constant.
fn fold(n: Node) -> Node {
    let all_const = match &n {
        Node::Neg(a) | Node::Call(_, a) | Node::PowConst(a, _) => a.is_const().is_some(),
        Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Pow(a, b) => {
            a.is_const().is_some() && b.is_const().is_some()
        }
        Node::Const(_) | Node::Var => false,
    };
    if all_const {
        Node::Const(n.eval(0.0))
    } else {
        n
    }
}

impl Parser<'_> {
    fn skip_ws(&mut self) {
        while self.pos < self.chars.len() && self.chars[self.pos].is_whitespace() {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip_ws();
        self.chars.get(self.pos).copied()
    }

    fn found(&self) -> String {
        match self.chars.get(self.pos) {
            Some(c) => format!("{c:?}"),
            None => "the end of the expression".to_string(),
        }
    }

    fn expected(&self, what: &'static str) -> ExprError {
        ExprError::Expected {
            expected: what,
            found: self.found(),
            position: self.pos,
            source_text: self.src.to_string(),
        }
    }

    fn expr(&mut self) -> Result<Node, ExprError> {
        let mut lhs = self.term()?;
        while let Some(c) = self.peek() {
            match c {
                '+' => {
                    self.pos += 1;
                    let rhs = self.term()?;
                    lhs = fold(Node::Add(Box::new(lhs), Box::new(rhs)));
                }
                '-' => {
                    self.pos += 1;
                    let rhs = self.term()?;
                    lhs = fold(Node::Sub(Box::new(lhs), Box::new(rhs)));
                }
                _ => break,
            }
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Node, ExprError> {
        let mut lhs = self.unary()?;
        while let Some(c) = self.peek() {
            match c {
                '*' => {
                    self.pos += 1;
                    let rhs = self.unary()?;
                    lhs = fold(Node::Mul(Box::new(lhs), Box::new(rhs)));
                }
                '/' => {
                    self.pos += 1;
                    let rhs = self.unary()?;
                    lhs = fold(Node::Div(Box::new(lhs), Box::new(rhs)));
                }
                _ => break,
            }
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Node, ExprError> {
        match self.peek() {
            Some('-') => {
                self.pos += 1;
                let a = self.unary()?;
                Ok(fold(Node::Neg(Box::new(a))))
            }
            Some('+') => {
                self.pos += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Node, ExprError> {
        let base = self.primary()?;
        if self.peek() == Some('^') {
            self.pos += 1;
            let exponent = self.unary()?;
            let node = match exponent.is_const() {
                Some(p) => Node::PowConst(Box::new(base), p),
                None => Node::Pow(Box::new(base), Box::new(exponent)),
            };
            return Ok(fold(node));
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Node, ExprError> {
        match self.peek() {
            None => Err(self.expected("a number, a name or '('")),
            Some('(') => {
                self.pos += 1;
                let e = self.expr()?;
                if self.peek() != Some(')') {
                    return Err(self.expected("')'"));
                }
                self.pos += 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_alphabetic() || c == '_' => self.name(),
            Some(c) if "+-*/^)".contains(c) => Err(self.expected("a number, a name or '('")),
            Some(c) => Err(ExprError::UnexpectedChar {
                found: c,
                position: self.pos,
                source_text: self.src.to_string(),
            }),
        }
    }

    fn number(&mut self) -> Result<Node, ExprError> {
        let start = self.pos;
        let n = self.chars.len();
        while self.pos < n && (self.chars[self.pos].is_ascii_digit() || self.chars[self.pos] == '.')
        {
            self.pos += 1;
        }
        if self.pos < n && (self.chars[self.pos] == 'e' || self.chars[self.pos] == 'E') {
            let save = self.pos;
            self.pos += 1;
            if self.pos < n && (self.chars[self.pos] == '+' || self.chars[self.pos] == '-') {
                self.pos += 1;
            }
            if self.pos < n && self.chars[self.pos].is_ascii_digit() {
                while self.pos < n && self.chars[self.pos].is_ascii_digit() {
                    self.pos += 1;
                }
            } else {
                self.pos = save;
            }
        }
        let text: String = self.chars[start..self.pos].iter().collect();
        text.parse::<f64>()
            .map(Node::Const)
            .map_err(|_| ExprError::BadNumber {
                text,
                position: start,
                source_text: self.src.to_string(),
            })
    }

    fn name(&mut self) -> Result<Node, ExprError> {
        let start = self.pos;
        while self.pos < self.chars.len()
            && (self.chars[self.pos].is_alphanumeric() || self.chars[self.pos] == '_')
        {
            self.pos += 1;
        }
        let name: String = self.chars[start..self.pos].iter().collect();
        if name == self.var {
            return Ok(Node::Var);
        }
        if name == "pi" {
            return Ok(Node::Const(std::f64::consts::PI));
        }
        let func = match name.as_str() {
            "exp" => Func::Exp,
            "ln" | "log" => Func::Ln,
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "sqrt" => Func::Sqrt,
            _ => {
                return Err(ExprError::UnknownName {
                    name,
                    var: self.var.to_string(),
                    position: start,
                    source_text: self.src.to_string(),
                })
            }
        };
        if self.peek() != Some('(') {
            return Err(self.expected("'(' after a function name"));
        }
        self.pos += 1;
        let arg = self.expr()?;
        if self.peek() != Some(')') {
            return Err(self.expected("')'"));
        }
        self.pos += 1;
        Ok(fold(Node::Call(func, Box::new(arg))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_values() {
        let e = Expr::parse("0.11*(1+3*x)", "x").unwrap();
        assert!((e.eval(0.5) - 0.11 * 2.5).abs() < 1e-16);
        assert_eq!(Expr::parse("-x^2", "x").unwrap().eval(3.0), -9.0);
        assert_eq!(Expr::parse("2^3^2", "x").unwrap().eval(0.0), 512.0);
        assert_eq!(Expr::parse("1 - 2 - 3", "x").unwrap().eval(0.0), -4.0);
        assert_eq!(Expr::parse("8/2/2", "x").unwrap().eval(0.0), 2.0);
        assert_eq!(
            Expr::parse("2*pi", "t").unwrap().as_constant(),
            Some(2.0 * std::f64::consts::PI)
        );
        assert!(
            (Expr::parse("1 + 10*t^2*exp(-2*t)", "t").unwrap().eval(1.0)
                - (1.0 + 10.0 * (-2.0f64).exp()))
            .abs()
                < 1e-15
        );
        assert_eq!(Expr::parse("1e-3", "t").unwrap().eval(0.0), 1e-3);
        assert_eq!(Expr::parse(".5e+1", "t").unwrap().eval(0.0), 5.0);
    }

    #[test]
    fn errors_name_problem_and_position() {
        match Expr::parse("1 + * 2", "x") {
            Err(ExprError::Expected { position, .. }) => assert_eq!(position, 4),
            other => panic!("{other:?}"),
        }
        match Expr::parse("0.1*(1+3*y)", "x") {
            Err(ExprError::UnknownName { name, position, .. }) => {
                assert_eq!(name, "y");
                assert_eq!(position, 9);
            }
            other => panic!("{other:?}"),
        }
        match Expr::parse("(1+x", "x") {
            Err(ExprError::Expected {
                expected, position, ..
            }) => {
                assert_eq!(expected, "')'");
                assert_eq!(position, 4);
            }
            other => panic!("{other:?}"),
        }
        match Expr::parse("2 $ x", "x") {
            Err(ExprError::UnexpectedChar {
                found, position, ..
            }) => {
                assert_eq!(found, '$');
                assert_eq!(position, 2);
            }
            other => panic!("{other:?}"),
        }
        assert!(Expr::parse("", "x").is_err());
        assert!(Expr::parse("1.2.3", "x").is_err());
        assert!(Expr::parse("x x", "x").is_err());
        assert!(Expr::parse("sin x", "x").is_err());
    }
}

//! Events: sign changes of a function `g(t, x)` located on the dense output.

use std::fmt;

/// Which sign changes of `g` count.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Either way.
    #[default]
    Either,
}

impl Direction {
    /// Whether `g` going from `g0` to `g1` over a step is a crossing. A step that starts on
    /// zero is not (the crossing was the previous step's), so one root fires once.
    pub(crate) fn crosses(self, g0: f64, g1: f64) -> bool {
        let rising = g0 < 0.0 && g1 >= 0.0;
        let falling = g0 > 0.0 && g1 <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }
}

/// An event function `g(t, x)`.
type EventFn<'a> = dyn Fn(f64, &[f64]) -> f64 + 'a;

/// An event: a zero of `g(t, x)`, found by Brent's method on the solver's dense output to
/// about `1e-12` in `t` (plus the interpolant's own error, which is of the order of the
/// tolerances).
///
/// Each step is checked at its ends only, so two zeros within one step cancel and are
/// missed; limit the step (`Dopri5::with_h_max`) when `g` oscillates faster than the
/// solution.
pub struct Event<'a> {
    g: Box<EventFn<'a>>,
    direction: Direction,
    terminal: bool,
}

impl<'a> Event<'a> {
    /// An event at the zeros of `g`, of either direction, not terminal.
    pub fn new(g: impl Fn(f64, &[f64]) -> f64 + 'a) -> Self {
        Self { g: Box::new(g), direction: Direction::Either, terminal: false }
    }

    /// Counts only crossings in `direction`.
    pub fn with_direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Stops the solve at the first occurrence: the solution then ends at the event's time
    /// and state.
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }

    /// Which crossings count.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// Whether the event stops the solve.
    pub fn is_terminal(&self) -> bool {
        self.terminal
    }

    /// `g(t, x)`.
    pub fn eval(&self, t: f64, x: &[f64]) -> f64 {
        (self.g)(t, x)
    }
}

impl fmt::Debug for Event<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// An event that fired.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// Index of the event, in the order events were added.
    pub event: usize,
    /// Time of the zero.
    pub t: f64,
    /// State at that time.
    pub state: Vec<f64>,
}

/// Brent's zeroin on `[a, b]` with `f(a) = fa`, `f(b) = fb` of opposite signs: returns `t`
/// within `2 ε |t| + tol/2` of a zero (R. P. Brent, *Algorithms for Minimization without
/// Derivatives*, 1973, ch. 4).
pub(crate) fn brent(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    tol: f64,
) -> f64 {
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    // Bisection alone would need about 60 halvings for any f64 bracket.
    for _ in 0..200 {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // Secant.
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                // Inverse quadratic interpolation.
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            // The event function failed inside the bracket: settle for its better end.
            return if fa.abs() <= fc.abs() { a } else { c };
        }
    }
    b
}

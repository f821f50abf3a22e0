//! Where a system's expressions are written, for a system loaded from text: a derivation
//! that fails because of one expression can then say which, and the model file's loader
//! can point at it.

use std::ops::Range;
use std::sync::Arc;

use eom_sym::Id;

/// The text a system was loaded from, and where in it each of its expressions is written.
#[derive(Clone, Debug, Default)]
pub struct Source {
    /// The file's path as given, which diagnostics name.
    pub path: String,
    /// The text (a model file's contents).
    pub text: Arc<str>,
    /// Every expression as parsed (a definition's value, a body's position, a load's
    /// force …) with the byte range of its string in `text`, in file order.
    pub spans: Vec<(Id, Range<usize>)>,
}

/// The work [`largest_canonical`] may take, in products of terms: a sixth of Newton–Euler's
/// bound on canonical forms, a few tenths of a second at most (at 600 000 the scan of
/// thirty products of thirty cosines took 2 s of the 4.5 s that code generation needed to
/// refuse them).
pub const LOCATE_BUDGET: u64 = 100_000;

/// The expression of a system whose canonical form alone costs the most work.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Largest {
    /// Its byte range in the system's [`Source::text`].
    pub span: Range<usize>,
    /// The work of its canonical form, in products of terms (see [`eom_sym::Budget`]):
    /// what it adds to the forms of the expressions written before it.
    pub work: u64,
    /// Whether that work alone went past `bound`.
    pub exceeds: bool,
}

/// The expression of `system`'s source whose canonical form costs the most, each measured
/// in file order on what the ones before it left in the cache, all within `bound`
/// products of terms: the scan ends at the expression that spends it. `None` without a
/// source, or when no expression costs a hundredth of `bound`: then no one expression is
/// large, the model is as a whole (a long chain of small ones).
pub fn largest_canonical(system: &crate::System, bound: u64) -> Option<Largest> {
    let source = system.source.as_ref()?;
    let mut ex = system.exprs.clone();
    let outer = ex.set_budget(Some(bound));
    let mut best: Option<Largest> = None;
    let mut before = 0;
    for (e, span) in &source.spans {
        ex.canonical(*e);
        let used = ex.budget().map_or(0, |b| b.used);
        let work = used - before;
        before = used;
        let exceeds = ex.over_budget();
        if work > 0 && best.as_ref().is_none_or(|b| work > b.work) {
            best = Some(Largest { span: span.clone(), work, exceeds });
        }
        if exceeds {
            break;
        }
    }
    ex.restore_budget(outer);
    best.filter(|b| b.work.saturating_mul(100) >= bound)
}

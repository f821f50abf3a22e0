//! The expression parser: `Exprs::parse_declaring` on any text, then on what parsed the
//! printers (text and LaTeX), the text parsed back (it must give the same node), the
//! canonical form, a derivative by every symbol, the time derivative, and an evaluation.
#![no_main]

use eom_sym::Exprs;
use libfuzzer_sys::fuzz_target;

/// The largest [`eom_fuzz::expansion_estimate`] whose canonical form is computed.
const BUDGET: u64 = 256;

/// The largest [`Exprs::tree_size`] printed and differentiated: a tree this size prints
/// in milliseconds; derivatives of larger ones (nested `dot` of symbolic powers) are
/// exponentially large answers, not faults.
const TREE_BUDGET: u64 = 20_000;

/// The longest number (as text) derived and put in canonical form.
const MAX_DIGITS: usize = 40;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // Products of huge numbers (see `eom_fuzz::literal_magnitude`) are left out.
    if eom_fuzz::literal_magnitude(text) > 20_000 {
        return;
    }
    let mut ex = Exprs::new();
    // A few symbols of every kind, so that `dot()`/`ddot()` have coordinates to act on;
    // any other name becomes a plain symbol.
    ex.coordinate("x");
    ex.coordinate("phi");
    ex.parameter("m");
    ex.parameter("l");
    ex.input("u");
    let Ok(e) = ex.parse_declaring(text) else { return };
    if ex.tree_size(e) > TREE_BUDGET {
        return;
    }

    let printed = ex.to_text(e);
    let _ = ex.to_latex(e);
    match ex.parse(&printed) {
        Ok(back) => {
            assert!(back == e, "{text:?} printed as {printed:?}, which parses to another node")
        }
        Err(err) => panic!("{text:?} printed as {printed:?}, which does not parse: {err}"),
    }

    // Numbers of more digits than any model writes (see `eom_fuzz::longest_number`).
    if eom_fuzz::longest_number(&ex, e) > MAX_DIGITS {
        return;
    }

    // The canonical form's known blow-ups (see `eom_fuzz`) are left out.
    let canonical = eom_fuzz::expansion_estimate(&ex, e) <= BUDGET;
    let c = if canonical { ex.canonical(e) } else { e };
    let _ = ex.to_text(c);
    let symbols: Vec<_> = ex
        .names()
        .map(str::to_string)
        .collect::<Vec<_>>()
        .into_iter()
        .filter_map(|n| ex.lookup(&n))
        .collect();
    for &s in &symbols {
        let d = ex.diff(e, s);
        if ex.tree_size(d) > TREE_BUDGET {
            continue;
        }
        let _ = ex.to_text(d);
        if canonical && eom_fuzz::expansion_estimate(&ex, d) <= BUDGET {
            let _ = ex.canonical(d);
        }
    }
    let d = ex.dt(e);
    if ex.tree_size(d) <= TREE_BUDGET {
        let _ = ex.to_text(d);
    }
    let _ = ex.eval(e, &|_| Some(0.75));
    let _ = ex.eval(c, &|_| Some(0.0));
});

//! Formatting the generated source with prettyplease, the methods of a large module in
//! parallel.
//!
//! Parsing and printing take about half of code generation for a large model (a 64-link
//! chain's module is two megabytes). prettyplease prints each method of an `impl` on its
//! own, at the indentation of its nesting, with nothing between methods, so a run of
//! methods formatted inside the same nesting (`mod { impl { … } }`) gives the very lines
//! the whole file would: the module is formatted as a skeleton with one placeholder per
//! run, the runs are formatted on other threads, and their lines replace the
//! placeholders. A test checks that both ways give the same bytes.

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::CodegenError;

/// Sources shorter than this are formatted whole: threads would gain nothing.
const PARALLEL_MIN_BYTES: usize = 64 * 1024;

/// `source` formatted by prettyplease. `cuts` are byte offsets into `source` that split
/// the methods of its one `impl` block (nested one module deep) into runs: the first is
/// where the first method starts, the last where the last one ends.
pub(crate) fn format(source: &str, cuts: &[usize]) -> Result<String, CodegenError> {
    if source.len() < PARALLEL_MIN_BYTES || cuts.len() < 3 {
        return whole(source);
    }
    // Runs without a method (no Jacobians asked for) are left out.
    let runs: Vec<&str> =
        cuts.windows(2).map(|w| &source[w[0]..w[1]]).filter(|r| !r.trim().is_empty()).collect();
    let mut skeleton = String::with_capacity(cuts[0] + 64 * runs.len());
    skeleton.push_str(&source[..cuts[0]]);
    for k in 0..runs.len() {
        skeleton.push_str(&format!("fn {}() {{}}\n", placeholder(k)));
    }
    skeleton.push_str(&source[cuts[cuts.len() - 1]..]);

    // Largest runs first, taken by whichever thread is free; results kept by index, so the
    // output does not depend on the scheduling.
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by_key(|&k| std::cmp::Reverse(runs[k].len()));
    let next = AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4);
    let work = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(&k) = order.get(i) else { return done };
            done.push((k, run(runs[k])));
        }
    };
    let (skeleton, mut formatted) = std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..threads).map(|_| scope.spawn(work)).collect();
        let skeleton = whole(&skeleton);
        let mut formatted = work();
        for h in helpers {
            formatted.extend(h.join().expect("a formatting thread panicked"));
        }
        (skeleton, formatted)
    });
    let skeleton = skeleton?;
    formatted.sort_by_key(|&(k, _)| k);
    let mut lines: Vec<Vec<String>> = Vec::with_capacity(runs.len());
    for (_, r) in formatted {
        lines.push(r?);
    }

    let mut out = String::with_capacity(source.len());
    let mut k = 0;
    for line in skeleton.lines() {
        if k < lines.len() && line.trim() == format!("fn {}() {{}}", placeholder(k)) {
            for l in &lines[k] {
                out.push_str(l);
                out.push('\n');
            }
            k += 1;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    if k != lines.len() {
        return Err(CodegenError::Syntax(format!(
            "formatting: {} of {} placeholders found in the formatted module",
            k,
            lines.len()
        )));
    }
    Ok(out)
}

fn placeholder(k: usize) -> String {
    format!("__eom_run_{k}")
}

/// The whole source parsed and printed.
pub(crate) fn whole(source: &str) -> Result<String, CodegenError> {
    let file: syn::File =
        syn::parse_str(source).map_err(|e| CodegenError::Syntax(format!("{e}\n{source}")))?;
    Ok(prettyplease::unparse(&file))
}

/// A run of methods formatted at the nesting they have in the module, as lines.
fn run(methods: &str) -> Result<Vec<String>, CodegenError> {
    let text = whole(&format!("mod m {{\nimpl X {{\n{methods}}}\n}}\n"))?;
    let lines: Vec<&str> = text.lines().collect();
    // `mod m {`, `impl X {` … `}`, `}`.
    if lines.len() < 4 {
        return Err(CodegenError::Syntax(format!("formatting a run of methods gave {text}")));
    }
    Ok(lines[2..lines.len() - 2].iter().map(|l| l.to_string()).collect())
}

#[cfg(test)]
mod tests {
    use eom_mech::chain::{Base, chain};

    /// The module formatted in runs on several threads is the module formatted whole,
    /// byte for byte, with and without the Jacobians.
    #[test]
    fn runs_in_parallel_give_the_whole_file() {
        for (links, base, jacobians) in
            [(12, Base::Cart, true), (16, Base::Wheel, false), (20, Base::Cart, false)]
        {
            let eq = eom_mech::lagrange(&chain(links, base).unwrap()).unwrap();
            let opts = crate::Options { jacobians, ..crate::Options::default() };
            let (source, _, cuts) = crate::module::module(&eq, &opts);
            assert!(source.len() >= super::PARALLEL_MIN_BYTES, "{links}: {} bytes", source.len());
            let parallel = super::format(&source, &cuts).unwrap();
            assert_eq!(parallel, super::whole(&source).unwrap(), "{links} links on a {base:?}");
        }
    }
}

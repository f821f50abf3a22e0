//! Names: what a valid one looks like, and the nearest known name for a hint.

/// Names that the expression syntax reserves for functions.
pub const RESERVED: &[&str] = &["sin", "cos", "tan", "exp", "ln", "sqrt", "dot", "ddot"];

/// Whether `s` is an identifier of the expression syntax.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Whether `s` is snake_case: lowercase letters, digits and underscores, starting with a letter.
pub fn is_snake_case(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// The known name closest to `name` (edit distance at most 2, or equal ignoring case).
pub fn nearest<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    for k in known {
        let d = if k.eq_ignore_ascii_case(name) { 0 } else { distance(name, k) };
        let limit = if name.len() <= 2 { 1 } else { 2 };
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, k));
        }
    }
    best.map(|b| b.1)
}

fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_names() {
        let known = ["phi", "Theta_r", "m_r", "x"];
        assert_eq!(nearest("ph", known), Some("phi"));
        assert_eq!(nearest("theta_r", known), Some("Theta_r"));
        assert_eq!(nearest("m_q", known), Some("m_r"));
        assert_eq!(nearest("omega", known), None);
        assert!(is_identifier("Theta_r") && !is_identifier("2x") && !is_identifier("a-b"));
        assert!(is_snake_case("wheel_rod") && !is_snake_case("WheelRod"));
    }
}

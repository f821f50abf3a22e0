//! Measures of a sampled response `y(tₖ)` that moves from `initial` to `target`.

/// The settling time: the time from which on `|y − target| ≤ band` holds to the last
/// sample, interpolated linearly where the response enters the band for the last time.
/// `Some(t₀)` when it never leaves the band, `None` when the last sample is outside (not
/// settled within the record), or for an empty record.
pub fn settling_time(t: &[f64], y: &[f64], target: f64, band: f64) -> Option<f64> {
    let n = t.len().min(y.len());
    if n == 0 {
        return None;
    }
    let err = |k: usize| (y[k] - target).abs();
    let outside = |k: usize| err(k).is_nan() || err(k) > band;
    if outside(n - 1) {
        return None;
    }
    match (0..n).rev().find(|&k| outside(k)) {
        None => Some(t[0]),
        Some(k) => {
            let (e0, e1) = (err(k), err(k + 1));
            let s = if e0.is_finite() && e0 > e1 { (e0 - band) / (e0 - e1) } else { 1.0 };
            Some(t[k] + s.clamp(0.0, 1.0) * (t[k + 1] - t[k]))
        }
    }
}

/// The overshoot as a fraction of the change `|target − initial|`: how far `y` goes past
/// `target` in the direction of travel, 0 when it never does. For a return to `target =
/// 0` from a tilt, how far it swings through to the other side.
pub fn overshoot(y: &[f64], initial: f64, target: f64) -> f64 {
    let change = target - initial;
    if change == 0.0 {
        return 0.0;
    }
    let dir = change.signum();
    y.iter().map(|v| (v - target) * dir).fold(0.0, f64::max) / change.abs()
}

/// The undershoot as a fraction of the change: how far `y` first moves the wrong way (from
/// `initial`, away from `target`), 0 when it never does. A non-minimum-phase response (a
/// balancing robot backing up before it drives off) has one.
pub fn undershoot(y: &[f64], initial: f64, target: f64) -> f64 {
    let change = target - initial;
    if change == 0.0 {
        return 0.0;
    }
    let dir = change.signum();
    y.iter().map(|v| (initial - v) * dir).fold(0.0, f64::max) / change.abs()
}

/// The largest `|y|` (NaN when a sample is NaN).
pub fn peak_abs(y: &[f64]) -> f64 {
    y.iter()
        .try_fold(0.0f64, |m, v| if v.is_nan() { None } else { Some(m.max(v.abs())) })
        .unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_step() {
        // y = 1 − e^{−t}: 2 % settling at t = ln 50.
        let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t.iter().map(|t| 1.0 - (-t).exp()).collect();
        let ts = settling_time(&t, &y, 1.0, 0.02).unwrap();
        assert!((ts - 50f64.ln()).abs() < 1e-6, "{ts}");
        assert_eq!(overshoot(&y, 0.0, 1.0), 0.0);
        assert_eq!(undershoot(&y, 0.0, 1.0), 0.0);
        assert!(settling_time(&t[..100], &y[..100], 1.0, 0.02).is_none());
    }

    #[test]
    fn swing_through() {
        let y = [0.1, 0.05, -0.02, -0.01, 0.0];
        assert!((overshoot(&y, 0.1, 0.0) - 0.2).abs() < 1e-12);
        let y = [0.0, -0.1, 0.5, 1.2, 1.0];
        assert!((overshoot(&y, 0.0, 1.0) - 0.2).abs() < 1e-12);
        assert!((undershoot(&y, 0.0, 1.0) - 0.1).abs() < 1e-12);
        assert_eq!(peak_abs(&[1.0, -3.0, 2.0]), 3.0);
        assert!(peak_abs(&[1.0, f64::NAN]).is_nan());
    }
}

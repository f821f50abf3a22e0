//! Checks every derivation's result must pass: M symmetric, every coordinate moving some
//! mass, and M positive definite at the model's parameter values.

use eom_sym::{Evaluator, Symbol};

use crate::{Equations, MechError};

/// Configurations at which positive definiteness is checked: q = 0 and a few seeded ones.
const SAMPLES: usize = 8;

pub(crate) fn check(eq: &Equations) -> Result<(), MechError> {
    let ex = &eq.system.exprs;
    let n = eq.dof();
    for i in 0..n {
        for j in 0..i {
            if eq.mass_matrix[i][j] != eq.mass_matrix[j][i] {
                return Err(MechError::Asymmetric { i, j });
            }
        }
    }
    for (i, c) in eq.system.coordinates.iter().enumerate() {
        if eq.mass_matrix[i].iter().all(|&m| ex.is_zero(m)) {
            return Err(MechError::UnusedCoordinate { name: c.name.clone() });
        }
    }
    let coords = eq.coordinates();
    let mut seed = 0x00c0_ffee_u64;
    // Angles of a sequence of rotations are singular where two axes line up (z–x–z Euler
    // angles at θ = 0, a gimbal lock): `M` is singular there by the choice of coordinates,
    // not by the model. A spatial model is checked at the seeded configurations only,
    // where the chance of landing on such a set is nil; so is one with declared speeds,
    // whose `M = Wᵀ M W` is singular wherever its kinematic equations are.
    let first = usize::from(eq.system.is_spatial() || !eq.system.speeds.is_empty());
    // All entries in one evaluation, found once: they share subexpressions, and one walk
    // of the DAG serves every configuration.
    let all: Vec<eom_sym::Id> = eq.mass_matrix.iter().flatten().copied().collect();
    let entries = ex.evaluator(&all);
    for sample in first..SAMPLES {
        let values: Vec<f64> = coords
            .iter()
            .map(|_| if sample == 0 { 0.0 } else { -3.0 + 6.0 * next_unit(&mut seed) })
            .collect();
        let m = numeric_mass_matrix(eq, &entries, &coords, &values)?;
        if !cholesky_ok(&m) {
            let at = eq
                .system
                .coordinates
                .iter()
                .zip(&values)
                .map(|(c, v)| format!("{} = {v:.3}", c.name))
                .collect::<Vec<_>>()
                .join(", ");
            return Err(MechError::NotPositiveDefinite { at });
        }
    }
    Ok(())
}

/// `M` at the coordinates' `values` (and the parameters' values), from its entries.
fn numeric_mass_matrix(
    eq: &Equations,
    entries: &Evaluator,
    coords: &[Symbol],
    values: &[f64],
) -> Result<Vec<Vec<f64>>, MechError> {
    let lookup = |s: Symbol| {
        coords
            .iter()
            .position(|&c| c == s)
            .map(|i| values[i])
            .or_else(|| eq.system.parameter_value(s))
    };
    let values = entries.eval(&lookup)?;
    Ok(values.chunks(eq.dof().max(1)).map(<[f64]>::to_vec).collect())
}

/// Whether the symmetric matrix `m` has a Cholesky factor (is positive definite).
pub(crate) fn cholesky_ok(m: &[Vec<f64>]) -> bool {
    let n = m.len();
    let mut l = vec![vec![0.0; n]; n];
    let scale =
        m.iter().enumerate().map(|(i, r)| r[i].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    // The envelope: row `i` of L is zero before the first nonzero entry of row `i` of M,
    // so the sums start there (a thousand uncoupled coordinates cost `n`, not `n³`).
    let first: Vec<usize> =
        m.iter().enumerate().map(|(i, r)| (0..i).find(|&k| r[k] != 0.0).unwrap_or(i)).collect();
    for j in 0..n {
        let d = m[j][j] - (first[j]..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
        if d.is_nan() || d <= 1e-12 * scale {
            return false;
        }
        l[j][j] = d.sqrt();
        for i in j + 1..n {
            if first[i] > j {
                continue;
            }
            let from = first[i].max(first[j]);
            l[i][j] = (m[i][j] - (from..j).map(|k| l[i][k] * l[j][k]).sum::<f64>()) / l[j][j];
        }
    }
    true
}

pub(crate) fn next_unit(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

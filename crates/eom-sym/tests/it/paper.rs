//! The paper's energies, typed by hand: Lagrange's equation (9) with K (12), Π (11) and the
//! generalized forces (14) gives the Newtonian results (7) and (8).

use eom_sym::{Exprs, Id, Method};

use crate::{paper_store, s};

struct Paper {
    ex: Exprs,
    x: Id,
    phi: Id,
    k: Id,
    pi: Id,
}

fn paper() -> Paper {
    let mut ex = paper_store();
    let [x, phi, m_r, m_w, th_r, th_w, l, r, g] =
        ["x", "phi", "m_r", "m_w", "Theta_r", "Theta_w", "l", "r", "g"].map(|n| s(&mut ex, n));
    let (xd, phid) = (ex.dot(x).unwrap(), ex.dot(phi).unwrap());
    let half = ex.num(eom_sym::Rational::frac(1, 2).unwrap());
    // eq. (12): K = ½(m_r + m_w + Θ_w/r²) ẋ² − m_r ℓ ẋ φ̇ cos φ + ½(m_r ℓ² + Θ_r) φ̇²
    let r2 = ex.powi(r, 2);
    let tw = ex.div(th_w, r2);
    let mx = ex.add(&[m_r, m_w, tw]);
    let xd2 = ex.powi(xd, 2);
    let t1 = ex.mul(&[half, mx, xd2]);
    let cp = ex.cos(phi);
    let t2 = ex.mul(&[m_r, l, xd, phid, cp]);
    let l2 = ex.powi(l, 2);
    let mrl2 = ex.mul2(m_r, l2);
    let mp = ex.add2(mrl2, th_r);
    let pd2 = ex.powi(phid, 2);
    let t3 = ex.mul(&[half, mp, pd2]);
    let t12 = ex.sub(t1, t2);
    let k = ex.add2(t12, t3);
    // eq. (11): Π = m_r g ℓ cos φ
    let pi = ex.mul(&[m_r, g, l, cp]);
    Paper { ex, x, phi, k, pi }
}

/// d/dt(∂K/∂q̇) − ∂K/∂q + ∂Π/∂q − Q, eq. (9).
fn lagrange_residual(p: &mut Paper, q: Id, generalized_force: Id) -> Id {
    let ex = &mut p.ex;
    let qd = ex.dot(q).unwrap();
    let (qs, qds) = (ex.as_sym(q).unwrap(), ex.as_sym(qd).unwrap());
    let dk_dqd = ex.diff(p.k, qds);
    let term1 = ex.dt(dk_dqd);
    let term2 = ex.diff(p.k, qs);
    let term3 = ex.diff(p.pi, qs);
    let lhs = ex.sub(term1, term2);
    let lhs = ex.add2(lhs, term3);
    ex.sub(lhs, generalized_force)
}

#[test]
fn lagrange_gives_eq_7_for_phi() {
    let mut p = paper();
    let zero = p.ex.zero();
    let phi = p.phi;
    let res = lagrange_residual(&mut p, phi, zero); // Q_φ = 0, eq. (14)
    // eq. (7): Θ_r φ̈ = m_r ℓ ẍ cos φ − m_r ℓ² φ̈ + m_r g ℓ sin φ, as lhs − rhs
    let ex = &mut p.ex;
    let eq7 = ex
        .parse(
            "Theta_r*ddot(phi) - (m_r*l*ddot(x)*cos(phi) - m_r*l^2*ddot(phi) + m_r*g*l*sin(phi))",
        )
        .unwrap();
    let v = ex.equivalent(res, eq7);
    assert!(v.equal, "{} vs {}", ex.to_text(res), ex.to_text(eq7));
    assert_eq!(v.method, Method::Canonical);
}

#[test]
fn lagrange_gives_eq_8_for_x() {
    let mut p = paper();
    let q_x = p.ex.parse("-T/r").unwrap(); // eq. (14)
    let x = p.x;
    let res = lagrange_residual(&mut p, x, q_x);
    let ex = &mut p.ex;
    // eq. (8), divided by r: the x row of Lagrange's equation is eq. (8)/r.
    let eq8 = ex
        .parse(
            "(Theta_w/r*ddot(x) - (m_r*r*l*(ddot(phi)*cos(phi) - dot(phi)^2*sin(phi)) \
             - (m_w + m_r)*r*ddot(x) - T))/r",
        )
        .unwrap();
    let v = ex.equivalent(res, eq8);
    assert!(v.equal, "{} vs {}", ex.to_text(res), ex.to_text(eq8));
    assert_eq!(v.method, Method::Canonical);
}

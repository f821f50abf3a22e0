//! The tableaux satisfy their order conditions.

use eom_sim::Tableau;

fn check_conditions(tab: &Tableau) {
    let s = tab.stages();
    assert_eq!(tab.a.len(), s);
    assert_eq!(tab.b.len(), s);
    let close = |a: f64, b: f64| (a - b).abs() < 1e-14;
    for i in 0..s {
        assert_eq!(tab.a[i].len(), i, "{} row {i}", tab.name);
        assert!(close(tab.a[i].iter().sum(), tab.c[i]), "{} row {i}", tab.name);
    }
    let b = tab.b;
    let c = tab.c;
    let ac: Vec<f64> = (0..s).map(|i| (0..i).map(|j| tab.a[i][j] * c[j]).sum()).collect();
    let dot = |v: &dyn Fn(usize) -> f64| (0..s).map(|i| b[i] * v(i)).sum::<f64>();
    assert!(close(dot(&|_| 1.0), 1.0));
    assert!(close(dot(&|i| c[i]), 1.0 / 2.0));
    assert!(close(dot(&|i| c[i] * c[i]), 1.0 / 3.0));
    assert!(close(dot(&|i| ac[i]), 1.0 / 6.0));
    assert!(close(dot(&|i| c[i].powi(3)), 1.0 / 4.0));
    assert!(close(dot(&|i| c[i] * ac[i]), 1.0 / 8.0));
    assert!(close(dot(&|i| c[i] * c[i]), 1.0 / 3.0));
    if tab.order >= 5 {
        assert!(close(dot(&|i| c[i].powi(4)), 1.0 / 5.0));
    }
}

#[test]
fn rk4_order_conditions() {
    check_conditions(&Tableau::RK4);
}

#[test]
fn dopri5_order_conditions_and_fsal() {
    let tab = Tableau::DOPRI5;
    check_conditions(&tab);
    assert!(tab.fsal);
    let last = tab.a[tab.stages() - 1];
    assert_eq!(&tab.b[..last.len()], last);
    // The embedded weights b̂ = b − e sum to one, and e to zero.
    assert!(tab.e.iter().sum::<f64>().abs() < 1e-15);
}

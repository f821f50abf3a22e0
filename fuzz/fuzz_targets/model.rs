//! The model loader: `eom_model::load_str` on any text, the diagnostics rendered, and on a
//! model that loads, Lagrange's equations and Kane's method (which must agree).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match eom_model::load_str(text, "fuzz.toml") {
        Err(err) => {
            // Rendering walks the spans into the text: every one must be in range.
            let _ = err.to_string();
        }
        // The canonical form's known blow-ups (see `eom_fuzz`) are left out: the energies
        // square the velocities, so every expression must stay small.
        Ok(system)
            if eom_fuzz::roots(&system)
                .iter()
                .any(|&e| eom_fuzz::expansion_estimate(&system.exprs, e) > 16) => {}
        Ok(system) => match (eom_mech::lagrange(&system), eom_mech::kane(&system)) {
            (Ok(l), Ok(k)) => {
                let a = eom_mech::compare(&l, &k);
                assert!(a.equal, "Lagrange and Kane differ in {:?}", a.differences);
            }
            (l, k) => {
                let _ = l.map_err(|e| e.to_string());
                let _ = k.map_err(|e| e.to_string());
            }
        },
    }
});

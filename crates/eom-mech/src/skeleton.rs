//! What every method of derivation does, whatever it does in between: declare the state
//! (coordinates, speeds and their rates), compute each body's kinematics and energies and
//! each load's virtual work, split the equations into `M` and `F`, and check `M`.

use std::collections::HashMap;

use eom_sym::{Exprs, Id, Symbol};

use crate::energy::body_terms;
use crate::equations::{BodyTerms, Derivation, Form, LoadTerms};
use crate::virtual_work::load_terms;
use crate::{Equations, MechError, State, System};

/// A derivation under way: the system's copy whose store grows, its state, and the form
/// its expressions are kept in.
pub(crate) struct Skeleton {
    /// The copy of the system the derivation builds in.
    pub(crate) sys: System,
    /// The state layout.
    pub(crate) state: State,
    /// Canonical or working form.
    pub(crate) form: Form,
}

/// The energies and virtual work of a system, shared by every method.
pub(crate) struct Energies {
    /// Per body.
    pub(crate) bodies: Vec<BodyTerms>,
    /// Per frame.
    pub(crate) frames: Vec<crate::FrameTerms>,
    /// Per load.
    pub(crate) loads: Vec<LoadTerms>,
    /// `K`.
    pub(crate) kinetic: Id,
    /// The parts of `Π`: each body's, then each spring's.
    pub(crate) potential_parts: Vec<Id>,
    /// `Π`.
    pub(crate) potential: Id,
    /// `R`.
    pub(crate) dissipation: Id,
}

impl Skeleton {
    /// Starts a derivation of `system` with the coordinates' rates as speeds, its
    /// expressions in `form`.
    pub(crate) fn new(system: &System, form: Form) -> Result<Skeleton, MechError> {
        if system.coordinates.is_empty() {
            return Err(MechError::NoCoordinates);
        }
        let mut sys = system.clone();
        if form == Form::Canonical {
            // A canonical derivation makes hundreds of nodes per body (about 500 for one
            // two-axis spatial link, 1000 for a spherical one): room for them up front.
            let bodies = system.bodies.len();
            sys.exprs.reserve(1024 * bodies.clamp(1, 16));
        }
        let q: Vec<Symbol> = system.coordinates.iter().map(|c| c.symbol).collect();
        let state = State::velocities(&mut sys.exprs, &q);
        Ok(Skeleton { sys, state, form })
    }

    /// The store.
    pub(crate) fn ex(&mut self) -> &mut Exprs {
        &mut self.sys.exprs
    }

    /// Each body's kinematics and energies, each load's virtual work, and their sums.
    pub(crate) fn energies(&mut self, system: &System) -> Result<Energies, MechError> {
        self.energies_in(system, true)
    }

    /// [`Skeleton::energies`]; without `kinetic`, every body's `K` and their sum are left
    /// zero for the caller to fill in (as Kane's method does from `M`).
    pub(crate) fn energies_in(
        &mut self,
        system: &System,
        kinetic: bool,
    ) -> Result<Energies, MechError> {
        let ex = &mut self.sys.exprs;
        let (q, u) = (&self.state.coordinates, &self.state.speeds);
        let mut frames = crate::space::frame_terms(ex, &system.frames)?;
        let form = self.form;
        for f in &mut frames {
            f.angular_velocity = f.angular_velocity.map(|w| form.of(ex, w));
        }
        let bodies = body_terms(ex, system, &frames, self.form, kinetic);
        let mut loads = Vec::with_capacity(system.loads.len());
        for load in &system.loads {
            loads.push(load_terms(ex, system, (&frames, &bodies), load, q, u, self.form)?);
        }
        // Sums of canonical expressions are canonical as they are (`add` collects like
        // terms).
        let k_terms: Vec<Id> = bodies.iter().map(|b| b.kinetic_energy).collect();
        let kinetic = ex.add(&k_terms);
        let mut potential_parts: Vec<Id> = bodies.iter().map(|b| b.potential_energy).collect();
        potential_parts.extend(loads.iter().filter_map(|l| l.potential));
        let potential = ex.add(&potential_parts);
        let r_terms: Vec<Id> = loads.iter().filter_map(|l| l.dissipation).collect();
        let dissipation = ex.add(&r_terms);
        Ok(Energies { bodies, frames, loads, kinetic, potential_parts, potential, dissipation })
    }

    /// The table of partial velocities of `bodies` (their kinematics in this derivation's
    /// form) by the speeds.
    pub(crate) fn partials(&mut self, bodies: &[BodyTerms]) -> crate::partials::Partials {
        crate::partials::Partials::of(&mut self.sys.exprs, self.form, bodies, &self.state)
    }

    /// The generalized forces of eq. (10), each load's summed per coordinate.
    pub(crate) fn generalized_forces(&mut self, loads: &[LoadTerms]) -> Vec<Id> {
        let ex = &mut self.sys.exprs;
        (0..self.state.n_coordinates())
            .map(|i| {
                let parts: Vec<Id> = loads.iter().map(|l| l.generalized[i]).collect();
                ex.add(&parts)
            })
            .collect()
    }

    /// Row `i` of `M` and `Fᵢ` from a residual `Σ M_ij u̇_j − Fᵢ` linear in the rates:
    /// `M_ij = ∂r/∂u̇_j`, `Fᵢ = −r|_{u̇=0}`, in the derivation's form.
    pub(crate) fn split(&mut self, residual: Id) -> (Vec<Id>, Id) {
        let form = self.form;
        let ex = &mut self.sys.exprs;
        let rates = &self.state.speed_rates;
        if form == Form::Canonical {
            // A canonical residual's rows read off its terms, without a derivative per rate.
            let mut memo = HashMap::new();
            if let Some(split) = crate::inertial::split_row(ex, residual, &[], rates, &mut memo) {
                return split;
            }
        }
        let zero = ex.zero();
        let at_rest: HashMap<Id, Id> = rates.iter().map(|&s| (ex.sym(s), zero)).collect();
        let row = rates
            .iter()
            .map(|&a| {
                let m = ex.diff(residual, a);
                form.of(ex, m)
            })
            .collect();
        let rest = ex.subs(residual, &at_rest);
        let f = ex.neg(rest);
        (row, form.of(ex, f))
    }

    /// The equations, with `B = ∂F/∂u` where it exists, after the checks every `M` must
    /// pass (symmetric, positive definite, every coordinate moving some mass).
    pub(crate) fn finish(
        mut self,
        mut mass_matrix: Vec<Vec<Id>>,
        mut forcing: Vec<Id>,
        mut generalized_forces: Vec<Id>,
        energies: Energies,
        mut derivation: Derivation,
    ) -> Result<Equations, MechError> {
        let (mut kinetic, mut dissipation) = (energies.kinetic, energies.dissipation);
        let mut in_speeds = None;
        if !self.sys.speeds.is_empty() {
            // In the declared speeds (`crate::speeds`), within a bound of its own.
            let form = self.form;
            let outer = self.sys.exprs.set_budget(Some(crate::speeds::SPEEDS_BUDGET));
            let declared =
                (self.sys.speeds.iter().map(|s| s.symbol).collect(), self.sys.kinematics.clone());
            let change =
                crate::speeds::InSpeeds::new(&mut self.sys.exprs, declared, &self.state, form);
            // K in the speeds from the working-form velocities, so that `q̇ = W u` meets the
            // factors it cancels (`sin θ · (…)/sin θ`) before the canonical form multiplies
            // out; `M` is its Hessian in `u`.
            let system = self.sys.clone();
            self.form = Form::Working;
            let working = self.energies(&system);
            self.form = form;
            let ex = &mut self.sys.exprs;
            kinetic = change.of(ex, working?.kinetic);
            forcing = change.forcing(ex, &mass_matrix, &forcing);
            mass_matrix = change.hessian(ex, kinetic);
            let q: Vec<Id> = generalized_forces.iter().map(|&g| change.of(ex, g)).collect();
            generalized_forces = change.rows(ex, &q);
            dissipation = change.of(ex, dissipation);
            change.derivation(ex, &mut derivation);
            self.state = change.state.clone();
            let over = ex.over_budget();
            ex.restore_budget(outer);
            if over {
                return Err(MechError::TooLarge {
                    method: "the change to the declared speeds".into(),
                    what: "the equations written in the speeds, `Wᵀ (F − M Ẇ w)`".into(),
                    budget: crate::speeds::SPEEDS_BUDGET,
                    hint: "declare fewer speeds, or derive in the coordinates' rates (remove \
                           [[speeds]] and the rates)"
                        .into(),
                    at: None,
                });
            }
            in_speeds = Some(change);
        }
        let constraints = if !self.sys.has_constraints() {
            None
        } else {
            let system = self.sys.clone();
            let (ex, form) = (&mut self.sys.exprs, self.form);
            crate::constraint::constraints(ex, &system, &self.state, in_speeds.as_ref(), form)?
        };
        let inputs: Vec<Symbol> = self.sys.inputs.iter().map(|u| u.symbol).collect();
        let form = self.form;
        let input_matrix = input_matrix(self.ex(), &forcing, &inputs, form);
        let equations = Equations {
            state: self.state,
            form,
            mass_matrix,
            forcing,
            input_matrix,
            kinetic_energy: kinetic,
            potential_energy: energies.potential,
            dissipation,
            generalized_forces,
            bodies: energies.bodies,
            frames: energies.frames,
            loads: energies.loads,
            constraints,
            derivation,
            system: self.sys,
        };
        crate::check::check(&equations)?;
        Ok(equations)
    }
}

/// `∂F/∂u` when `F` is affine in `u` (`None` otherwise): in the canonical form read off the
/// derivatives' forms, in the working form proved by `∂²F/∂u² = 0` (exactly, by
/// [`Exprs::equivalent`]).
fn input_matrix(
    ex: &mut Exprs,
    forcing: &[Id],
    inputs: &[Symbol],
    form: Form,
) -> Option<Vec<Vec<Id>>> {
    let zero = ex.zero();
    let mut b = Vec::with_capacity(forcing.len());
    for &f in forcing {
        let mut row = Vec::with_capacity(inputs.len());
        for &u in inputs {
            let d = ex.diff(f, u);
            let d = form.of(ex, d);
            let affine = match form {
                Form::Canonical => !inputs.iter().any(|&w| ex.contains(d, w)),
                Form::Working => inputs.iter().all(|&w| {
                    !ex.contains(d, w) || {
                        let dd = ex.diff(d, w);
                        ex.is_zero(dd) || ex.equivalent(dd, zero).equal
                    }
                }),
            };
            if !affine {
                return None;
            }
            row.push(d);
        }
        b.push(row);
    }
    Some(b)
}

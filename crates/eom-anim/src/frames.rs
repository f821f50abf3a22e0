//! The scene evaluated along a trajectory: numbers per frame.

use eom_mech::Shape;
use eom_sim::Solution;
use eom_sym::{Id, Tape};

use crate::AnimError;
use crate::scene::Scene;

/// One shape at one instant: the model's [`Shape`], its expressions evaluated.
pub type Geometry = Shape<f64>;

/// Everything drawn at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The time.
    pub t: f64,
    /// The scene's parts, in order.
    pub parts: Vec<Geometry>,
    /// Fixed pivots.
    pub pivots: Vec<[f64; 2]>,
    /// Pins between bodies.
    pub pins: Vec<[f64; 2]>,
    /// Centres of mass.
    pub centres: Vec<[f64; 2]>,
}

/// A scene along a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Frames {
    /// The system's name.
    pub name: String,
    /// The system's title.
    pub title: String,
    /// The unit of lengths (of the first coordinate that is a length), for the scale bar.
    pub unit: String,
    /// The height of the ground (at the first frame: the ground is flat and still).
    pub ground: Option<f64>,
    /// One frame per sample of the trajectory.
    pub frames: Vec<Frame>,
}

impl Scene {
    /// Evaluates the scene at every sample of `solution` (states `[q, q̇]`, inputs as
    /// recorded), with `parameters` in the system's order.
    ///
    /// Fails when a value is not finite, or the sizes do not match the scene.
    pub fn frames(&self, parameters: &[f64], solution: &Solution) -> Result<Frames, AnimError> {
        let s = &self.symbols;
        let n = s.coordinates.len();
        if parameters.len() != s.parameters.len() {
            return Err(AnimError::Size {
                what: "parameters",
                expected: s.parameters.len(),
                got: parameters.len(),
            });
        }
        // The state starts with the coordinates, whatever speeds follow (the coordinates'
        // rates, declared speeds, or the independent ones of a constrained model): the
        // shapes are where the bodies are.
        if solution.n_states() < n {
            return Err(AnimError::Size { what: "states", expected: n, got: solution.n_states() });
        }
        if solution.n_inputs() != s.inputs.len() {
            return Err(AnimError::Size {
                what: "inputs",
                expected: s.inputs.len(),
                got: solution.n_inputs(),
            });
        }
        let mut outputs: Vec<Id> = Vec::new();
        for p in &self.parts {
            match &p.shape {
                Shape::Rod { from, to } => outputs.extend(from.iter().chain(to)),
                Shape::Disc { centre, radius, angle } => {
                    outputs.extend(centre.iter().chain([radius]).chain(angle));
                }
                Shape::Box { centre, size, angle } => {
                    outputs.extend(centre.iter().chain(size).chain(angle));
                }
                Shape::Point { at } => outputs.extend(at),
            }
        }
        for p in self.pivots.iter().chain(&self.pins).chain(&self.centres) {
            outputs.extend(p);
        }
        outputs.extend(self.ground);
        let inputs: Vec<_> =
            s.coordinates.iter().chain(&s.parameters).chain(&s.inputs).copied().collect();
        let tape = Tape::compile(&self.exprs, &inputs, &outputs)
            .map_err(|e| AnimError::Kinematics(e.to_string()))?;
        let mut scratch = tape.new_scratch();
        let mut values = vec![0.0; outputs.len()];
        let mut args = vec![0.0; inputs.len()];
        let mut frames = Vec::with_capacity(solution.len());
        let mut ground = None;
        for (k, &t) in solution.times().iter().enumerate() {
            args[..n].copy_from_slice(&solution.state(k)[..n]);
            args[n..n + parameters.len()].copy_from_slice(parameters);
            args[n + parameters.len()..].copy_from_slice(solution.input(k));
            tape.eval(&args, &mut scratch, &mut values);
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(AnimError::NotFinite { what: self.exprs.to_text(outputs[i]), t });
            }
            let mut v = Cursor { values: &values, at: 0 };
            let parts = self
                .parts
                .iter()
                .map(|p| match &p.shape {
                    Shape::Rod { .. } => Shape::Rod { from: v.point(), to: v.point() },
                    Shape::Disc { angle, .. } => Shape::Disc {
                        centre: v.point(),
                        radius: v.next(),
                        angle: angle.map(|_| v.next()),
                    },
                    Shape::Box { angle, .. } => Shape::Box {
                        centre: v.point(),
                        size: v.point(),
                        angle: angle.map(|_| v.next()),
                    },
                    Shape::Point { .. } => Shape::Point { at: v.point() },
                })
                .collect();
            let mut points = |n: usize| (0..n).map(|_| v.point()).collect::<Vec<_>>();
            let pivots = points(self.pivots.len());
            let pins = points(self.pins.len());
            let centres = points(self.centres.len());
            if k == 0 && self.ground.is_some() {
                ground = Some(v.next());
            }
            frames.push(Frame { t, parts, pivots, pins, centres });
        }
        Ok(Frames {
            name: self.name.clone(),
            title: self.title.clone(),
            unit: self.unit.clone(),
            ground,
            frames,
        })
    }
}

/// Reads the tape's outputs in the order they were listed.
struct Cursor<'a> {
    values: &'a [f64],
    at: usize,
}

impl Cursor<'_> {
    fn next(&mut self) -> f64 {
        let v = self.values.get(self.at).copied().unwrap_or(0.0);
        self.at += 1;
        v
    }
    fn point(&mut self) -> [f64; 2] {
        [self.next(), self.next()]
    }
}

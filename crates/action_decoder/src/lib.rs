//! rPRAE's action decoder, natively: an LSTM cell fed its own joints (and the
//! initial image) from the initial posture, one step at a time, stopped at the
//! first step whose end-of-action probability reaches the threshold.
//!
//! onnxruntime runs the same decoder from the bundle's `action_decoder.onnx`,
//! all `max_steps` steps unrolled, at about 0.6 us of overhead per graph node
//! (14 nodes a step); here a step is two small matrix-vector products and a
//! few hundred `tanh`, and a fast action stops at half the steps. The weights
//! are the graph's own, in its layout (`rprae_train.bundle.export._ActionDecoder`):
//!
//! | weight | shape | |
//! |---|---|---|
//! | `cell` | (J + 1 + I + U, 4U) | the cell's input (row, image, h) to its gates i, f, g, o; i, f, o halved |
//! | `cell_bias` | (4U,) | |
//! | `scale`, `shift` | (4U,) | gate = tanh(.) * scale + shift: sigmoid(x) = (1 + tanh(x / 2)) / 2 |
//! | `head` | (U, J + 1) | joints and half the stop logit, from h |
//! | `head_bias` | (J + 1,) | |
//! | `stop_z` | (Z, J + 1) | half the stop logit from z (zero on the joints' columns) |
//! | `init` | (2U, Z [+ I]) | the initial (h, c) from z [and the image, then tanh] |
//! | `init_bias` | (2U,) | |
//! | `arm` | (2, U), (2,) | the arm gate: each arm's probability of moving, from the initial h |
//!
//! J joints, I image features, U units, Z latent. Every input is validated and
//! an [`Error`] returned instead of a panic: the Python binding relies on it.

mod kernel;
mod panels;

use panels::Panels;

use thiserror::Error;

/// What can be wrong with the weights or an input; each message names it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    #[error("{name} has {found} values where the decoder's shape needs {expected}")]
    Length {
        name: &'static str,
        found: usize,
        expected: usize,
    },
    #[error("{name} has {value} at index {index}: values must be finite")]
    NonFinite {
        name: &'static str,
        index: usize,
        value: f32,
    },
    #[error("{0}")]
    Invalid(String),
}

/// The decoder's dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape {
    pub joints: usize,
    pub image: usize,
    pub units: usize,
    pub z: usize,
}

/// The arm gate's head and which arm each joint belongs to (0 or 1).
#[derive(Debug, Clone)]
pub struct Arm {
    pub weight: Vec<f32>,
    pub bias: Vec<f32>,
    pub of_joint: Vec<usize>,
}

/// The weights, in the graph's layout (see the crate's documentation).
#[derive(Debug, Clone)]
pub struct Weights {
    pub cell: Vec<f32>,
    pub cell_bias: Vec<f32>,
    pub scale: Vec<f32>,
    pub shift: Vec<f32>,
    pub head: Vec<f32>,
    pub head_bias: Vec<f32>,
    pub stop_z: Vec<f32>,
    pub init: Vec<f32>,
    pub init_bias: Vec<f32>,
    /// Whether the initial state reads the image (then through tanh), as with the arm gate.
    pub init_image: bool,
    pub arm: Option<Arm>,
}

/// A generated trajectory: `steps` rows of `joints` values, row 0 the initial posture.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub joints: Vec<f32>,
    /// The end-of-action probability of each row (row 0's is unused: 0.5).
    pub stop: Vec<f32>,
    pub steps: usize,
}

/// A decoder whose weights were checked against its shape.
#[derive(Debug, Clone)]
pub struct Decoder {
    shape: Shape,
    w: Weights, // the biases, scales and the arm head, as given
    cell: Panels,
    head: Panels,
    stop_z: Panels,
    init: Panels, // transposed: (inputs, 2U)
}

impl Decoder {
    pub fn new(shape: Shape, w: Weights) -> Result<Self, Error> {
        let Shape {
            joints: j,
            image: i,
            units: u,
            z,
        } = shape;
        if j == 0 || u == 0 || z == 0 {
            return Err(Error::Invalid(format!(
                "the decoder's dimensions must be positive, got {shape:?}"
            )));
        }
        let init_in = z + if w.init_image { i } else { 0 };
        let mut checks: Vec<(&'static str, &[f32], usize)> = vec![
            ("cell", &w.cell, (j + 1 + i + u) * 4 * u),
            ("cell_bias", &w.cell_bias, 4 * u),
            ("scale", &w.scale, 4 * u),
            ("shift", &w.shift, 4 * u),
            ("head", &w.head, u * (j + 1)),
            ("head_bias", &w.head_bias, j + 1),
            ("stop_z", &w.stop_z, z * (j + 1)),
            ("init", &w.init, 2 * u * init_in),
            ("init_bias", &w.init_bias, 2 * u),
        ];
        if let Some(arm) = &w.arm {
            checks.push(("arm weight", &arm.weight, 2 * u));
            checks.push(("arm bias", &arm.bias, 2));
            if arm.of_joint.len() != j || arm.of_joint.iter().any(|&a| a > 1) {
                return Err(Error::Invalid(format!(
                    "the arm of each of the {j} joints must be 0 or 1, got {:?}",
                    arm.of_joint
                )));
            }
        }
        for (name, values, expected) in checks {
            check(name, values, expected)?;
        }
        Ok(Decoder {
            shape,
            cell: Panels::new(&w.cell, j + 1 + i + u, 4 * u),
            head: Panels::new(&w.head, u, j + 1),
            stop_z: Panels::new(&w.stop_z, z, j + 1),
            init: Panels::transposed(&w.init, init_in, 2 * u),
            w,
        })
    }

    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// The trajectory from latent `z` (Z), initial posture `start` (J) and
    /// image `image` (I): rows up to and with the first step whose stop
    /// probability reaches `threshold`, at most `max_steps` rows.
    pub fn decode(
        &self,
        z: &[f32],
        start: &[f32],
        image: &[f32],
        max_steps: usize,
        threshold: f32,
    ) -> Result<Trajectory, Error> {
        check("z", z, self.shape.z)?;
        check("start", start, self.shape.joints)?;
        check("image", image, self.shape.image)?;
        if max_steps < 2 {
            return Err(Error::Invalid(format!("max_steps must be at least 2, got {max_steps}")));
        }
        if !(threshold > 0.0 && threshold < 1.0) {
            return Err(Error::Invalid(format!(
                "threshold must be a probability in (0, 1), got {threshold}"
            )));
        }
        Ok(kernel::decode(self, z, start, image, max_steps, threshold))
    }
}

fn check(name: &'static str, values: &[f32], expected: usize) -> Result<(), Error> {
    if values.len() != expected {
        return Err(Error::Length {
            name,
            found: values.len(),
            expected,
        });
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite {
            name,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

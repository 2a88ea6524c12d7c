//! The default inference engine: tract, called directly.
//!
//! Through ort's tract shim a network cost about a quarter more, for two reasons this file
//! removes:
//! - tract turns each ONNX `Elu` into five passes over the tensor (exp, subtract, multiply,
//!   compare, select), each writing a tensor of its own: a quarter of ED-R-S's time. Here `Elu`
//!   is one pass ([`FusedElu`]) that computes the same values bit for bit (tract's own
//!   vectorised exp, then the same subtraction, product and choice).
//! - the shim builds a fresh run state, with every intermediate tensor, on each call; here one
//!   state lives as long as the network.

use super::onnx::Port;
use std::path::Path;
use tract_onnx::pb::NodeProto;
use tract_onnx::prelude::*;
use tract_onnx::tract_core::internal::*;
use tract_onnx::tract_core::tract_linalg;
use tract_onnx::tract_hir::infer::{Factoid, InferenceOp};
use tract_onnx::tract_hir::ops::element_wise::ElementWiseOp as Elementwise;
use tract_onnx::tract_hir::ops::expandable::expand;

/// Elements of an `Elu` input handed to the exp kernel at a time (a buffer on the stack).
const ELU_BLOCK: usize = 2048;

tract_onnx::tract_core::element_wise!(fused_elu, FusedElu { alpha: f32 },
    [f32] => |op, xs| {
        let exp = tract_linalg::Func::Exp.ew_f32()?;
        let mut buf = [0f32; ELU_BLOCK];
        for block in xs.chunks_mut(ELU_BLOCK) {
            let e = &mut buf[..block.len()];
            e.copy_from_slice(block);
            exp.run(e)?;
            for (x, e) in block.iter_mut().zip(e.iter()) {
                // As tract's expansion: iff(0 < x, x, alpha * (exp(x) - 1)).
                *x = if 0.0 < *x { *x } else { op.alpha * (*e - 1.0) };
            }
        }
        Ok(())
    }
);

/// `Elu` as one [`FusedElu`] pass. (With alpha 0 tract's own translation is kept: it folds the
/// product by zero into a constant +0, where the fused pass would give -0 for negative inputs.
/// The fused pass is f32 only, as the networks here are; the interface check refuses other
/// input types.)
fn elu_op(alpha: f32) -> Box<dyn InferenceOp> {
    if alpha == 0.0 {
        expand(tract_onnx::tract_hir::ops::activations::Elu(alpha))
    } else {
        expand(Elementwise(fused_elu(alpha).0))
    }
}

/// The ONNX `Elu` translation registered in place of tract's.
fn elu(
    _: &tract_onnx::model::ParsingContext,
    node: &NodeProto,
) -> TractResult<(Box<dyn InferenceOp>, Vec<String>)> {
    Ok((elu_op(node.get_attr_opt("alpha")?.unwrap_or(1.0)), vec![]))
}

/// A network loaded into tract, with its run state.
pub(super) struct TractEngine {
    /// The run state (it holds its plan).
    state: TypedSimpleState,
    outputs: Vec<String>,
}

/// The dimensions an ONNX input declares (-1 where it is free), or None when it is not f32.
/// (Outputs are read from the built model instead: an ONNX file need not declare them.)
fn declared_dims(fact: &InferenceFact) -> Option<Vec<i64>> {
    if let Some(dt) = fact.datum_type.concretize() {
        if dt != f32::datum_type() {
            return None;
        }
    }
    Some(
        fact.shape
            .dims()
            .map(|d| d.concretize().and_then(|d| d.to_i64().ok()).unwrap_or(-1))
            .collect(),
    )
}

fn outlet_name(model: &InferenceModel, o: OutletId) -> String {
    model
        .outlet_label(o)
        .map(str::to_owned)
        .unwrap_or_else(|| model.node(o.node).name.clone())
}

impl TractEngine {
    /// Reads the model at `path` and says what it takes, as the file declares it;
    /// [`TractEngine::build`] then fixes the input shapes, optimises and says what it gives.
    pub(super) fn read(path: &Path) -> Result<(InferenceModel, Vec<Port>), String> {
        let mut onnx = tract_onnx::onnx();
        onnx.op_register.insert("Elu", elu);
        let model = onnx.model_for_path(path).map_err(|e| format!("{e:#}"))?;
        let inputs = model
            .input_outlets()
            .map_err(|e| e.to_string())?
            .iter()
            .map(|&o| {
                let fact = model.outlet_fact(o).map_err(|e| e.to_string())?;
                Ok((outlet_name(&model, o), declared_dims(fact)))
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok((model, inputs))
    }

    /// Fixes each input's shape (`shapes`, in the model's input order), optimises the model and
    /// makes its run state; gives the outputs as the optimised model has them.
    pub(super) fn build(
        mut model: InferenceModel,
        shapes: &[Vec<usize>],
    ) -> Result<(TractEngine, Vec<Port>), String> {
        for (i, shape) in shapes.iter().enumerate() {
            model = model
                .with_input_fact(i, f32::fact(shape).into())
                .map_err(|e| format!("{e:#}"))?;
        }
        let names = model
            .output_outlets()
            .map_err(|e| e.to_string())?
            .iter()
            .map(|&o| outlet_name(&model, o))
            .collect::<Vec<_>>();
        let optimised = model.into_optimized().map_err(|e| format!("{e:#}"))?;
        let outputs = names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let fact = optimised.output_fact(i).map_err(|e| e.to_string())?;
                let dims = (fact.datum_type == f32::datum_type())
                    .then(|| fact.shape.as_concrete())
                    .flatten()
                    .map(|d| d.iter().map(|&v| v as i64).collect());
                Ok((name.clone(), dims))
            })
            .collect::<Result<Vec<Port>, String>>()?;
        let plan = optimised.into_runnable().map_err(|e| format!("{e:#}"))?;
        let state = plan.spawn().map_err(|e| format!("{e:#}"))?;
        Ok((
            TractEngine {
                state,
                outputs: names,
            },
            outputs,
        ))
    }

    /// Runs the network on `inputs` (each a name, a shape and its values, in the model's input
    /// order: tract takes them by position) and gives each output by name.
    pub(super) fn run(
        &mut self,
        inputs: &[(&str, &[usize], &[f32])],
    ) -> Result<Vec<(String, Vec<f32>)>, String> {
        let values = inputs
            .iter()
            .map(|(_, shape, data)| {
                Tensor::from_shape(shape, data)
                    .map(TValue::from)
                    .map_err(|e| e.to_string())
            })
            .collect::<Result<TVec<_>, String>>()?;
        let out = self.state.run(values).map_err(|e| format!("{e:#}"))?;
        out.iter()
            .zip(&self.outputs)
            .map(|(t, name)| {
                let plain = t
                    .try_as_plain_ram()
                    .map_err(|e| format!("output `{name}`: {e}"))?;
                let v = plain
                    .as_slice::<f32>()
                    .map_err(|e| format!("output `{name}`: {e}"))?;
                Ok((name.clone(), v.to_vec()))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `op` on `x`, through a one-node model optimised as a network's would be.
    fn apply(op: Box<dyn InferenceOp>, x: &[f32]) -> Vec<f32> {
        let mut m = InferenceModel::default();
        let source = m.add_source("x", f32::fact([x.len()]).into()).unwrap();
        let y = m.wire_node("elu", op, &[source]).unwrap();
        m.select_output_outlets(&y).unwrap();
        let out = m
            .into_optimized()
            .unwrap()
            .into_runnable()
            .unwrap()
            .run(tvec!(Tensor::from_shape(&[x.len()], x).unwrap().into()))
            .unwrap();
        out[0]
            .try_as_plain_ram()
            .unwrap()
            .as_slice::<f32>()
            .unwrap()
            .to_vec()
    }

    /// The one-pass `Elu` gives the bits of tract's own, for the alphas a network may carry
    /// (0 included) and the values where an `Elu` can go wrong: both zeros, the smallest
    /// numbers, large negatives, infinities, NaN, and a run longer than one exp block.
    #[test]
    fn one_pass_elu_gives_the_bits_of_tracts_own() {
        let mut x = vec![
            0.0,
            -0.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1e-30,
            -1e-30,
            -1e-7,
            -88.0,
            -104.0,
            -1e30,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            3.5,
        ];
        x.extend((0..3 * ELU_BLOCK + 7).map(|i| (i as f32 * 0.37).sin() * 6.0));
        for alpha in [1.0, 0.5, 2.0, 0.0] {
            let fused = apply(elu_op(alpha), &x);
            let stock = apply(
                expand(tract_onnx::tract_hir::ops::activations::Elu(alpha)),
                &x,
            );
            for (i, (a, b)) in fused.iter().zip(&stock).enumerate() {
                assert_eq!(
                    a.to_bits(),
                    b.to_bits(),
                    "alpha {alpha}, x = {}: {a} against tract's {b}",
                    x[i]
                );
            }
            // And both are an Elu: far below zero it is -alpha (+0 for alpha 0), above zero x.
            let at = |v: f32| fused[x.iter().position(|&y| y == v).unwrap()];
            if alpha > 0.0 {
                assert!(
                    (at(-88.0) + alpha).abs() < 1e-6,
                    "alpha {alpha}: {}",
                    at(-88.0)
                );
            } else {
                assert_eq!(at(-88.0).to_bits(), 0.0f32.to_bits());
            }
            assert_eq!(at(3.5), 3.5);
        }
    }
}

//! A direct interpreter of tapes, work vector and all, as CasADi's own virtual machine runs them.
//!
//! It shares nothing with the SSA lowering and the optimisation passes but the operations' semantics
//! ([`Op::eval`](crate::op::Op::eval)), so comparing the two is an independent check of lowering and passes,
//! and comparing it with a tape's golden vectors checks those semantics against CasADi's.

use crate::tape::{Instr, Tape};

/// Runs a validated tape at `inputs` (each flattened column-major) and returns its outputs.
///
/// A slot read before it is written reads NaN, and an output element never written is NaN (lowering
/// rejects both).
///
/// # Panics
///
/// If `inputs` does not match the tape's inputs in number and sizes.
#[must_use]
pub fn run(tape: &Tape, inputs: &[Vec<f64>]) -> Vec<Vec<f64>> {
    assert_eq!(
        inputs.len(),
        tape.inputs.len(),
        "{}: wrong number of inputs",
        tape.name
    );
    let mut work = vec![f64::NAN; tape.n_work];
    let mut outputs: Vec<Vec<f64>> = tape
        .outputs
        .iter()
        .map(|o| vec![f64::NAN; o.numel()])
        .collect();
    for ins in &tape.instructions {
        match *ins {
            Instr::Input { dst, arg, nz } => work[dst] = inputs[arg][nz],
            Instr::Const { dst, value } => work[dst] = value,
            Instr::Output { out, nz, src } => outputs[out][nz] = work[src],
            Instr::Op { op, dst, ref args } => {
                let x = work[args[0]];
                let y = args.get(1).map_or(0.0, |&w| work[w]);
                work[dst] = op.eval(x, y);
            }
        }
    }
    outputs
}

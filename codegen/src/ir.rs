//! The program the renderer optimises and prints: a tape in static single assignment (SSA) form.
//!
//! CasADi reuses work slots, so one slot holds many values over a tape's life. Lowering replaces each slot
//! by the value it holds at each point ([`Operand`]): an SSA variable ([`Var`]) defined by one statement, an
//! input element, or a constant. Constants and inputs are not statements of their own; they appear inline
//! wherever they are used, so that a statement is exactly one arithmetic operation.

use std::collections::BTreeMap;

use crate::error::TapeError;
use crate::op::Op;
use crate::tape::{Instr, Tape};

/// An SSA variable, printed `v<N>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Var(pub u32);

/// A value a statement reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operand {
    Var(Var),
    /// Element `nz` (column-major) of input `arg`.
    Input {
        arg: usize,
        nz: usize,
    },
    /// A finite constant.
    Const(f64),
}

impl Operand {
    /// A totally ordered identity of the operand, which tells two equal operands apart from two merely
    /// numerically equal ones (`0.0` and `-0.0` differ here).
    #[must_use]
    pub fn key(self) -> (u8, u64, u64) {
        match self {
            Operand::Var(Var(v)) => (0, u64::from(v), 0),
            Operand::Input { arg, nz } => (1, arg as u64, nz as u64),
            Operand::Const(c) => (2, c.to_bits(), 0),
        }
    }
}

/// One operation of the program.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `dst = op(args)`, with `args.len() == op.arity()`.
    Op {
        dst: Var,
        op: Op,
        args: Vec<Operand>,
    },
    /// `(sin, cos) = sin_cos(arg)`: a sine and a cosine of the same value in one call.
    SinCos { sin: Var, cos: Var, arg: Operand },
}

impl Stmt {
    /// The operands the statement reads.
    #[must_use]
    pub fn args(&self) -> &[Operand] {
        match self {
            Stmt::Op { args, .. } => args,
            Stmt::SinCos { arg, .. } => std::slice::from_ref(arg),
        }
    }

    /// The operands, to rewrite them.
    pub fn args_mut(&mut self) -> &mut [Operand] {
        match self {
            Stmt::Op { args, .. } => args,
            Stmt::SinCos { arg, .. } => std::slice::from_mut(arg),
        }
    }

    /// The variables the statement defines: one, or two for [`Stmt::SinCos`].
    #[must_use]
    pub fn defs(&self) -> Vec<Var> {
        match *self {
            Stmt::Op { dst, .. } => vec![dst],
            Stmt::SinCos { sin, cos, .. } => vec![sin, cos],
        }
    }
}

/// A run of statements executed only when `cond` is nonzero (`crate::guards`): the arithmetic masked by
/// `if_else_zero(cond, ·)`, skipped when the mask is 0: a slot of the tape (an obstacle, a bad region) that
/// is unused, or a far-field factor that is saturated. When skipped, every variable in `escapes` (the
/// block's definitions read after it) is 0.0.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// The condition: an input element (`params[k]`, a slot's `active` flag) or a computed value.
    pub cond: Operand,
    /// The input condition that is 0 whenever `cond` is (a factor's slot), if any: the block is skipped
    /// with that slot too. `None` for a block of an input condition.
    pub inside: Option<Operand>,
    /// The statements `stmts[start..end]`.
    pub start: usize,
    pub end: usize,
    /// The block's definitions that statements after it or outputs read, in order of definition.
    pub escapes: Vec<Var>,
}

/// A straight-line program: statements in order, then each output's elements (column-major); some runs of
/// statements may be guarded [`Block`]s.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    pub stmts: Vec<Stmt>,
    pub outputs: Vec<Vec<Operand>>,
    /// One more than the largest variable number in use: the next fresh variable.
    pub next_var: u32,
    /// Guarded runs of `stmts`, disjoint and in order; empty until [`crate::guards::guard_slots`] runs.
    pub blocks: Vec<Block>,
}

impl Program {
    /// Lowers a validated tape to SSA form: one statement per arithmetic instruction, `OP_ASSIGN` included
    /// (copy propagation removes it).
    ///
    /// # Errors
    ///
    /// An instruction that reads a work slot no earlier instruction wrote, or an output element that is
    /// written twice or never.
    pub fn lower(tape: &Tape) -> Result<Program, TapeError> {
        let mut slots: Vec<Option<Operand>> = vec![None; tape.n_work];
        let mut outputs: Vec<Vec<Option<Operand>>> =
            tape.outputs.iter().map(|o| vec![None; o.numel()]).collect();
        let mut program = Program {
            stmts: Vec::new(),
            outputs: Vec::new(),
            next_var: 0,
            blocks: Vec::new(),
        };
        for (index, ins) in tape.instructions.iter().enumerate() {
            let read = |w: usize, op: &str| {
                slots[w].ok_or_else(|| TapeError::Instruction {
                    index,
                    op: op.to_owned(),
                    message: format!("reads work slot {w} before any instruction writes it"),
                })
            };
            match *ins {
                Instr::Input { dst, arg, nz } => slots[dst] = Some(Operand::Input { arg, nz }),
                Instr::Const { dst, value } => slots[dst] = Some(Operand::Const(value)),
                Instr::Output { out, nz, src } => {
                    let value = read(src, "OP_OUTPUT")?;
                    if outputs[out][nz].replace(value).is_some() {
                        return Err(TapeError::Instruction {
                            index,
                            op: "OP_OUTPUT".to_owned(),
                            message: format!(
                                "writes element {nz} of output `{}` twice",
                                tape.outputs[out].name
                            ),
                        });
                    }
                }
                Instr::Op { op, dst, ref args } => {
                    let args = args
                        .iter()
                        .map(|&w| read(w, op.name()))
                        .collect::<Result<Vec<_>, _>>()?;
                    let var = program.fresh();
                    program.stmts.push(Stmt::Op { dst: var, op, args });
                    slots[dst] = Some(Operand::Var(var));
                }
            }
        }
        for (out, elements) in outputs.into_iter().enumerate() {
            let dense = elements.iter().enumerate().map(|(nz, e)| {
                e.ok_or_else(|| {
                    TapeError::Invalid(format!(
                        "element {nz} of output `{}` is never written (outputs must be dense)",
                        tape.outputs[out].name
                    ))
                })
            });
            program.outputs.push(dense.collect::<Result<_, _>>()?);
        }
        Ok(program)
    }

    /// A new variable, distinct from every other of the program.
    pub fn fresh(&mut self) -> Var {
        let v = Var(self.next_var);
        self.next_var += 1;
        v
    }

    /// The number of arithmetic operations: one per statement (a `sin_cos` call counts once).
    #[must_use]
    pub fn n_ops(&self) -> usize {
        self.stmts.len()
    }

    /// The number of operations skipped when an input condition is 0, per input condition (in order of
    /// first appearance): its own blocks' and those of the computed conditions inside it.
    #[must_use]
    pub fn guarded_ops(&self) -> Vec<(Operand, usize)> {
        let mut counts: Vec<(Operand, usize)> = Vec::new();
        for b in &self.blocks {
            let Some(input) = b
                .inside
                .or(matches!(b.cond, Operand::Input { .. }).then_some(b.cond))
            else {
                continue;
            };
            let n = b.end - b.start;
            match counts.iter_mut().find(|(c, _)| c.key() == input.key()) {
                Some((_, total)) => *total += n,
                None => counts.push((input, n)),
            }
        }
        counts
    }

    /// The computed conditions' blocks: how many distinct conditions, and their operations in all.
    #[must_use]
    pub fn computed_guards(&self) -> (usize, usize) {
        let mut conditions: Vec<(u8, u64, u64)> = Vec::new();
        let mut ops = 0;
        for b in self
            .blocks
            .iter()
            .filter(|b| matches!(b.cond, Operand::Var(_)))
        {
            if !conditions.contains(&b.cond.key()) {
                conditions.push(b.cond.key());
            }
            ops += b.end - b.start;
        }
        (conditions.len(), ops)
    }

    /// Evaluates the program at `inputs` (each flattened column-major) with the semantics of [`Op::eval`];
    /// a guarded block whose condition is 0 is skipped and its escaping variables are 0.
    ///
    /// # Panics
    ///
    /// If an input is shorter than the program reads, or the program reads a variable before defining it
    /// (which neither lowering nor any pass produces).
    #[must_use]
    pub fn eval(&self, inputs: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let mut vars: BTreeMap<Var, f64> = BTreeMap::new();
        let value = |vars: &BTreeMap<Var, f64>, o: Operand| match o {
            Operand::Var(v) => vars[&v],
            Operand::Input { arg, nz } => inputs[arg][nz],
            Operand::Const(c) => c,
        };
        let mut blocks = self.blocks.iter().peekable();
        let mut i = 0;
        while i < self.stmts.len() {
            if let Some(b) = blocks.next_if(|b| b.start == i)
                && value(&vars, b.cond) == 0.0
            {
                for v in &b.escapes {
                    vars.insert(*v, 0.0);
                }
                i = b.end;
                continue;
            }
            let stmt = &self.stmts[i];
            i += 1;
            match stmt {
                Stmt::Op { dst, op, args } => {
                    let x = value(&vars, args[0]);
                    let y = args.get(1).map_or(0.0, |&a| value(&vars, a));
                    vars.insert(*dst, op.eval(x, y));
                }
                Stmt::SinCos { sin, cos, arg } => {
                    let x = value(&vars, *arg);
                    vars.insert(*sin, Op::Sin.eval(x, 0.0));
                    vars.insert(*cos, Op::Cos.eval(x, 0.0));
                }
            }
        }
        self.outputs
            .iter()
            .map(|out| out.iter().map(|&o| value(&vars, o)).collect())
            .collect()
    }
}

//! Small optimisation passes over a [`Program`], each one safe under IEEE semantics without fast-math.
//!
//! LLVM does not do these itself when fast-math is off, because it cannot prove them exact (`pow(x, 3.0)`)
//! or does not know the functions (`sin` and `cos` of the same value). Each pass keeps the program's value,
//! bit for bit, for every input including ±0, infinities and NaN, except where its doc says otherwise.
//! [`optimise`] runs them in an order where each one sets up the next.

use std::collections::{BTreeMap, BTreeSet};

use crate::ir::{Operand, Program, Stmt, Var};
use crate::op::Op;

/// Runs every pass: copy propagation, constant folding, power expansion, dead-code elimination, sin/cos
/// fusion, guarded blocks for the tape's masked slots ([`crate::guards`]), then renumbers the variables
/// densely in order of definition.
pub fn optimise(program: &mut Program) {
    copy_propagation(program);
    constant_folding(program);
    expand_powers(program);
    dead_code_elimination(program);
    fuse_sin_cos(program);
    crate::guards::guard_slots(program);
    renumber(program);
}

/// Replacements of variables by operands, applied to each statement before it is looked at.
///
/// A replacement is recorded after its operand was itself rewritten, so one lookup always suffices.
#[derive(Default)]
struct Subst(BTreeMap<Var, Operand>);

impl Subst {
    fn resolve(&self, o: Operand) -> Operand {
        match o {
            Operand::Var(v) => self.0.get(&v).copied().unwrap_or(o),
            _ => o,
        }
    }

    fn apply(&self, stmt: &mut Stmt) {
        for a in stmt.args_mut() {
            *a = self.resolve(*a);
        }
    }

    fn apply_outputs(&self, outputs: &mut [Vec<Operand>]) {
        for o in outputs.iter_mut().flatten() {
            *o = self.resolve(*o);
        }
    }
}

/// Removes every `OP_ASSIGN`, reading its operand wherever its result was read.
pub fn copy_propagation(program: &mut Program) {
    let mut subst = Subst::default();
    program.stmts.retain_mut(|stmt| {
        subst.apply(stmt);
        match stmt {
            Stmt::Op {
                dst,
                op: Op::Assign,
                args,
            } => {
                subst.0.insert(*dst, args[0]);
                false
            }
            _ => true,
        }
    });
    subst.apply_outputs(&mut program.outputs);
}

/// Evaluates every operation whose operands are all constants, with the same semantics as the generated
/// code, and reads the constant instead.
///
/// A result that is not finite is left to be computed at run time: a literal for it would need a path
/// (`f64::NAN`) rather than a number, and such a result usually marks a bug upstream worth seeing in the code.
pub fn constant_folding(program: &mut Program) {
    let mut subst = Subst::default();
    let constant = |o: &Operand| {
        if let Operand::Const(c) = *o {
            Some(c)
        } else {
            None
        }
    };
    program.stmts.retain_mut(|stmt| {
        subst.apply(stmt);
        let Some(values) = stmt
            .args()
            .iter()
            .map(constant)
            .collect::<Option<Vec<f64>>>()
        else {
            return true;
        };
        let folded: Vec<(Var, f64)> = match stmt {
            Stmt::Op { dst, op, .. } => vec![(
                *dst,
                op.eval(values[0], values.get(1).copied().unwrap_or(0.0)),
            )],
            Stmt::SinCos { sin, cos, .. } => {
                vec![
                    (*sin, Op::Sin.eval(values[0], 0.0)),
                    (*cos, Op::Cos.eval(values[0], 0.0)),
                ]
            }
        };
        if folded.iter().any(|(_, c)| !c.is_finite()) {
            return true;
        }
        for (v, c) in folded {
            subst.0.insert(v, Operand::Const(c));
        }
        false
    });
    subst.apply_outputs(&mut program.outputs);
}

/// Replaces `pow(x, n)` for a constant `n` of 2, 3, 4 or -1 by multiplications or a division.
///
/// - 2 → `x * x` and -1 → `1.0 / x`: exact, since `pow` is exact whenever its result is representable and
///   both forms round the same real number once; signs of zeros, infinities and NaN agree too.
/// - 3 → `(x * x) * x` and 4 → `(x * x) * (x * x)`: two roundings instead of one, so the result may differ
///   from `pow` in the last bit or two (relative error below 3·2⁻⁵³ beside `pow`'s own), with the same
///   signs, infinities and NaN. CasADi already writes `x^3` and `x^4` so when it builds an `SX`, so this
///   rarely fires on its tapes.
///
/// Other exponents stay `pow`: -2 as `1 / (x * x)` would round twice, and 0.5 as `sqrt` differs at -0.0
/// and -inf.
pub fn expand_powers(program: &mut Program) {
    for stmt in std::mem::take(&mut program.stmts) {
        let Some((dst, x, n)) = small_power(&stmt) else {
            program.stmts.push(stmt);
            continue;
        };
        if n == 2.0 {
            program.stmts.push(Stmt::Op {
                dst,
                op: Op::Sq,
                args: vec![x],
            });
        } else if n == -1.0 {
            program.stmts.push(Stmt::Op {
                dst,
                op: Op::Inv,
                args: vec![x],
            });
        } else {
            let square = program.fresh();
            program.stmts.push(Stmt::Op {
                dst: square,
                op: Op::Sq,
                args: vec![x],
            });
            let (op, args) = if n == 3.0 {
                (Op::Mul, vec![Operand::Var(square), x])
            } else {
                (Op::Sq, vec![Operand::Var(square)])
            };
            program.stmts.push(Stmt::Op { dst, op, args });
        }
    }
}

/// `(dst, x, n)` if the statement is `dst = pow(x, n)` with `n` one of the exponents [`expand_powers`]
/// rewrites.
fn small_power(stmt: &Stmt) -> Option<(Var, Operand, f64)> {
    let Stmt::Op {
        dst,
        op: Op::Pow | Op::ConstPow,
        args,
    } = stmt
    else {
        return None;
    };
    match args[1] {
        Operand::Const(n) if [2.0, 3.0, 4.0, -1.0].contains(&n) => Some((*dst, args[0], n)),
        _ => None,
    }
}

/// Removes every statement whose results no output depends on (no operation has side effects).
pub fn dead_code_elimination(program: &mut Program) {
    let mut live: BTreeSet<Var> = BTreeSet::new();
    let mark = |live: &mut BTreeSet<Var>, o: &Operand| {
        if let Operand::Var(v) = *o {
            live.insert(v);
        }
    };
    for o in program.outputs.iter().flatten() {
        mark(&mut live, o);
    }
    let mut kept: Vec<Stmt> = Vec::with_capacity(program.stmts.len());
    for stmt in program.stmts.drain(..).rev() {
        if stmt.defs().iter().any(|v| live.contains(v)) {
            for a in stmt.args() {
                mark(&mut live, a);
            }
            kept.push(stmt);
        }
    }
    kept.reverse();
    program.stmts = kept;
}

/// Computes the sine and the cosine of the same operand in one `sin_cos` call, placed where the first of the
/// two was; the other statement goes. The results are those of separate `sin` and `cos` calls.
pub fn fuse_sin_cos(program: &mut Program) {
    let mut first_sin: BTreeMap<(u8, u64, u64), usize> = BTreeMap::new();
    let mut first_cos: BTreeMap<(u8, u64, u64), usize> = BTreeMap::new();
    for (i, stmt) in program.stmts.iter().enumerate() {
        if let Stmt::Op {
            op: op @ (Op::Sin | Op::Cos),
            args,
            ..
        } = stmt
        {
            let firsts = if *op == Op::Sin {
                &mut first_sin
            } else {
                &mut first_cos
            };
            firsts.entry(args[0].key()).or_insert(i);
        }
    }
    let mut fused: BTreeMap<usize, Stmt> = BTreeMap::new();
    let mut removed: BTreeSet<usize> = BTreeSet::new();
    for (key, &i) in &first_sin {
        let Some(&j) = first_cos.get(key) else {
            continue;
        };
        let (Stmt::Op { dst: sin, args, .. }, Stmt::Op { dst: cos, .. }) =
            (&program.stmts[i], &program.stmts[j])
        else {
            continue;
        };
        fused.insert(
            i.min(j),
            Stmt::SinCos {
                sin: *sin,
                cos: *cos,
                arg: args[0],
            },
        );
        removed.insert(i.max(j));
    }
    let stmts = std::mem::take(&mut program.stmts);
    program.stmts = stmts
        .into_iter()
        .enumerate()
        .filter(|(i, _)| !removed.contains(i))
        .map(|(i, stmt)| fused.remove(&i).unwrap_or(stmt))
        .collect();
}

/// Renumbers the variables `v0`, `v1`, … in order of definition, so that the printed program has no gaps
/// and its names do not depend on how many statements the passes removed.
pub fn renumber(program: &mut Program) {
    let mut names: BTreeMap<Var, Var> = BTreeMap::new();
    let mut next = 0;
    for stmt in &program.stmts {
        for v in stmt.defs() {
            names.insert(v, Var(next));
            next += 1;
        }
    }
    let rename = |o: &mut Operand| {
        if let Operand::Var(v) = o {
            *v = names[v];
        }
    };
    for stmt in &mut program.stmts {
        stmt.args_mut().iter_mut().for_each(rename);
        match stmt {
            Stmt::Op { dst, .. } => *dst = names[dst],
            Stmt::SinCos { sin, cos, .. } => {
                *sin = names[sin];
                *cos = names[cos];
            }
        }
    }
    program.outputs.iter_mut().flatten().for_each(rename);
    for block in &mut program.blocks {
        rename(&mut block.cond);
        block.inside.iter_mut().for_each(rename);
        block.escapes.iter_mut().for_each(|v| *v = names[v]);
    }
    program.next_var = next;
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Builds programs over one input `x` of three elements.
    pub(crate) struct Builder(pub(crate) Program);

    impl Builder {
        pub(crate) fn new() -> Self {
            Builder(Program {
                stmts: Vec::new(),
                outputs: Vec::new(),
                next_var: 0,
                blocks: Vec::new(),
            })
        }

        pub(crate) fn op(&mut self, op: Op, args: &[Operand]) -> Operand {
            let dst = self.0.fresh();
            self.0.stmts.push(Stmt::Op {
                dst,
                op,
                args: args.to_vec(),
            });
            Operand::Var(dst)
        }

        pub(crate) fn finish(mut self, outputs: &[Operand]) -> Program {
            self.0.outputs = vec![outputs.to_vec()];
            self.0
        }
    }

    pub(crate) fn x(nz: usize) -> Operand {
        Operand::Input { arg: 0, nz }
    }

    fn c(value: f64) -> Operand {
        Operand::Const(value)
    }

    /// Inputs that exercise the edges: signed zeros, infinities, NaN, tiny and huge values.
    fn edge_inputs() -> Vec<Vec<Vec<f64>>> {
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.3,
            1e-300,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            3.0,
        ];
        let mut sets = Vec::new();
        for (i, &a) in values.iter().enumerate() {
            for &b in &values[i % 3..] {
                sets.push(vec![vec![a, b, values[(i + 4) % values.len()]]]);
            }
        }
        sets
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Runs `pass` and checks that the program's value is unchanged, to the bit, at every edge input.
    fn assert_preserved(mut program: Program, pass: fn(&mut Program)) -> Program {
        let before = program.clone();
        pass(&mut program);
        for inputs in edge_inputs() {
            let (want, got) = (before.eval(&inputs), program.eval(&inputs));
            for (w, g) in want.iter().flatten().zip(got.iter().flatten()) {
                assert!(
                    same(*w, *g),
                    "at {inputs:?}: {g} instead of {w}\n{program:#?}"
                );
            }
        }
        program
    }

    #[test]
    fn copy_propagation_removes_assignments() {
        let mut b = Builder::new();
        let a = b.op(Op::Assign, &[x(0)]);
        let a2 = b.op(Op::Assign, &[a]);
        let s = b.op(Op::Add, &[a2, x(1)]);
        let k = b.op(Op::Assign, &[c(2.0)]);
        let p = assert_preserved(b.finish(&[s, a2, k]), copy_propagation);
        assert_eq!(p.stmts.len(), 1);
        assert_eq!(p.stmts[0].args(), &[x(0), x(1)]);
        assert_eq!(p.outputs[0][1..], [x(0), c(2.0)]);
    }

    #[test]
    fn constant_folding_evaluates_constant_operations() {
        let mut b = Builder::new();
        let s = b.op(Op::Sin, &[c(0.5)]);
        let t = b.op(Op::Mul, &[s, c(3.0)]);
        let u = b.op(Op::Add, &[t, x(0)]);
        let nan = b.op(Op::Div, &[c(0.0), c(0.0)]);
        let p = assert_preserved(b.finish(&[u, t, nan]), constant_folding);
        assert_eq!(p.stmts.len(), 2, "{p:#?}");
        assert_eq!(p.outputs[0][1], c(libm::sin(0.5) * 3.0));
        assert!(
            matches!(p.outputs[0][2], Operand::Var(_)),
            "0/0 must stay a division"
        );
    }

    #[test]
    fn power_expansion_is_exact_for_2_and_minus_1() {
        let mut b = Builder::new();
        let sq = b.op(Op::ConstPow, &[x(0), c(2.0)]);
        let inv = b.op(Op::Pow, &[x(1), c(-1.0)]);
        let half = b.op(Op::ConstPow, &[x(2), c(0.5)]);
        let minus_two = b.op(Op::ConstPow, &[x(2), c(-2.0)]);
        let p = assert_preserved(b.finish(&[sq, inv, half, minus_two]), expand_powers);
        let ops: Vec<Op> = p
            .stmts
            .iter()
            .filter_map(|s| {
                if let Stmt::Op { op, .. } = s {
                    Some(*op)
                } else {
                    None
                }
            })
            .collect();
        assert_eq!(ops, [Op::Sq, Op::Inv, Op::ConstPow, Op::ConstPow]);
    }

    #[test]
    fn power_expansion_of_3_and_4_is_within_two_ulps() {
        let mut b = Builder::new();
        let cube = b.op(Op::ConstPow, &[x(0), c(3.0)]);
        let fourth = b.op(Op::Pow, &[x(1), c(4.0)]);
        let before = b.finish(&[cube, fourth]);
        let mut after = before.clone();
        expand_powers(&mut after);
        assert_eq!(after.n_ops(), 4);
        let mut inputs = edge_inputs();
        inputs.extend((1..200).map(|i| {
            vec![vec![
                f64::from(i) * 0.37 - 31.0,
                1.0 / (f64::from(i) * 0.011),
                0.0,
            ]]
        }));
        for inputs in inputs {
            for (w, g) in before.eval(&inputs)[0].iter().zip(&after.eval(&inputs)[0]) {
                let two_ulps = (w.abs() * 2.0 * f64::EPSILON).max(f64::MIN_POSITIVE);
                assert!(
                    same(*w, *g) || (w - g).abs() <= two_ulps,
                    "at {inputs:?}: {g} instead of {w}"
                );
            }
        }
    }

    #[test]
    fn dead_code_elimination_keeps_only_what_outputs_need() {
        let mut b = Builder::new();
        let used = b.op(Op::Sin, &[x(0)]);
        let dead = b.op(Op::Cos, &[x(1)]);
        let _dead_too = b.op(Op::Mul, &[dead, dead]);
        let out = b.op(Op::Add, &[used, x(2)]);
        let p = assert_preserved(b.finish(&[out]), dead_code_elimination);
        assert_eq!(p.n_ops(), 2);
    }

    #[test]
    fn sin_cos_fusion_pairs_the_same_operand() {
        let mut b = Builder::new();
        let y = b.op(Op::Mul, &[x(0), x(1)]);
        let cos = b.op(Op::Cos, &[y]);
        let other_sin = b.op(Op::Sin, &[x(2)]);
        let sin = b.op(Op::Sin, &[y]);
        let out = b.op(Op::Mul, &[sin, cos]);
        let p = assert_preserved(b.finish(&[out, other_sin]), fuse_sin_cos);
        assert_eq!(p.n_ops(), 4);
        assert!(
            matches!(p.stmts[1], Stmt::SinCos { arg, .. } if arg == y),
            "{p:#?}"
        );
    }

    #[test]
    fn renumbering_is_dense_and_in_order() {
        let mut b = Builder::new();
        let _gap = b.op(Op::Sin, &[x(0)]);
        let a = b.op(Op::Sin, &[x(1)]);
        let s = b.op(Op::Cos, &[x(1)]);
        let out = b.op(Op::Add, &[a, s]);
        let mut p = b.finish(&[out]);
        dead_code_elimination(&mut p);
        fuse_sin_cos(&mut p);
        let p = assert_preserved(p, renumber);
        assert_eq!(
            p.stmts[0],
            Stmt::SinCos {
                sin: Var(0),
                cos: Var(1),
                arg: x(1)
            }
        );
        assert_eq!(p.outputs[0][0], Operand::Var(Var(2)));
        assert_eq!(p.next_var, 3);
    }

    #[test]
    fn optimise_runs_every_pass() {
        let mut b = Builder::new();
        let k = b.op(Op::Twice, &[c(1.5)]);
        let a = b.op(Op::Assign, &[x(0)]);
        let p = b.op(Op::ConstPow, &[a, k]);
        let s = b.op(Op::Sin, &[p]);
        let co = b.op(Op::Cos, &[p]);
        let _dead = b.op(Op::Exp, &[x(1)]);
        let out = b.op(Op::Sub, &[s, co]);
        let mut program = b.finish(&[out]);
        let before = program.clone();
        optimise(&mut program);
        assert_eq!(program.n_ops(), 4, "{program:#?}");
        for inputs in edge_inputs() {
            let (w, g) = (before.eval(&inputs)[0][0], program.eval(&inputs)[0][0]);
            let ulp = (w.abs() * 4.0 * f64::EPSILON).max(f64::MIN_POSITIVE);
            assert!(
                same(w, g) || (w - g).abs() <= ulp,
                "at {inputs:?}: {g} instead of {w}"
            );
        }
    }
}

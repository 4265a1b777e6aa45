//! Guarded blocks: the arithmetic of an unused slot is skipped at run time.
//!
//! The navigation functions are generated for a fixed number of obstacle and bad-region slots (the robot
//! file's `[codegen]` capacities), and a scene uses some of them. An unused slot is masked in the model by
//! `if_else_zero(active, ·)` (`codegen/model/obstacles.py: masked`), which makes its contribution exactly
//! neutral but still computes it: with the paper's two obstacles in four slots, half the obstacle arithmetic
//! of every call is thrown away, and the obstacles are half of every navigation function. This pass finds,
//! for each such condition `c` (an input element), the statements whose results are not needed when `c` is
//! 0, and groups them into blocks `if c != 0 { … }` so that they are not run.
//!
//! # Which statements
//!
//! 1. *c-zero* values are 0 whenever c = 0: `if_else_zero(c, x)`, and what arithmetic keeps at 0 from a
//!    c-zero operand: x·z, z·x, z/x, −z, z ± z′, and the unary functions that map 0 to 0 (sqrt, sin, tanh …,
//!    `x^k` for a constant k > 0). This is exact in IEEE arithmetic as long as the other operands are
//!    finite (0·∞ is NaN); an unused slot's arithmetic could only give an infinity if its parameters were
//!    degenerate, which is what the mask is for, so a skipped slot is, if anything, safer than a computed
//!    one. Outside that case the program's values do not change, bit for bit (up to the sign of a zero).
//!    The condition itself is c-zero, and so are the derivatives that CasADi builds through a mask (its
//!    partial derivative ∂ if_else_zero(c, y)/∂y is c itself, so adjoints and tangents are products with c):
//!    a slot's reverse sweep and forward tangents are found as well as its value.
//! 2. A skipped statement's values read as 0.0 afterwards. A statement may go into c's block when its result
//!    is c-zero (0.0 is then its true value), or when each of its readers is in c's block too or turns a 0.0
//!    there into its own true value 0 (a c-zero reader, unless it divides by the operand). Walking backwards
//!    from the outputs, each statement takes one such block, preferring the condition of a mask applied to
//!    it, then the block of most of its readers. That keeps the invariant: every statement that runs sees
//!    each operand's true value, or a 0.0 that gives its own true value.
//! 3. The statements are then reordered (a list schedule that respects every dependency and keeps to one
//!    block as long as it has ready statements), so that each block's statements are contiguous runs.
//!
//! The result is [`Program::blocks`]; [`Program::eval`] skips them as the rendered code does.

use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap};

use crate::ir::{Block, Operand, Program, Stmt, Var};
use crate::op::Op;

/// At most this many distinct conditions are tracked (one bit each); further ones are left unguarded.
const MAX_CONDITIONS: usize = 64;

/// Finds the guarded blocks of `program` and reorders its statements so that each is contiguous (module
/// documentation). Run after the other passes: they do not know about blocks.
pub fn guard_slots(program: &mut Program) {
    debug_assert!(program.blocks.is_empty(), "guard_slots runs once");
    let conditions = conditions(program);
    if conditions.is_empty() {
        return;
    }
    let n = program.stmts.len();
    let mut def_of: BTreeMap<Var, usize> = BTreeMap::new();
    for (i, stmt) in program.stmts.iter().enumerate() {
        for v in stmt.defs() {
            def_of.insert(v, i);
        }
    }

    // 1. c-zero masks, forwards.
    let mut zero: BTreeMap<Var, u64> = BTreeMap::new();
    // A condition is itself c-zero: CasADi differentiates if_else_zero(c, y) with ∂/∂y = c, so the adjoints
    // and tangents that pass through a mask are products with c.
    let mask_of = |zero: &BTreeMap<Var, u64>, o: Operand| -> u64 {
        match o {
            Operand::Var(v) => zero.get(&v).copied().unwrap_or(0),
            // ±0 both.
            Operand::Const(0.0) => u64::MAX,
            Operand::Input { .. } => conditions
                .iter()
                .position(|c| c.key() == o.key())
                .map_or(0, |k| 1u64 << k),
            Operand::Const(_) => 0,
        }
    };
    for stmt in &program.stmts {
        match stmt {
            Stmt::Op { dst, op, args } => {
                let a = mask_of(&zero, args[0]);
                let b = args.get(1).map_or(0, |&o| mask_of(&zero, o));
                let m = match op {
                    Op::IfElseZero => a | b,
                    Op::Mul => a | b,
                    Op::Div => a,
                    Op::Add | Op::Sub => a & b,
                    Op::Assign
                    | Op::Neg
                    | Op::Sq
                    | Op::Twice
                    | Op::Fabs
                    | Op::Sqrt
                    | Op::Sin
                    | Op::Tan
                    | Op::Asin
                    | Op::Atan
                    | Op::Sinh
                    | Op::Tanh
                    | Op::Asinh
                    | Op::Atanh
                    | Op::Expm1
                    | Op::Log1p
                    | Op::Erf => a,
                    Op::ConstPow => match args[1] {
                        Operand::Const(k) if k > 0.0 => a,
                        _ => 0,
                    },
                    _ => 0,
                };
                if m != 0 {
                    zero.insert(*dst, m);
                }
            }
            Stmt::SinCos { sin, arg, .. } => {
                let m = mask_of(&zero, *arg);
                if m != 0 {
                    zero.insert(*sin, m);
                }
            }
        }
    }

    // 2. Assignment, backwards: readers first.
    let mut readers: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, stmt) in program.stmts.iter().enumerate() {
        for a in stmt.args() {
            if let Operand::Var(v) = a {
                let d = def_of[v];
                if readers[d].last() != Some(&i) {
                    readers[d].push(i);
                }
            }
        }
    }
    let mut output_read = vec![false; n];
    for o in program.outputs.iter().flatten() {
        if let Operand::Var(v) = o {
            output_read[def_of[v]] = true;
        }
    }
    let zero_of = |i: usize| -> u64 {
        // A statement is c-zero if every value it defines is (a sin_cos's cosine never is).
        program.stmts[i]
            .defs()
            .iter()
            .map(|v| zero.get(v).copied().unwrap_or(0))
            .fold(u64::MAX, |acc, m| acc & m)
    };
    let mut group: Vec<Option<usize>> = vec![None; n];
    for i in (0..n).rev() {
        let defs = program.stmts[i].defs();
        // Skipped, the statement's values read as 0.0. That is its true value under each condition it is
        // c-zero for; under any other condition c, every reader must be skipped with it (in c's block) or
        // give 0 from a 0.0 in this operand (itself c-zero, and not a division by it).
        let mut allowed = if output_read[i] { 0 } else { u64::MAX };
        for &r in &readers[i] {
            let tolerant = match &program.stmts[r] {
                Stmt::Op {
                    op: Op::Div, args, ..
                } if matches!(args[1], Operand::Var(v) if defs.contains(&v)) => 0,
                _ => zero_of(r),
            };
            allowed &= group[r].map_or(0, |c| 1u64 << c) | tolerant;
        }
        let candidates = allowed | zero_of(i);
        if candidates == 0 {
            continue;
        }
        // Among the possible blocks, the one of the mask applied to this value, then the one most of its
        // readers are in: a slot's statements then share one block rather than splitting on cross terms.
        let score = |c: usize| -> usize {
            readers[i]
                .iter()
                .map(|&r| match &program.stmts[r] {
                    Stmt::Op {
                        op: Op::IfElseZero,
                        args,
                        ..
                    } if args[0].key() == conditions[c].key() => 2,
                    _ if group[r] == Some(c) => 1,
                    _ => 0,
                })
                .sum()
        };
        group[i] = (0..conditions.len())
            .filter(|&c| candidates & (1u64 << c) != 0)
            .max_by_key(|&c| (score(c), Reverse(c)));
    }
    if group.iter().all(Option::is_none) {
        return;
    }

    // 3. List schedule: dependencies first, one group at a time for as long as it has ready statements.
    let groups = conditions.len() + 1;
    let key = |g: Option<usize>| g.map_or(0, |c| c + 1);
    let mut waiting: Vec<usize> = program
        .stmts
        .iter()
        .map(|stmt| {
            let mut deps: Vec<usize> = stmt
                .args()
                .iter()
                .filter_map(|a| match a {
                    Operand::Var(v) => Some(def_of[v]),
                    _ => None,
                })
                .collect();
            deps.sort_unstable();
            deps.dedup();
            deps.len()
        })
        .collect();
    let mut ready: Vec<BinaryHeap<Reverse<usize>>> = vec![BinaryHeap::new(); groups];
    for (i, &w) in waiting.iter().enumerate() {
        if w == 0 {
            ready[key(group[i])].push(Reverse(i));
        }
    }
    let mut order: Vec<usize> = Vec::with_capacity(n);
    let mut current = 0;
    while order.len() < n {
        if ready[current].is_empty() {
            current = (0..groups)
                .filter_map(|g| ready[g].peek().map(|r| (r.0, g)))
                .min()
                .map(|(_, g)| g)
                .expect("a statement is ready: the program is acyclic");
        }
        let Reverse(i) = ready[current].pop().expect("non-empty");
        order.push(i);
        for &r in &readers[i] {
            waiting[r] -= 1;
            if waiting[r] == 0 {
                ready[key(group[r])].push(Reverse(r));
            }
        }
    }

    // The runs of one condition become blocks; their escaping variables are read after the run.
    let stmts = std::mem::take(&mut program.stmts);
    let mut slots: Vec<Option<Stmt>> = stmts.into_iter().map(Some).collect();
    let mut position = vec![0; n];
    for (p, &i) in order.iter().enumerate() {
        position[i] = p;
    }
    let mut blocks = Vec::new();
    let mut p = 0;
    while p < n {
        let Some(c) = group[order[p]] else {
            p += 1;
            continue;
        };
        let start = p;
        while p < n && group[order[p]] == Some(c) {
            p += 1;
        }
        let mut escapes = Vec::new();
        for &i in &order[start..p] {
            let read_after = output_read[i]
                || readers[i]
                    .iter()
                    .any(|&r| position[r] >= p || position[r] < start);
            if read_after {
                escapes.extend(slots[i].as_ref().expect("present").defs());
            }
        }
        blocks.push(Block {
            cond: conditions[c],
            start,
            end: p,
            escapes,
        });
    }
    program.stmts = order
        .iter()
        .map(|&i| slots[i].take().expect("each statement once"))
        .collect();
    program.blocks = blocks;
}

/// The distinct input elements that `if_else_zero` statements test, in order of first appearance.
fn conditions(program: &Program) -> Vec<Operand> {
    let mut found: Vec<Operand> = Vec::new();
    for stmt in &program.stmts {
        if let Stmt::Op {
            op: Op::IfElseZero,
            args,
            ..
        } = stmt
        {
            let c = args[0];
            if matches!(c, Operand::Input { .. })
                && found.len() < MAX_CONDITIONS
                && !found.iter().any(|f| f.key() == c.key())
            {
                found.push(c);
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::passes::tests::{Builder, x};

    /// Two masked slots (conditions x2 and x3) of a product, its derivative-like sum of masked terms, and
    /// an unmasked part; like `obstacles.masked` and what AD makes of it.
    fn two_slots() -> Program {
        let mut b = Builder::new();
        let shared = b.op(Op::Sin, &[x(0)]);
        let mut product = Operand::Const(1.0);
        let mut sum = Operand::Const(0.0);
        for (slot, cond) in [(1, x(2)), (2, x(3))] {
            let d = b.op(Op::Sub, &[shared, Operand::Const(f64::from(slot))]);
            let d2 = b.op(Op::Mul, &[d, d]);
            let t = b.op(Op::Tanh, &[d2]);
            let m1 = b.op(Op::Sub, &[t, Operand::Const(1.0)]);
            let masked = b.op(Op::IfElseZero, &[cond, m1]);
            let factor = b.op(Op::Add, &[Operand::Const(1.0), masked]);
            product = b.op(Op::Mul, &[product, factor]);
            // A "derivative": the mask's adjoint times the slot's own values, then summed with the others.
            let seed = b.op(Op::IfElseZero, &[cond, x(1)]);
            let g = b.op(Op::Mul, &[seed, d]);
            let g2 = b.op(Op::Mul, &[g, t]);
            sum = b.op(Op::Add, &[sum, g2]);
        }
        let out = b.op(Op::Mul, &[product, shared]);
        let mut p = b.0;
        p.outputs = vec![vec![out, sum]];
        p
    }

    #[test]
    fn slots_become_blocks_and_values_are_kept() {
        let program = two_slots();
        let mut guarded = program.clone();
        guard_slots(&mut guarded);
        let counts = guarded.guarded_ops();
        assert_eq!(counts.len(), 2, "{guarded:#?}");
        // Each slot: d, d², tanh, t − 1, mask, seed, g, g·t (and the first slot's 0 + g·t, which is 0 too).
        for (cond, n) in &counts {
            assert!((8..=9).contains(n), "condition {cond:?}: {n}\n{guarded:#?}");
        }
        for a in [0.0, 0.7, -1.3] {
            for seed in [0.0, 2.0] {
                for (c2, c3) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                    let inputs = vec![vec![a, seed, c2, c3]];
                    let (want, got) = (program.eval(&inputs), guarded.eval(&inputs));
                    assert_eq!(want, got, "at {inputs:?}");
                }
            }
        }
    }

    #[test]
    fn a_value_read_outside_the_slot_is_not_guarded() {
        let mut b = Builder::new();
        let d = b.op(Op::Sub, &[x(0), Operand::Const(1.0)]);
        let masked = b.op(Op::IfElseZero, &[x(1), d]);
        // `d` is also read unmasked: it must be computed whatever the condition.
        let out = b.op(Op::Add, &[masked, d]);
        let mut p = b.0;
        p.outputs = vec![vec![out]];
        let mut guarded = p.clone();
        guard_slots(&mut guarded);
        // Only the mask itself is skippable (it is 0 when the condition is).
        assert_eq!(guarded.guarded_ops().iter().map(|c| c.1).sum::<usize>(), 1);
        for inputs in [vec![vec![3.0, 0.0]], vec![vec![3.0, 1.0]]] {
            assert_eq!(p.eval(&inputs), guarded.eval(&inputs));
        }
    }

    #[test]
    fn a_skipped_slot_does_not_leak_its_infinities() {
        // 1/(x − x) is ∞ for every x; masked and multiplied it would be NaN, skipped it is 0.
        let mut b = Builder::new();
        let zero = b.op(Op::Sub, &[x(0), x(0)]);
        let inf = b.op(Op::Div, &[Operand::Const(1.0), zero]);
        let seed = b.op(Op::IfElseZero, &[x(1), x(0)]);
        let g = b.op(Op::Mul, &[seed, inf]);
        let out = b.op(Op::Add, &[g, x(0)]);
        let mut p = b.0;
        p.outputs = vec![vec![out]];
        let inputs = vec![vec![2.0, 0.0]];
        assert!(p.eval(&inputs)[0][0].is_nan());
        guard_slots(&mut p);
        assert_eq!(p.eval(&inputs)[0][0], 2.0);
    }

    #[test]
    fn programs_without_masks_are_untouched() {
        let mut b = Builder::new();
        let s = b.op(Op::Sin, &[x(0)]);
        let out = b.op(Op::Mul, &[s, x(1)]);
        let mut p = b.0;
        p.outputs = vec![vec![out]];
        let before = p.clone();
        guard_slots(&mut p);
        assert_eq!(p, before);
    }
}

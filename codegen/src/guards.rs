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
//! A condition may also be computed: a far-field factor is `if_else(active ∧ u/s < 20, tanh(u/s), 1)`
//! (`obstacles.far_factor`), exactly 1 with zero derivatives beyond its tanh's saturation, and most robot
//! parts are far from most obstacles. Such a condition is 0 whenever its slot's flag is (it is c-zero for
//! the flag), so its block lies within the slot's: a statement that both could skip goes to the inner one,
//! a reader in the inner block counts as one in the outer, and the block comes after the statement that
//! computes its condition, none of whose dependencies it may hold. A computed condition whose block would
//! be small is not worth its branch and is dropped.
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
const MAX_CONDITIONS: usize = 128;

/// A computed condition whose block would hold fewer statements than this is not worth its branch: its
/// statements run unguarded (a slot's input condition is kept whatever its size).
const MIN_COMPUTED_BLOCK: usize = 8;

/// One bit per condition.
type Mask = u128;

fn bit(c: usize) -> Mask {
    1 << c
}

/// Finds the guarded blocks of `program` and reorders its statements so that each is contiguous (module
/// documentation). Run after the other passes: they do not know about blocks.
pub fn guard_slots(program: &mut Program) {
    debug_assert!(program.blocks.is_empty(), "guard_slots runs once");
    let mut conditions = conditions(program);
    let graph = Graph::of(program);
    // Computed conditions whose blocks are too small are dropped, and the assignment is made again
    // without them: a statement's block depends on its readers' blocks.
    let (group, within) = loop {
        if conditions.is_empty() {
            return;
        }
        let (group, within) = assign(program, &graph, &conditions);
        let mut size = vec![0; conditions.len()];
        for c in group.iter().flatten() {
            size[*c] += 1;
        }
        let before = conditions.len();
        let mut k = 0;
        conditions.retain(|c| {
            let keep = matches!(c, Operand::Input { .. }) || size[k] >= MIN_COMPUTED_BLOCK;
            k += 1;
            keep
        });
        if conditions.len() == before {
            break (group, within);
        }
    };
    if group.iter().all(Option::is_none) {
        return;
    }
    schedule(program, &graph, &conditions, &within, &group);
}

/// Who reads whom: each variable's defining statement, each statement's readers, and which statements
/// the outputs read.
struct Graph {
    def_of: BTreeMap<Var, usize>,
    readers: Vec<Vec<usize>>,
    output_read: Vec<bool>,
}

impl Graph {
    fn of(program: &Program) -> Graph {
        let n = program.stmts.len();
        let mut def_of: BTreeMap<Var, usize> = BTreeMap::new();
        for (i, stmt) in program.stmts.iter().enumerate() {
            for v in stmt.defs() {
                def_of.insert(v, i);
            }
        }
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
        Graph {
            def_of,
            readers,
            output_read,
        }
    }

    /// The statement defining a computed condition; `None` for an input element.
    fn def_of_condition(&self, c: Operand) -> Option<usize> {
        match c {
            Operand::Var(v) => Some(self.def_of[&v]),
            _ => None,
        }
    }
}

/// Steps 1 and 2 of the module documentation: each statement's condition (an index into `conditions`), or
/// `None` to run it unguarded.
fn assign(
    program: &Program,
    graph: &Graph,
    conditions: &[Operand],
) -> (Vec<Option<usize>>, Vec<Mask>) {
    let n = program.stmts.len();
    let index_of = |o: Operand| conditions.iter().position(|c| c.key() == o.key());

    // 1. c-zero masks, forwards.
    let mut zero: BTreeMap<Var, Mask> = BTreeMap::new();
    // A condition is itself c-zero: CasADi differentiates if_else_zero(c, y) with ∂/∂y = c, so the adjoints
    // and tangents that pass through a mask are products with c.
    let mask_of = |zero: &BTreeMap<Var, Mask>, o: Operand| -> Mask {
        let own = index_of(o).map_or(0, bit);
        match o {
            Operand::Var(v) => zero.get(&v).copied().unwrap_or(0) | own,
            // ±0 both.
            Operand::Const(0.0) => Mask::MAX,
            Operand::Input { .. } => own,
            Operand::Const(_) => 0,
        }
    };
    for stmt in &program.stmts {
        match stmt {
            Stmt::Op { dst, op, args } => {
                let a = mask_of(&zero, args[0]);
                let b = args.get(1).map_or(0, |&o| mask_of(&zero, o));
                let m = match op {
                    Op::IfElseZero | Op::Mul | Op::And => a | b,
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
    let zero_of = |i: usize| -> Mask {
        // A statement is c-zero if every value it defines is (a sin_cos's cosine never is).
        program.stmts[i]
            .defs()
            .iter()
            .map(|v| mask_of(&zero, Operand::Var(*v)))
            .fold(Mask::MAX, |acc, m| acc & m)
    };
    // A computed condition c that is d-zero is 0 whenever d is, so c's block runs only inside d's: c's
    // block counts as d's for the readers' test below. The masks are transitive by construction.
    let within: Vec<Mask> = conditions
        .iter()
        .enumerate()
        .map(|(k, &c)| bit(k) | graph.def_of_condition(c).map_or(0, &zero_of))
        .collect();
    // A computed condition's statement and everything it depends on must run before its block tests it:
    // none of them may be skipped by it.
    let mut forbidden: Vec<Mask> = vec![0; n];
    for (k, &c) in conditions.iter().enumerate() {
        if let Some(d) = graph.def_of_condition(c) {
            forbidden[d] |= bit(k);
        }
    }
    for i in (0..n).rev() {
        if forbidden[i] == 0 {
            continue;
        }
        for a in program.stmts[i].args() {
            if let Operand::Var(v) = a {
                forbidden[graph.def_of[v]] |= forbidden[i];
            }
        }
    }

    // 2. Assignment, backwards: readers first.
    let mut group: Vec<Option<usize>> = vec![None; n];
    for i in (0..n).rev() {
        let defs = program.stmts[i].defs();
        // Skipped, the statement's values read as 0.0. That is its true value under each condition it is
        // c-zero for; under any other condition c, every reader must be skipped with it (in c's block, or
        // in a block that runs only inside c's) or give 0 from a 0.0 in this operand (itself c-zero, and not
        // a division by it).
        let mut allowed = if graph.output_read[i] { 0 } else { Mask::MAX };
        for &r in &graph.readers[i] {
            let tolerant = match &program.stmts[r] {
                Stmt::Op {
                    op: Op::Div, args, ..
                } if matches!(args[1], Operand::Var(v) if defs.contains(&v)) => 0,
                _ => zero_of(r),
            };
            allowed &= group[r].map_or(0, |c| within[c]) | tolerant;
        }
        let mut candidates = (allowed | zero_of(i)) & !forbidden[i];
        if candidates == 0 {
            continue;
        }
        // A block nested in another (a far-field factor's in its slot's) is skipped more often: prefer it.
        for (c, &w) in within.iter().enumerate() {
            if candidates & bit(c) != 0 {
                candidates &= !(w & !bit(c));
            }
        }
        // Among the possible blocks, the one of the mask applied to this value, then the one most of its
        // readers are in: a slot's statements then share one block rather than splitting on cross terms.
        let score = |c: usize| -> usize {
            graph.readers[i]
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
            .filter(|&c| candidates & bit(c) != 0)
            .max_by_key(|&c| (score(c), Reverse(c)));
    }
    (group, within)
}

/// Step 3: a list schedule that puts each block's statements in contiguous runs, and the blocks.
fn schedule(
    program: &mut Program,
    graph: &Graph,
    conditions: &[Operand],
    within: &[Mask],
    group: &[Option<usize>],
) {
    let n = program.stmts.len();
    // The first input condition each computed one lies within (a factor's slot).
    let outermost: Vec<Option<Operand>> = conditions
        .iter()
        .zip(within)
        .map(|(c, &w)| match c {
            Operand::Input { .. } => None,
            _ => (0..conditions.len())
                .find(|&d| w & bit(d) != 0 && matches!(conditions[d], Operand::Input { .. }))
                .map(|d| conditions[d]),
        })
        .collect();
    // Dependencies: the operands, and for a statement of a computed condition's block, that condition.
    let mut deps: Vec<Vec<usize>> = program
        .stmts
        .iter()
        .enumerate()
        .map(|(i, stmt)| {
            let mut d: Vec<usize> = stmt
                .args()
                .iter()
                .filter_map(|a| match a {
                    Operand::Var(v) => Some(graph.def_of[v]),
                    _ => None,
                })
                .chain(group[i].and_then(|c| graph.def_of_condition(conditions[c])))
                .collect();
            d.sort_unstable();
            d.dedup();
            d
        })
        .collect();
    let mut dependents: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, d) in deps.iter_mut().enumerate() {
        for &j in d.iter() {
            dependents[j].push(i);
        }
    }
    let groups = conditions.len() + 1;
    let key = |g: Option<usize>| g.map_or(0, |c| c + 1);
    let mut waiting: Vec<usize> = deps.iter().map(Vec::len).collect();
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
        for &r in &dependents[i] {
            waiting[r] -= 1;
            if waiting[r] == 0 {
                ready[key(group[r])].push(Reverse(r));
            }
        }
    }

    // The runs of one condition become blocks; their escaping variables are read after the run, by a
    // statement, an output, or a later block's test.
    let stmts = std::mem::take(&mut program.stmts);
    let mut slots: Vec<Option<Stmt>> = stmts.into_iter().map(Some).collect();
    let mut position = vec![0; n];
    for (p, &i) in order.iter().enumerate() {
        position[i] = p;
    }
    let tested: Vec<bool> = {
        let mut t = vec![false; n];
        for &c in conditions {
            if let Some(d) = graph.def_of_condition(c) {
                t[d] = true;
            }
        }
        t
    };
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
            let read_after = graph.output_read[i]
                || tested[i]
                || graph.readers[i]
                    .iter()
                    .any(|&r| position[r] >= p || position[r] < start);
            if read_after {
                escapes.extend(slots[i].as_ref().expect("present").defs());
            }
        }
        blocks.push(Block {
            cond: conditions[c],
            inside: outermost[c],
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

/// The distinct conditions that `if_else_zero` statements test, in order of first appearance: input
/// elements (a slot's `active` flag) and computed values (a far-field factor's test).
///
/// A computed condition that only ever masks constants (the `if_else_zero(¬c, 1)` half of an
/// `if_else(c, x, 1)`) would guard nothing but those tests, and is left out.
fn conditions(program: &Program) -> Vec<Operand> {
    let mut found: Vec<Operand> = Vec::new();
    let mut masks_values: Vec<bool> = Vec::new();
    for stmt in &program.stmts {
        if let Stmt::Op {
            op: Op::IfElseZero,
            args,
            ..
        } = stmt
        {
            let c = args[0];
            if !matches!(c, Operand::Input { .. } | Operand::Var(_)) {
                continue;
            }
            let value = !matches!(args[1], Operand::Const(_)) || matches!(c, Operand::Input { .. });
            match found.iter().position(|f| f.key() == c.key()) {
                Some(k) => masks_values[k] |= value,
                None => {
                    found.push(c);
                    masks_values.push(value);
                }
            }
        }
    }
    found
        .into_iter()
        .zip(masks_values)
        .filter_map(|(c, value)| value.then_some(c))
        .take(MAX_CONDITIONS)
        .collect()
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

    /// One slot (active flag x2) with two far-field factors, as `obstacles.far_factor` and AD make them:
    /// each factor's condition is active ∧ u < 20, its value if_else(near, tanh u, 1), and its share of a
    /// "derivative" a chain of products masked by that condition.
    fn slot_with_far_factors() -> Program {
        let mut b = Builder::new();
        let active = x(2);
        let mut product = Operand::Const(1.0);
        let mut sum = Operand::Const(0.0);
        for shift in [0.0, 3.0] {
            let d = b.op(Op::Sub, &[x(0), Operand::Const(shift)]);
            let u = b.op(Op::Mul, &[d, d]);
            let lt = b.op(Op::Lt, &[u, Operand::Const(20.0)]);
            let near = b.op(Op::And, &[active, lt]);
            let t = b.op(Op::Tanh, &[u]);
            let value = b.op(Op::IfElseZero, &[near, t]);
            let far = b.op(Op::Not, &[near]);
            let one = b.op(Op::IfElseZero, &[far, Operand::Const(1.0)]);
            let factor = b.op(Op::Add, &[value, one]);
            product = b.op(Op::Mul, &[product, factor]);
            // ∂tanh = 1 − t², masked, then through u = d² and on along a chain.
            let t2 = b.op(Op::Mul, &[t, t]);
            let dt = b.op(Op::Sub, &[Operand::Const(1.0), t2]);
            let seed = b.op(Op::IfElseZero, &[near, x(1)]);
            let mut g = b.op(Op::Mul, &[seed, dt]);
            for _ in 0..4 {
                let twice = b.op(Op::Twice, &[d]);
                g = b.op(Op::Mul, &[g, twice]);
            }
            sum = b.op(Op::Add, &[sum, g]);
        }
        let m1 = b.op(Op::Sub, &[product, Operand::Const(1.0)]);
        let masked = b.op(Op::IfElseZero, &[active, m1]);
        let beta = b.op(Op::Add, &[Operand::Const(1.0), masked]);
        let mut p = b.0;
        p.outputs = vec![vec![beta, sum]];
        p
    }

    #[test]
    fn far_factors_get_blocks_inside_their_slot_and_values_are_kept() {
        let program = slot_with_far_factors();
        let mut guarded = program.clone();
        guard_slots(&mut guarded);
        let computed: Vec<&Block> = guarded
            .blocks
            .iter()
            .filter(|b| matches!(b.cond, Operand::Var(_)))
            .collect();
        assert_eq!(guarded.computed_guards().0, 2, "{guarded:#?}");
        // Each factor's tanh, 1 − t², the masked seed and the chain are skipped with it.
        assert!(guarded.computed_guards().1 >= 2 * 12, "{guarded:#?}");
        for b in &computed {
            assert_eq!(b.inside.map(Operand::key), Some(x(2).key()));
        }
        // A block's condition is defined before the block.
        for b in &computed {
            let Operand::Var(c) = b.cond else {
                unreachable!()
            };
            let def = guarded.stmts.iter().position(|s| s.defs().contains(&c));
            assert!(def.is_some_and(|d| d < b.start), "{guarded:#?}");
        }
        // Near both, near one, far from both; the slot used or not; seed 0 or not.
        for a in [0.5, 2.0, 4.9, -4.0, 9.0] {
            for seed in [0.0, 1.5] {
                for active in [0.0, 1.0] {
                    let inputs = vec![vec![a, seed, active]];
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

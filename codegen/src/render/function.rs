//! One generated function's file (`src/<function>.rs`: its signature, doc comment and straight-line body)
//! and its golden test (`tests/<function>.rs`).

use std::collections::BTreeSet;
use std::fmt::Write as _;

use askama::Template;

use super::text::{doc_comment, escape_brackets, literal, output_struct_name};
use crate::ir::{Operand, Program, Stmt};
use crate::op::MathFn;
use crate::tape::{Arg, Tape};

/// A function ready to render: its tape (named by file, as the banner cites it) and its optimised program.
#[derive(Debug)]
pub struct Function {
    /// The tape's file name, `puma560_fk.json`.
    pub tape_file: String,
    pub tape: Tape,
    pub program: Program,
}

/// The shape of an argument in a doc comment, as code so that rustdoc takes `[6]` for no link.
fn shape(arg: &Arg) -> String {
    match arg.shape().split_once(", ") {
        Some((dims, rest)) => format!("`{dims}`, {rest}"),
        None if arg.is_scalar() => arg.shape(),
        None => format!("`{}`", arg.shape()),
    }
}

/// The shape of an output in a doc comment: as [`shape`], but a 1×1 output is an array too.
fn output_shape(arg: &Arg) -> String {
    if arg.is_scalar() {
        "`[1]`".to_owned()
    } else {
        shape(arg)
    }
}

/// The Rust type of an input parameter: a plain `f64` for a 1×1 input, a reference to an array otherwise.
fn param_type(arg: &Arg) -> String {
    if arg.is_scalar() {
        "f64".to_owned()
    } else {
        format!("&[f64; {}]", arg.numel())
    }
}

fn operand(tape: &Tape, o: Operand) -> String {
    match o {
        Operand::Var(v) => format!("v{}", v.0),
        Operand::Input { arg, nz } => {
            let input = &tape.inputs[arg];
            if input.is_scalar() {
                input.name.clone()
            } else {
                format!("{}[{nz}]", input.name)
            }
        }
        Operand::Const(c) => literal(c),
    }
}

fn statement(tape: &Tape, stmt: &Stmt) -> String {
    match stmt {
        Stmt::Op { dst, op, args } => {
            let x = operand(tape, args[0]);
            let y = args.get(1).map(|&a| operand(tape, a)).unwrap_or_default();
            format!("let v{} = {};", dst.0, op.rust(&x, &y))
        }
        Stmt::SinCos { sin, cos, arg } => {
            format!(
                "let (v{}, v{}) = math::{}({});",
                sin.0,
                cos.0,
                MathFn::SinCos.name(),
                operand(tape, *arg)
            )
        }
    }
}

/// The function body: one `let` per statement, each guarded block as
/// `let (escapes…) = if cond != 0.0 { …; (escapes…) } else { (0.0, …) };` (`crate::guards`).
fn body(tape: &Tape, program: &Program) -> Vec<String> {
    let mut lines = Vec::with_capacity(program.stmts.len() + 4 * program.blocks.len());
    let mut blocks = program.blocks.iter().peekable();
    let mut i = 0;
    while i < program.stmts.len() {
        let Some(b) = blocks.next_if(|b| b.start == i) else {
            lines.push(statement(tape, &program.stmts[i]));
            i += 1;
            continue;
        };
        let names: Vec<String> = b.escapes.iter().map(|v| format!("v{}", v.0)).collect();
        let zeros = vec!["0.0"; names.len()].join(", ");
        let (pattern, value, zero) = if let [one] = names.as_slice() {
            (one.clone(), one.clone(), zeros)
        } else {
            let tuple = format!("({})", names.join(", "));
            (tuple.clone(), tuple, format!("({zeros})"))
        };
        lines.push(format!(
            "let {pattern} = if {} != 0.0 {{",
            operand(tape, b.cond)
        ));
        let inner = &program.stmts[b.start..b.end];
        // A block whose one escape is its last statement ends with that statement's expression (not
        // `let v = …; v`, which clippy flags).
        let tail = match (inner.last(), b.escapes.as_slice()) {
            (Some(Stmt::Op { dst, op, args }), [only]) if dst == only => {
                let x = operand(tape, args[0]);
                let y = args.get(1).map(|&a| operand(tape, a)).unwrap_or_default();
                Some(op.rust(&x, &y))
            }
            _ => None,
        };
        let (inner, value) = match tail {
            Some(expression) => (&inner[..inner.len() - 1], expression),
            None => (inner, value),
        };
        lines.extend(inner.iter().map(|s| statement(tape, s)));
        lines.push(format!("{value}\n}} else {{\n{zero}\n}};"));
        i = b.end;
    }
    lines
}

pub(crate) fn math_fns(program: &Program) -> impl Iterator<Item = MathFn> + '_ {
    program.stmts.iter().filter_map(|stmt| match stmt {
        Stmt::Op { op, .. } => op.math_fn(),
        Stmt::SinCos { .. } => Some(MathFn::SinCos),
    })
}

fn array(elements: impl IntoIterator<Item = String>) -> String {
    format!("[{}]", elements.into_iter().collect::<Vec<_>>().join(", "))
}

/// A field of an output struct.
struct Field {
    doc: Vec<String>,
    name: String,
    len: usize,
}

/// The output struct of a function with several outputs.
struct OutputStruct {
    name: String,
    fields: Vec<Field>,
}

#[derive(Template)]
#[template(path = "function.rs.jinja", escape = "none")]
struct FunctionFile<'a> {
    tape_file: &'a str,
    casadi_version: &'a str,
    name: &'a str,
    doc: Vec<String>,
    params: String,
    ret: String,
    output_struct: Option<OutputStruct>,
    uses_math: bool,
    unused_inputs: Vec<String>,
    body: Vec<String>,
    result: String,
}

/// Renders `src/<function>.rs` (before rustfmt).
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn function_file(f: &Function) -> Result<String, askama::Error> {
    let (tape, program) = (&f.tape, &f.program);
    let mut doc = escape_brackets(&tape.doc);
    let _ = write!(doc, "\n\nSource: `{}`.\n\n# Inputs\n\n", tape.source);
    for a in &tape.inputs {
        let _ = writeln!(
            doc,
            "- `{}` ({}): {}",
            a.name,
            shape(a),
            escape_brackets(&a.doc)
        );
    }
    doc.push_str("\n# Outputs\n\n");
    for a in &tape.outputs {
        let _ = writeln!(
            doc,
            "- `{}` ({}): {}",
            a.name,
            output_shape(a),
            escape_brackets(&a.doc)
        );
    }
    let _ = write!(
        doc,
        "\nTotal ops: {} (the CasADi tape has `n_ops` = {}).",
        program.n_ops(),
        tape.n_ops
    );
    let guarded = program.guarded_ops();
    if !guarded.is_empty() {
        let per_slot: Vec<String> = guarded
            .iter()
            .map(|(c, n)| format!("`{}`: {n}", operand(tape, *c)))
            .collect();
        let _ = write!(
            doc,
            " Of these, {} are skipped when their slot is unused (its `active` flag 0): {}.",
            guarded.iter().map(|g| g.1).sum::<usize>(),
            per_slot.join(", ")
        );
    }
    let (conditions, computed) = program.computed_guards();
    if conditions > 0 {
        let _ = write!(
            doc,
            " {computed} of them, in {conditions} blocks of a far-field factor each, are also skipped while \
             that factor is saturated (its tanh exactly 1: the robot part far from the obstacle or bad region)."
        );
    }

    let used: BTreeSet<usize> = program
        .stmts
        .iter()
        .flat_map(Stmt::args)
        .chain(program.outputs.iter().flatten())
        .filter_map(|o| {
            if let Operand::Input { arg, .. } = o {
                Some(*arg)
            } else {
                None
            }
        })
        .collect();
    let unused_inputs = tape
        .inputs
        .iter()
        .enumerate()
        .filter(|(i, _)| !used.contains(i))
        .map(|(_, a)| a.name.clone())
        .collect();

    let values = |out: &Vec<Operand>| array(out.iter().map(|&o| operand(tape, o)));
    let (ret, result, output_struct) = if let [single] = program.outputs.as_slice() {
        (
            format!("[f64; {}]", tape.outputs[0].numel()),
            values(single),
            None,
        )
    } else {
        let name = output_struct_name(&tape.name);
        let fields = tape
            .outputs
            .iter()
            .map(|a| Field {
                doc: doc_comment(&format!(
                    "{} ({})",
                    escape_brackets(&a.doc),
                    output_shape(a)
                )),
                name: a.name.clone(),
                len: a.numel(),
            })
            .collect();
        let init: Vec<String> = tape
            .outputs
            .iter()
            .zip(&program.outputs)
            .map(|(a, out)| format!("{}: {}", a.name, values(out)))
            .collect();
        let result = format!("{name} {{ {} }}", init.join(", "));
        (name.clone(), result, Some(OutputStruct { name, fields }))
    };

    FunctionFile {
        tape_file: &f.tape_file,
        casadi_version: &tape.casadi_version,
        name: &tape.name,
        doc: doc_comment(&doc),
        params: tape
            .inputs
            .iter()
            .map(|a| format!("{}: {}", a.name, param_type(a)))
            .collect::<Vec<_>>()
            .join(", "),
        ret,
        output_struct,
        uses_math: math_fns(program).next().is_some(),
        unused_inputs,
        body: body(tape, program),
        result,
    }
    .render()
}

/// One field of the golden vectors' struct: an input or an output, with its type.
struct GoldenField {
    name: String,
    ty: String,
    /// A 1×1 input, passed and stored as a plain `f64`.
    scalar: bool,
}

#[derive(Template)]
#[template(path = "golden.rs.jinja", escape = "none")]
struct GoldenFile<'a> {
    tape_file: &'a str,
    casadi_version: &'a str,
    name: &'a str,
    fields: Vec<GoldenField>,
    /// Per golden vector, a `Golden { … }` initialiser.
    vectors: Vec<String>,
    args: String,
    /// Per output: its name and the expression of its computed value.
    checks: Vec<(String, String)>,
}

/// Renders `tests/golden_<function>.rs` (before rustfmt).
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn golden_file(f: &Function) -> Result<String, askama::Error> {
    let tape = &f.tape;
    let field = |a: &Arg, scalar: bool| GoldenField {
        name: a.name.clone(),
        ty: if scalar {
            "f64".to_owned()
        } else {
            format!("[f64; {}]", a.numel())
        },
        scalar,
    };
    let fields: Vec<GoldenField> = tape
        .inputs
        .iter()
        .map(|a| field(a, a.is_scalar()))
        .chain(tape.outputs.iter().map(|a| field(a, false)))
        .collect();
    let vectors = tape
        .golden
        .iter()
        .map(|g| {
            let values = g
                .inputs
                .iter()
                .chain(&g.outputs)
                .zip(&fields)
                .map(|(v, field)| {
                    let value = if field.scalar {
                        literal(v[0])
                    } else {
                        array(v.iter().map(|&x| literal(x)))
                    };
                    format!("{}: {value}", field.name)
                });
            format!("Golden {{ {} }}", values.collect::<Vec<_>>().join(", "))
        })
        .collect();
    let call_args = tape
        .inputs
        .iter()
        .map(|a| {
            if a.is_scalar() {
                format!("g.{}", a.name)
            } else {
                format!("&g.{}", a.name)
            }
        })
        .collect::<Vec<_>>()
        .join(", ");
    let checks = tape
        .outputs
        .iter()
        .map(|a| {
            let got = if tape.outputs.len() == 1 {
                "got".to_owned()
            } else {
                format!("got.{}", a.name)
            };
            (a.name.clone(), got)
        })
        .collect();
    GoldenFile {
        tape_file: &f.tape_file,
        casadi_version: &tape.casadi_version,
        name: &tape.name,
        fields,
        vectors,
        args: call_args,
        checks,
    }
    .render()
}

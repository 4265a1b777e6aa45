//! Turning optimised programs into the files of the crate `surfnav-generated`.
//!
//! The Rust side prepares every line of code and documentation (statements, signatures, doc comments); the
//! askama templates in `codegen/templates/` only lay them out. Each template names itself in the banner it
//! writes, so that the banner always names the template that made the file. The banner names the tape as
//! `codegen/tapes/<file>`, its committed place, whatever `--tapes` was, so that the output does not depend
//! on where the renderer read it from.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use askama::Template;

use crate::ir::{Operand, Program, Stmt};
use crate::op::{MathFn, MathImpl};
use crate::tape::{Arg, Index, Tape};

/// A function ready to render: its tape (named by file, as the banner cites it) and its optimised program.
#[derive(Debug)]
pub struct Function {
    /// The tape's file name, `puma560_fk.json`.
    pub tape_file: String,
    pub tape: Tape,
    pub program: Program,
}

/// A finite `f64` as a Rust literal that reads back as the same value: the shortest round-trip form
/// (`3.0`, `0.1`, `1e-7`, `-2.5`, `1.5000000000000002`), which is always a valid float literal.
///
/// A negative literal needs parentheses beside a binary operator; [`crate::op::Op::rust`] adds them.
#[must_use]
pub fn literal(x: f64) -> String {
    debug_assert!(
        x.is_finite(),
        "tapes and constant folding produce finite constants only"
    );
    format!("{x:?}")
}

/// Escapes `[` and `]` in Markdown from a tape, so that rustdoc does not read units such as `[rad]` as
/// broken intra-doc links. Inline links `[text](url)`, intra-doc links written with code (``[`puma560_fk`]``),
/// code spans and already escaped brackets stay as they are.
#[must_use]
pub fn escape_brackets(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut in_code = false;
    let mut i = 0;
    while i < chars.len() {
        let ch = chars[i];
        match ch {
            '\\' => {
                out.extend(&chars[i..(i + 2).min(chars.len())]);
                i += 2;
                continue;
            }
            '`' => in_code = !in_code,
            '[' if !in_code => {
                let close = chars[i + 1..]
                    .iter()
                    .position(|&c| c == ']' || c == '[')
                    .map(|p| i + 1 + p);
                match close {
                    Some(close) if chars[close] == ']' => {
                        let is_link =
                            chars.get(i + 1) == Some(&'`') || chars.get(close + 1) == Some(&'(');
                        if is_link {
                            out.extend(&chars[i..=close]);
                        } else {
                            out.push_str("\\[");
                            out.extend(&chars[i + 1..close]);
                            out.push_str("\\]");
                        }
                        i = close + 1;
                    }
                    _ => {
                        out.push_str("\\[");
                        i += 1;
                    }
                }
                continue;
            }
            ']' if !in_code => {
                out.push_str("\\]");
                i += 1;
                continue;
            }
            _ => {}
        }
        out.push(ch);
        i += 1;
    }
    out
}

/// `///` lines of a doc comment (`///` alone for an empty line, no trailing spaces).
pub(crate) fn doc_comment(text: &str) -> Vec<String> {
    text.lines()
        .map(|line| {
            let line = line.trim_end();
            if line.is_empty() {
                "///".to_owned()
            } else {
                format!("/// {line}")
            }
        })
        .collect()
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

/// `Puma560DynamicsSetOutput` for `puma560_dynamics_set`.
#[must_use]
pub fn output_struct_name(function: &str) -> String {
    let mut name: String = function
        .split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars
                .next()
                .map(|c| c.to_ascii_uppercase())
                .into_iter()
                .chain(chars)
                .collect::<String>()
        })
        .collect();
    name.push_str("Output");
    name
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

fn math_fns(program: &Program) -> impl Iterator<Item = MathFn> + '_ {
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

/// A robot's constants in `lib.rs`.
struct RobotConstants {
    name: String,
    file: String,
    hash_name: String,
    hash: String,
    /// `(doc lines, name, value)`.
    constants: Vec<(Vec<String>, String, u64)>,
}

#[derive(Template)]
#[template(path = "lib.rs.jinja", escape = "none")]
struct LibFile<'a> {
    casadi_version: &'a str,
    modules: Vec<&'a str>,
    /// `<robot>_params` modules, one per robot with a parameter layout.
    param_modules: Vec<String>,
    /// `(doc lines, name, type, literal)` of the model's own constants.
    model_constants: Vec<(Vec<String>, String, String, String)>,
    robots: Vec<RobotConstants>,
    /// `(<robot>_robot, unit type)` of each robot that implements the generic traits.
    robot_types: Vec<(String, String)>,
    /// The unit types of the robots with navigation functions (`GeneratedRobot`).
    navigating_types: Vec<String>,
}

/// A 64-bit hash as a hex literal in groups of four digits: `0xcbf2_9ce4_8422_2325`.
fn hex_literal(x: u64) -> String {
    let digits = format!("{x:016x}");
    let groups: Vec<&str> = (0..4).map(|i| &digits[4 * i..4 * i + 4]).collect();
    format!("0x{}", groups.join("_"))
}

/// Renders `src/lib.rs` (before rustfmt): crate docs, modules in name order, constants per robot.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn lib_file(index: &Index, functions: &[Function]) -> Result<String, askama::Error> {
    let mut modules: Vec<&str> = functions.iter().map(|f| f.tape.name.as_str()).collect();
    modules.sort_unstable();
    let robots = index
        .robots
        .iter()
        .map(|r| RobotConstants {
            name: r.name.clone(),
            file: r.file.clone(),
            hash_name: format!("{}_ROBOT_FILE_FNV1A64", r.name.to_uppercase()),
            hash: hex_literal(r.file_fnv1a64),
            constants: r
                .constants
                .iter()
                .map(|c| {
                    (
                        doc_comment(&escape_brackets(&c.doc)),
                        c.name.clone(),
                        c.value,
                    )
                })
                .collect(),
        })
        .collect();
    let param_modules = index
        .robots
        .iter()
        .filter(|r| r.params.is_some())
        .map(|r| format!("{}_params", r.name))
        .collect();
    let model_constants = index
        .model_constants
        .iter()
        .map(|c| {
            (
                doc_comment(&escape_brackets(&c.doc)),
                c.name.clone(),
                c.rust_type.clone(),
                c.literal(),
            )
        })
        .collect();
    LibFile {
        casadi_version: &index.casadi_version,
        modules,
        param_modules,
        model_constants,
        robots,
        robot_types: crate::render_robot::typed_robots(index)
            .map(|r| {
                (
                    format!("{}_robot", r.name),
                    crate::render_robot::type_name(&r.name),
                )
            })
            .collect(),
        navigating_types: crate::render_robot::generic_robots(index)
            .map(|r| crate::render_robot::type_name(&r.name))
            .collect(),
    }
    .render()
}

/// A block of a parameter layout, as `params.rs.jinja` prints it.
pub(crate) struct ParamBlockItem {
    pub(crate) name: String,
    pub(crate) const_name: String,
    pub(crate) doc: Vec<String>,
    start: usize,
    end: usize,
    slots: usize,
    stride: usize,
    /// `(doc lines, NAME, start, end)` within a record; empty for a plain block.
    pub(crate) fields: Vec<(Vec<String>, String, usize, usize)>,
}

/// The blocks of a parameter layout, as the templates print them.
pub(crate) fn param_blocks(layout: &crate::tape::ParamLayout) -> Vec<ParamBlockItem> {
    layout
        .blocks
        .iter()
        .map(|b| ParamBlockItem {
            name: b.name.clone(),
            const_name: b.name.to_uppercase(),
            doc: doc_comment(&escape_brackets(&b.doc)),
            start: b.offset,
            end: b.offset + b.len,
            slots: b.slots.unwrap_or(1),
            stride: b.stride.unwrap_or(b.len),
            fields: b
                .fields
                .iter()
                .flatten()
                .map(|f| {
                    (
                        doc_comment(&escape_brackets(&f.doc)),
                        f.name.to_uppercase(),
                        f.offset,
                        f.offset + f.len,
                    )
                })
                .collect(),
        })
        .collect()
}

#[derive(Template)]
#[template(path = "params.rs.jinja", escape = "none")]
struct ParamsFile<'a> {
    casadi_version: &'a str,
    robot: &'a str,
    len: usize,
    blocks: Vec<ParamBlockItem>,
}

/// Renders `src/<robot>_params.rs` (before rustfmt), the named layout of a robot's parameter vector.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn params_file(
    index: &Index,
    robot: &str,
    layout: &crate::tape::ParamLayout,
) -> Result<String, askama::Error> {
    let blocks = param_blocks(layout);
    ParamsFile {
        casadi_version: &index.casadi_version,
        robot,
        len: layout.len,
        blocks,
    }
    .render()
}

/// A wrapper of `math.rs`.
struct MathItem {
    name: &'static str,
    doc: &'static str,
    params: &'static str,
    ret: &'static str,
    /// The body with `std`, or the only body.
    std: &'static str,
    /// The body without `std`, when it differs.
    libm: Option<&'static str>,
    /// `always`, or `never` where [`MathFn::inlined`] says so.
    inline: &'static str,
}

#[derive(Template)]
#[template(path = "math.rs.jinja", escape = "none")]
struct MathFile<'a> {
    casadi_version: &'a str,
    fns: Vec<MathItem>,
}

/// Renders `src/math.rs` (before rustfmt) with a wrapper for every math function the programs use.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn math_file(index: &Index, functions: &[Function]) -> Result<String, askama::Error> {
    let used: BTreeSet<MathFn> = functions
        .iter()
        .flat_map(|f| math_fns(&f.program))
        .collect();
    let fns = used
        .into_iter()
        .map(|m| {
            let (std, libm) = match m.body() {
                MathImpl::Always(body) => (body, None),
                MathImpl::Dispatch { std, libm } => (std, Some(libm)),
            };
            MathItem {
                name: m.name(),
                doc: m.doc(),
                params: if m.arity() == 1 {
                    "x: f64"
                } else {
                    "x: f64, y: f64"
                },
                ret: m.ret(),
                std,
                libm,
                inline: if m.inlined() { "always" } else { "never" },
            }
        })
        .collect();
    MathFile {
        casadi_version: &index.casadi_version,
        fns,
    }
    .render()
}

#[derive(Template)]
#[template(path = "Cargo.toml.jinja", escape = "none")]
struct CargoFile<'a> {
    casadi_version: &'a str,
}

/// Renders the generated crate's `Cargo.toml`.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn cargo_file(index: &Index) -> Result<String, askama::Error> {
    // askama drops a template's final newline; rustfmt restores it in the Rust files, nothing does here.
    CargoFile {
        casadi_version: &index.casadi_version,
    }
    .render()
    .map(|text| text + "\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_are_valid_rust_floats() {
        assert_eq!(literal(3.0), "3.0");
        assert_eq!(literal(-0.0), "-0.0");
        assert_eq!(literal(1e-7), "1e-7");
        assert_eq!(literal(1e21), "1e21");
        assert_eq!(literal(0.1), "0.1");
        for x in [
            1.5000000000000002,
            6.02214076e23,
            -1e-300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            assert_eq!(literal(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
            assert!(literal(x).contains(['.', 'e']), "{}", literal(x));
        }
    }

    #[test]
    fn brackets_are_escaped_but_links_kept() {
        assert_eq!(
            escape_brackets("joint angles [rad], [6]"),
            "joint angles \\[rad\\], \\[6\\]"
        );
        assert_eq!(
            escape_brackets("see [`puma560_fk`] and [paper](https://x.org)"),
            "see [`puma560_fk`] and [paper](https://x.org)"
        );
        assert_eq!(
            escape_brackets("code `a[i]` and \\[m\\]"),
            "code `a[i]` and \\[m\\]"
        );
        assert_eq!(escape_brackets("open [ only ]"), "open \\[ only \\]");
        assert_eq!(escape_brackets("lone ] and [x"), "lone \\] and \\[x");
    }

    #[test]
    fn struct_names_are_upper_camel_case() {
        assert_eq!(
            output_struct_name("puma560_dynamics_set"),
            "Puma560DynamicsSetOutput"
        );
        assert_eq!(output_struct_name("toy_mixed"), "ToyMixedOutput");
    }

    #[test]
    fn hashes_are_grouped_hex() {
        assert_eq!(hex_literal(0xcbf2_9ce4_8422_2325), "0xcbf2_9ce4_8422_2325");
        assert_eq!(hex_literal(0xff), "0x0000_0000_0000_00ff");
    }
}

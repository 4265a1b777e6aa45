//! The crate's own files: `src/lib.rs` (modules, per-robot constants, the robot lists), `src/math.rs` and
//! `Cargo.toml`.

use std::collections::BTreeSet;

use askama::Template;

use super::function::{Function, math_fns};
use super::text::{doc_comment, escape_brackets, hex_literal};
use crate::op::{MathFn, MathImpl};
use crate::tape::Index;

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
    /// `Type = "robot file"` of each robot with navigation functions (`GeneratedRobot`).
    navigating_types: Vec<String>,
    /// Every function as one entry of `with_flat_functions!` (see [`flat_function_entry`]).
    flat_functions: Vec<String>,
}

/// One function as `with_flat_functions!` lists it: `name "doc" (input: len, …) -> len` for one output, or
/// `-> { field: len, … }` for an output struct; lengths are element counts (column-major), the doc the
/// tape's with each argument's (shape, meaning and unit), as a string literal.
fn flat_function_entry(f: &Function) -> String {
    let t = &f.tape;
    let args = |args: &[crate::tape::Arg]| {
        args.iter()
            .map(|a| format!("{}: {}", a.name, a.numel()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let described = |args: &[crate::tape::Arg]| {
        args.iter()
            .map(|a| format!("- {}: {}", a.name, a.doc))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let doc = format!(
        "{}\n\nInputs:\n{}\n\nOutputs:\n{}",
        t.doc,
        described(&t.inputs),
        described(&t.outputs)
    );
    let outputs = match t.outputs.as_slice() {
        [one] => one.numel().to_string(),
        many => format!("{{ {} }}", args(many)),
    };
    format!("{} {:?} ({}) -> {}", t.name, doc, args(&t.inputs), outputs)
}

#[derive(Template)]
#[template(path = "golden_main.rs.jinja", escape = "none")]
struct GoldenMain<'a> {
    casadi_version: &'a str,
    modules: Vec<&'a str>,
}

/// Renders `tests/golden/main.rs` (before rustfmt): the one golden test binary, a module per function
/// (`tests/golden/<function>.rs`), so the crate's tests link once rather than once per function.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn golden_main_file(index: &Index, functions: &[Function]) -> Result<String, askama::Error> {
    let mut modules: Vec<&str> = functions.iter().map(|f| f.tape.name.as_str()).collect();
    modules.sort_unstable();
    GoldenMain {
        casadi_version: &index.casadi_version,
        modules,
    }
    .render()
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
        robot_types: super::robot::typed_robots(index)
            .map(|r| {
                (
                    format!("{}_robot", r.name),
                    super::robot::type_name(&r.name),
                )
            })
            .collect(),
        navigating_types: super::robot::generic_robots(index)
            .map(|r| format!("{} = {:?}", super::robot::type_name(&r.name), r.file))
            .collect(),
        flat_functions: {
            let mut sorted: Vec<&Function> = functions.iter().collect();
            sorted.sort_unstable_by(|a, b| a.tape.name.cmp(&b.tape.name));
            sorted.into_iter().map(flat_function_entry).collect()
        },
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

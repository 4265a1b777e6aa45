//! # surfnav-codegen
//!
//! Renders the expression tapes that `codegen/build.py` writes with CasADi (`codegen/tapes/*.json`, format in
//! `codegen/README.md`) into the crate `surfnav-generated`: one flat, allocation-free Rust function per tape,
//! a golden test per function, `lib.rs` with the robots' dimension constants, `math.rs` and `Cargo.toml`.
//!
//! The stages, one module each:
//!
//! 1. [`tape`] parses and validates a tape and `index.json`: an unknown op code, a bad shape or a non-finite
//!    constant is an error naming the file, never skipped;
//! 2. [`ir`] lowers the tape to SSA form, one statement per operation;
//! 3. [`passes`] optimises it (copy propagation, constant folding, small powers, dead code, `sin_cos`) and
//!    [`guards`] puts the arithmetic of each masked slot in a block that is skipped when the slot is unused,
//!    and that of each far-field factor in one skipped while the factor is saturated;
//! 4. before rendering, [`interp`] runs the raw tape and [`ir::Program::eval`] the optimised program at the
//!    tape's golden inputs, and both must reproduce CasADi's golden outputs;
//! 5. [`mod@render`] fills the askama templates of `codegen/templates/`, [`rustfmt`] formats the result, and
//!    [`files`] writes it or compares it with what is on disk.
#![forbid(unsafe_code)]

pub mod error;
pub mod files;
pub mod guards;
pub mod interp;
pub mod ir;
pub mod op;
pub mod passes;
pub mod render;
pub mod rustfmt;
pub mod tape;

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use error::{Error, TapeError};
use files::Files;
use ir::Program;
use render::Function;
use tape::{Index, Tape};

/// The relative error allowed between a computed output element `a` and CasADi's `b`:
/// `|a − b| ≤ GOLDEN_TOLERANCE · max(1, |b|)`, at render time and in the generated golden tests alike.
pub const GOLDEN_TOLERANCE: f64 = 1e-12;

/// The index of a tape directory.
pub const INDEX_FILE: &str = "index.json";

fn read(path: &Path) -> Result<String, Error> {
    fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_owned(),
        source,
    })
}

/// Checks computed outputs against a golden vector's.
fn check_outputs(
    tape: &Tape,
    vector: usize,
    by: &'static str,
    got: &[Vec<f64>],
    want: &[Vec<f64>],
) -> Result<(), TapeError> {
    for ((arg, got), want) in tape.outputs.iter().zip(got).zip(want) {
        for (element, (&a, &b)) in got.iter().zip(want).enumerate() {
            // False for a NaN, which therefore fails.
            let close = (a - b).abs() <= GOLDEN_TOLERANCE * b.abs().max(1.0);
            if !close {
                return Err(TapeError::Golden {
                    vector,
                    output: arg.name.clone(),
                    element,
                    by,
                    got: a,
                    want: b,
                    tolerance: GOLDEN_TOLERANCE,
                });
            }
        }
    }
    Ok(())
}

/// Lowers and optimises a tape, after checking that both the tape (run by the interpreter) and the optimised
/// program reproduce the tape's golden vectors.
///
/// # Errors
///
/// A data-flow error of the tape (see [`Program::lower`]), or a golden vector that is not reproduced.
pub fn compile(tape: &Tape) -> Result<Program, TapeError> {
    let mut program = Program::lower(tape)?;
    passes::optimise(&mut program);
    for (k, g) in tape.golden.iter().enumerate() {
        check_outputs(
            tape,
            k,
            "tape interpreter",
            &interp::run(tape, &g.inputs),
            &g.outputs,
        )?;
        check_outputs(
            tape,
            k,
            "optimised program",
            &program.eval(&g.inputs),
            &g.outputs,
        )?;
    }
    Ok(program)
}

/// Reads `index.json` and every tape it lists from `tapes`, and compiles each tape.
///
/// # Errors
///
/// Any file that cannot be read or is invalid, a tape whose name, robot or CasADi version does not match
/// the index, or a `.json` file in `tapes` that the index does not list.
pub fn load(tapes: &Path) -> Result<(Index, Vec<Function>), Error> {
    let index_path = tapes.join(INDEX_FILE);
    let index = Index::parse(&read(&index_path)?).map_err(|source| Error::Tape {
        path: index_path,
        source,
    })?;
    let mut listed = BTreeSet::new();
    let mut functions = Vec::new();
    for robot in &index.robots {
        for name in &robot.functions {
            let tape_file = format!("{name}.json");
            let path = tapes.join(&tape_file);
            let fail = |source: TapeError| Error::Tape {
                path: path.clone(),
                source,
            };
            let tape = Tape::parse(&read(&path)?).map_err(fail)?;
            let mismatch = if tape.name != *name {
                Some(format!(
                    "the tape is named `{}`, index.json lists it as `{name}`",
                    tape.name
                ))
            } else if tape.robot != robot.name {
                Some(format!(
                    "the tape's robot is `{}`, index.json lists it under `{}`",
                    tape.robot, robot.name
                ))
            } else if tape.casadi_version != index.casadi_version {
                Some(format!(
                    "the tape was made by CasADi {}, index.json by {}",
                    tape.casadi_version, index.casadi_version
                ))
            } else {
                None
            };
            if let Some(message) = mismatch {
                return Err(fail(TapeError::Invalid(message)));
            }
            let program = compile(&tape).map_err(fail)?;
            listed.insert(tape_file.clone());
            functions.push(Function {
                tape_file,
                tape,
                program,
            });
        }
    }
    let entries = fs::read_dir(tapes).map_err(|source| Error::Read {
        path: tapes.to_owned(),
        source,
    })?;
    let mut unlisted: Vec<PathBuf> = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| Error::Read {
            path: tapes.to_owned(),
            source,
        })?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".json") && name != INDEX_FILE && !listed.contains(&name) {
            unlisted.push(entry.path());
        }
    }
    unlisted.sort();
    if let Some(path) = unlisted.into_iter().next() {
        return Err(Error::Tape {
            path,
            source: TapeError::Invalid(
                "this tape is not listed in index.json; remove it or list it".to_owned(),
            ),
        });
    }
    functions.sort_by(|a, b| a.tape.name.cmp(&b.tape.name));
    Ok((index, functions))
}

/// Renders every file of the generated crate from the tapes in `tapes`, rustfmt run in `rustfmt_dir`
/// (see [`rustfmt::format`]).
///
/// # Errors
///
/// Any error of [`load`], or of rendering and formatting.
pub fn render(tapes: &Path, rustfmt_dir: &Path) -> Result<Files, Error> {
    let (index, functions) = load(tapes)?;
    let template = |file: &str, result: Result<String, askama::Error>| {
        result.map_err(|source| Error::Template {
            file: file.to_owned(),
            source,
        })
    };
    let rust =
        |file: String, result: Result<String, askama::Error>| -> Result<(String, String), Error> {
            let source = template(&file, result)?;
            let formatted = rustfmt::format(&source, &file, rustfmt_dir)?;
            Ok((file, formatted))
        };
    let mut files = Files::new();
    for f in &functions {
        let (file, text) = rust(format!("src/{}.rs", f.tape.name), render::function_file(f))?;
        files.insert(file, text);
        let (file, text) = rust(
            format!("tests/golden_{}.rs", f.tape.name),
            render::golden_file(f),
        )?;
        files.insert(file, text);
    }
    for robot in &index.robots {
        if let Some(layout) = &robot.params {
            let (file, text) = rust(
                format!("src/{}_params.rs", robot.name),
                render::params_file(&index, &robot.name, layout),
            )?;
            files.insert(file, text);
        }
    }
    render::robot::check(&index).map_err(|message| Error::Tape {
        path: tapes.join(INDEX_FILE),
        source: TapeError::Invalid(message),
    })?;
    if let Some(result) = render::robot::traits_file(&index) {
        let (file, text) = rust("src/traits.rs".to_owned(), result)?;
        files.insert(file, text);
    }
    for robot in render::robot::typed_robots(&index) {
        if let Some(result) = render::robot::robot_file(&index, robot) {
            let (file, text) = rust(format!("src/{}_robot.rs", robot.name), result)?;
            files.insert(file, text);
        }
    }
    for (file, result) in [
        ("src/lib.rs", render::lib_file(&index, &functions)),
        ("src/math.rs", render::math_file(&index, &functions)),
    ] {
        let (file, text) = rust(file.to_owned(), result)?;
        files.insert(file, text);
    }
    files.insert(
        "Cargo.toml".to_owned(),
        template("Cargo.toml", render::cargo_file(&index))?,
    );
    Ok(files)
}

/// The directory rustfmt should run in for output directory `out`: `out` itself, or its nearest existing
/// ancestor when `out` does not exist yet.
#[must_use]
pub fn rustfmt_dir(out: &Path) -> PathBuf {
    out.ancestors()
        .find(|dir| !dir.as_os_str().is_empty() && dir.is_dir())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

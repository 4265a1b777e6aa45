//! The fixture tapes (small CasADi functions covering every supported op) through the compiler: the tape
//! interpreter, the optimised program and CasADi's golden values must agree.

use std::path::{Path, PathBuf};

use surfnav_codegen::error::{Error, TapeError};
use surfnav_codegen::interp;
use surfnav_codegen::ir::Program;
use surfnav_codegen::passes;
use surfnav_codegen::tape::Tape;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn fixture_tapes() -> Vec<Tape> {
    ["toy_allops", "toy_mixed", "toy_rotation"]
        .iter()
        .map(|name| {
            let text = std::fs::read_to_string(fixtures().join(format!("{name}.json"))).unwrap();
            Tape::parse(&text).unwrap()
        })
        .collect()
}

/// Deterministic inputs near the golden ones: each golden input scaled and shifted a little.
fn perturbed_inputs(tape: &Tape) -> Vec<Vec<Vec<f64>>> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut sets = Vec::new();
    for g in &tape.golden {
        for _ in 0..20 {
            sets.push(
                g.inputs
                    .iter()
                    .map(|v| v.iter().map(|x| x * (0.9 + 0.2 * next())).collect())
                    .collect(),
            );
        }
    }
    sets
}

#[test]
fn optimised_programs_equal_the_tapes_bit_for_bit() {
    for tape in fixture_tapes() {
        let mut program = Program::lower(&tape).unwrap();
        passes::optimise(&mut program);
        assert!(
            program.n_ops() <= tape.n_ops,
            "{}: {} ops after, {} before",
            tape.name,
            program.n_ops(),
            tape.n_ops
        );
        for inputs in perturbed_inputs(&tape) {
            let want = interp::run(&tape, &inputs);
            let got = program.eval(&inputs);
            for (o, (w, g)) in want.iter().zip(&got).enumerate() {
                for (i, (w, g)) in w.iter().zip(g).enumerate() {
                    let same = w.to_bits() == g.to_bits() || (w.is_nan() && g.is_nan());
                    assert!(
                        same,
                        "{}: output {o} element {i}: {g} instead of {w} at {inputs:?}",
                        tape.name
                    );
                }
            }
        }
    }
}

#[test]
fn the_interpreter_reproduces_casadi() {
    for tape in fixture_tapes() {
        surfnav_codegen::compile(&tape).unwrap_or_else(|e| panic!("{}: {e}", tape.name));
    }
}

#[test]
fn a_wrong_golden_value_is_an_error() {
    let mut tape = fixture_tapes().remove(0);
    tape.golden[1].outputs[0][3] += 1e-9;
    let e = surfnav_codegen::compile(&tape).unwrap_err();
    assert!(
        matches!(
            e,
            TapeError::Golden {
                vector: 1,
                element: 3,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn the_fixtures_cover_every_op() {
    use std::collections::BTreeSet;
    use surfnav_codegen::op::Op;
    use surfnav_codegen::tape::Instr;
    let used: BTreeSet<Op> = fixture_tapes()
        .iter()
        .flat_map(|t| t.instructions.clone())
        .filter_map(|i| {
            if let Instr::Op { op, .. } = i {
                Some(op)
            } else {
                None
            }
        })
        .collect();
    // CasADi's SX graphs never hold an assignment; copy propagation's unit test covers it.
    let missing: Vec<&str> = Op::ALL
        .iter()
        .filter(|op| !used.contains(op) && **op != Op::Assign)
        .map(|op| op.name())
        .collect();
    assert!(missing.is_empty(), "no fixture uses {missing:?}");
}

/// Copies the fixtures into a temporary directory, with `edit` applied to one tape's text.
fn broken_fixtures(tape: &str, edit: impl Fn(&str) -> String) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for entry in std::fs::read_dir(fixtures()).unwrap() {
        let path = entry.unwrap().path();
        let mut text = std::fs::read_to_string(&path).unwrap();
        if path.file_name().unwrap() == tape {
            text = edit(&text);
        }
        std::fs::write(dir.path().join(path.file_name().unwrap()), text).unwrap();
    }
    dir
}

fn load_error(tape: &str, edit: impl Fn(&str) -> String) -> String {
    let dir = broken_fixtures(tape, edit);
    let e: Error = surfnav_codegen::load(dir.path()).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains(tape),
        "the error names the file: {message}"
    );
    assert_eq!(message.lines().count(), 1, "one line: {message}");
    message
}

#[test]
fn an_unknown_op_is_an_error() {
    let message = load_error("toy_mixed.json", |t| {
        t.replacen("\"OP_TANH\"", "\"OP_ERFINV\"", 1)
    });
    assert!(message.contains("unknown op code `OP_ERFINV`"), "{message}");
}

#[test]
fn bad_tapes_are_errors_naming_the_file() {
    type Edit = fn(&str) -> String;
    let cases: [(&str, Edit, &str); 7] = [
        (
            "toy_rotation.json",
            |t| t.replacen("1.5707963267948966", "NaN", 1),
            "non-finite number",
        ),
        (
            "toy_rotation.json",
            |t| t[..t.len() / 2].to_owned(),
            "bad JSON",
        ),
        (
            "toy_mixed.json",
            |t| t.replacen("[\"OP_OUTPUT\", [0, 5], [7]],", "", 1),
            "element 5 of output `y` is never written",
        ),
        (
            "toy_mixed.json",
            |t| t.replacen("\"rows\": 12", "\"rows\": 13", 1),
            "its shape 13×1 needs 13",
        ),
        (
            "toy_mixed.json",
            |t| t.replacen("\"n_ops\": 49", "\"n_ops\": 50", 1),
            "n_ops is 50",
        ),
        (
            "toy_allops.json",
            |t| t.replacen("\"rows\": 3", "\"rows\": 0", 1),
            "empty shape",
        ),
        (
            "toy_allops.json",
            |t| t.replacen("\"OP_INPUT\", [0], [0, 0]", "\"OP_INPUT\", [0], [0, 9]", 1),
            "out of range",
        ),
    ];
    for (tape, edit, expected) in cases {
        let message = load_error(tape, edit);
        assert!(
            message.contains(expected),
            "{tape}: expected `{expected}` in: {message}"
        );
    }
}

#[test]
fn an_unlisted_tape_is_an_error() {
    let dir = broken_fixtures("index.json", |t| {
        let mut index: serde_json::Value = serde_json::from_str(t).unwrap();
        index["robots"][0]["functions"]
            .as_array_mut()
            .unwrap()
            .retain(|f| f != "toy_allops");
        index.to_string()
    });
    let message = surfnav_codegen::load(dir.path()).unwrap_err().to_string();
    assert!(
        message.contains("toy_allops.json") && message.contains("not listed"),
        "{message}"
    );
}

#[test]
fn the_parameter_layout_becomes_named_constants() {
    let files = surfnav_codegen::render(&fixtures(), &fixtures()).expect("render the fixtures");
    let params = files
        .get("src/toy_params.rs")
        .expect("a params module for a robot with a layout");
    for needle in [
        "pub const LEN: usize = 9;",
        "pub const GAIN: Range<usize> = 0..1;",
        "pub mod obstacle {",
        "pub const OFFSET: usize = 1;",
        "pub const SLOTS: usize = 2;",
        "pub const STRIDE: usize = 4;",
        "pub const CENTER: Range<usize> = 0..3;",
        "pub const ACTIVE: Range<usize> = 3..4;",
    ] {
        assert!(
            params.contains(needle),
            "src/toy_params.rs lacks `{needle}`:\n{params}"
        );
    }
    assert!(
        files
            .get("src/lib.rs")
            .unwrap()
            .contains("pub mod toy_params;")
    );
}

#[test]
fn a_parameter_layout_with_a_gap_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    for entry in std::fs::read_dir(fixtures()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            std::fs::copy(&path, dir.path().join(path.file_name().unwrap())).unwrap();
        }
    }
    let index = dir.path().join("index.json");
    let text = std::fs::read_to_string(&index).unwrap();
    std::fs::write(&index, text.replace("\"offset\": 1,", "\"offset\": 2,")).unwrap();
    let Err(error) = surfnav_codegen::load(dir.path()) else {
        panic!("a layout with a gap must be refused");
    };
    let error = error.to_string();
    assert!(
        error.contains("block `obstacle`") && error.contains("expected to start at 1"),
        "{error}"
    );
}

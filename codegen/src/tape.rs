//! Reading and validating tapes (`surfnav-tape-1`) and the index (`surfnav-index-1`), as specified in
//! `codegen/README.md`.
//!
//! Validation is strict: every later stage (lowering, the interpreter, rendering) may index the work vector,
//! the inputs and the outputs with the numbers of a [`Tape`] without checking them again. What validation
//! leaves to [`crate::ir::Program::lower`] is the data flow: that no work slot is read before it is written
//! and that every output element is written exactly once.

use serde::Deserialize;

use crate::error::TapeError;
use crate::op::Op;

/// The `format` of a tape.
pub const TAPE_FORMAT: &str = "surfnav-tape-1";
/// The `format` of `index.json`.
pub const INDEX_FORMAT: &str = "surfnav-index-1";

/// An input or output of a function: a dense matrix, stored column-major.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arg {
    /// A Rust identifier (`snake_case`).
    pub name: String,
    pub rows: usize,
    pub cols: usize,
    /// Its meaning and units (Markdown).
    pub doc: String,
}

impl Arg {
    /// The number of elements, `rows × cols`.
    #[must_use]
    pub fn numel(&self) -> usize {
        self.rows * self.cols
    }

    /// A 1×1 argument, passed as a plain `f64`.
    #[must_use]
    pub fn is_scalar(&self) -> bool {
        self.rows == 1 && self.cols == 1
    }

    /// The shape as the documentation writes it: `scalar`, `[6]` or `[6×6], column-major`.
    #[must_use]
    pub fn shape(&self) -> String {
        match (self.rows, self.cols) {
            (1, 1) => "scalar".to_owned(),
            (n, 1) => format!("[{n}]"),
            (r, c) => format!("[{r}×{c}], column-major"),
        }
    }
}

/// One set of values CasADi itself evaluated: each input and output flattened column-major.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoldenVector {
    pub inputs: Vec<Vec<f64>>,
    pub outputs: Vec<Vec<f64>>,
}

/// One instruction of a validated tape. Slot, input and output numbers are in range.
#[derive(Clone, Debug, PartialEq)]
pub enum Instr {
    /// `OP_INPUT`: work slot `dst` ← input `arg`, flat element `nz`.
    Input { dst: usize, arg: usize, nz: usize },
    /// `OP_CONST`: work slot `dst` ← `value` (finite).
    Const { dst: usize, value: f64 },
    /// `OP_OUTPUT`: output `out`, flat element `nz` ← work slot `src`.
    Output { out: usize, nz: usize, src: usize },
    /// A scalar operation: work slot `dst` ← `op(args)`, with `args.len() == op.arity()`.
    Op {
        op: Op,
        dst: usize,
        args: Vec<usize>,
    },
}

/// A validated tape.
#[derive(Clone, Debug)]
pub struct Tape {
    pub name: String,
    pub robot: String,
    pub source: String,
    pub doc: String,
    pub casadi_version: String,
    pub inputs: Vec<Arg>,
    pub outputs: Vec<Arg>,
    /// CasADi's count of arithmetic instructions (all but `OP_INPUT`, `OP_OUTPUT`, `OP_CONST`).
    pub n_ops: usize,
    /// The size of CasADi's work vector.
    pub n_work: usize,
    pub instructions: Vec<Instr>,
    pub golden: Vec<GoldenVector>,
}

/// A tape as it is on disk, before validation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTape {
    format: String,
    name: String,
    robot: String,
    source: String,
    doc: String,
    casadi_version: String,
    inputs: Vec<Arg>,
    outputs: Vec<Arg>,
    n_ops: usize,
    n_work: usize,
    instructions: Vec<Vec<serde_json::Value>>,
    golden: Vec<GoldenVector>,
}

/// A dimension constant of a robot (`PUMA560_NQ = 6`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constant {
    pub name: String,
    pub value: u64,
    pub doc: String,
}

/// A robot of the index.
#[derive(Clone, Debug)]
pub struct Robot {
    pub name: String,
    /// The robot file, relative to the workspace root (`codegen/robots/puma560.toml`).
    pub file: String,
    /// The 64-bit FNV-1a hash of the robot file's bytes.
    pub file_fnv1a64: u64,
    pub constants: Vec<Constant>,
    pub functions: Vec<String>,
    /// Layout of the runtime parameter vector of the robot's navigation functions, if it has any.
    pub params: Option<ParamLayout>,
}

/// The layout of a runtime parameter vector (`"params"` of a robot in `index.json`): blocks in order,
/// each a plain run of numbers or `slots` records of named fields.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamLayout {
    pub len: usize,
    pub blocks: Vec<ParamBlock>,
}

/// One block of a [`ParamLayout`].
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamBlock {
    pub name: String,
    pub offset: usize,
    pub len: usize,
    pub doc: String,
    /// Number of records, for a slotted block.
    #[serde(default)]
    pub slots: Option<usize>,
    /// Length of one record, for a slotted block.
    #[serde(default)]
    pub stride: Option<usize>,
    /// The fields of one record, offsets within the record, for a slotted block.
    #[serde(default)]
    pub fields: Option<Vec<ParamField>>,
}

/// A field of a slotted block's record.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamField {
    pub name: String,
    pub offset: usize,
    pub len: usize,
    pub doc: String,
}

impl ParamLayout {
    /// Checks that the blocks tile `0..len` in order, that each slotted block's fields tile its record and
    /// its records tile the block, and that every name is a `snake_case` identifier used once.
    fn validate(&self, robot: &str) -> Result<(), TapeError> {
        let err = |what: String| invalid(format!("robot `{robot}`: params: {what}"));
        let mut next = 0;
        let mut names = Vec::new();
        for b in &self.blocks {
            if !is_snake_ident(&b.name) {
                return Err(err(format!(
                    "block name `{}` is not a snake_case identifier",
                    b.name
                )));
            }
            names.push(b.name.clone());
            if b.offset != next || b.len == 0 {
                return Err(err(format!(
                    "block `{}` is at {}..{}, expected to start at {next} with a positive length",
                    b.name,
                    b.offset,
                    b.offset + b.len
                )));
            }
            next = b.offset + b.len;
            match (b.slots, b.stride, &b.fields) {
                (None, None, None) => {}
                (Some(slots), Some(stride), Some(fields)) => {
                    if slots * stride != b.len {
                        return Err(err(format!(
                            "block `{}`: {slots} slots × stride {stride} ≠ length {}",
                            b.name, b.len
                        )));
                    }
                    let mut within = 0;
                    let mut field_names = Vec::new();
                    for f in fields {
                        if !is_snake_ident(&f.name) || f.offset != within || f.len == 0 {
                            return Err(err(format!(
                                "block `{}`: field `{}` at {}..{} does not continue the record at {within}",
                                b.name,
                                f.name,
                                f.offset,
                                f.offset + f.len
                            )));
                        }
                        field_names.push(f.name.clone());
                        within += f.len;
                    }
                    if within != stride {
                        return Err(err(format!(
                            "block `{}`: its fields cover {within} of a record of {stride}",
                            b.name
                        )));
                    }
                    field_names.sort_unstable();
                    if let Some(w) = field_names.windows(2).find(|w| w[0] == w[1]) {
                        return Err(err(format!(
                            "block `{}`: field `{}` is defined twice",
                            b.name, w[0]
                        )));
                    }
                }
                _ => {
                    return Err(err(format!(
                        "block `{}`: slots, stride and fields go together",
                        b.name
                    )));
                }
            }
        }
        if next != self.len {
            return Err(err(format!(
                "the blocks cover {next} of {} numbers",
                self.len
            )));
        }
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(err(format!("block `{}` is defined twice", w[0])));
        }
        Ok(())
    }
}

/// A number of the model that the runtime needs too (`N_NEWTON = 5`), exported by the generated crate so
/// that it is written once, in the model script.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConstant {
    pub name: String,
    /// `usize` or `f64`.
    #[serde(rename = "type")]
    pub rust_type: String,
    pub value: serde_json::Number,
    pub doc: String,
}

impl ModelConstant {
    /// The value as a Rust literal of its type: an integer, or the shortest round-trip `f64`.
    pub fn literal(&self) -> String {
        match self.rust_type.as_str() {
            "usize" => self.value.to_string(),
            _ => format!("{:?}", self.value.as_f64().unwrap_or(f64::NAN)),
        }
    }

    fn validate(&self) -> Result<(), String> {
        if !is_upper_ident(&self.name) {
            return Err(format!(
                "model constant `{}` is not an UPPER_SNAKE_CASE name",
                self.name
            ));
        }
        let ok = match self.rust_type.as_str() {
            "usize" => self.value.is_u64(),
            "f64" => self.value.as_f64().is_some_and(f64::is_finite),
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(format!(
                "model constant `{}`: {} is not a {} (usize or finite f64)",
                self.name, self.value, self.rust_type
            ))
        }
    }
}

/// A validated `index.json`.
#[derive(Clone, Debug)]
pub struct Index {
    pub casadi_version: String,
    pub model_constants: Vec<ModelConstant>,
    pub robots: Vec<Robot>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: String,
    file: String,
    file_fnv1a64: String,
    constants: Vec<Constant>,
    functions: Vec<String>,
    #[serde(default)]
    params: Option<ParamLayout>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIndex {
    format: String,
    casadi_version: String,
    #[serde(default)]
    model_constants: Vec<ModelConstant>,
    robots: Vec<RawRobot>,
}

/// Keywords (strict, reserved and edition-2024) that cannot name a function, argument or field.
const KEYWORDS: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "static", "struct", "super", "trait", "true", "try", "type", "typeof",
    "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// A lower-case `snake_case` Rust identifier that is not a keyword.
fn is_snake_ident(s: &str) -> bool {
    let mut chars = s.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_lowercase() || c == '_');
    first_ok
        && s != "_"
        && s.chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && !KEYWORDS.contains(&s)
}

/// An `UPPER_SNAKE_CASE` identifier.
fn is_upper_ident(s: &str) -> bool {
    s.chars().next().is_some_and(|c| c.is_ascii_uppercase())
        && s.chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
}

/// Names the generated function body uses itself: SSA values `v0`, `v1`, … and the `math` module.
fn is_reserved_input_name(s: &str) -> bool {
    s == "math"
        || s.strip_prefix('v')
            .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
}

/// Parses JSON, and names Python's bare `NaN`/`Infinity` for what they are rather than as a syntax error.
fn from_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, TapeError> {
    serde_json::from_str(text).map_err(|e| {
        if e.is_syntax() {
            let at = text
                .lines()
                .nth(e.line().saturating_sub(1))
                .and_then(|line| {
                    let start = line.char_indices().nth(e.column().saturating_sub(1))?.0;
                    Some(&line[start..])
                });
            if at.is_some_and(|rest| {
                ["NaN", "Infinity", "-Infinity"]
                    .iter()
                    .any(|w| rest.starts_with(w))
            }) {
                return TapeError::NonFinite {
                    line: e.line(),
                    column: e.column(),
                };
            }
        }
        TapeError::Json(e)
    })
}

fn invalid(message: impl Into<String>) -> TapeError {
    TapeError::Invalid(message.into())
}

/// Checks the inputs' or outputs' names and shapes.
fn check_args(args: &[Arg], what: &str) -> Result<(), TapeError> {
    for a in args {
        if !is_snake_ident(&a.name) {
            return Err(invalid(format!(
                "{what} name `{}` is not a snake_case Rust identifier",
                a.name
            )));
        }
        if a.rows == 0 || a.cols == 0 {
            return Err(invalid(format!(
                "{what} `{}` has an empty shape {}×{}",
                a.name, a.rows, a.cols
            )));
        }
    }
    Ok(())
}

/// A JSON array of non-negative integers, such as an instruction's `out` or `in`.
fn indices(value: &serde_json::Value) -> Option<Vec<usize>> {
    value
        .as_array()?
        .iter()
        .map(|v| v.as_u64().and_then(|n| usize::try_from(n).ok()))
        .collect()
}

impl Tape {
    /// Parses and validates a tape.
    ///
    /// # Errors
    ///
    /// Bad JSON, a missing or unknown key, a wrong format, a bad name or shape, an unknown op code, an
    /// instruction whose operands do not fit, a non-finite constant, golden vectors of the wrong size, or an
    /// `n_ops` that does not count the arithmetic instructions.
    pub fn parse(text: &str) -> Result<Tape, TapeError> {
        let raw: RawTape = from_json(text)?;
        if raw.format != TAPE_FORMAT {
            return Err(TapeError::Format {
                found: raw.format,
                expected: TAPE_FORMAT,
            });
        }
        if !is_snake_ident(&raw.robot) {
            return Err(invalid(format!(
                "robot name `{}` is not a snake_case Rust identifier",
                raw.robot
            )));
        }
        if !is_snake_ident(&raw.name) || !raw.name.starts_with(&format!("{}_", raw.robot)) {
            return Err(invalid(format!(
                "function name `{}` is not a snake_case Rust identifier prefixed by the robot name `{}_`",
                raw.name, raw.robot
            )));
        }
        check_args(&raw.inputs, "input")?;
        check_args(&raw.outputs, "output")?;
        if raw.outputs.is_empty() {
            return Err(invalid("the function has no output"));
        }
        if let Some(a) = raw.inputs.iter().find(|a| is_reserved_input_name(&a.name)) {
            return Err(invalid(format!(
                "input name `{}` is taken by the generated code (`math` and `v0`, `v1`, … are reserved)",
                a.name
            )));
        }
        let mut names: Vec<&str> = raw
            .inputs
            .iter()
            .chain(&raw.outputs)
            .map(|a| a.name.as_str())
            .collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(format!(
                "two inputs or outputs are named `{}`",
                w[0]
            )));
        }

        let instructions = raw
            .instructions
            .iter()
            .enumerate()
            .map(|(index, ins)| {
                parse_instruction(index, ins, &raw.inputs, &raw.outputs, raw.n_work)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let arithmetic = instructions
            .iter()
            .filter(|i| matches!(i, Instr::Op { .. }))
            .count();
        if arithmetic != raw.n_ops {
            return Err(invalid(format!(
                "n_ops is {} but the tape has {arithmetic} arithmetic instructions",
                raw.n_ops
            )));
        }

        if raw.golden.is_empty() {
            return Err(invalid("the tape has no golden vector"));
        }
        for (k, g) in raw.golden.iter().enumerate() {
            check_golden(k, "inputs", &g.inputs, &raw.inputs)?;
            check_golden(k, "outputs", &g.outputs, &raw.outputs)?;
        }

        Ok(Tape {
            name: raw.name,
            robot: raw.robot,
            source: raw.source,
            doc: raw.doc,
            casadi_version: raw.casadi_version,
            inputs: raw.inputs,
            outputs: raw.outputs,
            n_ops: raw.n_ops,
            n_work: raw.n_work,
            instructions,
            golden: raw.golden,
        })
    }
}

fn check_golden(k: usize, what: &str, values: &[Vec<f64>], args: &[Arg]) -> Result<(), TapeError> {
    if values.len() != args.len() {
        return Err(invalid(format!(
            "golden vector {k} has {} {what}, the function has {}",
            values.len(),
            args.len()
        )));
    }
    for (v, a) in values.iter().zip(args) {
        if v.len() != a.numel() {
            return Err(invalid(format!(
                "golden vector {k}: `{}` has {} values, its shape {}×{} needs {}",
                a.name,
                v.len(),
                a.rows,
                a.cols,
                a.numel()
            )));
        }
    }
    Ok(())
}

/// Validates one instruction `[op, out, in]` or `[op, out, in, value]`.
fn parse_instruction(
    index: usize,
    ins: &[serde_json::Value],
    inputs: &[Arg],
    outputs: &[Arg],
    n_work: usize,
) -> Result<Instr, TapeError> {
    let Some(name) = ins.first().and_then(serde_json::Value::as_str) else {
        return Err(invalid(format!(
            "instruction {index}: expected [op, out, in] or [op, out, in, value]"
        )));
    };
    let fail = |message: String| TapeError::Instruction {
        index,
        op: name.to_owned(),
        message,
    };
    let expected_len = if name == "OP_CONST" { 4 } else { 3 };
    if ins.len() != expected_len {
        return Err(fail(format!(
            "expected {expected_len} elements, found {}",
            ins.len()
        )));
    }
    let (Some(out), Some(inp)) = (indices(&ins[1]), indices(&ins[2])) else {
        return Err(fail(
            "`out` and `in` must be arrays of non-negative integers".to_owned(),
        ));
    };
    let slot = |w: usize| {
        if w < n_work {
            Ok(w)
        } else {
            Err(fail(format!(
                "work slot {w} is out of range (n_work = {n_work})"
            )))
        }
    };
    let element = |args: &[Arg], what: &str, i: usize, nz: usize| {
        let Some(a) = args.get(i) else {
            return Err(fail(format!(
                "{what} {i} does not exist (the function has {})",
                args.len()
            )));
        };
        if nz < a.numel() {
            Ok(())
        } else {
            Err(fail(format!(
                "element {nz} of {what} `{}` is out of range ({} elements)",
                a.name,
                a.numel()
            )))
        }
    };
    match (name, out.as_slice(), inp.as_slice()) {
        ("OP_INPUT", &[w], &[arg, nz]) => {
            element(inputs, "input", arg, nz)?;
            Ok(Instr::Input {
                dst: slot(w)?,
                arg,
                nz,
            })
        }
        ("OP_OUTPUT", &[o, nz], &[w]) => {
            element(outputs, "output", o, nz)?;
            Ok(Instr::Output {
                out: o,
                nz,
                src: slot(w)?,
            })
        }
        ("OP_CONST", &[w], &[]) => {
            let Some(value) = ins[3].as_f64() else {
                return Err(fail(format!("the value {} is not a number", ins[3])));
            };
            if !value.is_finite() {
                return Err(fail(format!("the value {value} is not finite")));
            }
            Ok(Instr::Const {
                dst: slot(w)?,
                value,
            })
        }
        ("OP_INPUT" | "OP_OUTPUT" | "OP_CONST", _, _) => Err(fail(format!(
            "malformed operands: out {out:?}, in {inp:?} (see the tape format in codegen/README.md)"
        ))),
        _ => {
            let Some(op) = Op::from_name(name) else {
                return Err(TapeError::UnknownOp {
                    index,
                    op: name.to_owned(),
                });
            };
            let &[dst] = out.as_slice() else {
                return Err(fail(format!("expected one output slot, found {out:?}")));
            };
            if inp.len() != op.arity() {
                return Err(fail(format!(
                    "expected {} operand(s), found {inp:?}",
                    op.arity()
                )));
            }
            let args = inp
                .iter()
                .map(|&w| slot(w))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Instr::Op {
                op,
                dst: slot(dst)?,
                args,
            })
        }
    }
}

impl Index {
    /// Parses and validates `index.json`.
    ///
    /// # Errors
    ///
    /// Bad JSON, a wrong format, a bad robot, constant or function name, a hash that is not 16 hex digits,
    /// or a name used twice.
    pub fn parse(text: &str) -> Result<Index, TapeError> {
        let raw: RawIndex = from_json(text)?;
        if raw.format != INDEX_FORMAT {
            return Err(TapeError::Format {
                found: raw.format,
                expected: INDEX_FORMAT,
            });
        }
        let mut robots = Vec::new();
        let mut constant_names = Vec::new();
        let mut function_names = Vec::new();
        for r in raw.robots {
            if !is_snake_ident(&r.name) {
                return Err(invalid(format!(
                    "robot name `{}` is not a snake_case Rust identifier",
                    r.name
                )));
            }
            let prefix = format!("{}_", r.name.to_uppercase());
            let hash_ok =
                r.file_fnv1a64.len() == 16 && r.file_fnv1a64.chars().all(|c| c.is_ascii_hexdigit());
            let file_fnv1a64 = u64::from_str_radix(&r.file_fnv1a64, 16)
                .ok()
                .filter(|_| hash_ok)
                .ok_or_else(|| {
                    invalid(format!(
                        "robot `{}`: file_fnv1a64 is not 16 hex digits",
                        r.name
                    ))
                })?;
            constant_names.push(format!("{prefix}ROBOT_FILE_FNV1A64"));
            for c in &r.constants {
                if !is_upper_ident(&c.name) || !c.name.starts_with(&prefix) {
                    return Err(invalid(format!(
                        "robot `{}`: constant `{}` is not an UPPER_SNAKE_CASE name prefixed by `{prefix}`",
                        r.name, c.name
                    )));
                }
                constant_names.push(c.name.clone());
            }
            for f in &r.functions {
                if !is_snake_ident(f) || !f.starts_with(&format!("{}_", r.name)) {
                    return Err(invalid(format!(
                        "robot `{}`: function `{f}` is not a snake_case name prefixed by `{}_`",
                        r.name, r.name
                    )));
                }
                function_names.push(f.clone());
            }
            if let Some(params) = &r.params {
                params.validate(&r.name)?;
            }
            robots.push(Robot {
                name: r.name,
                file: r.file,
                file_fnv1a64,
                constants: r.constants,
                functions: r.functions,
                params: r.params,
            });
        }
        for c in &raw.model_constants {
            c.validate().map_err(invalid)?;
            constant_names.push(c.name.clone());
        }
        for names in [&mut constant_names, &mut function_names] {
            names.sort_unstable();
            if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
                return Err(invalid(format!("`{}` is defined twice", w[0])));
            }
        }
        Ok(Index {
            casadi_version: raw.casadi_version,
            model_constants: raw.model_constants,
            robots,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tape_json(instructions: &str, n_ops: usize) -> String {
        format!(
            r#"{{"format": "surfnav-tape-1", "name": "toy_f", "robot": "toy", "source": "s", "doc": "d",
                "casadi_version": "3.8.2",
                "inputs": [{{"name": "x", "rows": 2, "cols": 1, "doc": "x"}}],
                "outputs": [{{"name": "y", "rows": 1, "cols": 1, "doc": "y"}}],
                "n_ops": {n_ops}, "n_work": 2,
                "instructions": [{instructions}],
                "golden": [{{"inputs": [[1.0, 2.0]], "outputs": [[3.0]]}}]}}"#
        )
    }

    #[test]
    fn parses_a_small_tape() {
        let t = Tape::parse(&tape_json(
            r#"["OP_INPUT", [0], [0, 0]], ["OP_INPUT", [1], [0, 1]], ["OP_ADD", [0], [0, 1]],
               ["OP_OUTPUT", [0, 0], [0]]"#,
            1,
        ))
        .unwrap();
        assert_eq!(
            t.instructions[2],
            Instr::Op {
                op: Op::Add,
                dst: 0,
                args: vec![0, 1]
            }
        );
    }

    #[test]
    fn rejects_an_unknown_op() {
        let e = Tape::parse(&tape_json(
            r#"["OP_INPUT", [0], [0, 0]], ["OP_MTIMES", [0], [0, 0]]"#,
            1,
        ))
        .unwrap_err();
        assert!(matches!(e, TapeError::UnknownOp { index: 1, .. }), "{e}");
        assert!(e.to_string().contains("OP_MTIMES"), "{e}");
    }

    #[test]
    fn rejects_bad_operands_and_counts() {
        let cases = [
            (r#"["OP_INPUT", [0], [0, 2]]"#, 0, "out of range"),
            (r#"["OP_INPUT", [5], [0, 0]]"#, 0, "work slot 5"),
            (r#"["OP_INPUT", [0], [1, 0]]"#, 0, "input 1 does not exist"),
            (r#"["OP_OUTPUT", [0, 1], [0]]"#, 0, "element 1 of output"),
            (r#"["OP_SIN", [0], [0, 1]]"#, 1, "expected 1 operand"),
            (r#"["OP_CONST", [0], [], "NaN"]"#, 0, "not a number"),
            (r#"["OP_CONST", [0], []]"#, 0, "expected 4 elements"),
            (
                r#"["OP_SIN", [0], [0]]"#,
                0,
                "n_ops is 0 but the tape has 1",
            ),
        ];
        for (ins, n_ops, message) in cases {
            let e = Tape::parse(&tape_json(ins, n_ops)).unwrap_err().to_string();
            assert!(e.contains(message), "{ins}: {e}");
        }
    }

    #[test]
    fn names_a_bare_nan_as_non_finite() {
        let e = Tape::parse(&tape_json(r#"["OP_CONST", [0], [], NaN]"#, 0)).unwrap_err();
        assert!(matches!(e, TapeError::NonFinite { .. }), "{e}");
    }

    #[test]
    fn rejects_reserved_input_names() {
        let text = tape_json("", 0).replace(r#""name": "x""#, r#""name": "v3""#);
        assert!(
            Tape::parse(&text)
                .unwrap_err()
                .to_string()
                .contains("reserved")
        );
    }

    #[test]
    fn parses_an_index() {
        let index = Index::parse(
            r#"{"format": "surfnav-index-1", "casadi_version": "3.8.2", "robots": [{"name": "toy",
                "file": "codegen/robots/toy.toml", "file_fnv1a64": "00000000000000ff",
                "constants": [{"name": "TOY_NQ", "value": 3, "doc": "joints"}], "functions": ["toy_f"]}]}"#,
        )
        .unwrap();
        assert_eq!(index.robots[0].file_fnv1a64, 0xff);
        let bad = r#"{"format": "surfnav-index-1", "casadi_version": "3.8.2", "robots": [{"name": "toy",
                "file": "f", "file_fnv1a64": "+0000000000000ff", "constants": [], "functions": []}]}"#;
        assert!(
            Index::parse(bad)
                .unwrap_err()
                .to_string()
                .contains("16 hex digits")
        );
        // Model constants: a usize and an f64 as Rust literals; a float where an integer belongs is refused.
        let with = |constants: &str| {
            format!(
                r#"{{"format": "surfnav-index-1", "casadi_version": "3.8.2", "model_constants": [{constants}],
                "robots": []}}"#
            )
        };
        let index = Index::parse(&with(
            r#"{"name": "N_STEPS", "type": "usize", "value": 5, "doc": "d"},
               {"name": "TINY", "type": "f64", "value": 1e-200, "doc": "d"}"#,
        ))
        .unwrap();
        let literals: Vec<String> = index
            .model_constants
            .iter()
            .map(ModelConstant::literal)
            .collect();
        assert_eq!(literals, ["5", "1e-200"]);
        let error = Index::parse(&with(
            r#"{"name": "N", "type": "usize", "value": 0.5, "doc": "d"}"#,
        ))
        .unwrap_err()
        .to_string();
        assert!(error.contains("model constant `N`"), "{error}");
    }
}

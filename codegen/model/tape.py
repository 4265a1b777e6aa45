"""Writing a CasADi `SX` `Function` as an expression tape, format `surfnav-tape-1` (see codegen/README.md).

A tape is CasADi's own instruction list (`instruction_id`, `instruction_output`, `instruction_input`,
`instruction_constant`), with each operator written by name, plus the function's signature, its operation
count and golden vectors that CasADi itself evaluated. The text is laid out for review: keys in the README's
order and one instruction per line, so that the diff of two tapes reads as the diff of two programs.
"""

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca


def _operator_names() -> dict[int, str]:
    """CasADi's operator codes → names, from the module's `OP_*` attributes.

    The codes change between CasADi versions and are never written; should two names ever share a code,
    the alphabetically first one is the canonical name, so that the choice does not depend on `dir()` order.
    """
    names: dict[int, str] = {}
    for name in sorted(n for n in dir(ca) if n.startswith("OP_")):
        names.setdefault(getattr(ca, name), name)
    return names


OPERATOR_NAMES = _operator_names()

# Instructions that move data rather than compute: not counted in `n_ops`.
_DATA_MOVES = frozenset((ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST))


@dataclass(frozen=True)
class Port:
    """A function's input or output: a Rust identifier, its symbolic value and a description with units."""

    name: str
    value: ca.SX
    doc: str


@dataclass(frozen=True)
class Golden:
    """One evaluation: every input and output flattened column-major."""

    inputs: list[list[float]]
    outputs: list[list[float]]


def operator_name(code: int) -> str:
    """The name of a CasADi operator code; an unknown code is an error, never skipped."""
    try:
        return OPERATOR_NAMES[code]
    except KeyError:
        raise ValueError(f"CasADi operator code {code} has no OP_* name in casadi {ca.__version__}") from None


def count_operations(function: ca.Function) -> int:
    """CasADi's arithmetic instruction count: every instruction but input, output and constant loads."""
    return sum(function.instruction_id(k) not in _DATA_MOVES for k in range(function.n_instructions()))


def evaluate(function: ca.Function, inputs: Sequence[Sequence[float]]) -> Golden:
    """Evaluate `function` with CasADi at flat column-major `inputs`; every value must come out finite."""
    golden = evaluate_finite(function, inputs)
    if golden is None:
        raise ValueError(f"{function.name()}: non-finite golden value at inputs {inputs!r}")
    return golden


def evaluate_finite(function: ca.Function, inputs: Sequence[Sequence[float]]) -> Golden | None:
    """Evaluate `function` with CasADi at flat column-major `inputs`; None if any input or output is not finite."""
    arguments = [ca.DM(list(values)).reshape(function.size_in(i)) for i, values in enumerate(inputs)]
    outputs = [_flat(v) for v in function.call(arguments)]
    for values in (*inputs, *outputs):
        if not all(math.isfinite(x) for x in values):
            return None
    return Golden([[float(x) for x in v] for v in inputs], outputs)


def _flat(value: ca.DM) -> list[float]:
    """A dense DM's entries, column-major."""
    if not value.sparsity().is_dense():
        raise ValueError("golden outputs must be dense")
    return [float(x) for x in value.nonzeros()]


def make_function(name: str, inputs: Sequence[Port], outputs: Sequence[Port]) -> ca.Function:
    """The CasADi `Function` of a tape: SX, common subexpressions eliminated, every output dense."""
    for port in outputs:
        if not port.value.sparsity().is_dense():
            raise ValueError(f"{name}: output {port.name} is not dense")
    return ca.Function(
        name,
        [p.value for p in inputs],
        [p.value for p in outputs],
        [p.name for p in inputs],
        [p.name for p in outputs],
        {"cse": True},
    )


def _instruction(function: ca.Function, k: int) -> str:
    code = function.instruction_id(k)
    entry = [operator_name(code), function.instruction_output(k), function.instruction_input(k)]
    if code == ca.OP_CONST:
        value = function.instruction_constant(k)
        if not math.isfinite(value):
            raise ValueError(f"{function.name()}: non-finite constant {value!r} in instruction {k}")
        entry.append(value)
    return dumps(entry)


def _port(port: Port) -> str:
    rows, cols = port.value.shape
    return dumps({"name": port.name, "rows": rows, "cols": cols, "doc": port.doc})


def dumps(value) -> str:
    """Compact one-line JSON of `value`."""
    # Floats go out as repr, the shortest string that reads back to the same double; docs stay readable UTF-8.
    return json.dumps(value, ensure_ascii=False, allow_nan=False)


def _array(lines: Sequence[str]) -> str:
    if not lines:
        return "[]"
    return "[\n" + ",\n".join(f"    {line}" for line in lines) + "\n  ]"


def tape_text(
    function: ca.Function,
    *,
    robot: str,
    source: str,
    doc: str,
    inputs: Sequence[Port],
    outputs: Sequence[Port],
    golden: Sequence[Golden],
) -> str:
    """The tape of `function` as JSON text, keys in the README's order, one instruction per line."""
    fields = [
        ("format", dumps("surfnav-tape-1")),
        ("name", dumps(function.name())),
        ("robot", dumps(robot)),
        ("source", dumps(source)),
        ("doc", dumps(doc)),
        ("casadi_version", dumps(ca.__version__)),
        ("inputs", _array([_port(p) for p in inputs])),
        ("outputs", _array([_port(p) for p in outputs])),
        ("n_ops", str(count_operations(function))),
        ("n_work", str(function.sz_w())),
        ("instructions", _array([_instruction(function, k) for k in range(function.n_instructions())])),
        ("golden", _array([dumps({"inputs": g.inputs, "outputs": g.outputs}) for g in golden])),
    ]
    return "{\n" + ",\n".join(f"  {dumps(key)}: {value}" for key, value in fields) + "\n}\n"

"""The runtime parameter vector of the navigation functions (docs/navigation.md, "Parameter vector").

The scenario's geometry, targets, weights and gains reach the generated navigation functions as one flat
input vector `params`, so that a new scenario needs no regeneration. This module owns its layout: the blocks of
docs/navigation.md in that order, the obstacle and bad-region blocks repeated as many times as the robot file's
`[codegen]` capacities say. It gives

- `Layout.for_robot(robot)`: the offsets and lengths of every block and field, `layout.describe()` their
  description for `index.json` (the renderer turns it into constants of the generated crate, through which
  alone `src/navigation/params.rs` fills the vector), and `layout.pack(...)` a numeric vector from named values
  (for golden vectors);
- `Params(layout)`: the vector as one CasADi `SX` symbol, with named accessors for its blocks (rotations as
  3×3 matrices, read column-major, local → base frame).

Every position and rotation is in the robot's base frame: the runtime transforms the scenario (given in the
world frame) before it fills the vector.
"""

from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca

from .robot import Robot

_ROTATION = "3×3 rotation, local → base frame, column-major"


@dataclass(frozen=True)
class Field:
    """A named run of `length` numbers: a whole block, or one field of a slotted block's record."""

    name: str
    length: int
    doc: str


@dataclass(frozen=True)
class Block:
    """A block of the vector: one field (`slots` is None) or `slots` records of `fields`, one after another."""

    name: str
    fields: tuple[Field, ...]
    slots: int | None = None
    doc: str = ""

    @property
    def stride(self) -> int:
        """Length of one record (of the block itself when it is not slotted)."""
        return sum(f.length for f in self.fields)

    @property
    def length(self) -> int:
        return self.stride * (self.slots if self.slots is not None else 1)


def _single(name: str, length: int, doc: str) -> Block:
    return Block(name, (Field(name, length, doc),))


def _blocks(obstacle_capacity: int, bad_region_capacity: int, n: int) -> tuple[Block, ...]:
    """The blocks of docs/navigation.md's table, in its order; units and symbols as in that page."""
    return (
        _single("surface_center", 3, "centre c of the surface ellipsoid (m)"),
        _single("surface_axes", 3, "semi-axes a₁, a₂, a₃ of the surface ellipsoid along its local x, y, z (m, > 0)"),
        _single("surface_rotation", 9, f"orientation of the surface ellipsoid: {_ROTATION}"),
        _single("delta", 1, "δ, half-width of the belt (m): h = 0 on β, δ on g′, 2δ on γ (§IV-A)"),
        _single("eps_perp", 1, "ε⊥ = F^d/K_e, the penetration at the desired force (m), 0 ≤ ε⊥ < δ (§IV-A)"),
        _single("workspace_center", 3, "centre p₀ of the workspace sphere of β₀ (m, §III-C)"),
        _single("workspace_radius", 1, "radius r₀ of the workspace sphere of β₀ (m, > 0)"),
        Block(
            "obstacle",
            (
                Field("center", 3, "centre c_k of the obstacle ellipsoid (m)"),
                Field("axes", 3, "semi-axes a_k of the obstacle ellipsoid (m, > 0 when active)"),
                Field("rotation", 9, f"orientation R_k of the obstacle ellipsoid: {_ROTATION}"),
                Field("active", 1, "1 for a used slot, 0 for an unused one (its factor is then exactly 1)"),
            ),
            obstacle_capacity,
            "workspace obstacles (§III-A): ellipsoids that no robot sphere and not the end effector may touch",
        ),
        Block(
            "bad_region",
            (
                Field("center", 3, "centre b_k of the bad region's sphere (m)"),
                Field("radius", 1, "radius ρ_k of the bad region's sphere (m, > 0 when active)"),
                Field("active", 1, "1 for a used slot, 0 for an unused one (its factor is then exactly 1)"),
            ),
            bad_region_capacity,
            "bad regions on the surface (§IV-B): spheres that the end effector may not enter",
        ),
        _single("scale_obstacle", 1, "scale s of the obstacle factors tanh(u/s) (dimensionless, > 0)"),
        _single("scale_surface", 1, "scale s of the robot-sphere-versus-surface factors (dimensionless, > 0)"),
        _single("scale_bad_region", 1, "scale s of the bad-region factors (dimensionless, > 0)"),
        _single("scale_joint_limit", 1, "scale s of the joint-limit factors (rad², > 0)"),
        _single("scale_wrist", 1, "scale s of the wrist-singularity factor (dimensionless, > 0)"),
        _single("scale_elbow", 1, "scale s of the elbow-singularity factor (m², > 0)"),
        _single("scale_shoulder", 1, "scale s of the shoulder-singularity factor (m², > 0)"),
        _single("target_approach_position", 3, "p_d1, the approach target of mode Φ (m, eq. 4), inside the surface"),
        _single("target_approach_rotation", 9, f"R_d1, the end effector's orientation at p_d1: {_ROTATION}"),
        _single("target_surface_position", 3, "p_d2, the target of mode B on g′ (m, eq. 5)"),
        _single("target_surface_rotation", 9, f"R_d2, the end effector's orientation at p_d2: {_ROTATION}"),
        _single("tracking_rotation", 9, f"R_tr, the orientation held while tracking (eq. 9): {_ROTATION}"),
        _single(
            "weight_orientation",
            1,
            "w_R, weight of the orientation error ½‖R − R_d‖²_F (= 3 − tr(R_dᵀR)) in γ (m², > 0)",
        ),
        _single("weight_normal", 1, "w_h, weight of (h − δ)² in γ of modes B and tracking (dimensionless, > 0)"),
        _single("joint_target", n, "q*, the branch at (p_d2, R_d2) in the start's singularity cell (rad)"),
        _single(
            "weight_joint_approach",
            n,
            "w_q,i of Σ w_q,i (q_i − q*_i)² in γ_Φ, one per joint (m²/rad², ≥ 0; 0 is the paper's γ_Φ)",
        ),
        _single(
            "weight_joint_surface",
            n,
            "w_q,i of Σ w_q,i (q_i − q*_i)² in γ_B, one per joint (m²/rad², ≥ 0; 0 is the paper's eq. 5)",
        ),
        _single("kappa_approach", 1, "κ of φ_Φ (eq. 4, > 0; κ ≥ 2 in practice)"),
        _single("kappa_surface", 1, "κ of φ_B (eq. 4 with eq. 5, > 0)"),
        _single("kappa_tracking", 1, "κ of φ_tr (eq. 9, > 0)"),
        _single("gain_approach", 1, "K_Φ, gain of the field f_Φ = −K_Φ(∇φ_Φ − F_T) (1/s, > 0)"),
        _single("gain_surface", 1, "K_B, gain of the field f_B = −K_B(∇φ_B − F_T) (1/s, > 0)"),
        _single("gain_tracking", 1, "K_tr, gain of the field f_tr (1/s, > 0)"),
        _single("epsilon_tracking", 1, "ε of sw(‖g‖², ε²) in f_tr (§V-B, > 0), in the units of ‖∇φ_tr‖"),
    )


@dataclass(frozen=True)
class Layout:
    """Offsets of every block of the parameter vector, for given capacities."""

    blocks: tuple[Block, ...]

    @staticmethod
    def for_robot(robot: Robot) -> "Layout":
        return Layout(_blocks(robot.capacities.obstacles, robot.capacities.bad_regions, len(robot.links)))

    @property
    def length(self) -> int:
        """NP, the length of the vector."""
        return sum(b.length for b in self.blocks)

    def offset(self, name: str) -> int:
        """Offset of the block `name`."""
        offset = 0
        for block in self.blocks:
            if block.name == name:
                return offset
            offset += block.length
        raise KeyError(f"no parameter block {name!r}")

    def block(self, name: str) -> Block:
        for block in self.blocks:
            if block.name == name:
                return block
        raise KeyError(f"no parameter block {name!r}")

    def field_offset(self, block: str, slot: int, field: str) -> int:
        """Offset of `field` in record `slot` of the slotted block `block`."""
        b = self.block(block)
        if b.slots is None or not 0 <= slot < b.slots:
            raise KeyError(f"parameter block {block!r} has no slot {slot}")
        offset = self.offset(block) + slot * b.stride
        for f in b.fields:
            if f.name == field:
                return offset
            offset += f.length
        raise KeyError(f"parameter block {block!r} has no field {field!r}")

    def describe(self) -> dict:
        """The `params` object of index.json (codegen/README.md): length, then every block in order."""
        blocks, offset = [], 0
        for b in self.blocks:
            if b.slots is None:
                blocks.append({"name": b.name, "offset": offset, "len": b.length, "doc": b.fields[0].doc})
            else:
                fields, within = [], 0
                for f in b.fields:
                    fields.append({"name": f.name, "offset": within, "len": f.length, "doc": f.doc})
                    within += f.length
                blocks.append(
                    {
                        "name": b.name,
                        "offset": offset,
                        "len": b.length,
                        "doc": b.doc,
                        "slots": b.slots,
                        "stride": b.stride,
                        "fields": fields,
                    }
                )
            offset += b.length
        return {"len": self.length, "blocks": blocks}

    def pack(self, values: Mapping[str, object]) -> list[float]:
        """A numeric vector from `values`: every plain block by name (a number or a flat list; rotations
        column-major), every slotted block as a list of `slots` records, each a mapping field → value.

        Every block must be given, with the right lengths: a missing or extra name is an error.
        """
        unknown = set(values) - {b.name for b in self.blocks}
        if unknown:
            raise KeyError(f"unknown parameter blocks {sorted(unknown)}")
        vector: list[float] = []
        for b in self.blocks:
            if b.name not in values:
                raise KeyError(f"parameter block {b.name!r} is missing")
            records = [{b.name: values[b.name]}] if b.slots is None else list(values[b.name])
            if b.slots is not None and len(records) != b.slots:
                raise ValueError(f"parameter block {b.name!r}: expected {b.slots} records, got {len(records)}")
            for record in records:
                if set(record) != {f.name for f in b.fields}:
                    raise KeyError(f"parameter block {b.name!r}: fields {sorted(record)} differ from its layout")
                for f in b.fields:
                    flat = _flat_numbers(record[f.name])
                    if len(flat) != f.length:
                        raise ValueError(f"parameter {b.name}.{f.name}: expected {f.length} numbers, got {len(flat)}")
                    vector.extend(flat)
        return vector


def _flat_numbers(value) -> list[float]:
    if isinstance(value, (int, float)):
        return [float(value)]
    return [float(x) for x in value]


@dataclass(frozen=True)
class Ellipsoid:
    """An ellipsoid read from the vector: centre, semi-axes (3×1) and rotation (3×3, local → base)."""

    center: ca.SX
    axes: ca.SX
    rotation: ca.SX


@dataclass(frozen=True)
class Obstacle:
    """One obstacle slot: its ellipsoid and its `active` flag (1 or 0)."""

    ellipsoid: Ellipsoid
    active: ca.SX


@dataclass(frozen=True)
class BadRegion:
    """One bad-region slot: a sphere (centre 3×1, radius) and its `active` flag."""

    center: ca.SX
    radius: ca.SX
    active: ca.SX


class Params:
    """The parameter vector as one `SX` symbol `vector` (NP×1), read through named accessors."""

    def __init__(self, layout: Layout):
        self.layout = layout
        self.vector = ca.SX.sym("params", layout.length)

    def _slice(self, offset: int, length: int) -> ca.SX:
        return self.vector[offset : offset + length]

    def get(self, name: str) -> ca.SX:
        """The plain block `name`: a scalar, or a column vector of its length."""
        b = self.layout.block(name)
        if b.slots is not None:
            raise KeyError(f"parameter block {name!r} is slotted: use its own accessor")
        return self._slice(self.layout.offset(name), b.length)

    def rotation(self, name: str) -> ca.SX:
        """The 9-number block `name` as a 3×3 matrix, column-major (CasADi's own reshape order)."""
        return ca.reshape(self.get(name), 3, 3)

    def _field(self, block: str, slot: int, field: str) -> ca.SX:
        length = next(f.length for f in self.layout.block(block).fields if f.name == field)
        return self._slice(self.layout.field_offset(block, slot, field), length)

    @property
    def surface(self) -> Ellipsoid:
        return Ellipsoid(self.get("surface_center"), self.get("surface_axes"), self.rotation("surface_rotation"))

    @property
    def obstacles(self) -> list[Obstacle]:
        return [
            Obstacle(
                Ellipsoid(
                    self._field("obstacle", k, "center"),
                    self._field("obstacle", k, "axes"),
                    ca.reshape(self._field("obstacle", k, "rotation"), 3, 3),
                ),
                self._field("obstacle", k, "active"),
            )
            for k in range(self.layout.block("obstacle").slots)
        ]

    @property
    def bad_regions(self) -> list[BadRegion]:
        return [
            BadRegion(
                self._field("bad_region", k, "center"),
                self._field("bad_region", k, "radius"),
                self._field("bad_region", k, "active"),
            )
            for k in range(self.layout.block("bad_region").slots)
        ]

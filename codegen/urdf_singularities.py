"""The side file's `[singularities]` table for codegen/urdf_import.py: joints named by URDF joint name,
written into the robot file by number (docs/singularities.md, codegen/README.md "From a URDF").

    [singularities]
    wrist = { axes = ["wrist_1_joint", "wrist_3_joint"], sign_axis = "wrist_2_joint" }
    elbow = { points = ["shoulder_lift_joint", "elbow_joint", "wrist_1_joint"], axis = "shoulder_lift_joint" }
    shoulder = { axes = ["shoulder_pan_joint", "shoulder_lift_joint"], point = "wrist_3_joint" }

The checks of the numbers themselves (distinct joints, a sign axis off the wrist axes, ...) are
codegen/model/robot.py's, run on the written file.
"""

# Each entry's keys and how many joints each names (1: a single name, not an array).
ENTRIES = {
    "wrist": (("axes", 2), ("sign_axis", 1)),
    "elbow": (("points", 3), ("axis", 1)),
    "shoulder": (("axes", 2), ("point", 1)),
}


def singularities_lines(table, numbers: dict[str, int], where: str, error) -> list[str]:
    """The robot file's `[singularities]` lines for the side file's `table` (None: no lines).

    `numbers` maps the chain's movable joint names to 1 … n; `error(message)` makes the one-line error.
    """
    if table is None:
        return []
    if not isinstance(table, dict):
        raise error(f"{where}: expected a table [singularities]")
    for name in table:
        if name not in ENTRIES:
            raise error(f"{where}.{name}: unknown key (expected wrist, elbow and shoulder)")
    named = [f"{i} = {n!r}" for n, i in numbers.items()]
    rows = [", ".join(named[k : k + 3]) for k in range(0, len(named), 3)]
    lines = ["", "# The singularities (docs/singularities.md), joints by number:", *[f"# {r}" for r in rows]]
    lines.append("[singularities]")
    for name, keys in ENTRIES.items():
        entry = table.get(name)
        if not isinstance(entry, dict):
            raise error(f"{where}.{name}: missing (a table of {' and '.join(k for k, _ in keys)})")
        for key in entry:
            if key not in dict(keys):
                raise error(f"{where}.{name}.{key}: unknown key (expected {' and '.join(k for k, _ in keys)})")
        fields = []
        for key, count in keys:
            if key not in entry:
                raise error(f"{where}.{name}.{key}: missing")
            value = entry[key]
            names = [value] if count == 1 else value
            if not isinstance(names, list) or len(names) != count or not all(isinstance(n, str) for n in names):
                what = "a joint name" if count == 1 else f"an array of {count} joint names"
                raise error(f"{where}.{name}.{key}: expected {what}, got {value!r}")
            for n in names:
                if n not in numbers:
                    raise error(f"{where}.{name}.{key}: {n!r} is not a movable joint of the chain")
            indices = [numbers[n] for n in names]
            fields.append(f"{key} = {indices[0] if count == 1 else indices}")
        lines.append(f"{name} = {{ {', '.join(fields)} }}")
    return lines

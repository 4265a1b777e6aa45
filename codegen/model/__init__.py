"""Symbolic model of a serial manipulator, built with CasADi at build time.

- `robot`: reads and validates a robot file (`codegen/robots/*.toml`);
- `kinematics`: DH frames, end-effector pose and geometric Jacobian;
- `dynamics`: inertia matrix (composite rigid body), Coriolis/centrifugal and gravity vectors and inverse
  dynamics (recursive Newton–Euler);
- `tape`: writes a CasADi `Function` as a `surfnav-tape-1` JSON tape.

Only `codegen/build.py` uses this package; nothing here runs at run time.
"""

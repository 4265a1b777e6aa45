"""Symbolic model of a serial manipulator, built with CasADi at build time.

- `robot`: reads and validates a robot file (`codegen/robots/*.toml`);
- `kinematics`: DH frames, end-effector pose and geometric Jacobian;
- `dynamics`: inertia matrix (composite rigid body), Coriolis/centrifugal and gravity vectors and inverse
  dynamics (recursive Newton–Euler);
- `surface`: the surface ellipsoid and the belt distance h;
- `params`: the layout of the navigation functions' runtime parameter vector;
- `obstacles`: the proximity factors of β (obstacles, surface, bad regions, singularities, joint limits), and
  the anthropomorphic closed forms of the singularity measures for a DH file without `[singularities]`;
- `singularities`: the singularity measures of a robot file's `[singularities]` table, any arm;
- `navigation`: the navigation functions of the three modes, their gradients, fields and derivatives;
- `tape`: writes a CasADi `Function` as a `surfnav-tape-1` JSON tape.

Only `codegen/build.py` uses this package; nothing here runs at run time.
"""

//! The C ABI of CasADi's generated code (`Function.generate`, CasADi 3.x), and the one place in this crate that
//! calls it: every `unsafe` is in this module.
//!
//! A generated function `f` exports its evaluation
//! `int f(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem)` and the
//! metadata a caller sizes and checks its buffers with: `f_n_in`, `f_n_out`, `f_name_in`, `f_name_out`,
//! `f_sparsity_in`, `f_sparsity_out`, `f_work`, `f_checkout`/`f_release` (the `mem` handle) and the sizes of
//! `casadi_int` and `casadi_real` the file was compiled with. [`CasadiFunction`] reads all of them once, at
//! construction, and its evaluation is then safe: the buffers it hands to C have the lengths C was checked to
//! read and write.
#![allow(unsafe_code)]

use core::ffi::{CStr, c_char, c_int, c_longlong};
use core::fmt;

/// `casadi_int` as the C files define it by default (`long long int`).
type CasadiInt = c_longlong;

/// `casadi_real` as the C files define it by default (`double`).
type CasadiReal = f64;

/// The signature of a CasADi function's evaluation: inputs, outputs, integer and real work, memory handle.
type Eval = unsafe extern "C" fn(
    arg: *mut *const CasadiReal,
    res: *mut *mut CasadiReal,
    iw: *mut CasadiInt,
    w: *mut CasadiReal,
    mem: c_int,
) -> c_int;

/// The entry points one CasADi-generated C function exports (`<name>`, `<name>_n_in`, ...).
#[derive(Debug)]
pub(crate) struct Symbols {
    /// The function's name, the prefix of every symbol.
    pub(crate) name: &'static str,
    eval: Eval,
    n_in: unsafe extern "C" fn() -> CasadiInt,
    n_out: unsafe extern "C" fn() -> CasadiInt,
    name_in: unsafe extern "C" fn(CasadiInt) -> *const c_char,
    name_out: unsafe extern "C" fn(CasadiInt) -> *const c_char,
    sparsity_in: unsafe extern "C" fn(CasadiInt) -> *const CasadiInt,
    sparsity_out: unsafe extern "C" fn(CasadiInt) -> *const CasadiInt,
    work: unsafe extern "C" fn(
        *mut CasadiInt,
        *mut CasadiInt,
        *mut CasadiInt,
        *mut CasadiInt,
    ) -> c_int,
    checkout: unsafe extern "C" fn() -> c_int,
    release: unsafe extern "C" fn(c_int),
    int_size: unsafe extern "C" fn() -> c_int,
    real_size: unsafe extern "C" fn() -> c_int,
}

/// Declares the symbols of the C function `$name` (compiled and linked by `build.rs`) as the static
/// `$name::SYMBOLS`.
macro_rules! casadi_symbols {
    ($($name:ident),* $(,)?) => {$(
        pub(crate) mod $name {
            use super::{CasadiInt, Symbols, c_char, c_int};

            // The declarations match the prototypes of the `.h` file of the same name (CasADi 3.8).
            unsafe extern "C" {
                fn $name(
                    arg: *mut *const f64,
                    res: *mut *mut f64,
                    iw: *mut CasadiInt,
                    w: *mut f64,
                    mem: c_int,
                ) -> c_int;
                #[link_name = concat!(stringify!($name), "_n_in")]
                fn n_in() -> CasadiInt;
                #[link_name = concat!(stringify!($name), "_n_out")]
                fn n_out() -> CasadiInt;
                #[link_name = concat!(stringify!($name), "_name_in")]
                fn name_in(i: CasadiInt) -> *const c_char;
                #[link_name = concat!(stringify!($name), "_name_out")]
                fn name_out(i: CasadiInt) -> *const c_char;
                #[link_name = concat!(stringify!($name), "_sparsity_in")]
                fn sparsity_in(i: CasadiInt) -> *const CasadiInt;
                #[link_name = concat!(stringify!($name), "_sparsity_out")]
                fn sparsity_out(i: CasadiInt) -> *const CasadiInt;
                #[link_name = concat!(stringify!($name), "_work")]
                fn work(
                    sz_arg: *mut CasadiInt,
                    sz_res: *mut CasadiInt,
                    sz_iw: *mut CasadiInt,
                    sz_w: *mut CasadiInt,
                ) -> c_int;
                #[link_name = concat!(stringify!($name), "_checkout")]
                fn checkout() -> c_int;
                #[link_name = concat!(stringify!($name), "_release")]
                fn release(mem: c_int);
                #[link_name = concat!(stringify!($name), "_casadi_int_size")]
                fn int_size() -> c_int;
                #[link_name = concat!(stringify!($name), "_casadi_real_size")]
                fn real_size() -> c_int;
            }

            /// The entry points of the C function of the same name.
            pub(crate) static SYMBOLS: Symbols = Symbols {
                name: stringify!($name),
                eval: $name,
                n_in,
                n_out,
                name_in,
                name_out,
                sparsity_in,
                sparsity_out,
                work,
                checkout,
                release,
                int_size,
                real_size,
            };
        }
    )*};
}

// Every file of codegen/casadi_c; the tests fail when a file there has no line here.
casadi_symbols!(
    puma560_belt_distance,
    puma560_coriolis,
    puma560_dynamics_set,
    puma560_fk,
    puma560_frames,
    puma560_gravity,
    puma560_inertia,
    puma560_inverse_dynamics,
    puma560_jacobian,
    puma560_nav_approach,
    puma560_nav_approach_hessian,
    puma560_nav_factors,
    puma560_nav_surface,
    puma560_nav_surface_hessian,
    puma560_nav_tracking,
    puma560_nav_tracking_hessian,
    ur10_belt_distance,
    ur10_coriolis,
    ur10_dynamics_set,
    ur10_fk,
    ur10_frames,
    ur10_gravity,
    ur10_inertia,
    ur10_inverse_dynamics,
    ur10_jacobian,
    ur10_nav_approach,
    ur10_nav_approach_hessian,
    ur10_nav_factors,
    ur10_nav_surface,
    ur10_nav_surface_hessian,
    ur10_nav_tracking,
    ur10_nav_tracking_hessian,
    ur3_belt_distance,
    ur3_coriolis,
    ur3_dynamics_set,
    ur3_fk,
    ur3_frames,
    ur3_gravity,
    ur3_inertia,
    ur3_inverse_dynamics,
    ur3_jacobian,
    ur3_nav_approach,
    ur3_nav_approach_hessian,
    ur3_nav_factors,
    ur3_nav_surface,
    ur3_nav_surface_hessian,
    ur3_nav_tracking,
    ur3_nav_tracking_hessian,
    ur5_belt_distance,
    ur5_coriolis,
    ur5_dynamics_set,
    ur5_fk,
    ur5_frames,
    ur5_gravity,
    ur5_inertia,
    ur5_inverse_dynamics,
    ur5_jacobian,
    ur5_nav_approach,
    ur5_nav_approach_hessian,
    ur5_nav_factors,
    ur5_nav_surface,
    ur5_nav_surface_hessian,
    ur5_nav_tracking,
    ur5_nav_tracking_hessian,
);

/// One input or output of a function as a wrapper expects it: its name and its dense shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Port {
    /// The name CasADi gave it (`<name>_name_in(i)`), the generated Rust's argument or field name.
    pub name: &'static str,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
}

impl Port {
    /// Entries of the dense matrix, column-major: the length of its buffer.
    pub const fn len(&self) -> usize {
        self.rows * self.cols
    }

    /// Whether the matrix has no entry at all.
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Input or output, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// An argument of the function (`arg`).
    Input,
    /// A result of the function (`res`).
    Output,
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Direction::Input => "input",
            Direction::Output => "output",
        })
    }
}

/// A C function that is not what its wrapper expects, or an evaluation that failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CasadiError {
    /// The C file was compiled with another `casadi_int` or `casadi_real` than this crate's declarations.
    Abi {
        /// The function.
        function: &'static str,
        /// `casadi_int` or `casadi_real`.
        kind: &'static str,
        /// Its size in the C file (bytes).
        size: i64,
        /// The size this crate declares (bytes).
        expected: usize,
    },
    /// A different number of inputs or outputs.
    Arity {
        /// The function.
        function: &'static str,
        /// Inputs or outputs.
        direction: Direction,
        /// What C reports.
        found: i64,
        /// What the wrapper expects.
        expected: usize,
    },
    /// An input or output with another name than the wrapper's (the C is of another function revision).
    Name {
        /// The function.
        function: &'static str,
        /// Inputs or outputs.
        direction: Direction,
        /// Its position.
        index: usize,
        /// The name in C (empty when C gives none).
        found: String,
        /// The wrapper's name.
        expected: &'static str,
    },
    /// An input or output whose sparsity is not the dense shape the wrapper expects.
    Sparsity {
        /// The function.
        function: &'static str,
        /// Inputs or outputs.
        direction: Direction,
        /// Its name.
        port: &'static str,
        /// Rows and columns in C.
        found: (i64, i64),
        /// Whether C stores it dense.
        dense: bool,
        /// Rows and columns the wrapper expects.
        expected: (usize, usize),
    },
    /// A metadata function failed or gave something impossible (work sizes, a missing sparsity).
    Metadata {
        /// The function.
        function: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// `<name>_checkout` gave no memory handle.
    Checkout {
        /// The function.
        function: &'static str,
        /// The (negative) handle it returned.
        handle: i32,
    },
    /// A buffer of the wrong length (or the wrong number of buffers) handed to [`CasadiFunction::eval`].
    Buffer {
        /// The function.
        function: &'static str,
        /// Inputs or outputs.
        direction: Direction,
        /// Which buffer, or the count when `index` is `None`.
        index: Option<usize>,
        /// The length given.
        found: usize,
        /// The length required.
        expected: usize,
    },
    /// The C function returned nonzero: CasADi's code does so only when an evaluation fails.
    Eval {
        /// The function.
        function: &'static str,
        /// Its return code.
        code: i32,
    },
}

impl fmt::Display for CasadiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CasadiError::Abi {
                function,
                kind,
                size,
                expected,
            } => write!(
                f,
                "{function}: compiled with a {size}-byte {kind}, this crate declares {expected} bytes"
            ),
            CasadiError::Arity {
                function,
                direction,
                found,
                expected,
            } => write!(
                f,
                "{function}: {found} {direction}s in the C code, the wrapper expects {expected}"
            ),
            CasadiError::Name {
                function,
                direction,
                index,
                found,
                expected,
            } => write!(
                f,
                "{function}: {direction} {index} is `{found}` in the C code, the wrapper expects `{expected}`"
            ),
            CasadiError::Sparsity {
                function,
                direction,
                port,
                found,
                dense,
                expected,
            } => write!(
                f,
                "{function}: {direction} `{port}` is {}×{} {} in the C code, the wrapper expects {}×{} dense",
                found.0,
                found.1,
                if *dense { "dense" } else { "sparse" },
                expected.0,
                expected.1
            ),
            CasadiError::Metadata { function, reason } => write!(f, "{function}: {reason}"),
            CasadiError::Checkout { function, handle } => {
                write!(f, "{function}: checkout returned the handle {handle}")
            }
            CasadiError::Buffer {
                function,
                direction,
                index: Some(index),
                found,
                expected,
            } => write!(
                f,
                "{function}: {direction} buffer {index} has {found} entries, {expected} required"
            ),
            CasadiError::Buffer {
                function,
                direction,
                index: None,
                found,
                expected,
            } => write!(
                f,
                "{function}: {found} {direction} buffers given, {expected} required"
            ),
            CasadiError::Eval { function, code } => {
                write!(f, "{function}: the C evaluation returned {code}")
            }
        }
    }
}

impl std::error::Error for CasadiError {}

/// One CasADi C function with its checked signature and its own work arrays.
///
/// The work arrays (`arg`, `res`, `iw`, `w`) are sized once from `<name>_work` when it is made, so an
/// evaluation allocates nothing. It holds the raw pointer arrays C reads its buffers from, so it is neither
/// `Send` nor `Sync`: make one per thread.
#[derive(Debug)]
pub struct CasadiFunction {
    symbols: &'static Symbols,
    inputs: &'static [Port],
    outputs: &'static [Port],
    arg: Vec<*const CasadiReal>,
    res: Vec<*mut CasadiReal>,
    iw: Vec<CasadiInt>,
    w: Vec<CasadiReal>,
    mem: c_int,
}

impl CasadiFunction {
    /// Checks that the C function `symbols` has exactly `inputs` and `outputs` (count, names, dense shapes)
    /// and was compiled with this crate's `casadi_int` and `casadi_real`, sizes its work arrays and checks
    /// out a memory handle.
    pub(crate) fn new(
        symbols: &'static Symbols,
        inputs: &'static [Port],
        outputs: &'static [Port],
    ) -> Result<Self, CasadiError> {
        let function = symbols.name;
        // SAFETY: the metadata functions take no pointer and only return constants (or, for name and
        // sparsity, a pointer to a static or null), whatever the argument.
        let (int_size, real_size, n_in, n_out) = unsafe {
            (
                (symbols.int_size)(),
                (symbols.real_size)(),
                (symbols.n_in)(),
                (symbols.n_out)(),
            )
        };
        for (kind, size, expected) in [
            ("casadi_int", int_size, size_of::<CasadiInt>()),
            ("casadi_real", real_size, size_of::<CasadiReal>()),
        ] {
            if usize::try_from(size).ok() != Some(expected) {
                return Err(CasadiError::Abi {
                    function,
                    kind,
                    size: size.into(),
                    expected,
                });
            }
        }
        for (direction, found, ports) in [
            (Direction::Input, n_in, inputs),
            (Direction::Output, n_out, outputs),
        ] {
            if usize::try_from(found).ok() != Some(ports.len()) {
                return Err(CasadiError::Arity {
                    function,
                    direction,
                    found,
                    expected: ports.len(),
                });
            }
            for (index, port) in ports.iter().enumerate() {
                Self::check_port(symbols, direction, index, port)?;
            }
        }
        let (mut sz_arg, mut sz_res, mut sz_iw, mut sz_w) = (0, 0, 0, 0);
        // SAFETY: `<name>_work` writes one casadi_int through each of the four pointers, which point to
        // live locals of that type.
        let code = unsafe { (symbols.work)(&mut sz_arg, &mut sz_res, &mut sz_iw, &mut sz_w) };
        let work = |reason: String| CasadiError::Metadata { function, reason };
        if code != 0 {
            return Err(work(format!("{function}_work returned {code}")));
        }
        let size = |what: &str, n: CasadiInt, at_least: usize| {
            usize::try_from(n)
                .ok()
                .filter(|&n| n >= at_least)
                .ok_or_else(|| {
                    work(format!(
                        "{function}_work: {what} = {n}, at least {at_least} needed"
                    ))
                })
        };
        let sz_arg = size("sz_arg", sz_arg, inputs.len())?;
        let sz_res = size("sz_res", sz_res, outputs.len())?;
        let sz_iw = size("sz_iw", sz_iw, 0)?;
        let sz_w = size("sz_w", sz_w, 0)?;
        // SAFETY: takes no argument.
        let mem = unsafe { (symbols.checkout)() };
        if mem < 0 {
            return Err(CasadiError::Checkout {
                function,
                handle: mem,
            });
        }
        Ok(CasadiFunction {
            symbols,
            inputs,
            outputs,
            arg: vec![core::ptr::null(); sz_arg],
            res: vec![core::ptr::null_mut(); sz_res],
            iw: vec![0; sz_iw],
            w: vec![0.0; sz_w],
            mem,
        })
    }

    /// Checks the name and the sparsity of input or output `index` against `port`.
    fn check_port(
        symbols: &'static Symbols,
        direction: Direction,
        index: usize,
        port: &Port,
    ) -> Result<(), CasadiError> {
        let function = symbols.name;
        let i = CasadiInt::try_from(index).expect("a port index fits a casadi_int");
        let (name, sparsity) = match direction {
            Direction::Input => (symbols.name_in, symbols.sparsity_in),
            Direction::Output => (symbols.name_out, symbols.sparsity_out),
        };
        // SAFETY: the name is null or a pointer to a static NUL-terminated string literal of the C file.
        let found = unsafe {
            let p = name(i);
            if p.is_null() {
                String::new()
            } else {
                CStr::from_ptr(p).to_string_lossy().into_owned()
            }
        };
        if found != port.name {
            return Err(CasadiError::Name {
                function,
                direction,
                index,
                found,
                expected: port.name,
            });
        }
        // SAFETY: the sparsity is null or a pointer to a static casadi_int array in CasADi's compressed
        // format, which has at least three entries: nrow, ncol, then either 1 (the dense marker) or the
        // column offsets colind[0..=ncol], whose first entry is 0.
        let head = unsafe {
            let p = sparsity(i);
            if p.is_null() {
                None
            } else {
                Some([*p, *p.add(1), *p.add(2)])
            }
        };
        let Some([rows, cols, marker]) = head else {
            return Err(CasadiError::Metadata {
                function,
                reason: format!("{direction} `{found}` has no sparsity"),
            });
        };
        let dense = marker == 1;
        if !dense
            || usize::try_from(rows).ok() != Some(port.rows)
            || usize::try_from(cols).ok() != Some(port.cols)
        {
            return Err(CasadiError::Sparsity {
                function,
                direction,
                port: port.name,
                found: (rows, cols),
                dense,
                expected: (port.rows, port.cols),
            });
        }
        Ok(())
    }

    /// The C function's name.
    pub fn name(&self) -> &'static str {
        self.symbols.name
    }

    /// Its inputs, in order.
    pub fn inputs(&self) -> &'static [Port] {
        self.inputs
    }

    /// Its outputs, in order.
    pub fn outputs(&self) -> &'static [Port] {
        self.outputs
    }

    /// Evaluates the function: reads every input from `inputs` and writes every output into `outputs`, each
    /// a dense column-major buffer of exactly its port's length. Allocates nothing.
    pub fn eval(
        &mut self,
        inputs: &[&[f64]],
        outputs: &mut [&mut [f64]],
    ) -> Result<(), CasadiError> {
        let function = self.symbols.name;
        check_buffers(
            function,
            Direction::Input,
            self.inputs,
            inputs.iter().map(|b| b.len()),
        )?;
        check_buffers(
            function,
            Direction::Output,
            self.outputs,
            outputs.iter().map(|b| b.len()),
        )?;
        for (slot, input) in self.arg.iter_mut().zip(inputs) {
            *slot = input.as_ptr();
        }
        for (slot, output) in self.res.iter_mut().zip(outputs.iter_mut()) {
            *slot = output.as_mut_ptr();
        }
        // SAFETY: construction checked that C reads n_in dense inputs and writes n_out dense outputs of the
        // ports' shapes, and above every buffer was checked to have exactly its port's length; `arg` and
        // `res` hold those buffers' pointers first and have the sizes `<name>_work` asked for (the slots
        // after the ports are C's own scratch), as do `iw` and `w`; `mem` is a handle from checkout. The
        // input buffers are borrowed shared and the outputs exclusively for the duration of the call, and C
        // keeps no pointer after it returns.
        let code = unsafe {
            (self.symbols.eval)(
                self.arg.as_mut_ptr(),
                self.res.as_mut_ptr(),
                self.iw.as_mut_ptr(),
                self.w.as_mut_ptr(),
                self.mem,
            )
        };
        if code == 0 {
            Ok(())
        } else {
            Err(CasadiError::Eval { function, code })
        }
    }
}

/// Checks that `lengths` are exactly the lengths of `ports`, in number and one by one.
fn check_buffers(
    function: &'static str,
    direction: Direction,
    ports: &[Port],
    lengths: impl ExactSizeIterator<Item = usize>,
) -> Result<(), CasadiError> {
    if lengths.len() != ports.len() {
        return Err(CasadiError::Buffer {
            function,
            direction,
            index: None,
            found: lengths.len(),
            expected: ports.len(),
        });
    }
    for (index, (found, port)) in lengths.zip(ports).enumerate() {
        if found != port.len() {
            return Err(CasadiError::Buffer {
                function,
                direction,
                index: Some(index),
                found,
                expected: port.len(),
            });
        }
    }
    Ok(())
}

impl Drop for CasadiFunction {
    fn drop(&mut self) {
        // SAFETY: `mem` came from this function's checkout and is released once.
        unsafe { (self.symbols.release)(self.mem) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const Q: Port = Port {
        name: "q",
        rows: 6,
        cols: 1,
    };
    const T_EE: Port = Port {
        name: "t_ee",
        rows: 4,
        cols: 4,
    };

    /// A wrapper whose ports are not the C code's is refused at construction, naming what differs.
    #[test]
    fn construction_checks_the_signature() {
        let fk = &puma560_fk::SYMBOLS;
        assert!(CasadiFunction::new(fk, &[Q], &[T_EE]).is_ok());
        assert_eq!(
            CasadiFunction::new(fk, &[Q, Q], &[T_EE]).unwrap_err(),
            CasadiError::Arity {
                function: "puma560_fk",
                direction: Direction::Input,
                found: 1,
                expected: 2
            }
        );
        const QD: Port = Port { name: "qd", ..Q };
        let err = CasadiFunction::new(fk, &[QD], &[T_EE]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "puma560_fk: input 0 is `q` in the C code, the wrapper expects `qd`"
        );
        const T_EE_3X4: Port = Port { rows: 3, ..T_EE };
        let err = CasadiFunction::new(fk, &[Q], &[T_EE_3X4]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "puma560_fk: output `t_ee` is 4×4 dense in the C code, the wrapper expects 3×4 dense"
        );
    }

    /// The work sizes come from C: every generated function here is straight-line SX code, with no work.
    #[test]
    fn work_arrays_are_sized_from_c() {
        let f = CasadiFunction::new(&puma560_fk::SYMBOLS, &[Q], &[T_EE]).expect("puma560_fk");
        assert_eq!(
            (f.arg.len(), f.res.len(), f.iw.len(), f.w.len()),
            (1, 1, 0, 0)
        );
        assert_eq!(f.mem, 0, "CasADi's single static memory");
    }
}

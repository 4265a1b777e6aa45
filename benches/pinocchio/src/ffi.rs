//! The C interface of the shim (`shim/surfnav_pinocchio.cpp`) and the one place in this crate that calls
//! it: every `unsafe` is in this module. The shim's functions are `noexcept` (no C++ exception reaches
//! Rust) and write exactly the lengths the signatures below name, for a model of [`NQ`] joints, which
//! [`Handle::new`] checks.
#![allow(unsafe_code)]

use crate::NQ;
use core::ffi::{c_char, c_int};
use std::ffi::{CStr, CString};
use std::ptr::NonNull;
use surfnav_generated::traits::DynamicsSet;

/// The shim's model handle (`struct surfnav_pin`): opaque.
#[repr(C)]
struct Raw {
    _private: [u8; 0],
}

unsafe extern "C" {
    fn surfnav_pin_new(
        urdf: *const c_char,
        tool_frame: *const c_char,
        armature: *const f64,
        nq: c_int,
        error: *mut c_char,
        error_len: usize,
    ) -> *mut Raw;
    fn surfnav_pin_free(h: *mut Raw);
    fn surfnav_pin_rnea(h: *mut Raw, q: *const f64, qd: *const f64, qdd: *const f64, tau: *mut f64);
    fn surfnav_pin_crba(h: *mut Raw, q: *const f64, b: *mut f64);
    fn surfnav_pin_nle(h: *mut Raw, q: *const f64, qd: *const f64, nle: *mut f64);
    fn surfnav_pin_coriolis(h: *mut Raw, q: *const f64, qd: *const f64, c: *mut f64);
    fn surfnav_pin_gravity(h: *mut Raw, q: *const f64, g: *mut f64);
    fn surfnav_pin_fk_jacobian(h: *mut Raw, q: *const f64, t_ee: *mut f64, j: *mut f64);
    fn surfnav_pin_dynamics_set(
        h: *mut Raw,
        q: *const f64,
        qd: *const f64,
        b: *mut f64,
        c: *mut f64,
        g: *mut f64,
        t_ee: *mut f64,
        j: *mut f64,
    );
}

/// A loaded model with its reused `pinocchio::Data`; freed on drop.
#[derive(Debug)]
pub(crate) struct Handle(NonNull<Raw>);

// The handle owns its model and data and is used through `&mut` only.
unsafe impl Send for Handle {}

type Vector = [f64; NQ];

impl Handle {
    /// Loads `urdf`, checks it has [`NQ`] joint coordinates and a frame `tool_frame`, sets the armature.
    pub(crate) fn new(urdf: &str, tool_frame: &str, armature: &Vector) -> Result<Self, String> {
        let urdf = CString::new(urdf).map_err(|e| e.to_string())?;
        let tool = CString::new(tool_frame).map_err(|e| e.to_string())?;
        let mut error = [0 as c_char; 512];
        // SAFETY: NUL-terminated strings, NQ armature values, an error buffer of the length passed; the
        // shim checks the model's size against NQ before returning a handle.
        let raw = unsafe {
            surfnav_pin_new(
                urdf.as_ptr(),
                tool.as_ptr(),
                armature.as_ptr(),
                NQ as c_int,
                error.as_mut_ptr(),
                error.len(),
            )
        };
        NonNull::new(raw).map(Handle).ok_or_else(|| {
            // SAFETY: the shim wrote a NUL-terminated message (snprintf) into the zeroed buffer.
            unsafe { CStr::from_ptr(error.as_ptr()) }
                .to_string_lossy()
                .into_owned()
        })
    }

    pub(crate) fn rnea(&mut self, q: &Vector, qd: &Vector, qdd: &Vector) -> Vector {
        let mut tau = [0.0; NQ];
        // SAFETY (every call below): a live handle of an NQ-joint model, inputs of NQ values, outputs of
        // the lengths the shim writes (NQ, NQ², 16, 6·NQ).
        unsafe {
            surfnav_pin_rnea(
                self.0.as_ptr(),
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_ptr(),
                tau.as_mut_ptr(),
            )
        };
        tau
    }

    pub(crate) fn crba(&mut self, q: &Vector) -> [f64; NQ * NQ] {
        let mut b = [0.0; NQ * NQ];
        unsafe { surfnav_pin_crba(self.0.as_ptr(), q.as_ptr(), b.as_mut_ptr()) };
        b
    }

    pub(crate) fn nle(&mut self, q: &Vector, qd: &Vector) -> Vector {
        let mut out = [0.0; NQ];
        unsafe { surfnav_pin_nle(self.0.as_ptr(), q.as_ptr(), qd.as_ptr(), out.as_mut_ptr()) };
        out
    }

    pub(crate) fn coriolis(&mut self, q: &Vector, qd: &Vector) -> Vector {
        let mut out = [0.0; NQ];
        unsafe { surfnav_pin_coriolis(self.0.as_ptr(), q.as_ptr(), qd.as_ptr(), out.as_mut_ptr()) };
        out
    }

    pub(crate) fn gravity(&mut self, q: &Vector) -> Vector {
        let mut out = [0.0; NQ];
        unsafe { surfnav_pin_gravity(self.0.as_ptr(), q.as_ptr(), out.as_mut_ptr()) };
        out
    }

    pub(crate) fn fk_jacobian(&mut self, q: &Vector) -> ([f64; 16], [f64; 6 * NQ]) {
        let (mut t_ee, mut j) = ([0.0; 16], [0.0; 6 * NQ]);
        unsafe {
            surfnav_pin_fk_jacobian(
                self.0.as_ptr(),
                q.as_ptr(),
                t_ee.as_mut_ptr(),
                j.as_mut_ptr(),
            )
        };
        (t_ee, j)
    }

    pub(crate) fn dynamics_set(&mut self, q: &Vector, qd: &Vector) -> DynamicsSet<NQ> {
        let mut out = DynamicsSet {
            b: [[0.0; NQ]; NQ],
            c: [0.0; NQ],
            g: [0.0; NQ],
            t_ee: [[0.0; 4]; 4],
            j: [[0.0; 6]; NQ],
        };
        let DynamicsSet { b, c, g, t_ee, j } = &mut out;
        unsafe {
            surfnav_pin_dynamics_set(
                self.0.as_ptr(),
                q.as_ptr(),
                qd.as_ptr(),
                b.as_flattened_mut().as_mut_ptr(),
                c.as_mut_ptr(),
                g.as_mut_ptr(),
                t_ee.as_flattened_mut().as_mut_ptr(),
                j.as_flattened_mut().as_mut_ptr(),
            )
        };
        out
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: the handle came from surfnav_pin_new and is freed once.
        unsafe { surfnav_pin_free(self.0.as_ptr()) };
    }
}

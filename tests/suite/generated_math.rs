//! The generated crate's math functions that have a body of their own (`surfnav_generated::math`, from
//! codegen/src/op.rs) against the standard library's: `tanh` from one exponential, within 3 ulp of libm's
//! everywhere, with its edge cases (signed zeros, NaN, infinities, the branch points) exactly libm's.

use surfnav_generated::math;

/// Distance in units in the last place between two finite values of one sign.
fn ulps(a: f64, b: f64) -> u64 {
    assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a} vs {b}");
    a.to_bits().abs_diff(b.to_bits())
}

#[test]
fn tanh_is_within_three_ulp_of_libm() {
    let (mut worst, mut at) = (0, 0.0);
    let n = 400_000;
    for i in 0..=n {
        // Dense near 0 and through both branch points (0.55 and 19.1), and far beyond.
        let u = 2.0 * i as f64 / n as f64 - 1.0;
        for x in [u * 1.0, u * 25.0, u * 1e-6, u * 800.0] {
            let (ours, libm) = (math::tanh(x), x.tanh());
            if x == 0.0 {
                assert_eq!(ours.to_bits(), libm.to_bits());
                continue;
            }
            let d = ulps(ours, libm);
            if d > worst {
                (worst, at) = (d, x);
            }
        }
    }
    assert!(worst <= 3, "{worst} ulp at {at}");
    for x in [0.55, 19.1, 19.06, 0.55_f64.next_down(), 19.1_f64.next_up()] {
        for x in [x, -x] {
            assert!(ulps(math::tanh(x), x.tanh()) <= 3, "at {x}");
        }
    }
    eprintln!("tanh: largest difference from libm {worst} ulp (at {at})");
}

#[test]
fn tanh_keeps_libm_at_the_edges() {
    assert_eq!(math::tanh(0.0).to_bits(), 0.0_f64.to_bits());
    assert_eq!(math::tanh(-0.0).to_bits(), (-0.0_f64).to_bits());
    assert!(math::tanh(f64::NAN).is_nan());
    assert_eq!(math::tanh(f64::INFINITY), 1.0);
    assert_eq!(math::tanh(f64::NEG_INFINITY), -1.0);
    assert_eq!(math::tanh(f64::MIN_POSITIVE), f64::MIN_POSITIVE.tanh());
    assert_eq!(math::tanh(5e-324), 5e-324);
    assert_eq!(math::tanh(1e300), 1.0);
}

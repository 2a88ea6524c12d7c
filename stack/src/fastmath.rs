//! Polynomial approximations for the rollout loops: accurate to about 1e-5, branch-light, and,
//! inside the vector kernels, several times cheaper than libm, which keeps the rollouts
//! vectorisable.
//!
//! The polynomials' Horner steps are fused multiply-adds (`mul_add`): one instruction and one
//! rounding where two were, which took a tenth off an MPPI iteration. IEEE 754 defines the
//! fused result exactly, so every vector set gives the same bits: the AVX2 and AVX-512 kernels
//! use the instruction, and code built for baseline x86-64 calls glibc's `fmaf`, which is
//! correctly rounded (slower, same result). Hot callers therefore run inside
//! [`crate::simd::run`]; the offline ones (identification, the cornering limit) do not.

/// atan(x) for any x, max error about 1e-5 rad.
#[inline(always)]
pub fn atan(x: f32) -> f32 {
    let ax = x.abs();
    let inv = ax > 1.0;
    let z = if inv { 1.0 / ax } else { ax };
    let z2 = z * z;
    // Minimax polynomial on [0, 1].
    let p = z * 0.020_835_1f32
        .mul_add(z2, -0.085_133)
        .mul_add(z2, 0.180_141)
        .mul_add(z2, -0.330_299_5)
        .mul_add(z2, 0.999_866);
    let r = if inv {
        std::f32::consts::FRAC_PI_2 - p
    } else {
        p
    };
    r.copysign(x)
}

/// sin(x) for x in [-pi, pi] (wider arguments are reduced), max error about 1e-6.
#[inline(always)]
pub fn sin(x: f32) -> f32 {
    let x = wrap_pi(x);
    // Fold to [-pi/2, pi/2] using sin(pi - x) = sin(x).
    let h = std::f32::consts::FRAC_PI_2;
    let x = if x > h {
        std::f32::consts::PI - x
    } else if x < -h {
        -std::f32::consts::PI - x
    } else {
        x
    };
    sin_core(x)
}

/// sin(x) for |x| <= pi, without the range reduction of [`sin`].
#[inline(always)]
pub fn sin_pi(x: f32) -> f32 {
    let a = x.abs();
    // sin(pi - a) = sin(a) folds [pi/2, pi] onto [0, pi/2].
    let folded = if a > std::f32::consts::FRAC_PI_2 {
        std::f32::consts::PI - a
    } else {
        a
    };
    sin_core(folded).copysign(x)
}

/// (sin x, cos x) for |x| <= pi, without range reduction: cos x = sin(pi/2 - |x|).
#[inline(always)]
pub fn sin_cos_pi(x: f32) -> (f32, f32) {
    (sin_pi(x), sin_core(std::f32::consts::FRAC_PI_2 - x.abs()))
}

/// The sine polynomial on [-pi/2, pi/2].
#[inline(always)]
fn sin_core(x: f32) -> f32 {
    let x2 = x * x;
    x * 2.752_6e-6f32
        .mul_add(x2, -0.000_198_409)
        .mul_add(x2, 0.008_333_331)
        .mul_add(x2, -0.166_666_67)
        .mul_add(x2, 1.0)
}

/// e^x for x <= 0 (arguments below -87 give e^-87, about 1.6e-38, instead of the underflow
/// that sends libm down a slow path); relative error about 2e-7, branch-free, so it vectorises.
#[inline(always)]
#[allow(clippy::manual_clamp)] // max, then min, maps a NaN argument to e^-87; clamp keeps NaN
pub fn exp_neg(x: f32) -> f32 {
    let x = x.max(-87.0).min(0.0);
    // x = n ln 2 + r with |r| <= ln 2 / 2 (Cody-Waite: ln 2 in two parts).
    let n = (x * std::f32::consts::LOG2_E + 0.5).floor();
    let r = x - n * 0.693_145_75 - n * 1.428_606_8e-6;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0))))));
    // 2^n from its exponent bits; n >= -126 for x >= -87.
    p * f32::from_bits(((n as i32 + 127) as u32) << 23)
}

/// tanh(x) as a rational function, x P(x^2) / Q(x^2) on x clamped to +-7.9 (where tanh is 1
/// within 5e-7), with the coefficients of Eigen's float tanh; absolute error about 1e-6 (test).
/// Fused multiply-adds throughout: correctly rounded by IEEE 754, so every vector set gives the
/// same bits, and there is no floor or exponent trick to slow the lanes.
#[inline(always)]
#[allow(clippy::manual_clamp)] // max, then min: a NaN argument gives +-7.9's value, not NaN
pub fn tanh(x: f32) -> f32 {
    let x = x.max(-7.905_311).min(7.905_311);
    let x2 = x * x;
    let p = (-2.760_768_5e-16f32)
        .mul_add(x2, 2.000_188e-13)
        .mul_add(x2, -8.604_672e-11)
        .mul_add(x2, 5.122_297e-8)
        .mul_add(x2, 1.485_722_4e-5)
        .mul_add(x2, 6.372_619_3e-4)
        .mul_add(x2, 4.893_524_6e-3);
    let q = 1.198_258_4e-6f32
        .mul_add(x2, 1.185_347e-4)
        .mul_add(x2, 2.268_434_6e-3)
        .mul_add(x2, 4.893_525e-3);
    x * p / q
}

/// cos(x), via sin.
#[inline(always)]
pub fn cos(x: f32) -> f32 {
    sin(x + std::f32::consts::FRAC_PI_2)
}

/// Wraps an angle to [-pi, pi].
#[inline(always)]
pub fn wrap_pi(x: f32) -> f32 {
    let tau = std::f32::consts::TAU;
    // floor, not round: it maps to one vector instruction where the CPU has them.
    x - tau * (x * (1.0 / tau) + 0.5).floor()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_neg_matches_libm() {
        for i in 0..=20000 {
            let x = -(i as f32) * 0.0043;
            let (got, want) = (exp_neg(x), (x as f64).exp());
            assert!(
                ((got as f64 - want) / want).abs() < 5e-7,
                "exp {x}: {got} vs {want}"
            );
        }
        assert!(exp_neg(-1e9) > 0.0 && exp_neg(-1e9) < 2e-38);
        assert_eq!(exp_neg(0.0), 1.0);
    }

    #[test]
    fn tanh_matches_libm() {
        for i in -20000..=20000 {
            let x = i as f32 * 0.001;
            let (got, want) = (tanh(x) as f64, (x as f64).tanh());
            assert!((got - want).abs() < 1.5e-6, "tanh {x}: {got} vs {want}");
        }
        assert!((tanh(100.0) - 1.0).abs() < 1e-6 && tanh(100.0) <= 1.0);
        assert!((tanh(-100.0) + 1.0).abs() < 1e-6 && tanh(-100.0) >= -1.0);
    }

    #[test]
    fn match_libm() {
        for i in -2000..=2000 {
            let x = i as f32 * 0.01;
            assert!((atan(x) - x.atan()).abs() < 2e-5, "atan {x}");
            assert!((sin(x) - x.sin()).abs() < 2e-5, "sin {x}");
            assert!((cos(x) - x.cos()).abs() < 2e-5, "cos {x}");
            if x.abs() <= std::f32::consts::PI {
                let (s, c) = sin_cos_pi(x);
                assert!(
                    (s - x.sin()).abs() < 2e-5 && (c - x.cos()).abs() < 2e-5,
                    "sin_cos_pi {x}"
                );
                // The same polynomial on the same folded argument as `sin`: the same bits.
                assert_eq!(sin_pi(x).to_bits(), sin(x).to_bits(), "sin_pi {x}");
            }
        }
    }
}

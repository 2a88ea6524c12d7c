//! Polynomial approximations for the rollout loops: accurate to about 1e-5, branch-light, and
//! several times cheaper than libm, which keeps the rollouts vectorisable.

/// atan(x) for any x, max error about 1e-5 rad.
#[inline(always)]
pub fn atan(x: f32) -> f32 {
    let ax = x.abs();
    let inv = ax > 1.0;
    let z = if inv { 1.0 / ax } else { ax };
    let z2 = z * z;
    // Minimax polynomial on [0, 1].
    let p = z
        * (0.999_866
            + z2 * (-0.330_299_5 + z2 * (0.180_141 + z2 * (-0.085_133 + z2 * 0.020_835_1))));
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
    let x2 = x * x;
    x * (1.0
        + x2 * (-0.166_666_67 + x2 * (0.008_333_331 + x2 * (-0.000_198_409 + x2 * 2.752_6e-6))))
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
    fn match_libm() {
        for i in -2000..=2000 {
            let x = i as f32 * 0.01;
            assert!((atan(x) - x.atan()).abs() < 2e-5, "atan {x}");
            assert!((sin(x) - x.sin()).abs() < 2e-5, "sin {x}");
            assert!((cos(x) - x.cos()).abs() < 2e-5, "cos {x}");
        }
    }
}

use crate::TireParams;

/// Force of one tyre in its contact frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TireForce {
    /// Along the wheel's heading, N.
    pub longitudinal: f32,
    /// Across the wheel (positive to the wheel's left), N.
    pub lateral: f32,
}

/// The combined-slip tyre force.
///
/// `v_long`, `v_lat`: contact-point velocity in the wheel's frame (m/s); `surface_speed`: the
/// wheel's omega * radius (m/s); `load`: normal force (N); `mu`: surface friction.
/// Slip ratio kappa = (surface_speed - v_long) / max(|v_long|, low_speed); slip angle
/// tan(alpha) = v_lat / max(|v_long|, low_speed); the resultant follows the magic formula on
/// s = |(kappa, tan alpha)| and is split along the slip direction, so the friction circle holds.
#[inline]
pub fn combined_slip_force(
    p: &TireParams,
    v_long: f32,
    v_lat: f32,
    surface_speed: f32,
    load: f32,
    mu: f32,
) -> TireForce {
    if load <= 0.0 {
        return TireForce::default();
    }
    let denom = v_long.abs().max(p.low_speed as f32);
    let kappa = (surface_speed - v_long) / denom;
    let tan_alpha = v_lat / denom;
    let s = (kappa * kappa + tan_alpha * tan_alpha).sqrt();
    if s < 1e-9 {
        return TireForce::default();
    }
    let f = mu * load * (p.c as f32 * (p.b as f32 * s).atan()).sin();
    TireForce {
        longitudinal: f * kappa / s,
        lateral: -f * tan_alpha / s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_slip_no_force_and_friction_circle_holds() {
        let p = TireParams::default();
        let f = combined_slip_force(&p, 5.0, 0.0, 5.0, 100.0, 0.9);
        assert_eq!(f, TireForce::default());
        for &(vl, vlat, ss) in &[(5.0, 1.0, 6.0), (3.0, -2.0, 0.0), (10.0, 4.0, 14.0)] {
            let f = combined_slip_force(&p, vl, vlat, ss, 100.0, 0.9);
            let total = f.longitudinal.hypot(f.lateral);
            assert!(total <= 0.9 * 100.0 + 1e-3, "force {total} exceeds mu*Fz");
        }
    }

    #[test]
    fn lateral_force_opposes_sideslip_and_peaks_then_falls() {
        let p = TireParams::default();
        let at = |deg: f32| {
            combined_slip_force(&p, 10.0, 10.0 * deg.to_radians().tan(), 10.0, 100.0, 1.0).lateral
        };
        assert!(at(5.0) < 0.0);
        let peak_deg = (1..80)
            .map(|d| d as f32)
            .min_by(|a, b| at(*a).partial_cmp(&at(*b)).unwrap())
            .unwrap();
        assert!(
            (5.0..20.0).contains(&peak_deg),
            "peak slip angle {peak_deg} deg"
        );
        // Past the peak the force falls off (the magic formula with C = 1.5 keeps about 80%
        // of the peak at 45 deg), and keeps falling.
        assert!(
            at(45.0).abs() < 0.9 * at(peak_deg).abs(),
            "force should fall past the peak: {} at 45 deg vs {} at the peak",
            at(45.0),
            at(peak_deg)
        );
        assert!(at(60.0).abs() < at(45.0).abs() && at(45.0).abs() < at(30.0).abs());
        assert!((at(peak_deg) + 100.0).abs() < 1.0, "peak equals mu*Fz");
    }
}

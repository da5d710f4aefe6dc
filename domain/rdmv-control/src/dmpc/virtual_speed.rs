//! The virtual speed laws: eq. 45 (nu_bar = U*(0|k) + nu(k)) and the TROV's law of eq. 46.

/// Eq. 45: the virtual speed law nu_bar = U*(0|k) + nu(k).
pub fn virtual_speed(u0: &[f64; 3], nu: &[f64; 3]) -> [f64; 3] {
    [u0[0] + nu[0], u0[1] + nu[1], u0[2] + nu[2]]
}

/// Eq. 46: the TROV's virtual law (u2_bar, v2_bar, delta_bar) from the MRT's (u1_bar, v1_bar, w1_bar)
/// at the measured delta; |u1_bar| < u1_min is replaced by u1_min with its sign, delta_bar clamped.
pub fn trov_virtual_law(nu1_bar: &[f64; 3], delta: f64, l2: f64, u1_min: f64, delta_max: f64) -> [f64; 3] {
    let (u1, v1, w1) = (nu1_bar[0], nu1_bar[1], nu1_bar[2]);
    let (s, c) = delta.sin_cos();
    let ug = if u1.abs() < u1_min {
        if u1 < 0.0 {
            -u1_min
        } else {
            u1_min
        }
    } else {
        u1
    };
    let delta_bar = (w1 / ug * l2).clamp(-delta_max, delta_max);
    [u1 * c + v1 * s, v1 * c - u1 * s, delta_bar]
}

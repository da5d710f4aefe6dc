//! The nominal model the controllers use: A, B of eqs. 28-29 read as explicit Euler at period t,
//! and the nominal g2, g3 of eqs. 31, 33 (no mismatch, no current, no noise; eq. 78), at a
//! measurement (the coupling signals, [`Measured`]).

use crate::coupling::Measured;
use crate::params::PlantParams;
use crate::{hrov, soil, trov};
use nalgebra::{SMatrix, SVector};

/// Eq. 28 (explicit Euler reading): A2 = I + t M2^-1 D2_lin with delta(k+1) = delta(k) + t w2,
/// B2 = t M2^-1 [I3; 0]. State (u2, v2, w2, delta), input (FX2, FY2, TN2).
pub fn trov_ab(p: &PlantParams, t: f64) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 3>) {
    let m = trov::mass(p);
    (euler_a(&m, &trov::linear_damping(p), t), euler_b(&m, t, [0, 1, 2]))
}

/// Eq. 29 (explicit Euler reading): A3 = I + t M3^-1 D3_lin with z(k+1) = z(k) + t w,
/// B3 = t M3^-1 mapping (FX3, FY3, FZ, TN3) onto the rows (u3, v3, w, w3).
/// State (u3, v3, w3, w, z), input (FX3, FY3, FZ, TN3).
pub fn hrov_ab(p: &PlantParams, t: f64) -> (SMatrix<f64, 5, 5>, SMatrix<f64, 5, 4>) {
    let m = hrov::mass(p);
    // input columns: 0 FX3 -> u3, 1 FY3 -> v3, 2 FZ -> w (row 3), 3 TN3 -> w3 (row 2)
    (euler_a(&m, &hrov::linear_damping(p), t), euler_b(&m, t, [0, 1, 3, 2]))
}

/// The A of eqs. 28-29 (explicit Euler at period t): I + t M^-1 D_lin on the N - 1 velocity
/// rows (masses `m`, linear damping `d`), and the last row (delta, z) integrating the last
/// velocity (w2, w): x_N(k+1) = x_N(k) + t x_(N-1)(k).
fn euler_a<const N: usize>(m: &[f64], d: &[f64], t: f64) -> SMatrix<f64, N, N> {
    let mut a = SMatrix::<f64, N, N>::identity();
    for i in 0..N - 1 {
        a[(i, i)] = 1.0 + t * d[i] / m[i];
    }
    a[(N - 1, N - 2)] = t;
    a
}

/// The B of eqs. 28-29 (explicit Euler at period t): t M^-1, input column j driving the
/// velocity row `rows[j]`.
fn euler_b<const N: usize, const M: usize>(m: &[f64], t: f64, rows: [usize; M]) -> SMatrix<f64, N, M> {
    let mut b = SMatrix::<f64, N, M>::zeros();
    for (j, i) in rows.into_iter().enumerate() {
        b[(i, j)] = t / m[i];
    }
    b
}

/// Nominal TROV forces from a measurement.
pub fn trov_forces(p: &PlantParams, m: &Measured) -> trov::TrovForces {
    trov::forces(
        p,
        m.trov_u,
        m.trov_v,
        m.trov_r,
        m.trov_delta,
        m.mrt_sinkage,
        m.link_tension,
        m.link_phi,
        m.link_theta,
        m.mrt_psi,
    )
}

/// Nominal HROV forces from a measurement.
pub fn hrov_forces(p: &PlantParams, m: &Measured) -> hrov::HrovForces {
    hrov::forces(p, m.hrov_u, m.hrov_v, m.hrov_r, m.hrov_w, m.link_tension, m.link_phi, m.link_theta, m.hrov_psi)
}

/// Eq. 31: nominal g2 (forces, N and N m) on (u2, v2, w2, delta); the delta row is 0.
pub fn trov_g(p: &PlantParams, m: &Measured) -> SVector<f64, 4> {
    let g = trov_forces(p, m).g(1.0);
    SVector::<f64, 4>::new(g[0], g[1], g[2], 0.0)
}

/// Eq. 33: nominal g3 (forces) on (u3, v3, w3, w, z); the z row is 0.
pub fn hrov_g(p: &PlantParams, m: &Measured) -> SVector<f64, 5> {
    let g = hrov_forces(p, m).g(1.0);
    SVector::<f64, 5>::new(g[0], g[1], g[2], g[3], 0.0)
}

/// The nominal discrete increment t [M2^-1; 0] g2 (eq. 30 without mismatch and current).
pub fn trov_f_nominal(p: &PlantParams, m: &Measured, t: f64) -> SVector<f64, 4> {
    euler_increment(&trov::mass(p), &trov_g(p, m), t)
}

/// The nominal discrete increment t [M3^-1; 0] g3 (eq. 32 without mismatch and current).
pub fn hrov_f_nominal(p: &PlantParams, m: &Measured, t: f64) -> SVector<f64, 5> {
    euler_increment(&hrov::mass(p), &hrov_g(p, m), t)
}

/// t [M^-1; 0] g of eqs. 30, 32: the forces g over the masses on the N - 1 velocity rows, 0 on
/// the last row (delta, z).
fn euler_increment<const N: usize>(mass: &[f64], g: &SVector<f64, N>, t: f64) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|i, _| if i < N - 1 { t * g[i] / mass[i] } else { 0.0 })
}

/// Support force of the soil on the MRT at a measured state (N): W - T cos(phi) cos(theta).
pub fn support_force(p: &PlantParams, m: &Measured) -> f64 {
    soil::support_from_tension(p, m.link_tension, m.link_phi, m.link_theta)
}

/// Eq. 33 with T_link = 0: the single ROV's hydrodynamics g on (u, v, r, w) at its state
/// (Section 4.1; state order of [`crate::coupling::single_rov`]).
pub fn single_rov_g(p: &PlantParams, x: &[f64]) -> [f64; 4] {
    use crate::coupling::single_rov::{PSI, R, U, V, W};
    hrov::forces(p, x[U], x[V], x[R], x[W], 0.0, 0.0, 0.0, x[PSI]).hydro
}

//! The plant: state, right-hand side (eqs. 1-33 with the disturbances of Section 4) and the two
//! integration options. The disturbance process lives on the paper's grid t = k T: the noise of
//! period k is drawn at t = kT and spread evenly over [kT, (k+1)T) as a constant rate w(k)/T, so
//! that over one full period it adds exactly w(k), whatever the substeps or the caller's step.

use crate::coupling::Measured;
use crate::disturbance::{self, Case, NoiseSource};
use crate::outputs::Outputs;
use crate::params::{Integrator, PlantParams};
pub use crate::state::{aux, ix, Aux, Initial, NX};
use crate::{hrov, kinematics, state, trov};
use serde::{Deserialize, Serialize};

/// What kind of error a [`PlantError`] is: whether the caller can go on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PlantErrorKind {
    /// Invalid parameters or initial conditions: the plant is not built (or not moved).
    Invalid,
    /// The step as asked is refused, the plant is unchanged and can go on with another step:
    /// h not finite and positive, h spanning more than [`MAX_PERIODS_PER_STEP`] periods or
    /// ending beyond [`MAX_PERIOD_INDEX`] periods (a shorter step is taken), a non-finite input
    /// (another input is).
    StepRefused,
    /// The trajectory left the model's validity domain: the two-force member beyond
    /// `max_link_angle`, the MRT buried (sinkage > h), or a non-finite state. The plant stays at
    /// its last valid state, but it cannot go on: its trajectory under the held inputs does not
    /// depend on the caller's step (fixed internal substeps, noise on the period grid), so a
    /// shorter step reaches the same boundary at the same time. Also what [`Plant::set_state`]
    /// answers for a state outside the domain.
    OutOfDomain,
}

/// An error of the plant: its kind and the message saying what and why.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantError {
    /// Whether the caller can go on (see [`PlantErrorKind`]).
    pub kind: PlantErrorKind,
    /// What happened, with the values involved.
    pub message: String,
}

impl PlantError {
    fn new(kind: PlantErrorKind, message: String) -> Self {
        PlantError { kind, message }
    }
    fn invalid(message: String) -> Self {
        Self::new(PlantErrorKind::Invalid, message)
    }
    fn refused(message: String) -> Self {
        Self::new(PlantErrorKind::StepRefused, message)
    }
    fn out_of_domain(message: String) -> Self {
        Self::new(PlantErrorKind::OutOfDomain, message)
    }
    /// Whether the plant cannot go on from here ([`PlantErrorKind::OutOfDomain`]).
    pub fn is_out_of_domain(&self) -> bool {
        self.kind == PlantErrorKind::OutOfDomain
    }
}

impl std::fmt::Display for PlantError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}
impl std::error::Error for PlantError {}

/// A step spans at most this many disturbance periods T (1e6 = 50,000 s at T = 0.05 s, about
/// 10 s of computation): a longer one is refused, so a huge finite h cannot hang the caller in
/// the period loop of `advance`.
pub const MAX_PERIODS_PER_STEP: f64 = 1e6;
/// Largest |t| / T: beyond it the period index k = floor(t / T) loses integer precision (and
/// overflowed u64 at 1e300 s, restarting the period loop from t = 0), so such times are refused.
pub const MAX_PERIOD_INDEX: f64 = (1u64 << 50) as f64;

/// Refuses a time the plant's period grid cannot represent (an error of `kind`).
fn check_time(t: f64, t_period: f64, what: &str, kind: PlantErrorKind) -> Result<(), PlantError> {
    if (t / t_period).abs() <= MAX_PERIOD_INDEX {
        Ok(())
    } else {
        Err(PlantError::new(
            kind,
            format!("{what} = {t} s is beyond {MAX_PERIOD_INDEX:e} disturbance periods T = {t_period} s"),
        ))
    }
}

/// Everything besides the state that the right-hand side needs over one segment.
#[derive(Debug, Clone, Copy)]
struct Drive {
    tau2: [f64; 3],
    tau3: [f64; 4],
    /// noise rates w(k)/T
    rate2: [f64; 4],
    rate3: [f64; 5],
    current: bool,
}

/// The continuous right-hand side dx/dt (eqs. 1-33 with the disturbances of Section 4): what
/// the RK4 and Euler substeps integrate, and what [`Plant::derivatives`] gives an importer's
/// solver.
fn rhs(p: &PlantParams, x: &[f64; NX], t: f64, d: &Drive) -> [f64; NX] {
    let a = aux(p, x);
    let fac = 1.0 + p.mismatch;
    let mut dx = [0.0; NX];
    // TROV (eqs. 6-11, 27-31): M2 nu2' = D_lin nu2 + g2 + g~2 + tau2; + h_e2 + noise
    let m2 = trov::mass(p);
    let d2 = trov::linear_damping(p);
    let g2 = a.trov.g(fac);
    let he2 = if d.current { disturbance::current_trov(p, x[ix::U2], x[ix::V2], x[ix::W2], t) } else { [0.0; 4] };
    for i in 0..3 {
        dx[ix::U2 + i] = (d2[i] * x[ix::U2 + i] + g2[i] + d.tau2[i]) / m2[i] + he2[i] + d.rate2[i];
    }
    dx[ix::DELTA] = x[ix::W2] + he2[3] + d.rate2[3]; // eq. 4: delta' = w2
                                                     // MRT pose: eq. 1 speeds rotated to the global frame, eq. 4 yaw rate
    let (xd1, yd1) = kinematics::body_to_global(x[ix::PSI1], a.u1, a.v1);
    dx[ix::X1] = xd1;
    dx[ix::Y1] = yd1;
    dx[ix::PSI1] = a.w1;
    // HROV (eq. 23, 29, 32-33) on (u3, v3, w3, w); inputs (FX3, FY3, FZ, TN3)
    let m3 = hrov::mass(p);
    let d3 = hrov::linear_damping(p);
    let g3 = a.hrov.g(fac);
    let he3 = if d.current { disturbance::current_hrov(p, x[ix::W], t) } else { [0.0; 5] };
    let tau3_rows = [d.tau3[0], d.tau3[1], d.tau3[3], d.tau3[2]];
    for i in 0..4 {
        dx[ix::U3 + i] = (d3[i] * x[ix::U3 + i] + g3[i] + tau3_rows[i]) / m3[i] + he3[i] + d.rate3[i];
    }
    dx[ix::Z] = x[ix::W] + he3[4] + d.rate3[4];
    dx[ix::PSI3] = x[ix::W3];
    // link angles (eqs. 24-26): relative global acceleration of the HROV and the MRT
    let (du1, dv1) = kinematics::mrt_accel(x[ix::U2], x[ix::V2], x[ix::DELTA], dx[ix::U2], dx[ix::V2], dx[ix::DELTA]);
    let (ax1, ay1) = kinematics::global_accel(x[ix::PSI1], a.u1, a.v1, a.w1, du1, dv1);
    let (ax3, ay3) = kinematics::global_accel(x[ix::PSI3], x[ix::U3], x[ix::V3], x[ix::W3], dx[ix::U3], dx[ix::V3]);
    let (dp, dq) =
        kinematics::link_angle_accel(x[ix::PHI], x[ix::THETA], x[ix::P], x[ix::Q], p.l1, ax3 - ax1, ay3 - ay1);
    dx[ix::PHI] = x[ix::P];
    dx[ix::THETA] = x[ix::Q];
    dx[ix::P] = dp;
    dx[ix::Q] = dq;
    dx
}

fn axpy(x: &[f64; NX], h: f64, k: &[f64; NX]) -> [f64; NX] {
    std::array::from_fn(|i| x[i] + h * k[i])
}

/// Why the state `x` at time `t` is outside the model's validity domain, if it is: non-finite,
/// the two-force member beyond `max_link_angle`, the MRT buried (sinkage > h). Cheap (no forces):
/// checked after every substep, so a step reports the first boundary its trajectory crosses, at
/// the substep it crosses it, whatever the communication step.
fn domain_error(p: &PlantParams, x: &[f64; NX], t: f64) -> Option<PlantError> {
    domain_error_within(p, x, t, 0.0)
}

/// As [`domain_error`], with the boundaries moved inwards by `margin` (of the link angle in rad,
/// of the sinkage in m): where a solver that locates a boundary to its tolerance stops.
fn domain_error_within(p: &PlantParams, x: &[f64; NX], t: f64, margin: f64) -> Option<PlantError> {
    if !x.iter().all(|v| v.is_finite()) {
        return Some(PlantError::out_of_domain(format!("plant state became non-finite at t = {t}")));
    }
    let lim = p.max_link_angle - margin;
    let (phi, theta) = (x[ix::PHI], x[ix::THETA]);
    if phi.abs() > lim || theta.abs() > lim {
        return Some(PlantError::out_of_domain(format!(
            "two-force member angle (phi = {phi:.4}, theta = {theta:.4} rad) beyond max_link_angle = {} at t = {t:.4}",
            p.max_link_angle
        )));
    }
    // eq. 2's geometry alone (the forces of `aux` are not needed for it)
    let sinkage = kinematics::sinkage(phi, theta, x[ix::Z], p.l1, p.h);
    if sinkage > p.h - margin {
        return Some(PlantError::out_of_domain(format!(
            "MRT sinkage {sinkage:.4} m beyond its height h = {} m at t = {t:.4}: the MRT is buried (outside the model)",
            p.h
        )));
    }
    None
}

/// The RDMV plant.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    case: Case,
    seed: u64,
    noise: NoiseSource,
    x: [f64; NX],
    t: f64,
    /// index of the current paper period [kT, (k+1)T)
    k: u64,
    noise2: [f64; 4],
    noise3: [f64; 5],
}

impl Plant {
    /// A plant at `initial` (t = 0), with the noise of period 0 drawn.
    pub fn new(params: PlantParams, case: Case, seed: u64, initial: &Initial) -> Result<Self, PlantError> {
        params.validate().map_err(PlantError::invalid)?;
        let x = initial.state(&params);
        let mut noise = NoiseSource::new(seed);
        let (noise2, noise3) = noise.draw(&params, case);
        let plant = Plant { params, case, seed, noise, x, t: 0.0, k: 0, noise2, noise3 };
        // an initial state outside the domain is an invalid initial condition
        plant.check().map_err(|e| PlantError::invalid(e.message))?;
        // the HROV must be able to hold the MRT where it starts
        state::check_heave_reach(&plant.params, &plant.x).map_err(PlantError::invalid)?;
        Ok(plant)
    }

    /// Move the plant's clock to `t0` (a simulation that starts at t0 != 0): the current of
    /// eq. 76 depends on absolute time, and the noise periods stay on the grid k*T.
    /// Refuses a time the period grid cannot represent (see [`MAX_PERIOD_INDEX`]).
    pub fn start_at(&mut self, t0: f64) -> Result<(), PlantError> {
        check_time(t0, self.params.t_period, "start time", PlantErrorKind::Invalid)?;
        self.t = t0;
        // a start on the period grid begins a period, whatever the rounding of t0 / T
        // (the same 1e-9 tolerance `advance` uses for period boundaries)
        let q = t0 / self.params.t_period;
        let k = if (q - q.round()).abs() <= 1e-9 { q.round() } else { q.floor() };
        self.k = k.max(0.0) as u64;
        Ok(())
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }
    pub fn case(&self) -> Case {
        self.case
    }
    pub fn seed(&self) -> u64 {
        self.seed
    }
    pub fn time(&self) -> f64 {
        self.t
    }
    pub fn state(&self) -> &[f64; NX] {
        &self.x
    }
    /// Place the plant at a state (checked: finite, link angles within the limit).
    pub fn set_state(&mut self, x: [f64; NX]) -> Result<(), PlantError> {
        let mut next = self.clone();
        next.x = x;
        next.check()?;
        *self = next;
        Ok(())
    }

    /// Current period's noise increments (w2, w3).
    pub fn noise(&self) -> ([f64; 4], [f64; 5]) {
        (self.noise2, self.noise3)
    }

    /// True if every state and every derived output is finite.
    pub fn state_is_finite(&self) -> bool {
        self.x.iter().all(|v| v.is_finite()) && self.outputs().values().iter().all(|v| v.is_finite())
    }

    fn check(&self) -> Result<(), PlantError> {
        if let Some(e) = domain_error(&self.params, &self.x, self.t) {
            return Err(e);
        }
        if !self.state_is_finite() {
            return Err(PlantError::out_of_domain(format!("plant outputs became non-finite at t = {}", self.t)));
        }
        Ok(())
    }

    /// Advance by h > 0 with constant inputs tau2 = (FX2, FY2, TN2), tau3 = (FX3, FY3, FZ, TN3).
    /// On error the plant is left unchanged; the error's kind says whether another step can go
    /// on ([`PlantErrorKind::StepRefused`]) or the trajectory left the domain
    /// ([`PlantErrorKind::OutOfDomain`]).
    pub fn step(&mut self, tau2: [f64; 3], tau3: [f64; 4], h: f64) -> Result<(), PlantError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::refused(format!("step size h = {h} must be finite and > 0")));
        }
        let tp = self.params.t_period;
        if h / tp > MAX_PERIODS_PER_STEP {
            return Err(PlantError::refused(format!(
                "step h = {h} s spans more than {MAX_PERIODS_PER_STEP:e} disturbance periods T = {tp} s; use shorter steps"
            )));
        }
        check_time(self.t + h, tp, "step end", PlantErrorKind::StepRefused)?;
        if !tau2.iter().chain(tau3.iter()).all(|v| v.is_finite()) {
            return Err(PlantError::refused(format!("non-finite input tau2 = {tau2:?}, tau3 = {tau3:?}")));
        }
        let mut next = self.clone();
        next.advance(tau2, tau3, h)?;
        next.check()?;
        *self = next;
        Ok(())
    }

    /// Integrates over [t, t + h]; stops at the first substep outside the domain.
    fn advance(&mut self, tau2: [f64; 3], tau3: [f64; 4], h: f64) -> Result<(), PlantError> {
        let tp = self.params.t_period;
        let tol = 1e-9 * tp;
        let mut t_end = self.t + h;
        loop {
            let boundary = (self.k + 1) as f64 * tp;
            if (t_end - boundary).abs() <= tol {
                t_end = boundary;
            }
            let seg_end = t_end.min(boundary);
            if seg_end > self.t {
                self.integrate(tau2, tau3, seg_end)?;
            }
            if seg_end >= boundary {
                // start of period k + 1: draw its noise
                self.t = boundary;
                self.k += 1;
                let (w2, w3) = self.noise.draw(&self.params, self.case);
                self.noise2 = w2;
                self.noise3 = w3;
            }
            if seg_end >= t_end {
                self.t = t_end;
                break;
            }
        }
        Ok(())
    }

    /// Integrate from self.t to t1 (inside one period) in equal substeps <= `substep`; an error
    /// at the first substep whose state is outside the domain ([`domain_error`]).
    fn integrate(&mut self, tau2: [f64; 3], tau3: [f64; 4], t1: f64) -> Result<(), PlantError> {
        let p = &self.params;
        let span = t1 - self.t;
        let n = ((span / p.substep) - 1e-9).ceil().max(1.0) as u64;
        let hs = span / n as f64;
        let d = self.drive(tau2, tau3);
        let t0 = self.t;
        for i in 0..n {
            let t = t0 + i as f64 * hs;
            self.x = match p.integrator {
                // explicit Euler: X <- X + hs (M^-1 (D X + g + g~ + tau) + h_e) + (hs/T) w  (eq. 27)
                Integrator::Discrete => axpy(&self.x, hs, &rhs(p, &self.x, t, &d)),
                Integrator::Rk4 => {
                    let k1 = rhs(p, &self.x, t, &d);
                    let k2 = rhs(p, &axpy(&self.x, 0.5 * hs, &k1), t + 0.5 * hs, &d);
                    let k3 = rhs(p, &axpy(&self.x, 0.5 * hs, &k2), t + 0.5 * hs, &d);
                    let k4 = rhs(p, &axpy(&self.x, hs, &k3), t + hs, &d);
                    std::array::from_fn(|j| self.x[j] + hs / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]))
                }
            };
            if let Some(e) = domain_error(p, &self.x, t + hs) {
                return Err(e);
            }
        }
        self.t = t1;
        Ok(())
    }

    /// The inputs and the current period's noise rates w(k)/T, as the right-hand side takes them.
    fn drive(&self, tau2: [f64; 3], tau3: [f64; 4]) -> Drive {
        let tp = self.params.t_period;
        Drive {
            tau2,
            tau3,
            rate2: self.noise2.map(|w| w / tp),
            rate3: self.noise3.map(|w| w / tp),
            current: self.case.has_current(),
        }
    }

    // The continuous-time model, for an importer's own solver (Model Exchange): the same
    // right-hand side the substeps above integrate, the noise held on its grid t0 + kT (each
    // grid point a time event), and the validity domain's boundaries as event indicators.

    /// dx/dt at the current state and time under the inputs tau2, tau3 and the current
    /// period's noise: the right-hand side the RK4 substeps integrate (one function).
    pub fn derivatives(&self, tau2: [f64; 3], tau3: [f64; 4]) -> [f64; NX] {
        rhs(&self.params, &self.x, self.t, &self.drive(tau2, tau3))
    }

    /// Places the plant at state `x` and time `t` as an importer's solver asks, unchecked (a
    /// solver tries states it may reject; [`Plant::domain_error_within`] and
    /// [`Plant::boundary_indicators`] say where the domain ends). The noise period stays the
    /// current one: it changes only at [`Plant::time_event`].
    pub fn place(&mut self, x: [f64; NX], t: f64) {
        self.x = x;
        self.t = t;
    }

    /// The start of the next noise period (k + 1) T: the next time event.
    pub fn next_time_event(&self) -> f64 {
        (self.k + 1) as f64 * self.params.t_period
    }

    /// At time `t` (set by [`Plant::place`]): draws the noise of every period that begins by
    /// `t` (within the 1e-9 T the substeps use for period boundaries), as the substeps do at
    /// each boundary; returns whether a period began. Refused ([`PlantErrorKind::OutOfDomain`],
    /// the plant unchanged): a time the period grid cannot represent, or one more than
    /// [`MAX_PERIODS_PER_STEP`] periods past the next time event (an importer that did not stop
    /// at the time events; drawing them all could take hours).
    pub fn time_event(&mut self) -> Result<bool, PlantError> {
        let tp = self.params.t_period;
        check_time(self.t, tp, "time", PlantErrorKind::OutOfDomain)?;
        let skipped = (self.t - self.next_time_event()) / tp;
        if skipped > MAX_PERIODS_PER_STEP {
            return Err(PlantError::out_of_domain(format!(
                "t = {} s is {skipped:.0} disturbance periods past the time event at {} s: the importer did not stop \
                 at the time events, the noise of the periods skipped is undefined",
                self.t,
                self.next_time_event()
            )));
        }
        let tol = 1e-9 * tp;
        let mut began = false;
        while self.t >= self.next_time_event() - tol {
            self.k += 1;
            let (w2, w3) = self.noise.draw(&self.params, self.case);
            self.noise2 = w2;
            self.noise3 = w3;
            began = true;
        }
        Ok(began)
    }

    /// The validity domain's boundaries as event indicators, each positive inside and zero on
    /// its boundary: max_link_angle - phi, max_link_angle + phi, the same for theta, and
    /// h - sinkage (the MRT buried).
    pub fn boundary_indicators(&self) -> [f64; 5] {
        let p = &self.params;
        let (phi, theta) = (self.x[ix::PHI], self.x[ix::THETA]);
        let lim = p.max_link_angle;
        let sinkage = kinematics::sinkage(phi, theta, self.x[ix::Z], p.l1, p.h);
        [lim - phi, lim + phi, lim - theta, lim + theta, p.h - sinkage]
    }

    /// Why the current state is outside the domain shrunk by `margin` (see
    /// [`Plant::boundary_indicators`]), if it is; `margin` = 0 is the domain the substeps check.
    pub fn domain_error_within(&self, margin: f64) -> Option<PlantError> {
        domain_error_within(&self.params, &self.x, self.t, margin)
    }

    /// Derived quantities at the current state.
    pub fn aux(&self) -> Aux {
        aux(&self.params, &self.x)
    }

    /// What the controllers measure (the coupling signals) at the current state.
    pub fn measured(&self) -> Measured {
        let o = self.outputs();
        Measured::from_fn(|n| o.get(n).expect("every coupling signal is a plant output"))
    }

    /// True f2 (eq. 30) and f3 (eq. 32) at the current state and time: the increment over one
    /// period T of the Euler-discrete model besides A X + B U and the noise:
    /// f = T [M^-1; 0] (g + g~) + T h_e.
    pub fn true_f(&self) -> ([f64; 4], [f64; 5]) {
        let p = &self.params;
        let x = &self.x;
        let a = self.aux();
        let fac = 1.0 + p.mismatch;
        let tp = p.t_period;
        let (he2, he3) = self.current();
        let (m2, g2) = (trov::mass(p), a.trov.g(fac));
        let (m3, g3) = (hrov::mass(p), a.hrov.g(fac));
        let _ = x;
        let f2 =
            [tp * (g2[0] / m2[0] + he2[0]), tp * (g2[1] / m2[1] + he2[1]), tp * (g2[2] / m2[2] + he2[2]), tp * he2[3]];
        let f3 = [
            tp * (g3[0] / m3[0] + he3[0]),
            tp * (g3[1] / m3[1] + he3[1]),
            tp * (g3[2] / m3[2] + he3[2]),
            tp * (g3[3] / m3[3] + he3[3]),
            tp * he3[4],
        ];
        (f2, f3)
    }

    /// Ocean current accelerations (h_e2, h_e3) of eq. 76 at the current state (0 in NoOcdRan).
    pub fn current(&self) -> ([f64; 4], [f64; 5]) {
        if !self.case.has_current() {
            return ([0.0; 4], [0.0; 5]);
        }
        let x = &self.x;
        (
            disturbance::current_trov(&self.params, x[ix::U2], x[ix::V2], x[ix::W2], self.t),
            disturbance::current_hrov(&self.params, x[ix::W], self.t),
        )
    }

    /// Inputs that make the velocity derivatives zero at the current state without current and
    /// noise (with the mismatch): the steady thrusts, e.g. at the reference initial state.
    pub fn equilibrium_inputs(&self) -> ([f64; 3], [f64; 4]) {
        state::equilibrium_inputs(&self.params, &self.x)
    }

    /// Every output (see [`crate::outputs::OUTPUTS`]).
    pub fn outputs(&self) -> Outputs {
        let p = &self.params;
        let x = &self.x;
        let a = self.aux();
        // the coupling signals (rdmv_model::state::measured, what the controllers are told) fill
        // the outputs of their names
        let m = state::measured_with(p, x, &a);
        let (f2, f3) = self.true_f();
        let (he2, he3) = self.current();
        let tp = p.t_period;
        let (w2, w3) = (self.noise2, self.noise3);
        Outputs {
            time: self.t,
            link_p: x[ix::P],
            link_q: x[ix::Q],
            soil_support: a.support,
            soil_f_r: a.trov.f_r,
            soil_m_o2: a.trov.m_o2,
            f2_1: f2[0],
            f2_2: f2[1],
            f2_3: f2[2],
            f2_4: f2[3],
            f3_1: f3[0],
            f3_2: f3[1],
            f3_3: f3[2],
            f3_4: f3[3],
            f3_5: f3[4],
            noise2_1: w2[0],
            noise2_2: w2[1],
            noise2_3: w2[2],
            noise2_4: w2[3],
            noise3_1: w3[0],
            noise3_2: w3[1],
            noise3_3: w3[2],
            noise3_4: w3[3],
            noise3_5: w3[4],
            current2_1: tp * he2[0],
            current2_2: tp * he2[1],
            current2_3: tp * he2[2],
            current2_4: tp * he2[3],
            current3_1: tp * he3[0],
            current3_2: tp * he3[1],
            current3_3: tp * he3[2],
            current3_4: tp * he3[3],
            current3_5: tp * he3[4],
            ..Outputs::from_measured(&m)
        }
    }
}

/// The default plant at its default initial state: all its outputs (the plant built as the FMU
/// builds it, case NoOcdRan) and the inputs that hold it, [`rdmv_model::state::default_trim`]'s
/// (a test checks that its coupling signals are these outputs, bit for bit).
pub fn default_trim() -> (Outputs, [f64; 3], [f64; 4]) {
    let p = PlantParams::default();
    let plant =
        Plant::new(p.clone(), Case::NoOcdRan, 0, &Initial::from_params(&p)).expect("the default plant is valid");
    let (_, tau2, tau3) = state::default_trim();
    (plant.outputs(), tau2, tau3)
}

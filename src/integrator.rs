//! RODAS4 (Hairer & Wanner, Solving ODEs II, §IV.7): a 6-stage, order 4(3),
//! L-stable, stiffly accurate Rosenbrock method with embedded error control.
//!
//! It is one-step: everything it carries between calls is (t, y, h) in
//! [`IntegratorState`], so a saved state continues bit-identically.
//! See docs/integrator.md for why this is written here rather than taken from a crate.

use serde::{Deserialize, Serialize};
use std::fmt;

/// An autonomous ODE system y' = f(y) with its Jacobian.
pub trait OdeSystem<const N: usize> {
    fn rhs(&self, y: &[f64; N]) -> [f64; N];
    fn jacobian(&self, y: &[f64; N]) -> [[f64; N]; N];
    /// Both at once; systems that can share work between the two override this.
    fn rhs_and_jacobian(&self, y: &[f64; N]) -> ([f64; N], [[f64; N]; N]) {
        (self.rhs(y), self.jacobian(y))
    }
    /// Maps an accepted state back onto the admissible set (e.g. a pressure floor).
    fn project(&self, _y: &mut [f64; N]) {}
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IntegratorState<const N: usize> {
    pub t: f64,
    #[serde(with = "serde_arrays")]
    pub y: [f64; N],
    /// Step size proposed for the next step.
    pub h: f64,
}

mod serde_arrays {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    pub fn serialize<S: Serializer, const N: usize>(a: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
        a.as_slice().serialize(s)
    }
    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        v.try_into().map_err(|v: Vec<f64>| serde::de::Error::invalid_length(v.len(), &"state vector"))
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<const N: usize> {
    pub rtol: f64,
    /// Absolute tolerance per state component.
    pub atol: [f64; N],
}

/// Work counters, accumulated over calls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    pub rhs_evals: u64,
    pub jac_evals: u64,
    pub accepted: u64,
    pub rejected: u64,
}

#[derive(Debug, Clone, PartialEq)]
pub enum IntegrationError {
    /// The step size fell below what floating point can resolve at time `t`.
    StepSizeUnderflow { t: f64, h: f64 },
    /// Too many steps were needed for one call.
    TooManySteps { t: f64 },
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrationError::StepSizeUnderflow { t, h } => {
                write!(f, "step size underflow at t = {t} s (h = {h:e} s)")
            }
            IntegrationError::TooManySteps { t } => write!(f, "too many steps; stopped at t = {t} s"),
        }
    }
}

impl std::error::Error for IntegrationError {}

const GAMMA: f64 = 0.25;
const A: [[f64; 5]; 6] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0],
    [3.314825187068521, 2.896124015972201, 0.9986419139977817, 0.0, 0.0],
    [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 0.0],
    [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 1.0],
];
const C: [[f64; 5]; 6] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0],
    [-0.1073529058151375, -9.594562251023355, -20.47028614809616, 0.0, 0.0],
    [7.496443313967647, -10.24680431464352, -33.99990352819905, 11.7089089320616, 0.0],
    [8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136, -6.058818238834054],
];
/// The solution weights: stiffly accurate, y1 = Y_6 + K_6; the error estimate is K_6.
const M: [f64; 6] = [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 1.0, 1.0];

const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;
const SAFETY: f64 = 0.9;
const MAX_STEPS_PER_CALL: usize = 1_000_000;

/// Advances `state` to exactly `t_end`. On error, `state` is left at the last
/// accepted point, which is always finite.
pub fn integrate_to<const N: usize, S: OdeSystem<N>>(
    system: &S,
    state: &mut IntegratorState<N>,
    t_end: f64,
    tol: &Tolerances<N>,
    stats: &mut Stats,
) -> Result<(), IntegrationError> {
    let mut reject_last = false;
    let mut steps = 0usize;
    let resolution = |t: f64| f64::EPSILON * 16.0 * t.abs().max(1e-3);
    if t_end > state.t && t_end - state.t <= resolution(state.t) {
        // An interval below time resolution (rounding of a grid): nothing to integrate.
        state.t = t_end;
    }
    while state.t < t_end {
        if steps >= MAX_STEPS_PER_CALL {
            return Err(IntegrationError::TooManySteps { t: state.t });
        }
        steps += 1;
        let remaining = t_end - state.t;
        let proposal = state.h;
        // Stretch to the end rather than leaving a sliver step behind.
        let clipped = proposal * 1.05 >= remaining;
        let h = if clipped { remaining } else { proposal };
        if !(h > resolution(state.t)) {
            return Err(IntegrationError::StepSizeUnderflow { t: state.t, h });
        }

        let (y_new, err) = rodas4_step(system, &state.y, h, tol, stats);
        let fac = if err.is_finite() {
            (SAFETY / err.max(1e-10).powf(0.25)).clamp(FAC_MIN, FAC_MAX)
        } else {
            FAC_MIN
        };
        if err <= 1.0 {
            stats.accepted += 1;
            state.y = y_new;
            system.project(&mut state.y);
            state.t = if clipped { t_end } else { state.t + h };
            let mut h_next = h * if reject_last { fac.min(1.0) } else { fac };
            if clipped {
                // A step cut short by t_end says little about the step size the solution allows.
                h_next = h_next.max(proposal);
            }
            state.h = h_next;
            reject_last = false;
        } else {
            stats.rejected += 1;
            state.h = h * fac.min(1.0);
            reject_last = true;
        }
    }
    Ok(())
}

/// One RODAS4 step of size h; returns the new state and its scaled error norm
/// (infinite if anything became non-finite).
fn rodas4_step<const N: usize, S: OdeSystem<N>>(
    system: &S,
    y: &[f64; N],
    h: f64,
    tol: &Tolerances<N>,
    stats: &mut Stats,
) -> ([f64; N], f64) {
    let (f0, jac) = system.rhs_and_jacobian(y);
    stats.jac_evals += 1;
    let mut g = jac.map(|row| row.map(|v| -v));
    let inv_hg = 1.0 / (h * GAMMA);
    for (i, row) in g.iter_mut().enumerate() {
        row[i] += inv_hg;
    }
    let Some(lu) = Lu::factor(g) else {
        return (*y, f64::INFINITY);
    };

    let mut k = [[0.0; N]; 6];
    for stage in 0..6 {
        let mut y_stage = *y;
        for (j, kj) in k.iter().enumerate().take(stage) {
            for i in 0..N {
                y_stage[i] += A[stage][j] * kj[i];
            }
        }
        // Stage 1 is at y itself (A[0] = 0), evaluated with the Jacobian.
        let f = if stage == 0 { f0 } else { system.rhs(&y_stage) };
        stats.rhs_evals += 1;
        let mut b = f;
        for (j, kj) in k.iter().enumerate().take(stage) {
            let c = C[stage][j] / h;
            for i in 0..N {
                b[i] += c * kj[i];
            }
        }
        lu.solve(&mut b);
        k[stage] = b;
    }

    let mut y_new = *y;
    for (mj, kj) in M.iter().zip(k.iter()) {
        for i in 0..N {
            y_new[i] += mj * kj[i];
        }
    }
    let mut sum = 0.0;
    for i in 0..N {
        let scale = tol.atol[i] + tol.rtol * y[i].abs().max(y_new[i].abs());
        let e = k[5][i] / scale;
        sum += e * e;
    }
    let err = (sum / N as f64).sqrt();
    if err.is_finite() && y_new.iter().all(|v| v.is_finite()) { (y_new, err) } else { (*y, f64::INFINITY) }
}

/// Dense LU factorisation with partial pivoting, on the stack. nalgebra's LU
/// needs typenum bounds that do not compose with a const-generic N, and the
/// system is tiny (6 x 6), so this is the simpler tool here.
struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    pivot: [usize; N],
}

impl<const N: usize> Lu<N> {
    fn factor(mut a: [[f64; N]; N]) -> Option<Self> {
        let mut pivot = [0usize; N];
        for col in 0..N {
            let p = (col..N).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
            if !(a[p][col].abs() > 0.0) || !a[p][col].is_finite() {
                return None;
            }
            a.swap(col, p);
            pivot[col] = p;
            let inv = 1.0 / a[col][col];
            for row in col + 1..N {
                let factor = a[row][col] * inv;
                a[row][col] = factor;
                for k in col + 1..N {
                    a[row][k] -= factor * a[col][k];
                }
            }
        }
        Some(Lu { lu: a, pivot })
    }

    fn solve(&self, b: &mut [f64; N]) {
        for col in 0..N {
            b.swap(col, self.pivot[col]);
        }
        for row in 0..N {
            for k in 0..row {
                b[row] -= self.lu[row][k] * b[k];
            }
        }
        for row in (0..N).rev() {
            for k in row + 1..N {
                b[row] -= self.lu[row][k] * b[k];
            }
            b[row] /= self.lu[row][row];
        }
    }
}

//! Linearly implicit one-step integrators with embedded error control: RODAS5P
//! (Steinebach 2023; 8 stages, order 5(4)) at tight tolerances and ROS3P (3 stages,
//! order 3(2)) at loose ones ([`Method::for_tolerance`]); RODAS4, RODAS5, RODAS3 and
//! ROS34PW2 stay selectable for comparison (`cargo bench --bench methods`).
//!
//! It is one-step: everything it carries between calls is (t, y, h) in
//! [`IntegratorState`], so a saved state continues bit-identically.
//! See docs/integrator.md for why this is written here rather than taken from a crate,
//! and for the measured error and cost of each method.

use serde::{Deserialize, Serialize};
use std::fmt;

/// An autonomous ODE system y' = f(y) with its Jacobian.
pub trait OdeSystem<const N: usize> {
    /// A number of leading states whose rates depend on no later state (the Jacobian is
    /// block lower triangular): the LU then factors the two diagonal blocks alone. 0: dense.
    const DECOUPLED_LEAD: usize = 0;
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

/// Work counters, accumulated over calls. `rhs_evals` counts every evaluation of f,
/// including the one `rhs_and_jacobian` makes with each Jacobian.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    pub rhs_evals: u64,
    pub jac_evals: u64,
    pub accepted: u64,
    pub rejected: u64,
    /// LU factorisations of the iteration matrix, one per attempted step (a singular one included).
    #[serde(default)]
    pub factorizations: u64,
    /// Forward and back substitutions with a factorisation, one per stage.
    #[serde(default)]
    pub solves: u64,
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

/// A Rosenbrock method in the transformed form of Hairer & Wanner (IV.7.25), which
/// needs no products with J: stage i solves
/// (I/(h·gamma) − J) U_i = f(y + Σ_j a_ij U_j) + Σ_j (c_ij/h) U_j,
/// then y1 = y + Σ m_i U_i and Σ e_i U_i estimates the local error.
/// Q is the order of the error estimate's leading term (embedded order + 1), part of
/// the type so that the step-size controller's root and thresholds are constants.
struct Tableau<const S: usize, const Q: u8> {
    gamma: f64,
    a: [[f64; S]; S],
    c: [[f64; S]; S],
    m: [f64; S],
    e: [f64; S],
    /// False where stage i has stage i-1's argument (a rows equal) and reuses its f.
    new_f: [bool; S],
}

/// RODAS4 (coefficients of `rodas.f`): L-stable, stiffly accurate, y1 = Y_6 + U_6, error U_6.
const RODAS4: Tableau<6, 4> = Tableau {
    gamma: 0.25,
    a: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0, 0.0],
        [3.314825187068521, 2.896124015972201, 0.9986419139977817, 0.0, 0.0, 0.0],
        [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 0.0, 0.0],
        [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 1.0, 0.0],
    ],
    c: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-5.6688, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0, 0.0],
        [-0.1073529058151375, -9.594562251023355, -20.47028614809616, 0.0, 0.0, 0.0],
        [7.496443313967647, -10.24680431464352, -33.99990352819905, 11.7089089320616, 0.0, 0.0],
        [8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136, -6.058818238834054, 0.0],
    ],
    m: [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    new_f: [true; 6],
};

/// RODAS5 (G. A. Di Marzo, master's thesis, Univ. Geneva 1993): order 5(4), 8 stages,
/// L-stable, stiffly accurate: stages 7 and 8 sit at Y_6 + U_6 and Y_7 + U_7, y1 = Y_8 + U_8,
/// error U_8.
const RODAS5: Tableau<8, 5> = Tableau {
    gamma: 0.19,
    a: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.040894194418781, 1.041747909077569, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2.576417536461461, 1.62208306077664, -0.9089668560264532, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2.760842080225597, 1.446624659844071, -0.3036980084553738, 0.2877498600325443, 0.0, 0.0, 0.0, 0.0],
        [-14.09640773051259, 6.925207756232704, -41.47510893210728, 2.343771018586405, 24.13215229196062, 0.0, 0.0, 0.0],
        [-14.09640773051259, 6.925207756232704, -41.47510893210728, 2.343771018586405, 24.13215229196062, 1.0, 0.0, 0.0],
        [-14.09640773051259, 6.925207756232704, -41.47510893210728, 2.343771018586405, 24.13215229196062, 1.0, 1.0, 0.0],
    ],
    c: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-10.31323885133993, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-21.04823117650003, -7.234992135176716, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [32.22751541853323, -4.943732386540191, 19.44922031041879, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-20.69865579590063, -8.816374604402768, 1.260436877740897, -0.7495647613787146, 0.0, 0.0, 0.0, 0.0],
        [-46.22004352711257, -17.49534862857472, -289.6389582892057, 93.60855400400906, 318.3822534212147, 0.0, 0.0, 0.0],
        [34.20013733472935, -14.1553540271769, 57.823356409884, 25.83362985412365, 1.408950972071624, -6.551835421242162, 0.0, 0.0],
        [42.57076742291101, -13.80770672017997, 93.98938432427124, 18.77919633714503, -31.5835918722337, -6.685968952921985, -5.810979938412932, 0.0],
    ],
    m: [-14.09640773051259, 6.925207756232704, -41.47510893210728, 2.343771018586405, 24.13215229196062, 1.0, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    new_f: [true; 8],
};

/// RODAS5P (G. Steinebach, BIT Numer. Math. 63, 2023): RODAS5's structure with coefficients
/// chosen for a smaller error and better accuracy on Prothero-Robinson problems.
const RODAS5P: Tableau<8, 5> = Tableau {
    gamma: 0.21193756319429014,
    a: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2.849394379747939, 0.45842242204463923, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-6.954028509809101, 2.489845061869568, -10.358996098473584, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641, 0.0, 0.0, 0.0, 0.0],
        [-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946, 0.0, 0.0, 0.0],
        [-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946, 1.0, 0.0, 0.0],
        [-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946, 1.0, 1.0, 0.0],
    ],
    c: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-14.155112264123755, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-17.97296035885952, -2.859693295451294, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [147.12150275711716, -1.41221402718213, 71.68940251302358, 0.0, 0.0, 0.0, 0.0, 0.0],
        [165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306, 0.0, 0.0, 0.0, 0.0],
        [24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125, -0.6610691825249471, 0.0, 0.0, 0.0],
        [30.91273214028599, -3.1208243349937974, 77.79954646070892, 34.28646028294783, -19.097331116725623, -28.087943162872662, 0.0, 0.0],
        [37.80277123390563, -3.2571969029072276, 112.26918849496327, 66.9347231244047, -40.06618937091002, -54.66780262877968, -9.48861652309627, 0.0],
    ],
    m: [-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946, 1.0, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    new_f: [true; 8],
};

/// RODAS3 (Sandu et al., Atmos. Environ. 31, 1997): order 3(2), L-stable, stiffly
/// accurate; stage 2 sits at y (a_21 = 0), so 3 evaluations of f for 4 stages.
const RODAS3: Tableau<4, 3> = Tableau {
    gamma: 0.5,
    a: [[0.0; 4], [0.0, 0.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0], [2.0, 0.0, 1.0, 0.0]],
    c: [[0.0; 4], [4.0, 0.0, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0], [1.0, -1.0, -8.0 / 3.0, 0.0]],
    m: [2.0, 0.0, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 1.0],
    new_f: [true, false, true, true],
};

/// ROS3P (Lang & Verwer, BIT 41, 2001): order 3(2), A-stable but not L-stable
/// (R(∞) = −0.73); stage 3 shares stage 2's argument, so 2 evaluations of f.
/// Transformed by scripts/rosenbrock-coefficients.
const ROS3P: Tableau<3, 3> = Tableau {
    gamma: 7.88675134594812866e-1,
    a: [[0.0; 3], [1.26794919243112281, 0.0, 0.0], [1.26794919243112281, 0.0, 0.0]],
    c: [[0.0; 3], [-1.60769515458673617, 0.0, 0.0], [-3.46410161513775439, -1.73205080756887719, 0.0]],
    m: [2.0, 5.77350269189625731e-1, 4.22649730810374213e-1],
    e: [-1.13248654051871178e-1, -4.22649730810374213e-1, 0.0],
    new_f: [true, true, false],
};

/// ROS34PW2 (Rang & Angermann, BIT 45, 2005): a W-method of order 3(2), L-stable,
/// stiffly accurate, 4 evaluations of f. Transformed by scripts/rosenbrock-coefficients.
const ROS34PW2: Tableau<4, 3> = Tableau {
    gamma: 4.35866521508459004e-1,
    a: [
        [0.0; 4],
        [2.0, 0.0, 0.0, 0.0],
        [1.41921731745576474, -2.59232211672969726e-1, 0.0, 0.0],
        [4.18476048231916042, -2.85192017355495930e-1, 2.29428036027904181, 0.0],
    ],
    c: [
        [0.0; 4],
        [-4.58856072055808362, 0.0, 0.0, 0.0],
        [-4.18476048231916042, 2.85192017355495930e-1, 0.0, 0.0],
        [-6.36817920012835792, -6.79562094446683584, 2.87009860433105590, 0.0],
    ],
    m: [4.18476048231916042, -2.85192017355495875e-1, 2.29428036027904136, 1.0],
    e: [2.77749947647968121e-1, -1.40323989517599901, 1.77263012766755068, 0.5],
    new_f: [true; 4],
};

/// The integration methods; [`integrate_to`] picks one with [`Method::for_tolerance`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Rodas5,
    Rodas5p,
    Rodas4,
    Rodas3,
    Ros3p,
    Ros34pw2,
}

/// From this relative tolerance up, ROS3P replaces RODAS5P: at 1e-6 it takes as few steps
/// (one per 1 ms interval) with a quarter of the f evaluations, and stays far inside the
/// spec's bounds. Below, its error no longer falls with the tolerance (its estimate misses
/// the error of the stiff components), so RODAS5P takes over: its fifth order keeps 1 ms
/// steps at 1e-8 where RODAS4's step is held to ~0.3 ms by the spool. Figures:
/// docs/integrator.md.
pub const LOOSE_RTOL: f64 = 1e-6;

impl Method {
    pub const ALL: [Method; 6] = [Method::Rodas5, Method::Rodas5p, Method::Rodas4, Method::Rodas3, Method::Ros3p, Method::Ros34pw2];

    pub fn for_tolerance(rtol: f64) -> Method {
        if rtol >= LOOSE_RTOL { Method::Ros3p } else { Method::Rodas5p }
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Rodas5 => "RODAS5",
            Method::Rodas5p => "RODAS5P",
            Method::Rodas4 => "RODAS4",
            Method::Rodas3 => "RODAS3",
            Method::Ros3p => "ROS3P",
            Method::Ros34pw2 => "ROS34PW2",
        }
    }
}

const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;
const SAFETY: f64 = 0.9;
const MAX_STEPS_PER_CALL: usize = 1_000_000;

/// Advances `state` to exactly `t_end` with the method for `tol.rtol`. On error,
/// `state` is left at the last accepted point, which is always finite.
pub fn integrate_to<const N: usize, S: OdeSystem<N>>(
    system: &S,
    state: &mut IntegratorState<N>,
    t_end: f64,
    tol: &Tolerances<N>,
    stats: &mut Stats,
) -> Result<(), IntegrationError> {
    integrate_with(Method::for_tolerance(tol.rtol), system, state, t_end, tol, stats)
}

/// [`integrate_to`] with a given method.
pub fn integrate_with<const N: usize, S: OdeSystem<N>>(
    method: Method,
    system: &S,
    state: &mut IntegratorState<N>,
    t_end: f64,
    tol: &Tolerances<N>,
    stats: &mut Stats,
) -> Result<(), IntegrationError> {
    match method {
        Method::Rodas5 => run(&RODAS5, system, state, t_end, tol, stats),
        Method::Rodas5p => run(&RODAS5P, system, state, t_end, tol, stats),
        Method::Rodas4 => run(&RODAS4, system, state, t_end, tol, stats),
        Method::Rodas3 => run(&RODAS3, system, state, t_end, tol, stats),
        Method::Ros3p => run(&ROS3P, system, state, t_end, tol, stats),
        Method::Ros34pw2 => run(&ROS34PW2, system, state, t_end, tol, stats),
    }
}

fn run<const N: usize, const K: usize, const Q: u8, S: OdeSystem<N>>(
    tab: &Tableau<K, Q>,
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

        let (y_new, err2) = step(tab, system, &state.y, h, tol, stats);
        let fac = step_factor::<Q>(err2);
        if err2 <= 1.0 {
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

/// The step-size factor SAFETY·err^(−1/q), clamped to [FAC_MIN, FAC_MAX], from the
/// squared error norm: the root is taken only where the clamp does not decide (at one
/// step per input interval most errors are far below 1), and then approximately.
fn step_factor<const Q: u8>(err2: f64) -> f64 {
    let k = 2 * Q as i32;
    if !(err2 < (SAFETY / FAC_MIN).powi(k)) {
        FAC_MIN // also for a non-finite error
    } else if err2 <= (SAFETY / FAC_MAX).powi(k) {
        FAC_MAX
    } else {
        (SAFETY * inverse_root(err2, k)).clamp(FAC_MIN, FAC_MAX)
    }
}

/// x^(−1/k) for a positive finite x, to 0.6 % for k <= 10 and monotone in x: a float's
/// bits read as an integer are nearly its scaled logarithm, so one integer division
/// gives the power to 3 %, and one Newton step (no division) the rest. A step-size
/// controller needs no more; libm's cbrt or pow cost as much as a stage solve.
#[inline(always)]
fn inverse_root(x: f64, k: i32) -> f64 {
    // (1 + 1/k)·bits(1.0), shifted by 0.05 in the exponent to balance the error.
    let magic = ((1.0 + 1.0 / k as f64) * (1023.0 - 0.05) * (1u64 << 52) as f64) as u64;
    let y = f64::from_bits(magic - x.to_bits() / k as u64);
    y * ((k + 1) as f64 - x * y.powi(k)) / k as f64
}

/// One step of size h; returns the new state and the square of its scaled error norm
/// (infinite if anything became non-finite; the controller needs no square root). The tableau is a constant, so after inlining the
/// zero coefficients drop out of the stage sums.
#[inline(always)]
fn step<const N: usize, const K: usize, const Q: u8, S: OdeSystem<N>>(
    tab: &Tableau<K, Q>,
    system: &S,
    y: &[f64; N],
    h: f64,
    tol: &Tolerances<N>,
    stats: &mut Stats,
) -> ([f64; N], f64) {
    let (mut f, jac) = system.rhs_and_jacobian(y);
    stats.rhs_evals += 1;
    stats.jac_evals += 1;
    stats.factorizations += 1;
    let Some(lu) = Lu::iteration_matrix(&jac, 1.0 / (h * tab.gamma), S::DECOUPLED_LEAD) else {
        return (*y, f64::INFINITY);
    };

    let inv_h = 1.0 / h;
    let mut u = [[0.0; N]; K];
    for stage in 0..K {
        if stage > 0 && tab.new_f[stage] {
            let mut y_stage = *y;
            for (&a, uj) in tab.a[stage].iter().zip(&u).take(stage) {
                if a != 0.0 {
                    for i in 0..N {
                        y_stage[i] += a * uj[i];
                    }
                }
            }
            f = system.rhs(&y_stage);
            stats.rhs_evals += 1;
        }
        let mut b = f;
        for (&c, uj) in tab.c[stage].iter().zip(&u).take(stage) {
            if c != 0.0 {
                let c = c * inv_h;
                for i in 0..N {
                    b[i] += c * uj[i];
                }
            }
        }
        u[stage] = lu.solve(&b, S::DECOUPLED_LEAD);
        stats.solves += 1;
    }

    let mut y_new = *y;
    let mut e = [0.0; N];
    for ((&m, &ek), uk) in tab.m.iter().zip(&tab.e).zip(&u) {
        for i in 0..N {
            if m != 0.0 {
                y_new[i] += m * uk[i];
            }
            if ek != 0.0 {
                e[i] += ek * uk[i];
            }
        }
    }
    let mut sum = 0.0;
    for i in 0..N {
        let scale = tol.atol[i] + tol.rtol * y[i].abs().max(y_new[i].abs());
        let r = e[i] / scale;
        sum += r * r;
    }
    let err2 = sum / N as f64;
    let mut finite = err2.is_finite();
    for v in y_new {
        finite &= v.is_finite();
    }
    if finite { (y_new, err2) } else { (*y, f64::INFINITY) }
}

/// LU factorisation P·A = L·U with partial pivoting, on the stack, of a matrix whose
/// first `split` rows are zero right of column `split` (0: dense). The two diagonal
/// blocks are factored alone (pivoting inside each), the block below them is kept as it
/// is, and a solve is a block forward substitution: for the flow joint a 2x2 and a 4x4
/// LU instead of a 6x6. nalgebra's LU needs typenum bounds that do not compose with a
/// const-generic N, and the system is tiny (6 to 10 states), so this is the simpler tool
/// here. It keeps the reciprocals of U's diagonal and the row permutation as a gather,
/// so a solve has no division and no serial chain of swaps. Every loop runs 0..N with
/// its range as a condition: with N and `split` constants the compiler unrolls them
/// all and keeps the solution in registers.
struct Lu<const N: usize> {
    /// In each diagonal block L below the diagonal and U divided by its diagonal above it
    /// (both unit diagonals implied); below the blocks the matrix's own entries; rows in
    /// pivoted order.
    lu: [[f64; N]; N],
    inv_diag: [f64; N],
    /// Row i of P·A is row perm[i] of A (a row stays inside its block).
    perm: [usize; N],
}

/// The end of the diagonal block holding row or column `i`.
#[inline(always)]
fn block_end<const N: usize>(i: usize, split: usize) -> usize {
    if i < split { split } else { N }
}

impl<const N: usize> Lu<N> {
    /// Factors I·d − J, written straight into the factorisation's storage.
    /// `None` if a pivot is zero or not finite.
    #[inline(always)]
    fn iteration_matrix(jac: &[[f64; N]; N], d: f64, split: usize) -> Option<Self> {
        // Plain loops, not array::from_fn: its closures are not always inlined, and a call
        // per element costs as much as the factorisation (it depends on the codegen units).
        let mut lu = Lu { lu: [[0.0; N]; N], inv_diag: [0.0; N], perm: [0; N] };
        for i in 0..N {
            for j in 0..N {
                lu.lu[i][j] = -jac[i][j];
            }
            lu.lu[i][i] += d;
            lu.perm[i] = i;
        }
        debug_assert!(
            lu.lu[..split].iter().all(|row| row[split..].iter().all(|&v| v == 0.0)),
            "the Jacobian's first {split} rows depend on later states"
        );
        lu.factor(split).then_some(lu)
    }

    #[inline(always)]
    fn factor(&mut self, split: usize) -> bool {
        let a = &mut self.lu;
        for col in 0..N {
            let end = block_end::<N>(col, split);
            let mut p = col;
            let mut best = a[col][col].abs();
            for row in 0..N {
                if row > col && row < end && a[row][col].abs() > best {
                    best = a[row][col].abs();
                    p = row;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            // Swapping a row with itself still costs a round trip through memory.
            if p != col {
                a.swap(col, p);
                self.perm.swap(col, p);
            }
            let inv = 1.0 / a[col][col];
            self.inv_diag[col] = inv;
            let pivot_row = a[col];
            for row in 0..N {
                // Jacobians are sparse: most multipliers are zero.
                if row > col && row < end && a[row][col] != 0.0 {
                    let factor = a[row][col] * inv;
                    a[row][col] = factor;
                    for k in 0..N {
                        if k > col && k < end {
                            a[row][k] -= factor * pivot_row[k];
                        }
                    }
                }
            }
            // U's row scaled to a unit diagonal: the back substitution then multiplies
            // by the reciprocal before its chain of dependent updates, not inside it.
            for k in 0..N {
                if k > col && k < end {
                    a[col][k] *= inv;
                }
            }
        }
        true
    }

    #[inline(always)]
    fn solve(&self, b: &[f64; N], split: usize) -> [f64; N] {
        let mut x = [0.0; N];
        for i in 0..N {
            x[i] = b[self.perm[i]];
        }
        for block in [0..split, split..N] {
            // Forward: the earlier block's solution, then L of this block.
            for row in 0..N {
                if block.contains(&row) {
                    let mut s = x[row];
                    for k in 0..N {
                        if k < row {
                            s -= self.lu[row][k] * x[k];
                        }
                    }
                    x[row] = s;
                }
            }
            // Backward, the latest solved component last: the sum over the others
            // does not wait for it.
            for row in (0..N).rev() {
                if block.contains(&row) {
                    let mut s = x[row] * self.inv_diag[row];
                    for k in (0..N).rev() {
                        if k > row && k < block.end {
                            s -= self.lu[row][k] * x[k];
                        }
                    }
                    x[row] = s;
                }
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stiff nonlinear test problem (Robertson-like scaling kept mild so every method converges).
    struct Stiff;
    impl OdeSystem<3> for Stiff {
        fn rhs(&self, y: &[f64; 3]) -> [f64; 3] {
            [-0.04 * y[0] + 10.0 * y[1] * y[2], 0.04 * y[0] - 10.0 * y[1] * y[2] - 300.0 * y[1] * y[1], 300.0 * y[1] * y[1]]
        }
        fn jacobian(&self, y: &[f64; 3]) -> [[f64; 3]; 3] {
            [
                [-0.04, 10.0 * y[2], 10.0 * y[1]],
                [0.04, -10.0 * y[2] - 600.0 * y[1], -10.0 * y[1]],
                [0.0, 600.0 * y[1], 0.0],
            ]
        }
    }

    /// Fixed steps of h (tolerances so loose that no step is rejected) from 0 to 1.
    fn fixed_steps(method: Method, h: f64) -> ([f64; 3], Stats) {
        let mut stats = Stats::default();
        let mut state = IntegratorState { t: 0.0, y: [1.0, 0.0, 0.0], h };
        let tol = Tolerances { rtol: 0.5, atol: [1e3; 3] };
        let n = (1.0 / h).round() as usize;
        for k in 1..=n {
            state.h = h;
            integrate_with(method, &Stiff, &mut state, k as f64 * h, &tol, &mut stats).unwrap();
        }
        (state.y, stats)
    }

    #[test]
    fn each_method_converges_at_its_order() {
        let (reference, _) = fixed_steps(Method::Rodas4, 1.0 / 4096.0);
        for (method, order) in [(Method::Rodas5, 5.0), (Method::Rodas5p, 5.0), (Method::Rodas4, 4.0), (Method::Rodas3, 3.0), (Method::Ros3p, 3.0), (Method::Ros34pw2, 3.0)] {
            let err = |h: f64| {
                let (y, _) = fixed_steps(method, h);
                y.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
            };
            let observed = (err(1.0 / 32.0) / err(1.0 / 64.0)).log2();
            assert!((observed - order).abs() < 0.4, "{}: observed order {observed:.2}, expected {order}", method.name());
        }
    }

    #[test]
    fn counters_follow_the_stages() {
        for (method, stages, evals) in [(Method::Rodas5, 8, 8), (Method::Rodas5p, 8, 8), (Method::Rodas4, 6, 6), (Method::Rodas3, 4, 3), (Method::Ros3p, 3, 2), (Method::Ros34pw2, 4, 4)] {
            let (_, s) = fixed_steps(method, 1.0 / 16.0);
            let steps = s.accepted + s.rejected;
            assert_eq!((s.accepted, s.rejected), (16, 0), "{}", method.name());
            assert_eq!(s.jac_evals, steps);
            assert_eq!(s.factorizations, steps);
            assert_eq!(s.solves, stages * steps, "{}", method.name());
            assert_eq!(s.rhs_evals, evals * steps, "{}", method.name());
        }
    }

    #[test]
    fn step_factor_is_the_clamped_root() {
        fn check<const Q: u8>() {
            let q = Q as f64;
            let mut last = FAC_MAX;
            for j in 0..=20_000 {
                let err = 10f64.powf(-6.0 + 9.0 * j as f64 / 20_000.0);
                let exact = (SAFETY / err.powf(1.0 / q)).clamp(FAC_MIN, FAC_MAX);
                let fac = step_factor::<Q>(err * err);
                assert!((fac / exact - 1.0).abs() < 6e-3, "q {q}, err {err}: {fac} vs {exact}");
                assert!(fac <= last, "q {q}, err {err}: the factor grows with the error");
                last = fac;
            }
            for err2 in [0.0, 1e-300] {
                assert_eq!(step_factor::<Q>(err2), FAC_MAX);
            }
            for err2 in [1e300, f64::INFINITY, f64::NAN] {
                assert_eq!(step_factor::<Q>(err2), FAC_MIN);
            }
        }
        check::<3>();
        check::<4>();
        check::<5>();
    }

    #[test]
    fn stats_without_the_new_counters_still_read() {
        let old = r#"{"rhs_evals":12,"jac_evals":2,"accepted":2,"rejected":0}"#;
        let s: Stats = serde_json::from_str(old).unwrap();
        assert_eq!(s, Stats { rhs_evals: 12, jac_evals: 2, accepted: 2, rejected: 0, factorizations: 0, solves: 0 });
    }

    #[test]
    fn lu_solves_with_pivoting() {
        // The first pivot is 0: a row exchange is needed from the start.
        let a = [[0.0, 2.0, 1.0, 0.5], [1.0, 1.0, 0.0, 3.0], [4.0, -1.0, 2.0, 0.0], [-2.0, 0.5, 5.0, 1.0]];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b: [f64; 4] = std::array::from_fn(|i| (0..4).map(|j| a[i][j] * x[j]).sum());
        // I·0 − (−A) = A
        let lu = |a: [[f64; 4]; 4]| Lu::iteration_matrix(&a.map(|r| r.map(|v| -v)), 0.0, 0);
        let solved = lu(a).unwrap().solve(&b, 0);
        for (s, e) in solved.iter().zip(&x) {
            assert!((s - e).abs() < 1e-14, "{solved:?}");
        }
        let singular = [[1.0, 2.0, 0.0, 0.0], [2.0, 4.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        assert!(lu(singular).is_none());
    }

    #[test]
    fn block_lu_solves_like_the_dense_one() {
        // Blocks [0, 2) and [2, 5), each needing a row exchange, coupled below the diagonal.
        let a = [
            [0.5, 3.0, 0.0, 0.0, 0.0],
            [4.0, 1.0, 0.0, 0.0, 0.0],
            [2.0, 0.0, 0.1, 1.0, 2.0],
            [0.0, -1.0, 5.0, 0.0, 1.0],
            [1.5, 0.0, 0.0, 2.0, -3.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0, -0.25];
        let b: [f64; 5] = std::array::from_fn(|i| (0..5).map(|j| a[i][j] * x[j]).sum());
        let lu = |split| Lu::iteration_matrix(&a.map(|r| r.map(|v| -v)), 0.0, split).unwrap().solve(&b, split);
        let (dense, block) = (lu(0), lu(2));
        for i in 0..5 {
            assert!((dense[i] - x[i]).abs() < 1e-14 && (block[i] - x[i]).abs() < 1e-14, "{dense:?} {block:?}");
        }
        let mut singular = a;
        singular[1] = [1.0, 6.0, 0.0, 0.0, 0.0];
        assert!(Lu::iteration_matrix(&singular.map(|r| r.map(|v| -v)), 0.0, 2).is_none());
    }
}

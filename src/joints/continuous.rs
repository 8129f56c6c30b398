//! A joint as a continuous-time system for a solver outside it (FMI Model Exchange): one
//! fixed state vector per FMU whatever the configuration (a state the running assembly does
//! not have keeps its value and has derivative 0), the right-hand side with its Jacobian with
//! respect to the states and the inputs, the states' nominals, and as event indicators what
//! the co-simulation integrator handles inside a step: the cavitation floors (with a latch
//! and hysteresis) and the end stops.

use super::{Assembly, Joint};

/// Most inputs an assembly reads (the rotary joints': u, tau_ext, p_S, p_T, i).
pub const MAX_INPUTS: usize = 5;
/// Most states of an FMU's vector (the rotary FMU's 13).
pub const MAX_STATES: usize = 13;

/// How far above the vapour pressure a chamber that reached the floor must rise before it
/// counts as filled again, relative to the vapour pressure: without it the indicator would
/// sit at 0 after the clamp and every solver step could cross it.
pub const FLOOR_HYSTERESIS: f64 = 1e-2;

/// An FMU's continuous states by name (every configuration's) and which of them are chamber
/// pressures with a cavitation floor; the event indicators are one per floor (in this order),
/// then the lower and the upper end stop.
pub struct Layout {
    /// The assemblies' names of the states.
    pub states: &'static [&'static str],
    /// Their FMU variables' names (without quotes or primes) and units.
    pub variables: &'static [(&'static str, &'static str)],
    /// Indices into `states`.
    pub floors: &'static [usize],
}

impl Layout {
    pub fn indicators(&self) -> usize {
        self.floors.len() + 2
    }
}

/// An assembly as a continuous-time system: how its states sit in its FMU's vector, its
/// inputs as numbers, and the partial derivatives an importer's solver needs.
pub trait Continuous<const N: usize>: Assembly<N> {
    /// The FMU's layout and where each of the assembly's states sits in it.
    const LAYOUT: &'static Layout;
    const SLOTS: [usize; N];
    /// The inputs the right-hand side reads, in the order of their FMU variables; the
    /// motion inputs (position, velocity) follow them in the FMU.
    const INPUTS: &'static [&'static str];
    /// How many motion inputs follow: 2 (position, velocity) for a joint with motion
    /// coupling, 0 for one without.
    const MOTION_INPUTS: usize = 2;
    /// The chamber pressures with a cavitation floor (the states `project` floors).
    const FLOORS: &'static [usize];

    fn input_values(inputs: &Self::Inputs) -> [f64; MAX_INPUTS];
    fn with_input_values(inputs: &Self::Inputs, values: &[f64; MAX_INPUTS]) -> Self::Inputs;
    /// Typical magnitudes of the states from the parameters (and the supply): the importer
    /// scales its absolute tolerances by them.
    fn nominals(params: &Self::Params, inputs: &Self::Inputs) -> [f64; N];
    fn vapour_pressure(params: &Self::Params) -> f64;
    /// Where the end stops engage, (lower, upper), in the position state's unit.
    fn stops(params: &Self::Params) -> (f64, f64);
    /// The open interval of the position where both chamber volumes are positive.
    fn position_limits(params: &Self::Params) -> (f64, f64);

    /// df/dy: the assembly's own Jacobian.
    fn state_jacobian(prepared: &Self::Prepared<'_>, y: &[f64; N]) -> [[f64; N]; N] {
        Self::rhs_and_jacobian_prepared(prepared, y).1
    }

    /// df/du, columns in [`Continuous::INPUTS`] order: central differences unless the
    /// assembly has it analytically.
    fn input_jacobian(params: &Self::Params, inputs: &Self::Inputs, y: &[f64; N]) -> [[f64; MAX_INPUTS]; N] {
        let mut jac = [[0.0; MAX_INPUTS]; N];
        let u = Self::input_values(inputs);
        for j in 0..Self::INPUTS.len() {
            let h = 1e-6 * u[j].abs().max(1.0);
            let at = |value: f64| {
                let mut shifted = u;
                shifted[j] = value;
                Self::rhs(params, &Self::with_input_values(inputs, &shifted), y)
            };
            let (plus, minus) = (at(u[j] + h), at(u[j] - h));
            for i in 0..N {
                jac[i][j] = (plus[i] - minus[i]) / (2.0 * h);
            }
        }
        jac
    }
}

/// Why the right-hand side cannot be evaluated at a state (an importer's solver then
/// retries with a shorter step: fmi2Discard).
#[derive(Debug, Clone, PartialEq)]
pub struct NotEvaluable(pub String);

/// What the FMI layer needs of a running joint as a continuous-time system, in its FMU's
/// layout: vectors of `layout.states.len()` states, the Jacobian row-major over the states
/// then the inputs (the assembly's, then the motion inputs).
pub trait ContinuousJoint {
    fn layout(&self) -> &'static Layout;
    /// Inputs of the FMU's Jacobian columns after the states (motion inputs included).
    fn input_count(&self) -> usize;
    fn set_time(&mut self, t: f64);
    /// Writes the joint's states into their slots of `x`; the other slots are left as they are.
    fn get_states(&self, x: &mut [f64]);
    fn set_states(&mut self, x: &[f64]);
    /// dx/dt in every slot (0 in the slots the joint does not have, and for the position
    /// and velocity under imposed motion).
    fn derivatives(&self, dx: &mut [f64]) -> Result<(), NotEvaluable>;
    /// d(dx/dt)/d(x, u): `jac` has `n * (n + input_count)` entries, row i for dx_i/dt.
    fn jacobian(&self, jac: &mut [f64]) -> Result<(), NotEvaluable>;
    fn nominals(&self, out: &mut [f64]);
    /// One residual per floor of the layout (latched: its chamber reached the floor and must
    /// rise by the hysteresis), then the end stops; a residual changes sign at the event.
    fn event_indicators(&self, latches: u32, z: &mut [f64]);
    /// At an event: a chamber below its floor is clamped onto it and latched, a latched one
    /// risen past the hysteresis is released. True when a state changed.
    fn update_at_event(&mut self, latches: &mut u32) -> bool;
}

/// A running joint of an FMU as a continuous-time system, whichever assembly runs: the
/// FMU's layout and inputs (known without a running joint, for its modelDescription), and
/// the running assembly's view.
pub trait AsContinuous {
    const LAYOUT: &'static Layout;
    /// The FMU's inputs in the Jacobian's columns after the states: the assembly's, then
    /// the motion inputs (position, velocity).
    const INPUTS: &'static [&'static str];
    fn continuous(&self) -> &dyn ContinuousJoint;
    fn continuous_mut(&mut self) -> &mut dyn ContinuousJoint;
    /// A running joint of every configuration (valve, pilot stage, coupling) at its start.
    fn configurations() -> Vec<Self>
    where
        Self: Sized;
}

/// For each state of `J`'s layout, the columns (states, then inputs) its derivative depends
/// on in some configuration: the union of the Jacobians' non-zeros at `samples` random states
/// per configuration about the start, each state within its nominal (past the stops and
/// the spool's travel included).
pub fn dependencies<J: AsContinuous>(samples: usize) -> Vec<Vec<usize>> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(27);
    let n = J::LAYOUT.states.len();
    let width = n + J::INPUTS.len();
    let mut depends = vec![vec![false; width]; n];
    let (mut x0, mut x, mut nominals, mut jac) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n * width]);
    for mut joint in J::configurations() {
        let joint = joint.continuous_mut();
        joint.get_states(&mut x0);
        joint.nominals(&mut nominals);
        for _ in 0..samples {
            for i in 0..n {
                x[i] = x0[i] + nominals[i] * rng.random_range(-1.2..1.2);
            }
            joint.set_states(&x);
            if joint.jacobian(&mut jac).is_err() {
                continue;
            }
            for (k, entry) in jac.iter().enumerate() {
                if *entry != 0.0 {
                    depends[k / width][k % width] = true;
                }
            }
        }
    }
    depends.iter().map(|row| (0..width).filter(|&c| row[c]).collect()).collect()
}

impl<A: Continuous<N>, const N: usize> Joint<A, N> {
    /// The state the right-hand side sees: under imposed motion, the position and velocity
    /// are the inputs.
    fn evaluated_state(&self) -> [f64; N] {
        let mut y = self.state.y;
        if let Some(m) = self.motion {
            y[A::POSITION] = m.position;
            y[A::VELOCITY] = m.velocity;
        }
        y
    }

    fn check_evaluable(&self, y: &[f64; N]) -> Result<(), NotEvaluable> {
        let (lo, hi) = A::position_limits(&self.params);
        let position = y[A::POSITION];
        if !(position > lo && position < hi) {
            return Err(NotEvaluable(format!(
                "{} = {position} is outside ({lo}, {hi}), where a chamber volume vanishes",
                A::STATE_NAMES[A::POSITION]
            )));
        }
        if let Some(k) = y.iter().position(|v| !v.is_finite()) {
            return Err(NotEvaluable(format!("state {} = {} is not finite", A::STATE_NAMES[k], y[k])));
        }
        Ok(())
    }

    /// The indicator of floor `k` of the layout, for the state `i` it floors.
    fn floor_indicator(&self, i: usize, latched: bool) -> f64 {
        let p_vap = A::vapour_pressure(&self.params);
        let margin = if latched { FLOOR_HYSTERESIS * p_vap } else { 0.0 };
        self.state.y[i] - p_vap - margin
    }

    /// The layout's floor index of the assembly's state `i`.
    fn floor_of(i: usize) -> usize {
        A::LAYOUT.floors.iter().position(|&slot| slot == A::SLOTS[i]).expect("every floored state is a floor of the layout")
    }
}

impl<A: Continuous<N>, const N: usize> ContinuousJoint for Joint<A, N> {
    fn layout(&self) -> &'static Layout {
        A::LAYOUT
    }

    fn input_count(&self) -> usize {
        A::INPUTS.len() + A::MOTION_INPUTS
    }

    fn set_time(&mut self, t: f64) {
        self.state.t = t;
    }

    fn get_states(&self, x: &mut [f64]) {
        for (i, &slot) in A::SLOTS.iter().enumerate() {
            x[slot] = self.state.y[i];
        }
    }

    fn set_states(&mut self, x: &[f64]) {
        for (i, &slot) in A::SLOTS.iter().enumerate() {
            self.state.y[i] = x[slot];
        }
    }

    fn derivatives(&self, dx: &mut [f64]) -> Result<(), NotEvaluable> {
        let y = self.evaluated_state();
        self.check_evaluable(&y)?;
        let mut f = A::rhs(&self.params, &self.inputs, &y);
        if self.motion.is_some() {
            f[A::POSITION] = 0.0;
            f[A::VELOCITY] = 0.0;
        }
        dx.fill(0.0);
        for (i, &slot) in A::SLOTS.iter().enumerate() {
            dx[slot] = f[i];
        }
        Ok(())
    }

    fn jacobian(&self, jac: &mut [f64]) -> Result<(), NotEvaluable> {
        let y = self.evaluated_state();
        self.check_evaluable(&y)?;
        let n = A::LAYOUT.states.len();
        let width = n + self.input_count();
        let (dfdy, dfdu) = (A::state_jacobian(&A::prepare(&self.params, &self.inputs), &y), A::input_jacobian(&self.params, &self.inputs, &y));
        let motion_column = n + A::INPUTS.len();
        jac.fill(0.0);
        for i in 0..N {
            if self.motion.is_some() && (i == A::POSITION || i == A::VELOCITY) {
                continue;
            }
            let row = &mut jac[A::SLOTS[i] * width..][..width];
            for j in 0..N {
                // imposed motion: the position and velocity are the motion inputs
                let column = match self.motion {
                    Some(_) if j == A::POSITION => motion_column,
                    Some(_) if j == A::VELOCITY => motion_column + 1,
                    _ => A::SLOTS[j],
                };
                row[column] = dfdy[i][j];
            }
            row[n..n + A::INPUTS.len()].copy_from_slice(&dfdu[i][..A::INPUTS.len()]);
        }
        Ok(())
    }

    fn nominals(&self, out: &mut [f64]) {
        out.fill(1.0);
        for (i, nominal) in A::nominals(&self.params, &self.inputs).into_iter().enumerate() {
            out[A::SLOTS[i]] = nominal;
        }
    }

    fn event_indicators(&self, latches: u32, z: &mut [f64]) {
        // floors of other configurations: far from any event
        z.fill(1.0);
        for &i in A::FLOORS {
            let k = Self::floor_of(i);
            z[k] = self.floor_indicator(i, latches & (1 << k) != 0);
        }
        let (lower, upper) = A::stops(&self.params);
        let position = self.evaluated_state()[A::POSITION];
        let stops = A::LAYOUT.floors.len();
        z[stops] = position - lower;
        z[stops + 1] = upper - position;
    }

    fn update_at_event(&mut self, latches: &mut u32) -> bool {
        let p_vap = A::vapour_pressure(&self.params);
        let mut changed = false;
        for &i in A::FLOORS {
            let bit = 1 << Self::floor_of(i);
            let latched = *latches & bit != 0;
            if !latched && self.floor_indicator(i, false) <= 0.0 {
                changed |= self.state.y[i] != p_vap;
                self.state.y[i] = p_vap;
                *latches |= bit;
            } else if latched && self.floor_indicator(i, true) > 0.0 {
                *latches &= !bit;
            }
        }
        changed
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::joints::Motion;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The largest error of `joint`'s FMU Jacobian against central differences of its
    /// derivatives at `count` random states drawn by `draw` (in the FMU layout), each entry
    /// relative to its row's largest entry with the columns scaled by the states' nominals
    /// and the inputs' values.
    pub fn jacobian_error<A: Continuous<N> + Clone, const N: usize>(joint: &Joint<A, N>, count: usize, seed: u64, mut draw: impl FnMut(&mut ChaCha8Rng, &mut [f64])) -> f64 {
        let n = A::LAYOUT.states.len();
        let (inputs, width) = (A::INPUTS.len(), n + joint.input_count());
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (mut x, mut jac, mut plus, mut minus, mut nominals) = (vec![0.0; n], vec![0.0; n * width], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        joint.nominals(&mut nominals);
        let mut worst: f64 = 0.0;
        for _ in 0..count {
            let mut base = joint.clone();
            joint.get_states(&mut x);
            draw(&mut rng, &mut x);
            base.set_states(&x);
            base.jacobian(&mut jac).expect("evaluable");
            // inputs scaled by their value (the supply and tank pressures are some 1e5-1e7 Pa)
            let u = A::input_values(&base.inputs);
            let scale = |c: usize| if c < n { nominals[c] } else if c < n + inputs { u[c - n].abs().max(1.0) } else { 1.0 };
            for col in 0..width {
                let (mut jp, mut jm) = (base.clone(), base.clone());
                let h = if col < n {
                    let h = 1e-6 * x[col].abs().max(nominals[col]);
                    let (mut xp, mut xm) = (x.clone(), x.clone());
                    xp[col] += h;
                    xm[col] -= h;
                    jp.set_states(&xp);
                    jm.set_states(&xm);
                    h
                } else if col < n + inputs {
                    let h = 1e-6 * u[col - n].abs().max(1.0);
                    for (j, sign) in [(&mut jp, 1.0), (&mut jm, -1.0)] {
                        let mut shifted = u;
                        shifted[col - n] += sign * h;
                        j.inputs = A::with_input_values(&base.inputs, &shifted);
                    }
                    h
                } else {
                    let Some(m) = base.motion else { continue };
                    let h = 1e-6;
                    for (j, sign) in [(&mut jp, 1.0), (&mut jm, -1.0)] {
                        let mut shifted = m;
                        if col == n + inputs { shifted.position += sign * h } else { shifted.velocity += sign * h }
                        j.motion = Some(Motion { ..shifted });
                    }
                    h
                };
                jp.derivatives(&mut plus).expect("evaluable");
                jm.derivatives(&mut minus).expect("evaluable");
                for row in 0..n {
                    let size = (0..width).map(|c| (jac[row * width + c] * scale(c)).abs()).fold(0.0, f64::max);
                    if size == 0.0 {
                        assert_eq!(plus[row], minus[row], "row {row} ({}) has no entry but moves with column {col}", A::LAYOUT.states[row]);
                        continue;
                    }
                    let fd = (plus[row] - minus[row]) / (2.0 * h);
                    worst = worst.max((jac[row * width + col] - fd).abs() * scale(col) / size);
                }
            }
        }
        worst
    }

    fn slots_named<A: Continuous<N>, const N: usize>() {
        for i in 0..N {
            assert_eq!(A::LAYOUT.states[A::SLOTS[i]], A::STATE_NAMES[i]);
        }
        for &i in A::FLOORS {
            assert!(A::LAYOUT.floors.contains(&A::SLOTS[i]), "{} has a floor in the layout", A::STATE_NAMES[i]);
        }
    }

    #[test]
    fn every_state_sits_in_the_slot_of_its_name() {
        use crate::joints::pressure_rotary::PressureRotaryReduced;
        use crate::joints::{FlowRotary, LinearAssembly, PressureRotary};
        slots_named::<FlowRotary, { FlowRotary::N }>();
        slots_named::<PressureRotary, { PressureRotary::N }>();
        slots_named::<PressureRotaryReduced, { PressureRotaryReduced::N }>();
        slots_named::<LinearAssembly, { LinearAssembly::N }>();
    }

    /// A chamber below the floor is clamped and latched at the event; its indicator is then
    /// negative by the hysteresis, and it is released only once it has risen past it.
    #[test]
    fn the_floor_latches_with_hysteresis() {
        use crate::joints::rotary::{states, RotaryInitial, RotaryInputs};
        use crate::joints::FlowRotary;
        let (params, supply) = FlowRotary::preset("maestro_water").unwrap();
        let p_vap = params.fluid.p_vap;
        let mut j = crate::joints::FlowJoint::new(params, RotaryInputs::new(0.0, 0.0, supply), &RotaryInitial::default(), 1e-6, 0.0).unwrap();
        let layout = j.layout();
        let floor_a = layout.floors.iter().position(|&s| s == states::P_A).unwrap();
        let mut z = vec![0.0; layout.indicators()];
        let mut latches = 0;
        j.state.y[FlowRotary::P_A] = p_vap - 10.0;
        j.event_indicators(latches, &mut z);
        assert!(z[floor_a] < 0.0);
        assert!(j.update_at_event(&mut latches), "the clamp changes a state");
        assert_eq!((j.state.y[FlowRotary::P_A], latches), (p_vap, 1 << floor_a));
        j.event_indicators(latches, &mut z);
        assert_eq!(z[floor_a], -FLOOR_HYSTERESIS * p_vap);
        j.state.y[FlowRotary::P_A] = p_vap * (1.0 + 0.5 * FLOOR_HYSTERESIS);
        assert!(!j.update_at_event(&mut latches));
        assert_eq!(latches, 1 << floor_a, "still latched inside the hysteresis");
        j.state.y[FlowRotary::P_A] = p_vap * (1.0 + 2.0 * FLOOR_HYSTERESIS);
        assert!(!j.update_at_event(&mut latches));
        assert_eq!(latches, 0);
        // the end stops: positive inside the stroke, the floors of other valves far from 0
        j.event_indicators(latches, &mut z);
        assert!(z.iter().all(|&v| v > 0.0), "{z:?}");
    }
}

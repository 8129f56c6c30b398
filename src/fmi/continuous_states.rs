//! The continuous states of an FMU as Model Exchange sees them: their value references and
//! those of their derivatives. The states follow the running joint's layout
//! (`joints::continuous`), the same in every configuration.

/// First value reference of the states and of their derivatives, above every model's
/// parameter blocks.
pub const STATE_VR_BASE: u32 = 1000;
pub const DERIVATIVE_VR_BASE: u32 = 1100;

/// A Real value reference of a state (`Ok`) or a derivative (`Err`), by its index in the
/// layout of `n` states; None for any other reference.
pub fn continuous_variable(vr: u32, n: usize) -> Option<Result<usize, usize>> {
    let n = n as u32;
    if (STATE_VR_BASE..STATE_VR_BASE + n).contains(&vr) {
        Some(Ok((vr - STATE_VR_BASE) as usize))
    } else if (DERIVATIVE_VR_BASE..DERIVATIVE_VR_BASE + n).contains(&vr) {
        Some(Err((vr - DERIVATIVE_VR_BASE) as usize))
    } else {
        None
    }
}

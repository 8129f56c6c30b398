//! A hydraulic chamber: continuity with a moving volume, the bulk modulus law (entrained
//! air included) and the cavitation floor. Every assembly and the diagnosis's equation
//! residuals use this one statement of it.

crate::element_params! {
    /// The fluid's parameters (`fluid.*`).
    pub struct FluidParams = "fluid" {
        beta: "beta", "Pa", 1.5e9, [1e5, 1e12], fixed, "Effective bulk modulus of the fluid";
        p_vap: "p_vap", "Pa", 2.3e3, [1.0, 1e6], fixed, "Vapour pressure (cavitation floor)";
        alpha_air: "alpha_air", "1", 0.0, [0.0, 0.5], fixed, "Extension: entrained air volume fraction at 1 bar (0 = baseline)";
    }
}

/// Effective bulk modulus with entrained air, with d(beta_eff)/dp: a gas of volume fraction
/// alpha_air at 1 bar compressed adiabatically (n = 1.4: the pressure changes of a servo
/// joint are too fast for heat exchange), 1/beta_eff = 1/beta + alpha_air (1e5/p)^(1/n) / (n p).
/// Equal to beta when alpha_air = 0.
#[inline]
pub fn bulk_modulus(f: &FluidParams, pressure: f64) -> (f64, f64) {
    if f.alpha_air == 0.0 {
        return (f.beta, 0.0);
    }
    const P_ATM: f64 = 1e5;
    let pr = pressure.max(f.p_vap);
    const N: f64 = 1.4;
    let gas = f.alpha_air * (P_ATM / pr).powf(1.0 / N) / (N * pr);
    let compliance = 1.0 / f.beta + gas;
    let d_compliance = if pressure > f.p_vap { -(1.0 / N + 1.0) * gas / pr } else { 0.0 };
    (1.0 / compliance, -d_compliance / (compliance * compliance))
}

/// dp/dt of a chamber and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continuity {
    pub rate: f64,
    /// d(rate)/d(net inflow) = beta_eff / V (0 on the floor).
    pub d_inflow: f64,
    /// d(rate)/dp through the bulk modulus, at fixed inflow.
    pub d_pressure: f64,
    /// d(rate)/dV at fixed inflow.
    pub d_volume: f64,
}

/// Continuity dp/dt = beta_eff(p) / V * q_net, where `net_inflow` already holds the
/// volume change (-dV/dt). At or below the vapour pressure a chamber cannot fall further:
/// the rate and its derivatives are 0 there.
#[inline(always)]
pub fn continuity(f: &FluidParams, pressure: f64, volume: f64, net_inflow: f64) -> Continuity {
    let (beta, dbeta) = bulk_modulus(f, pressure);
    let rate = beta / volume * net_inflow;
    if pressure <= f.p_vap && rate < 0.0 {
        return Continuity { rate: 0.0, d_inflow: 0.0, d_pressure: 0.0, d_volume: 0.0 };
    }
    Continuity { rate, d_inflow: beta / volume, d_pressure: dbeta / volume * net_inflow, d_volume: -rate / volume }
}

/// Continuity as a residual from measured signals: the flow [m3/s] that the measured
/// pressure rate asks for beyond the model's rate, V / beta_eff * (dp/dt measured - model).
pub fn flow_residual(f: &FluidParams, pressure: f64, volume: f64, measured_rate: f64, model_rate: f64) -> f64 {
    volume / bulk_modulus(f, pressure).0 * (measured_rate - model_rate)
}

/// Keeps a chamber pressure on or above the floor after an integration step.
#[inline]
pub fn floor(f: &FluidParams, pressure: f64) -> f64 {
    pressure.max(f.p_vap)
}

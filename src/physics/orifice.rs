//! The orifice law of every metering land: turbulent above the transition pressure,
//! laminar below, joined by the C1 Lagrange blend of Conrad & Roli eq. 1.

/// g(dp) and dg/d(dp); the flow is `k * opening * g(dp)`.
#[inline]
pub fn orifice(dp: f64, p_tr: f64) -> (f64, f64) {
    let a = dp.abs();
    if a >= p_tr {
        let r = a.sqrt();
        (dp.signum() * r, 0.5 / r)
    } else {
        let k = 1.0 / (2.0 * p_tr * p_tr.sqrt());
        (dp * (3.0 * p_tr - a) * k, (3.0 * p_tr - 2.0 * a) * k)
    }
}

// The one list of model parameters. The crate (src/physics/params.rs) and build.rs
// each define their own `param_list!` macro and include this file, so value
// references, modelDescription.xml and the Rust accessors cannot drift apart.
//
// field: "fmi.name", "unit", maestro_water default, bound, tunable, "description";
// bound: Positive (> 0), NonNegative (>= 0), Finite.
param_list! {
    q_rated: "valve.Q_rated", "m3/s", 5.5e-3 / 60.0, Positive, false, "Rated flow of the servovalve at dp_rated (5.5 L/min)";
    dp_rated: "valve.dp_rated", "Pa", 70e5, Positive, false, "Rated pressure drop over both lands";
    f_n: "valve.f_n", "Hz", 80.0, Positive, false, "Spool natural frequency";
    zeta: "valve.zeta", "1", 0.7, Positive, false, "Spool damping ratio";
    x_leak: "valve.x_leak", "1", 0.025, NonNegative, false, "Leakage opening of every land, normalised";
    p_tr: "valve.p_tr", "Pa", 1e5, Positive, false, "Laminar/turbulent transition pressure of the orifice law";
    u_0: "valve.u_0", "1", 0.0, Finite, true, "Extension: valve null bias added to the command (0 = baseline)";
    x_d: "valve.x_d", "1", 0.0, NonNegative, false, "Extension: spool overlap dead band, normalised (0 = baseline)";
    d: "actuator.D", "m3/rad", 6.2e-5, Positive, false, "Vane displacement";
    theta_min: "actuator.theta_min", "rad", -2.35619449, Finite, false, "Lower end of stroke";
    theta_max: "actuator.theta_max", "rad", 2.35619449, Finite, false, "Upper end of stroke";
    v_0: "actuator.V_0", "m3", 3.0e-5, Positive, false, "Dead volume per chamber";
    c_l: "actuator.C_L", "m3/(s.Pa)", 5.0e-13, NonNegative, false, "Cross-vane laminar leakage coefficient";
    beta: "fluid.beta", "Pa", 1.5e9, Positive, false, "Effective bulk modulus of the fluid";
    p_vap: "fluid.p_vap", "Pa", 2.3e3, Positive, false, "Vapour pressure (cavitation floor)";
    alpha_air: "fluid.alpha_air", "1", 0.0, NonNegative, false, "Extension: entrained air volume fraction at 1 bar (0 = baseline)";
    j: "load.J", "kg.m2", 10.0, Positive, false, "Inertia of joint and link";
    m_x: "load.M_x", "N.m", 260.0, Finite, true, "Gravity torque amplitude, sin(theta) term";
    m_y: "load.M_y", "N.m", 0.0, Finite, true, "Gravity torque amplitude, cos(theta) term";
    tau_offset: "load.tau_offset", "N.m", 0.0, Finite, true, "Constant load torque offset";
    b_v: "friction.b_v", "N.m.s/rad", 60.1, NonNegative, false, "Viscous friction coefficient";
    b_c: "friction.b_c", "N.m", 17.3, NonNegative, false, "Coulomb friction torque";
    b_s: "friction.b_s", "N.m", 17.3, NonNegative, false, "Static (Stribeck peak) friction torque";
    omega_s: "friction.omega_s", "rad/s", 0.05, Positive, false, "Stribeck velocity";
    omega_reg: "friction.omega_reg", "rad/s", 2e-3, Positive, false, "Regularisation velocity of sign(omega)";
    k_stop: "stop.k", "N.m/rad", 1e6, NonNegative, false, "End-stop stiffness";
    d_stop: "stop.d", "N.m.s/rad", 1e4, NonNegative, false, "End-stop damping";
}

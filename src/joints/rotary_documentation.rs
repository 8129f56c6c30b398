//! The rotary joint's FMU documentation (the body of documentation/index.html), around its variables
//! and presets as `package` renders them.

/// WaterJoint.fmu's documentation/index.html: what the joint is, its equations, variables and presets, and fmpy usage.
pub fn documentation(rows: &str, presets: &str) -> String {
    format!(
        r#"<p>A water-hydraulic robot joint as an FMI 2.0 Co-Simulation FMU: a servovalve drives a rotary
vane actuator carrying a load (the CEA LIST Maestro elbow on demineralised water; Conrad &amp; Roli's tap-water
vane actuator). The Integer parameter <code>valve_type</code> chooses the valve: 0 (default) the four-way flow
servovalve of spec v1, commanded by <code>u</code>; 1 CEA's pressure-control servovalve, commanded by the current
<code>i</code> [mA]. The FMU integrates its own stiff ODE (Rosenbrock: ROS3P at relative tolerance 1e-6 and looser, RODAS5P below; error-controlled, relative tolerance from
<code>fmi2SetupExperiment</code>, default 1e-6) exactly to each communication point, with the inputs held over the step.</p>

<h2>Equations, valve_type = 0: flow servovalve (spec v1)</h2>
<pre>
Spool:      u_c = clamp(u + valve.u_0, -1, 1);  x_v'' = wn^2 (u_c - x_v) - 2 zeta wn x_v';  x = clamp(x_v, -1, 1)
Metering:   K_v = Q_rated / sqrt(dp_rated/2)
            a_PA = a_BT = max(x,0) + x_leak;   a_AT = a_PB = max(-x,0) + x_leak
            Q_PA = K_v a_PA g(p_S - p_A),  Q_AT = K_v a_AT g(p_A - p_T),  Q_PB = K_v a_PB g(p_S - p_B),  Q_BT = K_v a_BT g(p_B - p_T)
Orifice:    g(dp) = sign(dp) sqrt|dp|  for |dp| >= p_tr;  dp (3 p_tr - |dp|) / (2 p_tr^1.5) below (C1 blend)
Chambers:   V_A = V_0 + D (theta - theta_min),  V_B = V_0 + D (theta_max - theta),  Q_L = C_L (p_A - p_B)
            p_A' = beta/V_A (Q_PA - Q_AT - D omega - Q_L),  p_B' = beta/V_B (Q_PB - Q_BT + D omega + Q_L)
            cavitation floor: no chamber pressure falls below p_vap
Mechanics:  tau_f = b_v omega + tanh(omega/omega_reg) (b_c + (b_s - b_c) exp(-|omega|/omega_s))
            tau_g = M_x sin(theta) + M_y cos(theta),  tau_hyd = D (p_A - p_B),  end stops: k, d beyond theta_min/max
            J omega' = tau_hyd - tau_f - tau_g - tau_offset + tau_ext + tau_stop
Extensions (off by default): valve.u_0 null bias, valve.x_d spool overlap (opening = sign(x) max(|x| - x_d, 0)),
            fluid.alpha_air entrained air (1/beta_eff = 1/beta + alpha_air (1e5/p)^(1/1.4) / (1.4 p))
</pre>

<h2>Equations, valve_type = 1: pressure servovalve (seed 000 §4)</h2>
<p>A torque motor moves the armature-flapper between two nozzles; the flapper-nozzle pilot sets the pressures P' and P''
of two pilot chambers, which push the spool against its centring springs and the load-pressure feedback pistons
(area A_2, acting on p_A - p_B): the spool settles where the pilot force balances the load pressure, so the current
sets the chamber pressure difference (a torque source). With <code>pvalve.pilot_model = 0</code> (full), ten states: flapper x_f, v_f;
pilot P', P''; spool x_s, v_s; chambers p_A, p_B; vane theta, omega. With <code>pvalve.pilot_model = 1</code> (reduced, the default,
about twice as fast) the flapper, the spool's inertia and the pilot pressure difference are quasi-static: the flapper follows its force
balance, the spool's force balance (M_s = 0, no speed-dependent forces) gives P' - P'', and six states remain: the mean pilot
pressure, x_s, p_A, p_B, theta, omega. The static figures are the same; trajectories differ by about 1 % of the pressure swing.</p>
<pre>
Amplifier:  i_c = clamp(i, -pvalve.i_rated, pvalve.i_rated)
Flapper:    M_f x_f'' + B_f x_f' + (K_f - K_m) x_f = A_n (P'' - P') + pvalve.k_g (i_c + pvalve.i_0)
Pilot:      P' ' = beta/V' (Q_or' - Q_noz' - Q_sl' + Q_op' - A_1 x_s'),  and alike for P''
Spool:      M_s x_s'' = A_1 (P' - P'') - A_2 (p_A - p_B) - 2 K_s x_s - F_visc - F_flow,steady - F_flow,transient
Ports:      Q_A = Q_1S - Q_1R - Q_op'' + A_2 x_s',  Q_B = Q_2S - Q_2R - Q_op' - A_2 x_s'
            metering edges with the leakage opening pvalve.x_o; outlet-to-pilot leakage through the feedback
            pistons' clearance pvalve.c_fb (grows with its cube)
Chambers:   each is the port cavity pvalve.V_port plus the actuator chamber: p_A' = beta_eff/(V_port + V_A) (Q_A - D omega - Q_L)
Mechanics:  as for valve_type = 0
</pre>
<p>The valve's other values are its design's (docs/pressure-valve.md in the project): 205 bar blocked-port pressure
difference at 10 mA, about 152 bar with the prototype's clearance c_fb = 6.5e-6 m.</p>

<h2>Start pressures</h2>
<p>With <code>explicit_start_pressures = false</code> (default) both chambers start at the null-valve balance
(p_S + p_T)/2 of whatever supply is set; with <code>true</code> they start at <code>p_A_0</code> and <code>p_B_0</code>.</p>

<h2>Couplings: torque or motion</h2>
<p>The Integer parameter <code>coupling</code> (fixed; set it before <code>fmi2ExitInitializationMode</code>) chooses who
integrates the joint's mechanics.</p>
<ul>
<li><code>coupling = 0</code>, <b>torque</b> (default): the FMU integrates J omega' = tau_hyd - tau_f - tau_g - tau_offset
+ tau_ext + tau_stop together with the hydraulics; a connected arm model supplies <code>tau_ext</code> and reads
<code>theta</code>, <code>omega</code>. <code>theta_in</code>, <code>omega_in</code> are ignored.</li>
<li><code>coupling = 1</code>, <b>motion</b>: an arm model integrates the mechanics (inertia, gravity, friction of the
link); each <code>fmi2DoStep</code> starts from <code>theta_in</code> and holds <code>omega_in</code> over the step
(theta advances as theta_in + omega_in t), while the valve and chamber pressures evolve. The arm reads
<code>tau_hyd</code> = D (p_A - p_B). <code>tau_ext</code>, <code>load.*</code>, <code>friction.*</code> and
<code>stop.*</code> do not act (tau_fric is still reported for omega_in). No output depends directly on
<code>theta_in</code>/<code>omega_in</code>: they take effect in the next step, so there is no algebraic loop.
Hand over the step's mean speed (theta_{{k+1}} - theta_k)/h when the arm knows it; the sampled speed lags by half a step.
Set <code>theta_0</code> to the arm's start angle.</li>
</ul>
<p>Which to choose. Torque coupling is stable at any communication step when the arm is light or its
inertia is lumped into <code>load.J</code>: the stiff hydraulic-mechanical mode (12.9 Hz at mid stroke for the Maestro,
higher with less inertia) stays inside the FMU's implicit integrator, and only the slow arm torque crosses the interface.
It needs the arm's reaction torque, which for a multi-link arm is an acceleration-dependent (inertial) coupling: split
across the interface it is explicit and can go unstable when the arm's inertia reflected on the joint is large against
<code>load.J</code>. Motion coupling is the choice for multi-link arms whose mass matrix couples the joints (the arm model
owns D(theta)): the interface carries the stiff hydraulic spring explicitly, so the communication step must resolve the
hydraulic natural frequency: h well below 1/(2 pi f_h) with f_h = sqrt(beta D^2 (1/V_A + 1/V_B) / J_arm) / (2 pi);
the project's scenarios use 1 ms (f_h of 4-13 Hz). See docs/coupling.md in the project.</p>

<h2>Presets</h2>
<ul>
{presets}</ul>
<p>Apply one by setting its values as start values (the .ssv files are SSP parameter sets).</p>

<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>

<h2>Use from fmpy</h2>
<pre>
from fmpy import simulate_fmu
result = simulate_fmu("WaterJoint.fmu", stop_time=2.0, output_interval=1e-3,
                      start_values={{"u": 0.2, "load.M_x": 0.0}})
print(result["theta"][-1])
</pre>
<p>Stepping it yourself with <code>fmpy.fmi2.FMU2Slave</code>: instantiate, <code>setupExperiment(tolerance=1e-8)</code>,
<code>enterInitializationMode</code>, <code>exitInitializationMode</code>, then per step <code>setReal</code> the inputs and
<code>doStep(t, h)</code>. A step the integrator cannot finish returns fmi2Discard with the state at the last good time
(<code>fmi2GetRealStatus(fmi2LastSuccessfulTime)</code>).</p>
"#
    )
}

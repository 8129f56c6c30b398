//! The EHA bench's FMU documentation (the body of documentation/index.html), around its variables and
//! presets as `package` renders them.

/// WaterEhaRig.fmu's documentation/index.html.
pub fn documentation(rows: &str, presets: &str) -> String {
    format!(
        r#"<p>A laboratory electro-hydraulic actuator as an FMI 2.0 FMU (docs/real-recordings.md in the project): a DC motor
turns a fixed pump at the logged speed <code>n</code>; a closed-centre 4/3 on/off valve, switched by the command
<code>u</code> with the firmware's dead band, connects the pump to the lines of a single-rod cylinder (P to A extends);
hoses with their compliance, a gas accumulator on each line behind its on/off valve, and a loading device on the rod.
Six states (line pressures p_A, p_B; the encoder's reading x and the velocity v; the accumulators' oil V_fA, V_fB),
integrated by the project's Rosenbrock methods to each communication point with the inputs held over the step.</p>
<h2>Equations</h2>
<pre>
Pump:        Q = pump.D pump.speed_gain n/60 - k_leak (p_out - p_in), never below 0;  k_leak = (1 - eta_v) D n_nom/60 / dp_nom
Valve:       u &gt; u_deadband: P to A, B to T;  u &lt; -u_deadband: P to B, A to T;  else every port closed
             it acts on the command of valve.t_switch ago (held at communication points)
Lines:       p' = (Q_valve + Q_acc -+ A v -+ Q_L) / (V/beta_eff(p) + C_hose),  V = hose volume + dead volume + chamber
Accumulator: Q_acc = G open(p_other - p_line) (p_gas(V_f) - p_line),  p_gas = (p_pre + p_amb) (V_c/(V_c - V_f))^kappa
Piston:      m v' = A_A (p_A - p_amb) - A_B (p_B - p_amb) - F_load(x, phase) - F_f(v) - d_rod v + F_stop
Load:        holds from the valve's first extension (engaging over x_free, x_engage); from its first switch to
             retract decays with tau_release towards F_ret
</pre>
<p>The valve's position and the loading device's phase are discrete states, updated each time the inputs are held
(each communication point; in Model Exchange, each time inputs are set): step at the logger's interval to reproduce
the rig's recordings as the project's diagnosis simulates them.</p>
<h2>Presets</h2>
<ul>
{presets}</ul>
<p>The baseline preset <code>eha_bench</code> is the rig as its builder documents it. <code>waterjoint package
--calibration RESULT.json</code> writes this FMU with the values of a calibration over the rig's recordings as its
start values.</p>
<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
<h2>Use from fmpy</h2>
<pre>
from fmpy import simulate_fmu
result = simulate_fmu("WaterEhaRig.fmu", stop_time=1.0, output_interval=1e-3, start_values={{"n": 1500, "u": 200}})
print(result["x"][-1])
</pre>
"#
    )
}

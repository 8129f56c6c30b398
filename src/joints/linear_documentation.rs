//! The linear joint's FMU documentation (the body of documentation/index.html), around its variables
//! and presets as `package` renders them.

/// WaterLinearJoint.fmu's documentation/index.html.
pub fn documentation(rows: &str, presets: &str) -> String {
    format!(
        r#"<p>The water-hydraulic linear joint of CEA LIST (seed 000 §5) as an FMI 2.0 Co-Simulation FMU: a flow servovalve,
fed from the power pack through the supply passive jack, drives a single-rod primary jack that moves the joint's
section; two passive jacks carry supply and return through the joint and move with it. x = 0 at full retraction;
positive u extends. Seven states (spool x_v, v_v; chambers p_A, p_B; supply node p_Sv; section x, v), integrated by
the project's Rosenbrock methods to each communication point, inputs held over the step.</p>
<h2>Equations</h2>
<pre>
Spool, metering: as the rotary joint's flow servovalve, supplied at p_Sv (not p_S)
Primary jack:    V_A = V_0A + A_A x,  V_B = V_0B + A_B (stroke - x),  Q_L = C_L (p_A - p_B)
                 p_A' = beta/V_A (Q_A - A_A v - Q_L),  p_B' = beta/V_B (Q_B + A_B v + Q_L)
Supply node:     V_S = V_line + V_0 + A_S x  (line and supply passive jack)
                 Q_S = K r(dp) g(dp), dp = p_S - p_Sv > 0 (check valve: no flow back; r rises 0..1 over p_crack)
                 p_Sv' = (Q_S - Q_P - Q_relief - A_S v) / (V_S/beta + C_acc(p_Sv)),  C_acc = V_acc p_acc / p_Sv^2 above p_acc
                 Q_relief = G_relief (p_Sv - p_relief)^2 / (2 dp_relief) over the opening, then linear
Section:         m v' = A_A p_A - A_B p_B + A_S p_Sv + A_R p_T - F_f(v) - F_pf(v) - m g sin(incline) - F_offset + F_ext + F_stop
                 F_f = b_v v + tanh(v/v_reg) (F_c + (F_s - F_c) exp(-|v|/v_s)),  F_pf = passive.b_v v + tanh(v/v_reg) passive.F_c
</pre>
<h2>Couplings</h2>
<p><code>coupling = 0</code> (force, default): the FMU integrates the section's motion; an arm model supplies
<code>F_ext</code> and reads <code>x</code>, <code>v</code>. <code>coupling = 1</code> (motion): each step starts
from <code>x_in</code> and holds <code>v_in</code>; the arm reads <code>F_hyd</code>.</p>
<h2>Presets</h2>
<ul>
{presets}</ul>
<p>Apply one by setting its values as start values (the .ssv files are SSP parameter sets). Sources of every value:
docs/linear-joint.md in the project.</p>
<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
<h2>Use from fmpy</h2>
<pre>
from fmpy import simulate_fmu
result = simulate_fmu("WaterLinearJoint.fmu", stop_time=1.0, output_interval=1e-3, start_values={{"u": 0.5}})
print(result["x"][-1])
</pre>
"#
    )
}

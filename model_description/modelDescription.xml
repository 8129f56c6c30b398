<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WaterJoint" guid="{841e7dc5-a85c-0138-ba0a-5c65266e416e}" description="Water-hydraulic robot joint: a four-way flow servovalve (spec v1) or the CEA pressure servovalve (valve_type) driving a rotary vane actuator with its load" author="WaterJoint" version="0.1.0" generationTool="WaterJoint" variableNamingConvention="structured" numberOfEventIndicators="7">
  <ModelExchange modelIdentifier="WaterJoint" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="WaterJoint" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="L" factor="1000"/>
    </Unit>
    <Unit name="m3/rad">
      <BaseUnit m="3" rad="-1"/>
      <DisplayUnit name="cm3/rad" factor="1000000"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="(L/min)/bar" factor="6e9"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="mA">
      <BaseUnit A="1" factor="0.001"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="um" factor="1000000"/>
    </Unit>
    <Unit name="N/A">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialisation, reset, termination and state save/restore"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Steps the integrator could not complete (fmi2Discard)"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: bad arguments, illegal call sequence"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal"/>
    <Category name="logAll" description="Every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" description="Flow servovalve command, normalised; saturates at +-1; used only when valve_type = 0" causality="input" variability="continuous">
      <Real start="0" min="-10" max="10" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext" valueReference="1" description="External torque on the joint (1e6 N.m is some 800 times what the Maestro&apos;s vane holds)" causality="input" variability="continuous">
      <Real unit="N.m" start="0" min="-1000000" max="1000000" nominal="100"/>
    </ScalarVariable>
    <ScalarVariable name="p_S" valueReference="2" description="Supply pressure (absolute); must exceed p_T" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="2.11e7" min="1000" max="1e9" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="p_T" valueReference="3" description="Tank pressure (absolute); at least fluid.p_vap, below p_S" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="100000" min="1" max="5e8" nominal="100000"/>
    </ScalarVariable>
    <ScalarVariable name="i" valueReference="4" description="Torque-motor current of the pressure servovalve (210 bar at 10 mA); used only when valve_type = 1" causality="input" variability="continuous">
      <Real unit="mA" start="0" min="-1000" max="1000" nominal="10"/>
    </ScalarVariable>
    <ScalarVariable name="theta_in" valueReference="50" description="Imposed vane angle at the start of each step; used only when coupling = 1 (motion)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0" min="-100" max="100" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_in" valueReference="51" description="Imposed angular velocity, held over each step; used only when coupling = 1 (motion)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0" min="-10000" max="10000" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="10" description="Vane angle, 0 at mid stroke" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="11" description="Angular velocity" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="p_A" valueReference="12" description="Pressure in chamber A (absolute)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="p_B" valueReference="13" description="Pressure in chamber B (absolute)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="x_v" valueReference="14" description="Flow servovalve: spool position seen by the metering edges, clamped to +-1 (0 when valve_type = 1)" causality="output" variability="continuous">
      <Real nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_hyd" valueReference="15" description="Hydraulic torque D*(p_A - p_B)" causality="output" variability="continuous">
      <Real unit="N.m" nominal="100"/>
    </ScalarVariable>
    <ScalarVariable name="tau_fric" valueReference="16" description="Friction torque" causality="output" variability="continuous">
      <Real unit="N.m" nominal="10"/>
    </ScalarVariable>
    <ScalarVariable name="Q_A" valueReference="17" description="Net valve flow into chamber A" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="Q_B" valueReference="18" description="Net valve flow into chamber B" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="Q_S" valueReference="19" description="Flow drawn from supply" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="Q_T" valueReference="20" description="Flow returned to tank" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="Q_L" valueReference="21" description="Cross-vane leakage flow from A to B" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="x_s" valueReference="22" description="Pressure servovalve: spool displacement (0 when valve_type = 0)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um" nominal="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="dp_pilot" valueReference="23" description="Pressure servovalve: pilot pressure difference P&apos; - P&apos;&apos; (0 when valve_type = 0)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="explicit_start_pressures" valueReference="0" description="false: both chambers start at the null-valve balance (p_S+p_T)/2; true: at p_A_0 and p_B_0" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="valve_type" valueReference="1" description="0 = four-way flow servovalve (spec v1; command u); 1 = CEA pressure-control servovalve (seed 000 4; command i in mA, parameters pvalve.*)" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="coupling" valueReference="0" description="0 = torque coupling (the FMU integrates the joint mechanics; the arm supplies tau_ext); 1 = motion coupling (the arm integrates the mechanics and supplies theta_in, omega_in; the FMU returns tau_hyd)" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="pvalve.pilot_model" valueReference="2" description="Fidelity of the pressure servovalve&apos;s pilot stage: 0 = full (flapper, pilot chambers and spool dynamics, seed 000 eqs. 2-13); 1 = reduced, the default (flapper, spool inertia and differential pilot pressure quasi-static: static figures unchanged, about twice as fast; see docs/pressure-valve.md); used only when valve_type = 1" causality="parameter" variability="fixed">
      <Integer start="1" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_v_0" valueReference="30" description="Initial spool position" causality="parameter" variability="fixed">
      <Real start="0" min="-1" max="1" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="p_A_0" valueReference="31" description="Initial pressure in chamber A, used when explicit_start_pressures is true" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="1.06e7" min="0" max="1e9" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="p_B_0" valueReference="32" description="Initial pressure in chamber B, used when explicit_start_pressures is true" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="1.06e7" min="0" max="1e9" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="theta_0" valueReference="33" description="Initial vane angle; must lie inside the end stops" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0" min="-100" max="100" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_0" valueReference="34" description="Initial angular velocity (100 rad/s, some 40 times the Maestro&apos;s no-load speed, into an end stop is what the stop still takes: beyond, a solver fails)" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" start="0" min="-100" max="100" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="valve.Q_rated" valueReference="100" description="Rated flow of the servovalve at dp_rated (5.5 L/min)" causality="parameter" variability="fixed">
      <Real unit="m3/s" displayUnit="L/min" start="9.166666666666667e-5" min="1e-9" max="1" nominal="9.166666666666667e-5"/>
    </ScalarVariable>
    <ScalarVariable name="valve.dp_rated" valueReference="101" description="Rated pressure drop over both lands" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="7000000" min="1000" max="1e9" nominal="7000000"/>
    </ScalarVariable>
    <ScalarVariable name="valve.f_n" valueReference="102" description="Spool natural frequency" causality="parameter" variability="fixed">
      <Real unit="Hz" start="80" min="0.01" max="100000" nominal="80"/>
    </ScalarVariable>
    <ScalarVariable name="valve.zeta" valueReference="103" description="Spool damping ratio" causality="parameter" variability="fixed">
      <Real start="0.7" min="0.001" max="100" nominal="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="valve.x_leak" valueReference="104" description="Leakage opening of every land, normalised" causality="parameter" variability="fixed">
      <Real start="0.025" min="0" max="1" nominal="0.025"/>
    </ScalarVariable>
    <ScalarVariable name="valve.p_tr" valueReference="105" description="Laminar/turbulent transition pressure of the orifice law" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="100000" min="1" max="1e8" nominal="100000"/>
    </ScalarVariable>
    <ScalarVariable name="valve.u_0" valueReference="106" description="Extension: valve null bias added to the command (0 = baseline)" causality="parameter" variability="tunable">
      <Real start="0" min="-1" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="valve.x_d" valueReference="107" description="Extension: spool overlap dead band, normalised (0 = baseline)" causality="parameter" variability="fixed">
      <Real start="0" min="0" max="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.D" valueReference="108" description="Vane displacement" causality="parameter" variability="fixed">
      <Real unit="m3/rad" displayUnit="cm3/rad" start="6.2e-5" min="1e-9" max="1" nominal="6.2e-5"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.theta_min" valueReference="109" description="Lower end of stroke (theta is 0 at mid stroke or inside the stroke)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="-2.35619449" min="-100" max="0" nominal="2.35619449"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.theta_max" valueReference="110" description="Upper end of stroke; above theta_min" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="2.35619449" min="0" max="100" nominal="2.35619449"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.V_0" valueReference="111" description="Dead volume per chamber" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="3e-5" min="1e-12" max="10" nominal="3e-5"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.C_L" valueReference="112" description="Cross-vane laminar leakage coefficient" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="(L/min)/bar" start="5e-13" min="0" max="1e-6" nominal="5e-13"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.beta" valueReference="113" description="Effective bulk modulus of the fluid" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="1.5e9" min="100000" max="1e12" nominal="1.5e9"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.p_vap" valueReference="114" description="Vapour pressure (cavitation floor)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="2300" min="1" max="1000000" nominal="2300"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.alpha_air" valueReference="115" description="Extension: entrained air volume fraction at 1 bar (0 = baseline)" causality="parameter" variability="fixed">
      <Real start="0" min="0" max="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="load.J" valueReference="116" description="Inertia of joint and link" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="10" min="1e-9" max="1e9" nominal="10"/>
    </ScalarVariable>
    <ScalarVariable name="load.M_x" valueReference="117" description="Gravity torque amplitude, sin(theta) term (1e5 N.m, some 80 times what the Maestro&apos;s vane holds, is what the end stops still hold: beyond, a solver fails)" causality="parameter" variability="tunable">
      <Real unit="N.m" start="260" min="-100000" max="100000" nominal="260"/>
    </ScalarVariable>
    <ScalarVariable name="load.M_y" valueReference="118" description="Gravity torque amplitude, cos(theta) term (range as M_x)" causality="parameter" variability="tunable">
      <Real unit="N.m" start="0" min="-100000" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="load.tau_offset" valueReference="119" description="Constant load torque offset (range as M_x)" causality="parameter" variability="tunable">
      <Real unit="N.m" start="0" min="-100000" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b_v" valueReference="120" description="Viscous friction coefficient" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="60.1" min="0" max="1e9" nominal="60.1"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b_c" valueReference="121" description="Coulomb friction torque" causality="parameter" variability="fixed">
      <Real unit="N.m" start="17.3" min="0" max="1e9" nominal="17.3"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b_s" valueReference="122" description="Static (Stribeck peak) friction torque" causality="parameter" variability="fixed">
      <Real unit="N.m" start="17.3" min="0" max="1e9" nominal="17.3"/>
    </ScalarVariable>
    <ScalarVariable name="friction.omega_s" valueReference="123" description="Stribeck velocity" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" start="0.05" min="1e-9" max="1000000" nominal="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="friction.omega_reg" valueReference="124" description="Regularisation velocity of sign(omega)" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" start="0.002" min="1e-9" max="1000000" nominal="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="stop.k" valueReference="125" description="End-stop stiffness" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="1000000" min="0" max="1e12" nominal="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="stop.d" valueReference="126" description="End-stop damping" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="10000" min="0" max="1e9" nominal="10000"/>
    </ScalarVariable>
    <ScalarVariable name="stop.cushion" valueReference="127" description="Extension: the stops engage this far before each end of stroke (0 = at the ends, spec v1)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="pvalve.k_g" valueReference="300" description="Torque-motor force per current, referred to the nozzle; used only when valve_type = 1" causality="parameter" variability="fixed">
      <Real unit="N/A" start="130" min="0.001" max="1000000" nominal="130"/>
    </ScalarVariable>
    <ScalarVariable name="pvalve.i_0" valueReference="301" description="Null bias of the torque motor, as a current added to i; used only when valve_type = 1" causality="parameter" variability="fixed">
      <Real unit="mA" start="0" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="pvalve.c_fb" valueReference="302" description="Radial clearance of the load-pressure feedback pistons: the outlet-to-pilot leakage grows with its cube (the prototype&apos;s 6.5e-6 m limits it to about 150 bar at 10 mA); used only when valve_type = 1" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="2e-6" min="0" max="0.001" nominal="2e-6"/>
    </ScalarVariable>
    <ScalarVariable name="pvalve.x_o" valueReference="303" description="Leakage opening of the metering edges at null (sets the internal leak); used only when valve_type = 1" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="1.1e-5" min="1e-9" max="0.001" nominal="1.1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="pvalve.V_port" valueReference="304" description="Volume of each port cavity (valve and drilled block), in series with its chamber; used only when valve_type = 1" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="1e-5" min="1e-9" max="1" nominal="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="pvalve.i_rated" valueReference="305" description="Rated current: the servo-amplifier limits i to +-i_rated, as u saturates at +-1; used only when valve_type = 1" causality="parameter" variability="fixed">
      <Real unit="mA" start="10" min="0.001" max="1000" nominal="10"/>
    </ScalarVariable>
    <ScalarVariable name="state.x_v" valueReference="1000" description="Continuous state x_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="state.v_v" valueReference="1001" description="Continuous state v_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="state.x_f" valueReference="1002" description="Continuous state x_f of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="state.v_f" valueReference="1003" description="Continuous state v_f of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="state.P_R" valueReference="1004" description="Continuous state P&apos; of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.P_L" valueReference="1005" description="Continuous state P&apos;&apos; of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.P_mean" valueReference="1006" description="Continuous state P_mean of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.x_s" valueReference="1007" description="Continuous state x_s of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="state.v_s" valueReference="1008" description="Continuous state v_s of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="state.p_A" valueReference="1009" description="Continuous state p_A of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.p_B" valueReference="1010" description="Continuous state p_B of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.theta" valueReference="1011" description="Continuous state theta of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="state.omega" valueReference="1012" description="Continuous state omega of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.x_v)" valueReference="1100" description="Time derivative of state.x_v (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="65"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.v_v)" valueReference="1101" description="Time derivative of state.v_v (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="66"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.x_f)" valueReference="1102" description="Time derivative of state.x_f (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="67"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.v_f)" valueReference="1103" description="Time derivative of state.v_f (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="68"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.P_R)" valueReference="1104" description="Time derivative of state.P_R (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="69"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.P_L)" valueReference="1105" description="Time derivative of state.P_L (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="70"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.P_mean)" valueReference="1106" description="Time derivative of state.P_mean (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="71"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.x_s)" valueReference="1107" description="Time derivative of state.x_s (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="72"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.v_s)" valueReference="1108" description="Time derivative of state.v_s (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="73"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.p_A)" valueReference="1109" description="Time derivative of state.p_A (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="74"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.p_B)" valueReference="1110" description="Time derivative of state.p_B (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="75"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.theta)" valueReference="1111" description="Time derivative of state.theta (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="76"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.omega)" valueReference="1112" description="Time derivative of state.omega (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="77"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="3 4"/>
      <Unknown index="16" dependencies="3 4"/>
      <Unknown index="17" dependencies="3"/>
      <Unknown index="18" dependencies="4"/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="78" dependencies="66"/>
      <Unknown index="79" dependencies="1 65 66"/>
      <Unknown index="80" dependencies="68"/>
      <Unknown index="81" dependencies="5 67 68 69 70"/>
      <Unknown index="82" dependencies="3 4 67 69 72 73 75"/>
      <Unknown index="83" dependencies="3 4 67 70 72 73 74"/>
      <Unknown index="84" dependencies="3 4 5 71 72 74 75"/>
      <Unknown index="85" dependencies="3 4 5 71 72 73 74 75"/>
      <Unknown index="86" dependencies="3 4 69 70 72 73 74 75"/>
      <Unknown index="87" dependencies="3 4 5 6 7 65 70 71 72 73 74 75 76 77"/>
      <Unknown index="88" dependencies="3 4 5 6 7 65 69 71 72 73 74 75 76 77"/>
      <Unknown index="89" dependencies="77"/>
      <Unknown index="90" dependencies="2 74 75 76 77"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="8" dependencies="29"/>
      <Unknown index="9" dependencies="30"/>
      <Unknown index="10" dependencies="3 4 22 27"/>
      <Unknown index="11" dependencies="3 4 22 28"/>
      <Unknown index="12" dependencies="23 26"/>
      <Unknown index="13" dependencies="22 27 28 39"/>
      <Unknown index="14" dependencies="30 51 52 53 54 55"/>
      <Unknown index="15" dependencies="3 4 5 22 23 25 26 27 28 31 32 35 36 38 59 60 61 62"/>
      <Unknown index="16" dependencies="3 4 5 22 23 25 26 27 28 31 32 35 36 38 59 60 61 62"/>
      <Unknown index="17" dependencies="3 4 22 23 25 26 27 28 31 32 35 36 38 61 62"/>
      <Unknown index="18" dependencies="3 4 5 22 23 25 26 27 28 31 32 35 36 38 59 60 61 62"/>
      <Unknown index="19" dependencies="22 27 28 43"/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies="3 4 22 23 25 27 28 61"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
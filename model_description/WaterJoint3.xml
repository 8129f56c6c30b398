<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="WaterJoint" instantiationToken="{a9812f97-9ce6-9c6b-f206-d8340f811c42}" description="Water-hydraulic robot joint: a four-way flow servovalve (spec v1) or the CEA pressure servovalve (valve_type) driving a rotary vane actuator with its load" author="WaterJoint" version="0.1.0" generationTool="WaterJoint" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="WaterJoint" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="WaterJoint" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>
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
  <TypeDefinitions>
    <EnumerationType name="ValveType">
      <Item name="Flow" value="0"/>
      <Item name="Pressure" value="1"/>
    </EnumerationType>
    <EnumerationType name="RotaryCoupling">
      <Item name="Torque" value="0"/>
      <Item name="Motion" value="1"/>
    </EnumerationType>
  </TypeDefinitions>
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
    <Float64 name="time" valueReference="1300" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="0" description="Flow servovalve command, normalised; saturates at +-1; used only when valve_type = 0" causality="input" variability="continuous" min="-10" max="10" nominal="1" start="0"/>
    <Float64 name="tau_ext" valueReference="1" description="External torque on the joint (1e6 N.m is some 800 times what the Maestro&apos;s vane holds)" causality="input" variability="continuous" unit="N.m" min="-1000000" max="1000000" nominal="100" start="0"/>
    <Float64 name="p_S" valueReference="2" description="Supply pressure (absolute); must exceed p_T" causality="input" variability="continuous" unit="Pa" displayUnit="bar" min="1000" max="1e9" nominal="1e7" start="2.11e7"/>
    <Float64 name="p_T" valueReference="3" description="Tank pressure (absolute); at least fluid.p_vap, below p_S" causality="input" variability="continuous" unit="Pa" displayUnit="bar" min="1" max="5e8" nominal="100000" start="100000"/>
    <Float64 name="i" valueReference="4" description="Torque-motor current of the pressure servovalve (210 bar at 10 mA); used only when valve_type = 1" causality="input" variability="continuous" unit="mA" min="-1000" max="1000" nominal="10" start="0"/>
    <Float64 name="theta_in" valueReference="50" description="Imposed vane angle at the start of each step; used only when coupling = 1 (motion)" causality="input" variability="continuous" unit="rad" displayUnit="deg" min="-100" max="100" nominal="1" start="0"/>
    <Float64 name="omega_in" valueReference="51" description="Imposed angular velocity, held over each step; used only when coupling = 1 (motion)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" min="-10000" max="10000" nominal="1" start="0"/>
    <Float64 name="theta" valueReference="10" description="Vane angle, 0 at mid stroke" causality="output" variability="continuous" unit="rad" displayUnit="deg" nominal="1"/>
    <Float64 name="omega" valueReference="11" description="Angular velocity" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s" nominal="1"/>
    <Float64 name="p_A" valueReference="12" description="Pressure in chamber A (absolute)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1e7"/>
    <Float64 name="p_B" valueReference="13" description="Pressure in chamber B (absolute)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1e7"/>
    <Float64 name="x_v" valueReference="14" description="Flow servovalve: spool position seen by the metering edges, clamped to +-1 (0 when valve_type = 1)" causality="output" variability="continuous" nominal="1"/>
    <Float64 name="tau_hyd" valueReference="15" description="Hydraulic torque D*(p_A - p_B)" causality="output" variability="continuous" unit="N.m" nominal="100"/>
    <Float64 name="tau_fric" valueReference="16" description="Friction torque" causality="output" variability="continuous" unit="N.m" nominal="10"/>
    <Float64 name="Q_A" valueReference="17" description="Net valve flow into chamber A" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    <Float64 name="Q_B" valueReference="18" description="Net valve flow into chamber B" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    <Float64 name="Q_S" valueReference="19" description="Flow drawn from supply" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    <Float64 name="Q_T" valueReference="20" description="Flow returned to tank" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    <Float64 name="Q_L" valueReference="21" description="Cross-vane leakage flow from A to B" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    <Float64 name="x_s" valueReference="22" description="Pressure servovalve: spool displacement (0 when valve_type = 0)" causality="output" variability="continuous" unit="m" displayUnit="um" nominal="1e-5"/>
    <Float64 name="dp_pilot" valueReference="23" description="Pressure servovalve: pilot pressure difference P&apos; - P&apos;&apos; (0 when valve_type = 0)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1e7"/>
    <Boolean name="explicit_start_pressures" valueReference="3000" description="false: both chambers start at the null-valve balance (p_S+p_T)/2; true: at p_A_0 and p_B_0" causality="parameter" variability="fixed" start="false"/>
    <Enumeration name="valve_type" valueReference="2001" description="0 = four-way flow servovalve (spec v1; command u); 1 = CEA pressure-control servovalve (seed 000 4; command i in mA, parameters pvalve.*)" causality="parameter" variability="fixed" declaredType="ValveType" start="0"/>
    <Enumeration name="coupling" valueReference="2000" description="0 = torque coupling (the FMU integrates the joint mechanics; the arm supplies tau_ext); 1 = motion coupling (the arm integrates the mechanics and supplies theta_in, omega_in; the FMU returns tau_hyd)" causality="parameter" variability="fixed" declaredType="RotaryCoupling" start="0"/>
    <Int32 name="pvalve.pilot_model" valueReference="2002" description="Fidelity of the pressure servovalve&apos;s pilot stage: 0 = full (flapper, pilot chambers and spool dynamics, seed 000 eqs. 2-13); 1 = reduced, the default (flapper, spool inertia and differential pilot pressure quasi-static: static figures unchanged, about twice as fast; see docs/pressure-valve.md); used only when valve_type = 1" causality="parameter" variability="fixed" min="0" max="1" start="1"/>
    <Float64 name="x_v_0" valueReference="30" description="Initial spool position" causality="parameter" variability="fixed" min="-1" max="1" nominal="1" start="0"/>
    <Float64 name="p_A_0" valueReference="31" description="Initial pressure in chamber A, used when explicit_start_pressures is true" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e9" nominal="1e7" start="1.06e7"/>
    <Float64 name="p_B_0" valueReference="32" description="Initial pressure in chamber B, used when explicit_start_pressures is true" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e9" nominal="1e7" start="1.06e7"/>
    <Float64 name="theta_0" valueReference="33" description="Initial vane angle; must lie inside the end stops" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="-100" max="100" nominal="1" start="0"/>
    <Float64 name="omega_0" valueReference="34" description="Initial angular velocity (100 rad/s, some 40 times the Maestro&apos;s no-load speed, into an end stop is what the stop still takes: beyond, a solver fails)" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" min="-100" max="100" nominal="1" start="0"/>
    <Float64 name="valve.Q_rated" valueReference="100" description="Rated flow of the servovalve at dp_rated (5.5 L/min)" causality="parameter" variability="fixed" unit="m3/s" displayUnit="L/min" min="1e-9" max="1" nominal="9.166666666666667e-5" start="9.166666666666667e-5"/>
    <Float64 name="valve.dp_rated" valueReference="101" description="Rated pressure drop over both lands" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1000" max="1e9" nominal="7000000" start="7000000"/>
    <Float64 name="valve.f_n" valueReference="102" description="Spool natural frequency" causality="parameter" variability="fixed" unit="Hz" min="0.01" max="100000" nominal="80" start="80"/>
    <Float64 name="valve.zeta" valueReference="103" description="Spool damping ratio" causality="parameter" variability="fixed" min="0.001" max="100" nominal="0.7" start="0.7"/>
    <Float64 name="valve.x_leak" valueReference="104" description="Leakage opening of every land, normalised" causality="parameter" variability="fixed" min="0" max="1" nominal="0.025" start="0.025"/>
    <Float64 name="valve.p_tr" valueReference="105" description="Laminar/turbulent transition pressure of the orifice law" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1e8" nominal="100000" start="100000"/>
    <Float64 name="valve.u_0" valueReference="106" description="Extension: valve null bias added to the command (0 = baseline)" causality="parameter" variability="tunable" min="-1" max="1" start="0"/>
    <Float64 name="valve.x_d" valueReference="107" description="Extension: spool overlap dead band, normalised (0 = baseline)" causality="parameter" variability="fixed" min="0" max="0.9" start="0"/>
    <Float64 name="actuator.D" valueReference="108" description="Vane displacement" causality="parameter" variability="fixed" unit="m3/rad" displayUnit="cm3/rad" min="1e-9" max="1" nominal="6.2e-5" start="6.2e-5"/>
    <Float64 name="actuator.theta_min" valueReference="109" description="Lower end of stroke (theta is 0 at mid stroke or inside the stroke)" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="-100" max="0" nominal="2.35619449" start="-2.35619449"/>
    <Float64 name="actuator.theta_max" valueReference="110" description="Upper end of stroke; above theta_min" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="0" max="100" nominal="2.35619449" start="2.35619449"/>
    <Float64 name="actuator.V_0" valueReference="111" description="Dead volume per chamber" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-12" max="10" nominal="3e-5" start="3e-5"/>
    <Float64 name="actuator.C_L" valueReference="112" description="Cross-vane laminar leakage coefficient" causality="parameter" variability="fixed" unit="m3/(s.Pa)" displayUnit="(L/min)/bar" min="0" max="1e-6" nominal="5e-13" start="5e-13"/>
    <Float64 name="fluid.beta" valueReference="113" description="Effective bulk modulus of the fluid" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="100000" max="1e12" nominal="1.5e9" start="1.5e9"/>
    <Float64 name="fluid.p_vap" valueReference="114" description="Vapour pressure (cavitation floor)" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1000000" nominal="2300" start="2300"/>
    <Float64 name="fluid.alpha_air" valueReference="115" description="Extension: entrained air volume fraction at 1 bar (0 = baseline)" causality="parameter" variability="fixed" min="0" max="0.5" start="0"/>
    <Float64 name="load.J" valueReference="116" description="Inertia of joint and link" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" max="1e9" nominal="10" start="10"/>
    <Float64 name="load.M_x" valueReference="117" description="Gravity torque amplitude, sin(theta) term (1e5 N.m, some 80 times what the Maestro&apos;s vane holds, is what the end stops still hold: beyond, a solver fails)" causality="parameter" variability="tunable" unit="N.m" min="-100000" max="100000" nominal="260" start="260"/>
    <Float64 name="load.M_y" valueReference="118" description="Gravity torque amplitude, cos(theta) term (range as M_x)" causality="parameter" variability="tunable" unit="N.m" min="-100000" max="100000" start="0"/>
    <Float64 name="load.tau_offset" valueReference="119" description="Constant load torque offset (range as M_x)" causality="parameter" variability="tunable" unit="N.m" min="-100000" max="100000" start="0"/>
    <Float64 name="friction.b_v" valueReference="120" description="Viscous friction coefficient" causality="parameter" variability="fixed" unit="N.m.s/rad" min="0" max="1e9" nominal="60.1" start="60.1"/>
    <Float64 name="friction.b_c" valueReference="121" description="Coulomb friction torque" causality="parameter" variability="fixed" unit="N.m" min="0" max="1e9" nominal="17.3" start="17.3"/>
    <Float64 name="friction.b_s" valueReference="122" description="Static (Stribeck peak) friction torque" causality="parameter" variability="fixed" unit="N.m" min="0" max="1e9" nominal="17.3" start="17.3"/>
    <Float64 name="friction.omega_s" valueReference="123" description="Stribeck velocity" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" min="1e-9" max="1000000" nominal="0.05" start="0.05"/>
    <Float64 name="friction.omega_reg" valueReference="124" description="Regularisation velocity of sign(omega)" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" min="1e-9" max="1000000" nominal="0.002" start="0.002"/>
    <Float64 name="stop.k" valueReference="125" description="End-stop stiffness" causality="parameter" variability="fixed" unit="N.m/rad" min="0" max="1e12" nominal="1000000" start="1000000"/>
    <Float64 name="stop.d" valueReference="126" description="End-stop damping" causality="parameter" variability="fixed" unit="N.m.s/rad" min="0" max="1e9" nominal="10000" start="10000"/>
    <Float64 name="stop.cushion" valueReference="127" description="Extension: the stops engage this far before each end of stroke (0 = at the ends, spec v1)" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="0" max="1" start="0"/>
    <Float64 name="pvalve.k_g" valueReference="300" description="Torque-motor force per current, referred to the nozzle; used only when valve_type = 1" causality="parameter" variability="fixed" unit="N/A" min="0.001" max="1000000" nominal="130" start="130"/>
    <Float64 name="pvalve.i_0" valueReference="301" description="Null bias of the torque motor, as a current added to i; used only when valve_type = 1" causality="parameter" variability="fixed" unit="mA" min="-100" max="100" start="0"/>
    <Float64 name="pvalve.c_fb" valueReference="302" description="Radial clearance of the load-pressure feedback pistons: the outlet-to-pilot leakage grows with its cube (the prototype&apos;s 6.5e-6 m limits it to about 150 bar at 10 mA); used only when valve_type = 1" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="0" max="0.001" nominal="2e-6" start="2e-6"/>
    <Float64 name="pvalve.x_o" valueReference="303" description="Leakage opening of the metering edges at null (sets the internal leak); used only when valve_type = 1" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="1e-9" max="0.001" nominal="1.1e-5" start="1.1e-5"/>
    <Float64 name="pvalve.V_port" valueReference="304" description="Volume of each port cavity (valve and drilled block), in series with its chamber; used only when valve_type = 1" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-9" max="1" nominal="1e-5" start="1e-5"/>
    <Float64 name="pvalve.i_rated" valueReference="305" description="Rated current: the servo-amplifier limits i to +-i_rated, as u saturates at +-1; used only when valve_type = 1" causality="parameter" variability="fixed" unit="mA" min="0.001" max="1000" nominal="10" start="10"/>
    <Float64 name="state.x_v" valueReference="1000" description="Continuous state x_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous"/>
    <Float64 name="state.v_v" valueReference="1001" description="Continuous state v_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous"/>
    <Float64 name="state.x_f" valueReference="1002" description="Continuous state x_f of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="state.v_f" valueReference="1003" description="Continuous state v_f of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="state.P_R" valueReference="1004" description="Continuous state P&apos; of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.P_L" valueReference="1005" description="Continuous state P&apos;&apos; of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.P_mean" valueReference="1006" description="Continuous state P_mean of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.x_s" valueReference="1007" description="Continuous state x_s of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="state.v_s" valueReference="1008" description="Continuous state v_s of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="state.p_A" valueReference="1009" description="Continuous state p_A of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.p_B" valueReference="1010" description="Continuous state p_B of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.theta" valueReference="1011" description="Continuous state theta of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="rad"/>
    <Float64 name="state.omega" valueReference="1012" description="Continuous state omega of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="rad/s"/>
    <Float64 name="der(state.x_v)" valueReference="1100" description="Time derivative of state.x_v (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1000"/>
    <Float64 name="der(state.v_v)" valueReference="1101" description="Time derivative of state.v_v (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1001"/>
    <Float64 name="der(state.x_f)" valueReference="1102" description="Time derivative of state.x_f (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1002"/>
    <Float64 name="der(state.v_f)" valueReference="1103" description="Time derivative of state.v_f (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1003"/>
    <Float64 name="der(state.P_R)" valueReference="1104" description="Time derivative of state.P_R (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1004"/>
    <Float64 name="der(state.P_L)" valueReference="1105" description="Time derivative of state.P_L (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1005"/>
    <Float64 name="der(state.P_mean)" valueReference="1106" description="Time derivative of state.P_mean (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1006"/>
    <Float64 name="der(state.x_s)" valueReference="1107" description="Time derivative of state.x_s (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1007"/>
    <Float64 name="der(state.v_s)" valueReference="1108" description="Time derivative of state.v_s (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1008"/>
    <Float64 name="der(state.p_A)" valueReference="1109" description="Time derivative of state.p_A (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1009"/>
    <Float64 name="der(state.p_B)" valueReference="1110" description="Time derivative of state.p_B (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1010"/>
    <Float64 name="der(state.theta)" valueReference="1111" description="Time derivative of state.theta (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1011"/>
    <Float64 name="der(state.omega)" valueReference="1112" description="Time derivative of state.omega (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1012"/>
    <Float64 name="indicator.floor_P_R" valueReference="1200" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.floor_P_L" valueReference="1201" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.floor_P_mean" valueReference="1202" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.floor_p_A" valueReference="1203" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.floor_p_B" valueReference="1204" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.lower_stop" valueReference="1205" description="Event indicator of the end stop: the distance to where its spring-damper acts" causality="local" variability="continuous"/>
    <Float64 name="indicator.upper_stop" valueReference="1206" description="Event indicator of the end stop: the distance to where its spring-damper acts" causality="local" variability="continuous"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies="2 3"/>
    <Output valueReference="18" dependencies="2 3"/>
    <Output valueReference="19" dependencies="2"/>
    <Output valueReference="20" dependencies="3"/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <ContinuousStateDerivative valueReference="1100" dependencies="1001"/>
    <ContinuousStateDerivative valueReference="1101" dependencies="0 1000 1001"/>
    <ContinuousStateDerivative valueReference="1102" dependencies="1003"/>
    <ContinuousStateDerivative valueReference="1103" dependencies="4 1002 1003 1004 1005"/>
    <ContinuousStateDerivative valueReference="1104" dependencies="2 3 1002 1004 1007 1008 1010"/>
    <ContinuousStateDerivative valueReference="1105" dependencies="2 3 1002 1005 1007 1008 1009"/>
    <ContinuousStateDerivative valueReference="1106" dependencies="2 3 4 1006 1007 1009 1010"/>
    <ContinuousStateDerivative valueReference="1107" dependencies="2 3 4 1006 1007 1008 1009 1010"/>
    <ContinuousStateDerivative valueReference="1108" dependencies="2 3 1004 1005 1007 1008 1009 1010"/>
    <ContinuousStateDerivative valueReference="1109" dependencies="2 3 4 50 51 1000 1005 1006 1007 1008 1009 1010 1011 1012"/>
    <ContinuousStateDerivative valueReference="1110" dependencies="2 3 4 50 51 1000 1004 1006 1007 1008 1009 1010 1011 1012"/>
    <ContinuousStateDerivative valueReference="1111" dependencies="1012"/>
    <ContinuousStateDerivative valueReference="1112" dependencies="1 1009 1010 1011 1012"/>
    <InitialUnknown valueReference="10" dependencies="33"/>
    <InitialUnknown valueReference="11" dependencies="34"/>
    <InitialUnknown valueReference="12" dependencies="2 3 31 3000"/>
    <InitialUnknown valueReference="13" dependencies="2 3 32 3000"/>
    <InitialUnknown valueReference="14" dependencies="30 2001"/>
    <InitialUnknown valueReference="15" dependencies="31 32 108 3000"/>
    <InitialUnknown valueReference="16" dependencies="34 120 121 122 123 124"/>
    <InitialUnknown valueReference="17" dependencies="2 3 4 30 31 32 100 101 104 105 107 300 301 302 303 2001 2002 3000"/>
    <InitialUnknown valueReference="18" dependencies="2 3 4 30 31 32 100 101 104 105 107 300 301 302 303 2001 2002 3000"/>
    <InitialUnknown valueReference="19" dependencies="2 3 30 31 32 100 101 104 105 107 302 303 2001 2002 3000"/>
    <InitialUnknown valueReference="20" dependencies="2 3 4 30 31 32 100 101 104 105 107 300 301 302 303 2001 2002 3000"/>
    <InitialUnknown valueReference="21" dependencies="31 32 112 3000"/>
    <InitialUnknown valueReference="22" dependencies=""/>
    <InitialUnknown valueReference="23" dependencies="2 3 31 32 302 2001 2002 3000"/>
    <InitialUnknown valueReference="1000"/>
    <InitialUnknown valueReference="1001"/>
    <InitialUnknown valueReference="1002"/>
    <InitialUnknown valueReference="1003"/>
    <InitialUnknown valueReference="1004"/>
    <InitialUnknown valueReference="1005"/>
    <InitialUnknown valueReference="1006"/>
    <InitialUnknown valueReference="1007"/>
    <InitialUnknown valueReference="1008"/>
    <InitialUnknown valueReference="1009"/>
    <InitialUnknown valueReference="1010"/>
    <InitialUnknown valueReference="1011"/>
    <InitialUnknown valueReference="1012"/>
    <InitialUnknown valueReference="1100"/>
    <InitialUnknown valueReference="1101"/>
    <InitialUnknown valueReference="1102"/>
    <InitialUnknown valueReference="1103"/>
    <InitialUnknown valueReference="1104"/>
    <InitialUnknown valueReference="1105"/>
    <InitialUnknown valueReference="1106"/>
    <InitialUnknown valueReference="1107"/>
    <InitialUnknown valueReference="1108"/>
    <InitialUnknown valueReference="1109"/>
    <InitialUnknown valueReference="1110"/>
    <InitialUnknown valueReference="1111"/>
    <InitialUnknown valueReference="1112"/>
    <EventIndicator valueReference="1200"/>
    <EventIndicator valueReference="1201"/>
    <EventIndicator valueReference="1202"/>
    <EventIndicator valueReference="1203"/>
    <EventIndicator valueReference="1204"/>
    <EventIndicator valueReference="1205"/>
    <EventIndicator valueReference="1206"/>
  </ModelStructure>
</fmiModelDescription>
<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="WaterLinearJoint" instantiationToken="{5f31f88f-63ca-f454-2b79-75b00d03ebf9}" description="Water-hydraulic linear joint (seed 000 §5): a flow servovalve fed through a passive jack drives a single-rod primary jack moving the joint&apos;s section" author="WaterJoint" version="0.1.0" generationTool="WaterJoint" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="WaterLinearJoint" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="WaterLinearJoint" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>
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
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="L" factor="1000"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="(L/min)/bar" factor="6e9"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="um" factor="1000000"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="cm2" factor="10000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="LinearCoupling">
      <Item name="Force" value="0"/>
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
    <Float64 name="u" valueReference="0" description="Servovalve command, normalised; saturates at +-1; positive extends" causality="input" variability="continuous" min="-10" max="10" nominal="1" start="0"/>
    <Float64 name="F_ext" valueReference="1" description="External force on the moving section, positive extending (1e7 N is some 240 times what the primary jack pushes)" causality="input" variability="continuous" unit="N" displayUnit="kN" min="-1e7" max="1e7" nominal="1000" start="0"/>
    <Float64 name="p_S" valueReference="2" description="Supply pressure of the power pack (absolute); must exceed p_T" causality="input" variability="continuous" unit="Pa" displayUnit="bar" min="1000" max="1e9" nominal="1e7" start="2.11e7"/>
    <Float64 name="p_T" valueReference="3" description="Tank pressure (absolute); at least fluid.p_vap, below p_S" causality="input" variability="continuous" unit="Pa" displayUnit="bar" min="1" max="5e8" nominal="100000" start="100000"/>
    <Float64 name="x_in" valueReference="50" description="Imposed extension at the start of each step; used only when coupling = 1 (motion)" causality="input" variability="continuous" unit="m" displayUnit="um" min="-100" max="100" nominal="0.1" start="0"/>
    <Float64 name="v_in" valueReference="51" description="Imposed velocity, held over each step; used only when coupling = 1 (motion)" causality="input" variability="continuous" unit="m/s" displayUnit="mm/s" min="-1000" max="1000" nominal="0.1" start="0"/>
    <Float64 name="x" valueReference="10" description="Extension, 0 at full retraction" causality="output" variability="continuous" unit="m" displayUnit="um" nominal="0.1"/>
    <Float64 name="v" valueReference="11" description="Velocity, positive extending" causality="output" variability="continuous" unit="m/s" displayUnit="mm/s" nominal="0.1"/>
    <Float64 name="p_A" valueReference="12" description="Pressure in the primary jack&apos;s cap chamber A (absolute)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1e7"/>
    <Float64 name="p_B" valueReference="13" description="Pressure in the primary jack&apos;s rod chamber B (absolute)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1e7"/>
    <Float64 name="p_Sv" valueReference="14" description="Supply pressure after the passive jack, at the servovalve (absolute)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1e7"/>
    <Float64 name="x_v" valueReference="15" description="Spool position seen by the metering edges, clamped to +-1" causality="output" variability="continuous" nominal="1"/>
    <Float64 name="F_hyd" valueReference="16" description="Primary jack&apos;s force A_A p_A - A_B p_B, extending" causality="output" variability="continuous" unit="N" displayUnit="kN" nominal="10000"/>
    <Float64 name="F_fric" valueReference="17" description="Friction of primary and passive jacks, resisting motion" causality="output" variability="continuous" unit="N" displayUnit="kN" nominal="1000"/>
    <Float64 name="Q_A" valueReference="18" description="Net valve flow into chamber A" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    <Float64 name="Q_B" valueReference="19" description="Net valve flow into chamber B" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    <Float64 name="Q_S" valueReference="20" description="Flow from the power pack into the supply line" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    <Float64 name="Q_P" valueReference="21" description="Flow the servovalve draws from the supply line" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    <Float64 name="Q_T" valueReference="22" description="Flow into the tank: valve return and relief, less the return jack&apos;s draw" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    <Float64 name="Q_L" valueReference="23" description="Cross-piston leakage flow from A to B" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    <Float64 name="Q_relief" valueReference="24" description="Relief flow from the supply line to the tank" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    <Boolean name="explicit_start_pressures" valueReference="3000" description="false: p_Sv starts at p_S, p_B at (p_S+p_T)/2 and p_A where it holds the section at rest; true: at p_A_0, p_B_0, p_Sv_0" causality="parameter" variability="fixed" start="false"/>
    <Enumeration name="coupling" valueReference="2000" description="0 = force coupling (the FMU integrates the section&apos;s motion; the arm supplies F_ext); 1 = motion coupling (the arm integrates the motion and supplies x_in, v_in; the FMU returns F_hyd)" causality="parameter" variability="fixed" declaredType="LinearCoupling" start="0"/>
    <Float64 name="x_v_0" valueReference="30" description="Initial spool position" causality="parameter" variability="fixed" min="-1" max="1" nominal="1" start="0"/>
    <Float64 name="p_A_0" valueReference="31" description="Initial pressure in chamber A, used when explicit_start_pressures is true" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e9" nominal="1e7" start="1.06e7"/>
    <Float64 name="p_B_0" valueReference="32" description="Initial pressure in chamber B, used when explicit_start_pressures is true" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e9" nominal="1e7" start="1.06e7"/>
    <Float64 name="p_Sv_0" valueReference="33" description="Initial supply pressure after the passive jack, used when explicit_start_pressures is true" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e9" nominal="1e7" start="2.11e7"/>
    <Float64 name="x_0" valueReference="34" description="Initial extension; must lie inside the stroke" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="-100" max="100" nominal="0.1" start="0.6"/>
    <Float64 name="v_0" valueReference="35" description="Initial velocity" causality="parameter" variability="fixed" unit="m/s" displayUnit="mm/s" min="-1000" max="1000" nominal="0.1" start="0"/>
    <Float64 name="valve.Q_rated" valueReference="100" description="Rated flow of the servovalve at dp_rated (5.5 L/min)" causality="parameter" variability="fixed" unit="m3/s" displayUnit="L/min" min="1e-9" max="1" nominal="9.166666666666667e-5" start="0.0011333333333333334"/>
    <Float64 name="valve.dp_rated" valueReference="101" description="Rated pressure drop over both lands" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1000" max="1e9" nominal="7000000" start="7000000"/>
    <Float64 name="valve.f_n" valueReference="102" description="Spool natural frequency" causality="parameter" variability="fixed" unit="Hz" min="0.01" max="100000" nominal="80" start="50"/>
    <Float64 name="valve.zeta" valueReference="103" description="Spool damping ratio" causality="parameter" variability="fixed" min="0.001" max="100" nominal="0.7" start="0.7"/>
    <Float64 name="valve.x_leak" valueReference="104" description="Leakage opening of every land, normalised" causality="parameter" variability="fixed" min="0" max="1" nominal="0.025" start="0.005"/>
    <Float64 name="valve.p_tr" valueReference="105" description="Laminar/turbulent transition pressure of the orifice law" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1e8" nominal="100000" start="100000"/>
    <Float64 name="valve.u_0" valueReference="106" description="Extension: valve null bias added to the command (0 = baseline)" causality="parameter" variability="tunable" min="-1" max="1" start="0"/>
    <Float64 name="valve.x_d" valueReference="107" description="Extension: spool overlap dead band, normalised (0 = baseline)" causality="parameter" variability="fixed" min="0" max="0.9" start="0"/>
    <Float64 name="cylinder.A_A" valueReference="108" description="Cap-side piston area (50 mm bore)" causality="parameter" variability="fixed" unit="m2" displayUnit="cm2" min="1e-8" max="1" nominal="0.0019635" start="0.0019635"/>
    <Float64 name="cylinder.A_B" valueReference="109" description="Rod-side annulus area (50 mm bore, 25 mm rod)" causality="parameter" variability="fixed" unit="m2" displayUnit="cm2" min="1e-8" max="1" nominal="0.0014726" start="0.0014726"/>
    <Float64 name="cylinder.stroke" valueReference="110" description="Stroke: x runs from 0 (fully retracted) to stroke" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="0.001" max="100" nominal="1.2" start="1.2"/>
    <Float64 name="cylinder.V_0A" valueReference="111" description="Dead volume of the cap chamber and its line to the valve" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-9" max="10" nominal="1e-4" start="1e-4"/>
    <Float64 name="cylinder.V_0B" valueReference="112" description="Dead volume of the rod chamber and its line to the valve" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-9" max="10" nominal="1e-4" start="1e-4"/>
    <Float64 name="cylinder.C_L" valueReference="113" description="Cross-piston laminar leakage coefficient (A to B)" causality="parameter" variability="fixed" unit="m3/(s.Pa)" displayUnit="(L/min)/bar" min="0" max="1e-6" nominal="1e-13" start="1e-13"/>
    <Float64 name="passive.A_S" valueReference="114" description="Supply jack: volume change per extension, rod area (12 mm rod)" causality="parameter" variability="fixed" unit="m2" displayUnit="cm2" min="0" max="1" nominal="1.131e-4" start="1.131e-4"/>
    <Float64 name="passive.A_R" valueReference="115" description="Return jack: volume change per extension, rod area (12 mm rod)" causality="parameter" variability="fixed" unit="m2" displayUnit="cm2" min="0" max="1" nominal="1.131e-4" start="1.131e-4"/>
    <Float64 name="passive.V_0" valueReference="116" description="Supply jack&apos;s fluid volume at full retraction" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="0" max="10" nominal="5e-5" start="5e-5"/>
    <Float64 name="passive.b_v" valueReference="117" description="Viscous friction of both jacks (seed 000 Table 4: 24600 - 20600)" causality="parameter" variability="fixed" unit="N.s/m" min="0" max="1e9" nominal="4000" start="4000"/>
    <Float64 name="passive.F_c" valueReference="118" description="Dry friction of both jacks (seed 000 Table 4: 738 - 214)" causality="parameter" variability="fixed" unit="N" displayUnit="kN" min="0" max="1e9" nominal="524" start="524"/>
    <Float64 name="supply.Q_nom" valueReference="119" description="Flow of check valve and line at dp_nom (150 L/min)" causality="parameter" variability="fixed" unit="m3/s" displayUnit="L/min" min="1e-9" max="1" nominal="0.0025" start="0.0025"/>
    <Float64 name="supply.dp_nom" valueReference="120" description="Pressure drop of check valve and line at Q_nom" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="100" max="1e9" nominal="200000" start="200000"/>
    <Float64 name="supply.p_crack" valueReference="121" description="The check valve opens fully over this pressure difference" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1e8" nominal="50000" start="50000"/>
    <Float64 name="supply.V_line" valueReference="122" description="Volume between the check valve and the servovalve, passive jack excluded" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-9" max="10" nominal="1e-4" start="1e-4"/>
    <Float64 name="supply.V_acc" valueReference="123" description="Compensation: accumulator gas volume at its precharge (0 = none)" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="0" max="10" nominal="0.001" start="0.001"/>
    <Float64 name="supply.p_acc" valueReference="124" description="Compensation: accumulator precharge pressure" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="100000" max="1e9" nominal="1.4e7" start="1.4e7"/>
    <Float64 name="supply.p_relief" valueReference="125" description="Compensation: relief valve cracking pressure (to tank; 1e10 = none)" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="100000" max="1e10" nominal="2.5e7" start="2.5e7"/>
    <Float64 name="supply.dp_relief" valueReference="126" description="Relief valve: it opens fully over this pressure rise" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1e8" nominal="500000" start="500000"/>
    <Float64 name="supply.G_relief" valueReference="127" description="Relief valve: flow per pressure above full opening" causality="parameter" variability="fixed" unit="m3/(s.Pa)" displayUnit="(L/min)/bar" min="0" max="0.001" nominal="1e-9" start="1e-9"/>
    <Float64 name="fluid.beta" valueReference="128" description="Effective bulk modulus of the fluid" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="100000" max="1e12" nominal="1.5e9" start="1.5e9"/>
    <Float64 name="fluid.p_vap" valueReference="129" description="Vapour pressure (cavitation floor)" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1000000" nominal="2300" start="2300"/>
    <Float64 name="fluid.alpha_air" valueReference="130" description="Extension: entrained air volume fraction at 1 bar (0 = baseline)" causality="parameter" variability="fixed" min="0" max="0.5" start="0"/>
    <Float64 name="load.m" valueReference="131" description="Moving mass: primary jack rod, carriage, passive jacks&apos; moving tubes and payload" causality="parameter" variability="fixed" unit="kg" min="1e-6" max="1000000" nominal="50" start="50"/>
    <Float64 name="load.incline" valueReference="132" description="Inclination of the axis: 0 horizontal, +pi/2 extending straight up (gravity m g sin(incline) resists extension)" causality="parameter" variability="tunable" unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    <Float64 name="load.F_offset" valueReference="133" description="Constant force resisting extension (seed 000 Table 4 offset, plus the passive jacks&apos; pressure force at the nominal supply)" causality="parameter" variability="tunable" unit="N" displayUnit="kN" min="-1e9" max="1e9" nominal="2702.72" start="2702.72"/>
    <Float64 name="friction.b_v" valueReference="134" description="Viscous friction coefficient (seed 000 Table 4)" causality="parameter" variability="fixed" unit="N.s/m" min="0" max="1e9" nominal="20600" start="20600"/>
    <Float64 name="friction.F_c" valueReference="135" description="Dry (Coulomb) friction force (seed 000 Table 4)" causality="parameter" variability="fixed" unit="N" displayUnit="kN" min="0" max="1e9" nominal="214" start="214"/>
    <Float64 name="friction.F_s" valueReference="136" description="Static (Stribeck peak) friction force; F_s = F_c: no Stribeck effect" causality="parameter" variability="fixed" unit="N" displayUnit="kN" min="0" max="1e9" nominal="214" start="214"/>
    <Float64 name="friction.v_s" valueReference="137" description="Stribeck velocity" causality="parameter" variability="fixed" unit="m/s" displayUnit="mm/s" min="1e-9" max="1000000" nominal="0.01" start="0.01"/>
    <Float64 name="friction.v_reg" valueReference="138" description="Regularisation velocity of sign(v)" causality="parameter" variability="fixed" unit="m/s" displayUnit="mm/s" min="1e-9" max="1000000" nominal="0.001" start="0.001"/>
    <Float64 name="stop.k" valueReference="139" description="End-stop stiffness (steel head on a 50 mm rod)" causality="parameter" variability="fixed" unit="N/m" min="0" max="1e13" nominal="1e8" start="1e8"/>
    <Float64 name="stop.d" valueReference="140" description="End-stop damping" causality="parameter" variability="fixed" unit="N.s/m" min="0" max="1e10" nominal="100000" start="100000"/>
    <Float64 name="state.x_v" valueReference="1000" description="Continuous state x_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous"/>
    <Float64 name="state.v_v" valueReference="1001" description="Continuous state v_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous"/>
    <Float64 name="state.p_A" valueReference="1002" description="Continuous state p_A of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.p_B" valueReference="1003" description="Continuous state p_B of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.p_Sv" valueReference="1004" description="Continuous state p_Sv of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.x" valueReference="1005" description="Continuous state x of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="state.v" valueReference="1006" description="Continuous state v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="der(state.x_v)" valueReference="1100" description="Time derivative of state.x_v (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1000"/>
    <Float64 name="der(state.v_v)" valueReference="1101" description="Time derivative of state.v_v (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1001"/>
    <Float64 name="der(state.p_A)" valueReference="1102" description="Time derivative of state.p_A (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1002"/>
    <Float64 name="der(state.p_B)" valueReference="1103" description="Time derivative of state.p_B (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1003"/>
    <Float64 name="der(state.p_Sv)" valueReference="1104" description="Time derivative of state.p_Sv (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1004"/>
    <Float64 name="der(state.x)" valueReference="1105" description="Time derivative of state.x (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1005"/>
    <Float64 name="der(state.v)" valueReference="1106" description="Time derivative of state.v (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1006"/>
    <Float64 name="indicator.floor_p_A" valueReference="1200" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.floor_p_B" valueReference="1201" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.floor_p_Sv" valueReference="1202" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.lower_stop" valueReference="1203" description="Event indicator of the end stop: the distance to where its spring-damper acts" causality="local" variability="continuous"/>
    <Float64 name="indicator.upper_stop" valueReference="1204" description="Event indicator of the end stop: the distance to where its spring-damper acts" causality="local" variability="continuous"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies="3"/>
    <Output valueReference="19" dependencies="3"/>
    <Output valueReference="20" dependencies="2"/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies="3"/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <ContinuousStateDerivative valueReference="1100" dependencies="1001"/>
    <ContinuousStateDerivative valueReference="1101" dependencies="0 1000 1001"/>
    <ContinuousStateDerivative valueReference="1102" dependencies="3 50 51 1000 1002 1003 1004 1005 1006"/>
    <ContinuousStateDerivative valueReference="1103" dependencies="3 50 51 1000 1002 1003 1004 1005 1006"/>
    <ContinuousStateDerivative valueReference="1104" dependencies="2 50 51 1000 1002 1003 1004 1005 1006"/>
    <ContinuousStateDerivative valueReference="1105" dependencies="1006"/>
    <ContinuousStateDerivative valueReference="1106" dependencies="1 3 1002 1003 1004 1005 1006"/>
    <InitialUnknown valueReference="10" dependencies="34"/>
    <InitialUnknown valueReference="11" dependencies="35"/>
    <InitialUnknown valueReference="12" dependencies="1 2 3 31 108 109 114 115 131 132 133 3000"/>
    <InitialUnknown valueReference="13" dependencies="2 3 32 3000"/>
    <InitialUnknown valueReference="14" dependencies="2 33 3000"/>
    <InitialUnknown valueReference="15" dependencies="30"/>
    <InitialUnknown valueReference="16" dependencies="1 2 3 31 32 108 109 114 115 131 132 133 3000"/>
    <InitialUnknown valueReference="17" dependencies="35 117 118 134 135 136 137 138"/>
    <InitialUnknown valueReference="18" dependencies="1 2 3 30 31 33 100 101 104 105 107 108 109 114 115 131 132 133 3000"/>
    <InitialUnknown valueReference="19" dependencies="2 3 30 32 33 100 101 104 105 107 3000"/>
    <InitialUnknown valueReference="20" dependencies="2 33 119 120 121 3000"/>
    <InitialUnknown valueReference="21" dependencies="1 2 3 30 31 32 33 100 101 104 105 107 108 109 114 115 131 132 133 3000"/>
    <InitialUnknown valueReference="22" dependencies="1 2 3 30 31 32 33 35 100 101 104 105 107 108 109 114 115 125 126 127 131 132 133 3000"/>
    <InitialUnknown valueReference="23" dependencies="1 2 3 31 32 108 109 113 114 115 131 132 133 3000"/>
    <InitialUnknown valueReference="24" dependencies="33 125 126 127 3000"/>
    <InitialUnknown valueReference="1000"/>
    <InitialUnknown valueReference="1001"/>
    <InitialUnknown valueReference="1002"/>
    <InitialUnknown valueReference="1003"/>
    <InitialUnknown valueReference="1004"/>
    <InitialUnknown valueReference="1005"/>
    <InitialUnknown valueReference="1006"/>
    <InitialUnknown valueReference="1100"/>
    <InitialUnknown valueReference="1101"/>
    <InitialUnknown valueReference="1102"/>
    <InitialUnknown valueReference="1103"/>
    <InitialUnknown valueReference="1104"/>
    <InitialUnknown valueReference="1105"/>
    <InitialUnknown valueReference="1106"/>
    <EventIndicator valueReference="1200"/>
    <EventIndicator valueReference="1201"/>
    <EventIndicator valueReference="1202"/>
    <EventIndicator valueReference="1203"/>
    <EventIndicator valueReference="1204"/>
  </ModelStructure>
</fmiModelDescription>
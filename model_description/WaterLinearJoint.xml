<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WaterLinearJoint" guid="{39ce79fa-6d0e-f777-fcd9-a8ea8e5d2bf1}" description="Water-hydraulic linear joint (seed 000 §5): a flow servovalve fed through a passive jack drives a single-rod primary jack moving the joint&apos;s section" author="WaterJoint" version="0.1.0" generationTool="WaterJoint" variableNamingConvention="structured" numberOfEventIndicators="5">
  <ModelExchange modelIdentifier="WaterLinearJoint" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="WaterLinearJoint" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <ScalarVariable name="u" valueReference="0" description="Servovalve command, normalised; saturates at +-1; positive extends" causality="input" variability="continuous">
      <Real start="0" min="-10" max="10" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="F_ext" valueReference="1" description="External force on the moving section, positive extending (1e7 N is some 240 times what the primary jack pushes)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" start="0" min="-1e7" max="1e7" nominal="1000"/>
    </ScalarVariable>
    <ScalarVariable name="p_S" valueReference="2" description="Supply pressure of the power pack (absolute); must exceed p_T" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="2.11e7" min="1000" max="1e9" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="p_T" valueReference="3" description="Tank pressure (absolute); at least fluid.p_vap, below p_S" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="100000" min="1" max="5e8" nominal="100000"/>
    </ScalarVariable>
    <ScalarVariable name="x_in" valueReference="50" description="Imposed extension at the start of each step; used only when coupling = 1 (motion)" causality="input" variability="continuous">
      <Real unit="m" displayUnit="um" start="0" min="-100" max="100" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="v_in" valueReference="51" description="Imposed velocity, held over each step; used only when coupling = 1 (motion)" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0" min="-1000" max="1000" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="10" description="Extension, 0 at full retraction" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="11" description="Velocity, positive extending" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="p_A" valueReference="12" description="Pressure in the primary jack&apos;s cap chamber A (absolute)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="p_B" valueReference="13" description="Pressure in the primary jack&apos;s rod chamber B (absolute)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="p_Sv" valueReference="14" description="Supply pressure after the passive jack, at the servovalve (absolute)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="x_v" valueReference="15" description="Spool position seen by the metering edges, clamped to +-1" causality="output" variability="continuous">
      <Real nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="F_hyd" valueReference="16" description="Primary jack&apos;s force A_A p_A - A_B p_B, extending" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" nominal="10000"/>
    </ScalarVariable>
    <ScalarVariable name="F_fric" valueReference="17" description="Friction of primary and passive jacks, resisting motion" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" nominal="1000"/>
    </ScalarVariable>
    <ScalarVariable name="Q_A" valueReference="18" description="Net valve flow into chamber A" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="Q_B" valueReference="19" description="Net valve flow into chamber B" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="Q_S" valueReference="20" description="Flow from the power pack into the supply line" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="Q_P" valueReference="21" description="Flow the servovalve draws from the supply line" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="Q_T" valueReference="22" description="Flow into the tank: valve return and relief, less the return jack&apos;s draw" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="Q_L" valueReference="23" description="Cross-piston leakage flow from A to B" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="Q_relief" valueReference="24" description="Relief flow from the supply line to the tank" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="explicit_start_pressures" valueReference="0" description="false: p_Sv starts at p_S, p_B at (p_S+p_T)/2 and p_A where it holds the section at rest; true: at p_A_0, p_B_0, p_Sv_0" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="coupling" valueReference="0" description="0 = force coupling (the FMU integrates the section&apos;s motion; the arm supplies F_ext); 1 = motion coupling (the arm integrates the motion and supplies x_in, v_in; the FMU returns F_hyd)" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="1"/>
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
    <ScalarVariable name="p_Sv_0" valueReference="33" description="Initial supply pressure after the passive jack, used when explicit_start_pressures is true" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="2.11e7" min="0" max="1e9" nominal="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="x_0" valueReference="34" description="Initial extension; must lie inside the stroke" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="0.6" min="-100" max="100" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="v_0" valueReference="35" description="Initial velocity" causality="parameter" variability="fixed">
      <Real unit="m/s" displayUnit="mm/s" start="0" min="-1000" max="1000" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="valve.Q_rated" valueReference="100" description="Rated flow of the servovalve at dp_rated (5.5 L/min)" causality="parameter" variability="fixed">
      <Real unit="m3/s" displayUnit="L/min" start="0.0011333333333333334" min="1e-9" max="1" nominal="9.166666666666667e-5"/>
    </ScalarVariable>
    <ScalarVariable name="valve.dp_rated" valueReference="101" description="Rated pressure drop over both lands" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="7000000" min="1000" max="1e9" nominal="7000000"/>
    </ScalarVariable>
    <ScalarVariable name="valve.f_n" valueReference="102" description="Spool natural frequency" causality="parameter" variability="fixed">
      <Real unit="Hz" start="50" min="0.01" max="100000" nominal="80"/>
    </ScalarVariable>
    <ScalarVariable name="valve.zeta" valueReference="103" description="Spool damping ratio" causality="parameter" variability="fixed">
      <Real start="0.7" min="0.001" max="100" nominal="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="valve.x_leak" valueReference="104" description="Leakage opening of every land, normalised" causality="parameter" variability="fixed">
      <Real start="0.005" min="0" max="1" nominal="0.025"/>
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
    <ScalarVariable name="cylinder.A_A" valueReference="108" description="Cap-side piston area (50 mm bore)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" start="0.0019635" min="1e-8" max="1" nominal="0.0019635"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.A_B" valueReference="109" description="Rod-side annulus area (50 mm bore, 25 mm rod)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" start="0.0014726" min="1e-8" max="1" nominal="0.0014726"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.stroke" valueReference="110" description="Stroke: x runs from 0 (fully retracted) to stroke" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="1.2" min="0.001" max="100" nominal="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.V_0A" valueReference="111" description="Dead volume of the cap chamber and its line to the valve" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="1e-4" min="1e-9" max="10" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.V_0B" valueReference="112" description="Dead volume of the rod chamber and its line to the valve" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="1e-4" min="1e-9" max="10" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.C_L" valueReference="113" description="Cross-piston laminar leakage coefficient (A to B)" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="(L/min)/bar" start="1e-13" min="0" max="1e-6" nominal="1e-13"/>
    </ScalarVariable>
    <ScalarVariable name="passive.A_S" valueReference="114" description="Supply jack: volume change per extension, rod area (12 mm rod)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" start="1.131e-4" min="0" max="1" nominal="1.131e-4"/>
    </ScalarVariable>
    <ScalarVariable name="passive.A_R" valueReference="115" description="Return jack: volume change per extension, rod area (12 mm rod)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" start="1.131e-4" min="0" max="1" nominal="1.131e-4"/>
    </ScalarVariable>
    <ScalarVariable name="passive.V_0" valueReference="116" description="Supply jack&apos;s fluid volume at full retraction" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="5e-5" min="0" max="10" nominal="5e-5"/>
    </ScalarVariable>
    <ScalarVariable name="passive.b_v" valueReference="117" description="Viscous friction of both jacks (seed 000 Table 4: 24600 - 20600)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="4000" min="0" max="1e9" nominal="4000"/>
    </ScalarVariable>
    <ScalarVariable name="passive.F_c" valueReference="118" description="Dry friction of both jacks (seed 000 Table 4: 738 - 214)" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" start="524" min="0" max="1e9" nominal="524"/>
    </ScalarVariable>
    <ScalarVariable name="supply.Q_nom" valueReference="119" description="Flow of check valve and line at dp_nom (150 L/min)" causality="parameter" variability="fixed">
      <Real unit="m3/s" displayUnit="L/min" start="0.0025" min="1e-9" max="1" nominal="0.0025"/>
    </ScalarVariable>
    <ScalarVariable name="supply.dp_nom" valueReference="120" description="Pressure drop of check valve and line at Q_nom" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="200000" min="100" max="1e9" nominal="200000"/>
    </ScalarVariable>
    <ScalarVariable name="supply.p_crack" valueReference="121" description="The check valve opens fully over this pressure difference" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="50000" min="1" max="1e8" nominal="50000"/>
    </ScalarVariable>
    <ScalarVariable name="supply.V_line" valueReference="122" description="Volume between the check valve and the servovalve, passive jack excluded" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="1e-4" min="1e-9" max="10" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="supply.V_acc" valueReference="123" description="Compensation: accumulator gas volume at its precharge (0 = none)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="0.001" min="0" max="10" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="supply.p_acc" valueReference="124" description="Compensation: accumulator precharge pressure" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="1.4e7" min="100000" max="1e9" nominal="1.4e7"/>
    </ScalarVariable>
    <ScalarVariable name="supply.p_relief" valueReference="125" description="Compensation: relief valve cracking pressure (to tank; 1e10 = none)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="2.5e7" min="100000" max="1e10" nominal="2.5e7"/>
    </ScalarVariable>
    <ScalarVariable name="supply.dp_relief" valueReference="126" description="Relief valve: it opens fully over this pressure rise" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="500000" min="1" max="1e8" nominal="500000"/>
    </ScalarVariable>
    <ScalarVariable name="supply.G_relief" valueReference="127" description="Relief valve: flow per pressure above full opening" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="(L/min)/bar" start="1e-9" min="0" max="0.001" nominal="1e-9"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.beta" valueReference="128" description="Effective bulk modulus of the fluid" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="1.5e9" min="100000" max="1e12" nominal="1.5e9"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.p_vap" valueReference="129" description="Vapour pressure (cavitation floor)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="2300" min="1" max="1000000" nominal="2300"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.alpha_air" valueReference="130" description="Extension: entrained air volume fraction at 1 bar (0 = baseline)" causality="parameter" variability="fixed">
      <Real start="0" min="0" max="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="load.m" valueReference="131" description="Moving mass: primary jack rod, carriage, passive jacks&apos; moving tubes and payload" causality="parameter" variability="fixed">
      <Real unit="kg" start="50" min="1e-6" max="1000000" nominal="50"/>
    </ScalarVariable>
    <ScalarVariable name="load.incline" valueReference="132" description="Inclination of the axis: 0 horizontal, +pi/2 extending straight up (gravity m g sin(incline) resists extension)" causality="parameter" variability="tunable">
      <Real unit="rad" displayUnit="deg" start="0" min="-1.5707963267948966" max="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="load.F_offset" valueReference="133" description="Constant force resisting extension (seed 000 Table 4 offset, plus the passive jacks&apos; pressure force at the nominal supply)" causality="parameter" variability="tunable">
      <Real unit="N" displayUnit="kN" start="2702.72" min="-1e9" max="1e9" nominal="2702.72"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b_v" valueReference="134" description="Viscous friction coefficient (seed 000 Table 4)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="20600" min="0" max="1e9" nominal="20600"/>
    </ScalarVariable>
    <ScalarVariable name="friction.F_c" valueReference="135" description="Dry (Coulomb) friction force (seed 000 Table 4)" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" start="214" min="0" max="1e9" nominal="214"/>
    </ScalarVariable>
    <ScalarVariable name="friction.F_s" valueReference="136" description="Static (Stribeck peak) friction force; F_s = F_c: no Stribeck effect" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" start="214" min="0" max="1e9" nominal="214"/>
    </ScalarVariable>
    <ScalarVariable name="friction.v_s" valueReference="137" description="Stribeck velocity" causality="parameter" variability="fixed">
      <Real unit="m/s" displayUnit="mm/s" start="0.01" min="1e-9" max="1000000" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="friction.v_reg" valueReference="138" description="Regularisation velocity of sign(v)" causality="parameter" variability="fixed">
      <Real unit="m/s" displayUnit="mm/s" start="0.001" min="1e-9" max="1000000" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="stop.k" valueReference="139" description="End-stop stiffness (steel head on a 50 mm rod)" causality="parameter" variability="fixed">
      <Real unit="N/m" start="1e8" min="0" max="1e13" nominal="1e8"/>
    </ScalarVariable>
    <ScalarVariable name="stop.d" valueReference="140" description="End-stop damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="100000" min="0" max="1e10" nominal="100000"/>
    </ScalarVariable>
    <ScalarVariable name="state.x_v" valueReference="1000" description="Continuous state x_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="state.v_v" valueReference="1001" description="Continuous state v_v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="state.p_A" valueReference="1002" description="Continuous state p_A of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.p_B" valueReference="1003" description="Continuous state p_B of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.p_Sv" valueReference="1004" description="Continuous state p_Sv of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.x" valueReference="1005" description="Continuous state x of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="state.v" valueReference="1006" description="Continuous state v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.x_v)" valueReference="1100" description="Time derivative of state.x_v (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="71"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.v_v)" valueReference="1101" description="Time derivative of state.v_v (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="72"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.p_A)" valueReference="1102" description="Time derivative of state.p_A (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="73"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.p_B)" valueReference="1103" description="Time derivative of state.p_B (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="74"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.p_Sv)" valueReference="1104" description="Time derivative of state.p_Sv (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="75"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.x)" valueReference="1105" description="Time derivative of state.x (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="76"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.v)" valueReference="1106" description="Time derivative of state.v (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="77"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="4"/>
      <Unknown index="16" dependencies="4"/>
      <Unknown index="17" dependencies="3"/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies="4"/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="78" dependencies="72"/>
      <Unknown index="79" dependencies="1 71 72"/>
      <Unknown index="80" dependencies="4 5 6 71 73 74 75 76 77"/>
      <Unknown index="81" dependencies="4 5 6 71 73 74 75 76 77"/>
      <Unknown index="82" dependencies="3 5 6 71 73 74 75 76 77"/>
      <Unknown index="83" dependencies="77"/>
      <Unknown index="84" dependencies="2 4 73 74 75 76 77"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="7" dependencies="28"/>
      <Unknown index="8" dependencies="29"/>
      <Unknown index="9" dependencies="2 3 4 22 25 38 39 44 45 61 62 63"/>
      <Unknown index="10" dependencies="3 4 22 26"/>
      <Unknown index="11" dependencies="3 22 27"/>
      <Unknown index="12" dependencies="24"/>
      <Unknown index="13" dependencies="2 3 4 22 25 26 38 39 44 45 61 62 63"/>
      <Unknown index="14" dependencies="29 47 48 64 65 66 67 68"/>
      <Unknown index="15" dependencies="2 3 4 22 24 25 27 30 31 34 35 37 38 39 44 45 61 62 63"/>
      <Unknown index="16" dependencies="3 4 22 24 26 27 30 31 34 35 37"/>
      <Unknown index="17" dependencies="3 22 27 49 50 51"/>
      <Unknown index="18" dependencies="2 3 4 22 24 25 26 27 30 31 34 35 37 38 39 44 45 61 62 63"/>
      <Unknown index="19" dependencies="2 3 4 22 24 25 26 27 29 30 31 34 35 37 38 39 44 45 55 56 57 61 62 63"/>
      <Unknown index="20" dependencies="2 3 4 22 25 26 38 39 43 44 45 61 62 63"/>
      <Unknown index="21" dependencies="22 27 55 56 57"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="WaterEhaRig" instantiationToken="{fbb86716-4955-62bf-9f40-63f844858daa}" description="Pump-controlled cylinder rig (the EHA bench of docs/real-recordings.md): a pump at the logged motor speed feeds through a closed-centre 4/3 on/off valve, hoses and line accumulators a single-rod cylinder under a loading device" author="WaterJoint" version="0.1.0" generationTool="WaterJoint" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="WaterEhaRig" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="WaterEhaRig" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="1/Pa">
      <BaseUnit kg="-1" m="1" s="2"/>
    </Unit>
    <Unit name="rpm">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
    </Unit>
    <Unit name="m3/rev">
      <BaseUnit m="3" rad="-1" factor="0.15915494309189535"/>
      <DisplayUnit name="cm3/rev" factor="1000000"/>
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
    <Float64 name="time" valueReference="1300" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="n" valueReference="0" description="Motor speed as logged; the pump delivers pump.D pump.speed_gain n less its leakage" causality="input" variability="continuous" unit="rpm" min="-100000" max="100000" nominal="1000" start="0"/>
    <Float64 name="u" valueReference="1" description="Valve command as the firmware reads it: above valve.u_deadband P to A (extend), below its negative P to B, centred between" causality="input" variability="continuous" min="-1000000" max="1000000" nominal="100" start="0"/>
    <Float64 name="p_amb" valueReference="2" description="Ambient pressure (absolute): the zero of gauge pressures, the vented rod side" causality="input" variability="continuous" unit="Pa" displayUnit="bar" min="20000" max="120000" nominal="100000" start="101325"/>
    <Float64 name="x" valueReference="10" description="Piston position as the encoder reads it (0 where the run starts), positive extending" causality="output" variability="continuous" unit="m" displayUnit="um" nominal="0.01"/>
    <Float64 name="v" valueReference="11" description="Piston velocity, positive extending" causality="output" variability="continuous" unit="m/s" displayUnit="mm/s" nominal="0.01"/>
    <Float64 name="p_A" valueReference="12" description="Pressure of line A, the cap side (absolute)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1000000"/>
    <Float64 name="p_B" valueReference="13" description="Pressure of line B, the rod side (absolute)" causality="output" variability="continuous" unit="Pa" displayUnit="bar" nominal="1000000"/>
    <Float64 name="Q_pump" valueReference="14" description="Flow the pump delivers" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    <Float64 name="Q_accA" valueReference="15" description="Flow from accumulator A into line A" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    <Float64 name="Q_accB" valueReference="16" description="Flow from accumulator B into line B" causality="output" variability="continuous" unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    <Float64 name="F_load" valueReference="17" description="Force of the loading device, resisting extension" causality="output" variability="continuous" unit="N" displayUnit="kN" nominal="1000"/>
    <Float64 name="F_fric" valueReference="18" description="Friction and rod damping, resisting motion" causality="output" variability="continuous" unit="N" displayUnit="kN" nominal="1000"/>
    <Float64 name="V_fA" valueReference="19" description="Oil in accumulator A" causality="output" variability="continuous" unit="m3" displayUnit="L" nominal="1e-4"/>
    <Float64 name="V_fB" valueReference="20" description="Oil in accumulator B" causality="output" variability="continuous" unit="m3" displayUnit="L" nominal="1e-4"/>
    <Float64 name="p_A_0" valueReference="30" description="Initial pressure of line A (absolute)" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e9" nominal="1000000" start="101325"/>
    <Float64 name="p_B_0" valueReference="31" description="Initial pressure of line B (absolute)" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e9" nominal="1000000" start="101325"/>
    <Float64 name="x_0" valueReference="32" description="Initial encoder reading; must lie inside the stroke" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="-1" max="1" nominal="0.01" start="0"/>
    <Float64 name="v_0" valueReference="33" description="Initial piston velocity" causality="parameter" variability="fixed" unit="m/s" displayUnit="mm/s" min="-10" max="10" nominal="0.01" start="0"/>
    <Float64 name="pump.D" valueReference="100" description="Displacement per revolution of the logged shaft speed" causality="parameter" variability="fixed" unit="m3/rev" displayUnit="cm3/rev" min="1e-9" max="0.001" nominal="1.6e-6" start="1.6e-6"/>
    <Float64 name="pump.speed_gain" valueReference="101" description="True shaft speed per logged speed (only D * speed_gain acts on the flow)" causality="parameter" variability="fixed" min="0.1" max="10" nominal="1" start="1"/>
    <Float64 name="pump.eta_v" valueReference="102" description="Volumetric efficiency at n_nom and dp_nom (sets the leakage)" causality="parameter" variability="fixed" min="0" max="1" nominal="0.92" start="0.92"/>
    <Float64 name="pump.n_nom" valueReference="103" description="Nominal speed of the efficiency point" causality="parameter" variability="fixed" unit="rpm" min="1" max="100000" nominal="1500" start="1500"/>
    <Float64 name="pump.dp_nom" valueReference="104" description="Nominal pressure rise of the efficiency point" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1000" max="1e9" nominal="2.5e7" start="2.5e7"/>
    <Float64 name="valve.u_deadband" valueReference="105" description="Dead band of the command: |u| at or below it centres the valve" causality="parameter" variability="fixed" min="0" max="1000000" nominal="112" start="112"/>
    <Float64 name="valve.t_switch" valueReference="106" description="Switching time: the valve acts on the command this long ago" causality="parameter" variability="fixed" unit="s" displayUnit="ms" min="0" max="1" start="0"/>
    <Float64 name="hose.L_valve" valueReference="107" description="Hose from the valve port to the node" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="0" max="100" nominal="2" start="2"/>
    <Float64 name="hose.L_cyl" valueReference="108" description="Hose from the node to the cylinder port" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="0" max="100" nominal="1" start="1"/>
    <Float64 name="hose.d" valueReference="109" description="Hose bore" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="1e-4" max="0.1" nominal="0.005" start="0.005"/>
    <Float64 name="hose.k_wall" valueReference="110" description="Extension: wall compliance per unit of hose volume (0 = rigid hoses, the documented model)" causality="parameter" variability="fixed" unit="1/Pa" min="0" max="1e-6" start="0"/>
    <Float64 name="accumulator.V_c" valueReference="111" description="Gas volume at the precharge" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-7" max="1" nominal="3.5e-4" start="3.5e-4"/>
    <Float64 name="accumulator.p_pre" valueReference="112" description="Precharge pressure (gauge)" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="0" max="1e8" nominal="200000" start="200000"/>
    <Float64 name="accumulator.kappa" valueReference="113" description="Polytropic index of the gas (not documented: adiabatic assumed)" causality="parameter" variability="fixed" min="1" max="1.67" nominal="1.4" start="1.4"/>
    <Float64 name="accumulator.G" valueReference="114" description="Conductance of the on/off valve when open (not documented)" causality="parameter" variability="fixed" unit="m3/(s.Pa)" displayUnit="(L/min)/bar" min="1e-14" max="1e-6" nominal="2e-10" start="2e-10"/>
    <Float64 name="accumulator.dp_switch" valueReference="115" description="The on/off valve goes from shut to open over this difference of the line pressures" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1e7" nominal="10000" start="10000"/>
    <Float64 name="cylinder.A_A" valueReference="116" description="Cap-side piston area (50 mm bore)" causality="parameter" variability="fixed" unit="m2" displayUnit="cm2" min="1e-8" max="1" nominal="0.0019635" start="0.0019635"/>
    <Float64 name="cylinder.A_B" valueReference="117" description="Rod-side annulus area (50 mm bore, 25 mm rod)" causality="parameter" variability="fixed" unit="m2" displayUnit="cm2" min="1e-8" max="1" nominal="0.0014726" start="0.0014726"/>
    <Float64 name="cylinder.stroke" valueReference="118" description="Stroke: x runs from 0 (fully retracted) to stroke" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="0.001" max="100" nominal="1.2" start="1.2"/>
    <Float64 name="cylinder.V_0A" valueReference="119" description="Dead volume of the cap chamber and its line to the valve" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-9" max="10" nominal="1e-4" start="1e-4"/>
    <Float64 name="cylinder.V_0B" valueReference="120" description="Dead volume of the rod chamber and its line to the valve" causality="parameter" variability="fixed" unit="m3" displayUnit="L" min="1e-9" max="10" nominal="1e-4" start="1e-4"/>
    <Float64 name="cylinder.C_L" valueReference="121" description="Cross-piston laminar leakage coefficient (A to B)" causality="parameter" variability="fixed" unit="m3/(s.Pa)" displayUnit="(L/min)/bar" min="0" max="1e-6" nominal="1e-13" start="1e-13"/>
    <Float64 name="friction.b_v" valueReference="122" description="Viscous friction coefficient (seed 000 Table 4)" causality="parameter" variability="fixed" unit="N.s/m" min="0" max="1e9" nominal="20600" start="20600"/>
    <Float64 name="friction.F_c" valueReference="123" description="Dry (Coulomb) friction force (seed 000 Table 4)" causality="parameter" variability="fixed" unit="N" displayUnit="kN" min="0" max="1e9" nominal="214" start="214"/>
    <Float64 name="friction.F_s" valueReference="124" description="Static (Stribeck peak) friction force; F_s = F_c: no Stribeck effect" causality="parameter" variability="fixed" unit="N" displayUnit="kN" min="0" max="1e9" nominal="214" start="214"/>
    <Float64 name="friction.v_s" valueReference="125" description="Stribeck velocity" causality="parameter" variability="fixed" unit="m/s" displayUnit="mm/s" min="1e-9" max="1000000" nominal="0.01" start="0.01"/>
    <Float64 name="friction.v_reg" valueReference="126" description="Regularisation velocity of sign(v)" causality="parameter" variability="fixed" unit="m/s" displayUnit="mm/s" min="1e-9" max="1000000" nominal="0.001" start="0.001"/>
    <Float64 name="stop.k" valueReference="127" description="End-stop stiffness (steel head on a 50 mm rod)" causality="parameter" variability="fixed" unit="N/m" min="0" max="1e13" nominal="1e8" start="1e8"/>
    <Float64 name="stop.d" valueReference="128" description="End-stop damping" causality="parameter" variability="fixed" unit="N.s/m" min="0" max="1e10" nominal="100000" start="100000"/>
    <Float64 name="load.m" valueReference="129" description="Moving mass (piston, rod and loading device)" causality="parameter" variability="fixed" unit="kg" min="1e-6" max="1000000" nominal="1" start="1"/>
    <Float64 name="load.d_rod" valueReference="130" description="Damping of rod and device (not documented; the documented 1 kg on undamped oil springs rings at ~1.3 kHz, and 3000 N.s/m is 37 N at 12.5 mm/s)" causality="parameter" variability="fixed" unit="N.s/m" min="0" max="1e7" nominal="3000" start="3000"/>
    <Float64 name="load.F" valueReference="131" description="Load force resisting extension (the recording&apos;s load level)" causality="parameter" variability="tunable" unit="N" displayUnit="kN" min="-1000000" max="1000000" start="0"/>
    <Float64 name="load.x_free" valueReference="132" description="Extension: position where the device takes the rod (-1 m = from the start, the documented model)" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="-1" max="0.1" nominal="1" start="-1"/>
    <Float64 name="load.x_engage" valueReference="133" description="Extension: travel over which the force builds up after x_free" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="0" max="0.1" start="0"/>
    <Float64 name="load.F_ret" valueReference="134" description="Extension: force resisting extension left once released (negative: the device pushes the retracting rod back)" causality="parameter" variability="tunable" unit="N" displayUnit="kN" min="-1000000" max="1000000" start="0"/>
    <Float64 name="load.tau_release" valueReference="135" description="Extension: release time of the load after the valve goes to retract (0 = at once)" causality="parameter" variability="tunable" unit="s" displayUnit="ms" min="0" max="100" start="0"/>
    <Float64 name="fluid.beta" valueReference="136" description="Effective bulk modulus of the fluid" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="100000" max="1e12" nominal="1.5e9" start="1.5e9"/>
    <Float64 name="fluid.p_vap" valueReference="137" description="Vapour pressure (cavitation floor)" causality="parameter" variability="fixed" unit="Pa" displayUnit="bar" min="1" max="1000000" nominal="2300" start="2300"/>
    <Float64 name="fluid.alpha_air" valueReference="138" description="Extension: entrained air volume fraction at 1 bar (0 = baseline)" causality="parameter" variability="fixed" min="0" max="0.5" start="0"/>
    <Float64 name="encoder.x_stop" valueReference="139" description="Reading at the retracted stop (not documented; the L5 retractions reach -0.9 mm)" causality="parameter" variability="fixed" unit="m" displayUnit="um" min="-0.1" max="0" nominal="0.001" start="-0.001"/>
    <Float64 name="state.p_A" valueReference="1000" description="Continuous state p_A of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.p_B" valueReference="1001" description="Continuous state p_B of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="state.x" valueReference="1002" description="Continuous state x of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="state.v" valueReference="1003" description="Continuous state v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="state.V_fA" valueReference="1004" description="Continuous state V_fA of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m3"/>
    <Float64 name="state.V_fB" valueReference="1005" description="Continuous state V_fB of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" unit="m3"/>
    <Float64 name="der(state.p_A)" valueReference="1100" description="Time derivative of state.p_A (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1000"/>
    <Float64 name="der(state.p_B)" valueReference="1101" description="Time derivative of state.p_B (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1001"/>
    <Float64 name="der(state.x)" valueReference="1102" description="Time derivative of state.x (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1002"/>
    <Float64 name="der(state.v)" valueReference="1103" description="Time derivative of state.v (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1003"/>
    <Float64 name="der(state.V_fA)" valueReference="1104" description="Time derivative of state.V_fA (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1004"/>
    <Float64 name="der(state.V_fB)" valueReference="1105" description="Time derivative of state.V_fB (fmi3GetContinuousStateDerivatives)" causality="local" variability="continuous" derivative="1005"/>
    <Float64 name="indicator.floor_p_A" valueReference="1200" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.floor_p_B" valueReference="1201" description="Event indicator of the cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" causality="local" variability="continuous"/>
    <Float64 name="indicator.lower_stop" valueReference="1202" description="Event indicator of the end stop: the distance to where its spring-damper acts" causality="local" variability="continuous"/>
    <Float64 name="indicator.upper_stop" valueReference="1203" description="Event indicator of the end stop: the distance to where its spring-damper acts" causality="local" variability="continuous"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies="0 1"/>
    <Output valueReference="15" dependencies="2"/>
    <Output valueReference="16" dependencies="2"/>
    <Output valueReference="17" dependencies="1"/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <ContinuousStateDerivative valueReference="1100" dependencies="2 1000 1001 1002 1003 1004"/>
    <ContinuousStateDerivative valueReference="1101" dependencies="2 1000 1001 1002 1003 1005"/>
    <ContinuousStateDerivative valueReference="1102" dependencies="1003"/>
    <ContinuousStateDerivative valueReference="1103" dependencies="2 1000 1001 1002 1003"/>
    <ContinuousStateDerivative valueReference="1104" dependencies="2 1000 1001 1004"/>
    <ContinuousStateDerivative valueReference="1105" dependencies="2 1000 1001 1005"/>
    <InitialUnknown valueReference="10" dependencies="32"/>
    <InitialUnknown valueReference="11" dependencies="33"/>
    <InitialUnknown valueReference="12" dependencies="30"/>
    <InitialUnknown valueReference="13" dependencies="31"/>
    <InitialUnknown valueReference="14" dependencies="0 1 30 31 100 101 102 103 104 105 106"/>
    <InitialUnknown valueReference="15" dependencies="2 30 31 111 112 113 114 115"/>
    <InitialUnknown valueReference="16" dependencies="2 30 31 111 112 113 114 115"/>
    <InitialUnknown valueReference="17" dependencies="1 32 105 106 129 131 132 133 134 135"/>
    <InitialUnknown valueReference="18" dependencies="33 122 123 124 125 126 130"/>
    <InitialUnknown valueReference="19" dependencies="2 30 111 112 113"/>
    <InitialUnknown valueReference="20" dependencies="2 31 111 112 113"/>
    <InitialUnknown valueReference="1000"/>
    <InitialUnknown valueReference="1001"/>
    <InitialUnknown valueReference="1002"/>
    <InitialUnknown valueReference="1003"/>
    <InitialUnknown valueReference="1004"/>
    <InitialUnknown valueReference="1005"/>
    <InitialUnknown valueReference="1100"/>
    <InitialUnknown valueReference="1101"/>
    <InitialUnknown valueReference="1102"/>
    <InitialUnknown valueReference="1103"/>
    <InitialUnknown valueReference="1104"/>
    <InitialUnknown valueReference="1105"/>
    <EventIndicator valueReference="1200"/>
    <EventIndicator valueReference="1201"/>
    <EventIndicator valueReference="1202"/>
    <EventIndicator valueReference="1203"/>
  </ModelStructure>
</fmiModelDescription>
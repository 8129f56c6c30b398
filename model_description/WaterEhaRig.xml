<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WaterEhaRig" guid="{6a7297ce-6211-47ed-71d8-158f3ed4c6d2}" description="Pump-controlled cylinder rig (the EHA bench of docs/real-recordings.md): a pump at the logged motor speed feeds through a closed-centre 4/3 on/off valve, hoses and line accumulators a single-rod cylinder under a loading device" author="WaterJoint" version="0.1.0" generationTool="WaterJoint" variableNamingConvention="structured" numberOfEventIndicators="4">
  <ModelExchange modelIdentifier="WaterEhaRig" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="WaterEhaRig" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <ScalarVariable name="n" valueReference="0" description="Motor speed as logged; the pump delivers pump.D pump.speed_gain n less its leakage" causality="input" variability="continuous">
      <Real unit="rpm" start="0" min="-100000" max="100000" nominal="1000"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="1" description="Valve command as the firmware reads it: above valve.u_deadband P to A (extend), below its negative P to B, centred between" causality="input" variability="continuous">
      <Real start="0" min="-1000000" max="1000000" nominal="100"/>
    </ScalarVariable>
    <ScalarVariable name="p_amb" valueReference="2" description="Ambient pressure (absolute): the zero of gauge pressures, the vented rod side" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="101325" min="20000" max="120000" nominal="100000"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="10" description="Piston position as the encoder reads it (0 where the run starts), positive extending" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="11" description="Piston velocity, positive extending" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="p_A" valueReference="12" description="Pressure of line A, the cap side (absolute)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="p_B" valueReference="13" description="Pressure of line B, the rod side (absolute)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" nominal="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="Q_pump" valueReference="14" description="Flow the pump delivers" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="Q_accA" valueReference="15" description="Flow from accumulator A into line A" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="Q_accB" valueReference="16" description="Flow from accumulator B into line B" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" nominal="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="F_load" valueReference="17" description="Force of the loading device, resisting extension" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" nominal="1000"/>
    </ScalarVariable>
    <ScalarVariable name="F_fric" valueReference="18" description="Friction and rod damping, resisting motion" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" nominal="1000"/>
    </ScalarVariable>
    <ScalarVariable name="V_fA" valueReference="19" description="Oil in accumulator A" causality="output" variability="continuous">
      <Real unit="m3" displayUnit="L" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="V_fB" valueReference="20" description="Oil in accumulator B" causality="output" variability="continuous">
      <Real unit="m3" displayUnit="L" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="p_A_0" valueReference="30" description="Initial pressure of line A (absolute)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="101325" min="0" max="1e9" nominal="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="p_B_0" valueReference="31" description="Initial pressure of line B (absolute)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="101325" min="0" max="1e9" nominal="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="x_0" valueReference="32" description="Initial encoder reading; must lie inside the stroke" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="0" min="-1" max="1" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="v_0" valueReference="33" description="Initial piston velocity" causality="parameter" variability="fixed">
      <Real unit="m/s" displayUnit="mm/s" start="0" min="-10" max="10" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="pump.D" valueReference="100" description="Displacement per revolution of the logged shaft speed" causality="parameter" variability="fixed">
      <Real unit="m3/rev" displayUnit="cm3/rev" start="1.6e-6" min="1e-9" max="0.001" nominal="1.6e-6"/>
    </ScalarVariable>
    <ScalarVariable name="pump.speed_gain" valueReference="101" description="True shaft speed per logged speed (only D * speed_gain acts on the flow)" causality="parameter" variability="fixed">
      <Real start="1" min="0.1" max="10" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="pump.eta_v" valueReference="102" description="Volumetric efficiency at n_nom and dp_nom (sets the leakage)" causality="parameter" variability="fixed">
      <Real start="0.92" min="0" max="1" nominal="0.92"/>
    </ScalarVariable>
    <ScalarVariable name="pump.n_nom" valueReference="103" description="Nominal speed of the efficiency point" causality="parameter" variability="fixed">
      <Real unit="rpm" start="1500" min="1" max="100000" nominal="1500"/>
    </ScalarVariable>
    <ScalarVariable name="pump.dp_nom" valueReference="104" description="Nominal pressure rise of the efficiency point" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="2.5e7" min="1000" max="1e9" nominal="2.5e7"/>
    </ScalarVariable>
    <ScalarVariable name="valve.u_deadband" valueReference="105" description="Dead band of the command: |u| at or below it centres the valve" causality="parameter" variability="fixed">
      <Real start="112" min="0" max="1000000" nominal="112"/>
    </ScalarVariable>
    <ScalarVariable name="valve.t_switch" valueReference="106" description="Switching time: the valve acts on the command this long ago" causality="parameter" variability="fixed">
      <Real unit="s" displayUnit="ms" start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="hose.L_valve" valueReference="107" description="Hose from the valve port to the node" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="2" min="0" max="100" nominal="2"/>
    </ScalarVariable>
    <ScalarVariable name="hose.L_cyl" valueReference="108" description="Hose from the node to the cylinder port" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="1" min="0" max="100" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="hose.d" valueReference="109" description="Hose bore" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="0.005" min="1e-4" max="0.1" nominal="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="hose.k_wall" valueReference="110" description="Extension: wall compliance per unit of hose volume (0 = rigid hoses, the documented model)" causality="parameter" variability="fixed">
      <Real unit="1/Pa" start="0" min="0" max="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.V_c" valueReference="111" description="Gas volume at the precharge" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="3.5e-4" min="1e-7" max="1" nominal="3.5e-4"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.p_pre" valueReference="112" description="Precharge pressure (gauge)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="200000" min="0" max="1e8" nominal="200000"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.kappa" valueReference="113" description="Polytropic index of the gas (not documented: adiabatic assumed)" causality="parameter" variability="fixed">
      <Real start="1.4" min="1" max="1.67" nominal="1.4"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.G" valueReference="114" description="Conductance of the on/off valve when open (not documented)" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="(L/min)/bar" start="2e-10" min="1e-14" max="1e-6" nominal="2e-10"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.dp_switch" valueReference="115" description="The on/off valve goes from shut to open over this difference of the line pressures" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="10000" min="1" max="1e7" nominal="10000"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.A_A" valueReference="116" description="Cap-side piston area (50 mm bore)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" start="0.0019635" min="1e-8" max="1" nominal="0.0019635"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.A_B" valueReference="117" description="Rod-side annulus area (50 mm bore, 25 mm rod)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" start="0.0014726" min="1e-8" max="1" nominal="0.0014726"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.stroke" valueReference="118" description="Stroke: x runs from 0 (fully retracted) to stroke" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="1.2" min="0.001" max="100" nominal="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.V_0A" valueReference="119" description="Dead volume of the cap chamber and its line to the valve" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="1e-4" min="1e-9" max="10" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.V_0B" valueReference="120" description="Dead volume of the rod chamber and its line to the valve" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" start="1e-4" min="1e-9" max="10" nominal="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.C_L" valueReference="121" description="Cross-piston laminar leakage coefficient (A to B)" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="(L/min)/bar" start="1e-13" min="0" max="1e-6" nominal="1e-13"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b_v" valueReference="122" description="Viscous friction coefficient (seed 000 Table 4)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="20600" min="0" max="1e9" nominal="20600"/>
    </ScalarVariable>
    <ScalarVariable name="friction.F_c" valueReference="123" description="Dry (Coulomb) friction force (seed 000 Table 4)" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" start="214" min="0" max="1e9" nominal="214"/>
    </ScalarVariable>
    <ScalarVariable name="friction.F_s" valueReference="124" description="Static (Stribeck peak) friction force; F_s = F_c: no Stribeck effect" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" start="214" min="0" max="1e9" nominal="214"/>
    </ScalarVariable>
    <ScalarVariable name="friction.v_s" valueReference="125" description="Stribeck velocity" causality="parameter" variability="fixed">
      <Real unit="m/s" displayUnit="mm/s" start="0.01" min="1e-9" max="1000000" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="friction.v_reg" valueReference="126" description="Regularisation velocity of sign(v)" causality="parameter" variability="fixed">
      <Real unit="m/s" displayUnit="mm/s" start="0.001" min="1e-9" max="1000000" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="stop.k" valueReference="127" description="End-stop stiffness (steel head on a 50 mm rod)" causality="parameter" variability="fixed">
      <Real unit="N/m" start="1e8" min="0" max="1e13" nominal="1e8"/>
    </ScalarVariable>
    <ScalarVariable name="stop.d" valueReference="128" description="End-stop damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="100000" min="0" max="1e10" nominal="100000"/>
    </ScalarVariable>
    <ScalarVariable name="load.m" valueReference="129" description="Moving mass (piston, rod and loading device)" causality="parameter" variability="fixed">
      <Real unit="kg" start="1" min="1e-6" max="1000000" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="load.d_rod" valueReference="130" description="Damping of rod and device (not documented; the documented 1 kg on undamped oil springs rings at ~1.3 kHz, and 3000 N.s/m is 37 N at 12.5 mm/s)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="3000" min="0" max="1e7" nominal="3000"/>
    </ScalarVariable>
    <ScalarVariable name="load.F" valueReference="131" description="Load force resisting extension (the recording&apos;s load level)" causality="parameter" variability="tunable">
      <Real unit="N" displayUnit="kN" start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="load.x_free" valueReference="132" description="Extension: position where the device takes the rod (-1 m = from the start, the documented model)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="-1" min="-1" max="0.1" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="load.x_engage" valueReference="133" description="Extension: travel over which the force builds up after x_free" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="0" min="0" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="load.F_ret" valueReference="134" description="Extension: force resisting extension left once released (negative: the device pushes the retracting rod back)" causality="parameter" variability="tunable">
      <Real unit="N" displayUnit="kN" start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="load.tau_release" valueReference="135" description="Extension: release time of the load after the valve goes to retract (0 = at once)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" start="0" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.beta" valueReference="136" description="Effective bulk modulus of the fluid" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="1.5e9" min="100000" max="1e12" nominal="1.5e9"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.p_vap" valueReference="137" description="Vapour pressure (cavitation floor)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="2300" min="1" max="1000000" nominal="2300"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.alpha_air" valueReference="138" description="Extension: entrained air volume fraction at 1 bar (0 = baseline)" causality="parameter" variability="fixed">
      <Real start="0" min="0" max="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.x_stop" valueReference="139" description="Reading at the retracted stop (not documented; the L5 retractions reach -0.9 mm)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="um" start="-0.001" min="-0.1" max="0" nominal="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="state.p_A" valueReference="1000" description="Continuous state p_A of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.p_B" valueReference="1001" description="Continuous state p_B of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="state.x" valueReference="1002" description="Continuous state x of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="state.v" valueReference="1003" description="Continuous state v of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="state.V_fA" valueReference="1004" description="Continuous state V_fA of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="state.V_fB" valueReference="1005" description="Continuous state V_fB of Model Exchange (0 and constant in a configuration without it)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.p_A)" valueReference="1100" description="Time derivative of state.p_A (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="59"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.p_B)" valueReference="1101" description="Time derivative of state.p_B (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="60"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.x)" valueReference="1102" description="Time derivative of state.x (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="61"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.v)" valueReference="1103" description="Time derivative of state.v (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="62"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.V_fA)" valueReference="1104" description="Time derivative of state.V_fA (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="63"/>
    </ScalarVariable>
    <ScalarVariable name="der(state.V_fB)" valueReference="1105" description="Time derivative of state.V_fB (fmi2GetDerivatives)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="64"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="1 2"/>
      <Unknown index="9" dependencies="3"/>
      <Unknown index="10" dependencies="3"/>
      <Unknown index="11" dependencies="2"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="65" dependencies="3 59 60 61 62 63"/>
      <Unknown index="66" dependencies="3 59 60 61 62 64"/>
      <Unknown index="67" dependencies="62"/>
      <Unknown index="68" dependencies="3 59 60 61 62"/>
      <Unknown index="69" dependencies="3 59 60 63"/>
      <Unknown index="70" dependencies="3 59 60 64"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="17"/>
      <Unknown index="5" dependencies="18"/>
      <Unknown index="6" dependencies="15"/>
      <Unknown index="7" dependencies="16"/>
      <Unknown index="8" dependencies="1 2 15 16 19 20 21 22 23 24 25"/>
      <Unknown index="9" dependencies="3 15 16 30 31 32 33 34"/>
      <Unknown index="10" dependencies="3 15 16 30 31 32 33 34"/>
      <Unknown index="11" dependencies="2 17 24 25 48 50 51 52 53 54"/>
      <Unknown index="12" dependencies="18 41 42 43 44 45 49"/>
      <Unknown index="13" dependencies="3 15 30 31 32"/>
      <Unknown index="14" dependencies="3 16 30 31 32"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
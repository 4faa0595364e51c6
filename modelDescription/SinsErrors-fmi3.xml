<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SinsErrors" instantiationToken="{71ccedbe-4558-534c-a121-aa1093c9b49d}" description="Strapdown INS error dynamics (Schuler loop after Matveev, Tula State University; Earth rate; vertical channel): attitude, velocity and position errors from gyro and accelerometer noise and biases, with their predicted 1-sigma envelopes" author="SinsErrors developers" version="0.1.0" license="MIT" generationTool="sinsfmu 0.1.0 (native C99)" generationDateAndTime="2026-12-17T17:57:42Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="SinsErrors" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
      <DisplayUnit name="deg/h" factor="206264.80624709636"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s0.5">
      <DisplayUnit name="deg/h0.5" factor="3437.746770784939"/>
      <DisplayUnit name="deg/s0.5" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s1.5">
      <DisplayUnit name="deg/h1.5" factor="12375888.374825781"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
      <DisplayUnit name="ug" factor="101971.62129779284"/>
      <DisplayUnit name="mg" factor="101.97162129779284"/>
    </Unit>
    <Unit name="m/s1.5">
      <DisplayUnit name="m/s/h0.5" factor="60.0"/>
      <DisplayUnit name="ug/Hz0.5" factor="101971.62129779284"/>
    </Unit>
    <Unit name="m/s2.5">
      <DisplayUnit name="ug/h0.5" factor="6118297.2778675705"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="km" factor="0.001"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="min" factor="0.016666666666666666"/>
      <DisplayUnit name="h" factor="0.0002777777777777778"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard (a step that could not be taken)"/>
    <Category name="logStatusError" description="Messages with status fmi2Error (bad parameter or input)"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="180" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="74" description="Simulation time [s]" causality="independent" variability="continuous" unit="s"/>
    <Int32 name="mode" valueReference="0" description="Model: 1 = schuler (the paper's decoupled channels), 2 = earth_rate (Earth-rate and Coriolis coupling at latitude)" causality="parameter" variability="fixed" min="1" max="2" start="1"/>
    <Float64 name="gyro.arw" valueReference="1" description="Gyro angle random walk, white rate noise density [rad/s0.5]" causality="parameter" variability="fixed" unit="rad/s0.5" displayUnit="deg/h0.5" min="0.0" max="0.1" start="0.0008727"/>
    <Float64 name="gyro.turn_on_bias_sigma" valueReference="2" description="Gyro turn-on bias 1-sigma, random constant per run [rad/s]" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/h" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="gyro.markov_bias_sigma" valueReference="3" description="Gyro Gauss-Markov bias steady-state 1-sigma [rad/s]" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/h" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="gyro.markov_bias_time" valueReference="4" description="Gyro Gauss-Markov bias correlation time, &gt; 0 [s]" causality="parameter" variability="fixed" unit="s" min="1.0" max="1000000000.0" start="100.0"/>
    <Float64 name="gyro.rate_random_walk" valueReference="5" description="Gyro rate random walk density [rad/s1.5]" causality="parameter" variability="fixed" unit="rad/s1.5" displayUnit="deg/h1.5" min="0.0" max="0.01" start="0.0"/>
    <Float64 name="gyro.bias.x" valueReference="6" description="Gyro known constant bias, axis x (north) [rad/s]" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/h" min="-1.0" max="1.0" start="0.0"/>
    <Float64 name="gyro.bias.y" valueReference="7" description="Gyro known constant bias, axis y (east) [rad/s]" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/h" min="-1.0" max="1.0" start="0.0"/>
    <Float64 name="gyro.bias.z" valueReference="8" description="Gyro known constant bias, axis z (down) [rad/s]" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/h" min="-1.0" max="1.0" start="0.0"/>
    <Float64 name="accel.vrw" valueReference="9" description="Accelerometer velocity random walk, white noise density [m/s1.5]" causality="parameter" variability="fixed" unit="m/s1.5" displayUnit="m/s/h0.5" min="0.0" max="1.0" start="0.0011"/>
    <Float64 name="accel.turn_on_bias_sigma" valueReference="10" description="Accelerometer turn-on bias 1-sigma, random constant per run [m/s2]" causality="parameter" variability="fixed" unit="m/s2" displayUnit="ug" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="accel.markov_bias_sigma" valueReference="11" description="Accelerometer Gauss-Markov bias steady-state 1-sigma [m/s2]" causality="parameter" variability="fixed" unit="m/s2" displayUnit="ug" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="accel.markov_bias_time" valueReference="12" description="Accelerometer Gauss-Markov bias correlation time, &gt; 0 [s]" causality="parameter" variability="fixed" unit="s" min="1.0" max="1000000000.0" start="100.0"/>
    <Float64 name="accel.random_walk" valueReference="13" description="Accelerometer bias random walk density [m/s2.5]" causality="parameter" variability="fixed" unit="m/s2.5" displayUnit="ug/h0.5" min="0.0" max="0.1" start="0.0"/>
    <Float64 name="accel.bias.x" valueReference="14" description="Accelerometer known constant bias, axis x (north) [m/s2]" causality="parameter" variability="fixed" unit="m/s2" displayUnit="ug" min="-10.0" max="10.0" start="0.0"/>
    <Float64 name="accel.bias.y" valueReference="15" description="Accelerometer known constant bias, axis y (east) [m/s2]" causality="parameter" variability="fixed" unit="m/s2" displayUnit="ug" min="-10.0" max="10.0" start="0.0"/>
    <Float64 name="accel.bias.z" valueReference="16" description="Accelerometer known constant bias, axis z (down) [m/s2]" causality="parameter" variability="fixed" unit="m/s2" displayUnit="ug" min="-10.0" max="10.0" start="0.0"/>
    <Float64 name="init.attitude_error.north" valueReference="17" description="Initial attitude error phi, north [rad]" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="-1.0" max="1.0" start="0.0"/>
    <Float64 name="init.attitude_error.east" valueReference="18" description="Initial attitude error phi, east [rad]" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="-1.0" max="1.0" start="0.0"/>
    <Float64 name="init.attitude_error.down" valueReference="19" description="Initial attitude error phi, down [rad]" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="-1.0" max="1.0" start="0.0"/>
    <Float64 name="init.velocity_error.north" valueReference="20" description="Initial velocity error, north [m/s]" causality="parameter" variability="fixed" unit="m/s" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="init.velocity_error.east" valueReference="21" description="Initial velocity error, east [m/s]" causality="parameter" variability="fixed" unit="m/s" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="init.velocity_error.down" valueReference="22" description="Initial velocity error, down [m/s]" causality="parameter" variability="fixed" unit="m/s" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="init.position_error.north" valueReference="23" description="Initial position error, north [m]" causality="parameter" variability="fixed" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="init.position_error.east" valueReference="24" description="Initial position error, east [m]" causality="parameter" variability="fixed" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="init.position_error.down" valueReference="25" description="Initial position error, down [m]" causality="parameter" variability="fixed" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="earth.g" valueReference="26" description="Gravity magnitude, &gt; 0 [m/s2]" causality="parameter" variability="fixed" unit="m/s2" min="0.1" max="100.0" start="9.81"/>
    <Float64 name="earth.radius" valueReference="27" description="Earth radius, &gt; 0 [m]" causality="parameter" variability="fixed" unit="m" displayUnit="km" min="100000.0" max="100000000.0" start="6371000.0"/>
    <Float64 name="earth.rate" valueReference="28" description="Earth rotation rate [rad/s]" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/h" min="0.0" max="0.001" start="7.292115e-05"/>
    <Float64 name="latitude" valueReference="29" description="Latitude, |latitude| &lt; 90 deg in earth_rate mode [rad]" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0.9599"/>
    <Int32 name="vertical_channel" valueReference="30" description="Vertical channel: 0 = integrate (no gravity feedback), 1 = inertial (2g/R feedback, unstable), 2 = aided (vertical errors held at 0)" causality="parameter" variability="fixed" min="0" max="2" start="0"/>
    <Int32 name="seed" valueReference="31" description="Key of the run's Philox4x64-10 random stream" causality="parameter" variability="fixed" min="0" max="2147483647" start="1"/>
    <Boolean name="noise_enabled" valueReference="32" description="Draw the random error sources; false gives the deterministic response (sigma outputs unchanged)" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="gyro.bias_input.x" valueReference="33" description="Gyro error input: bias signal, held over each step, axis x (north) [rad/s]" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/h" start="0.0"/>
    <Float64 name="gyro.bias_input.y" valueReference="34" description="Gyro error input: bias signal, held over each step, axis y (east) [rad/s]" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/h" start="0.0"/>
    <Float64 name="gyro.bias_input.z" valueReference="35" description="Gyro error input: bias signal, held over each step, axis z (down) [rad/s]" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/h" start="0.0"/>
    <Float64 name="gyro.noise_input.x" valueReference="36" description="Gyro error input: noise signal, held over each step (sigma = density/sqrt(h)), axis x (north) [rad/s]" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/h" start="0.0"/>
    <Float64 name="gyro.noise_input.y" valueReference="37" description="Gyro error input: noise signal, held over each step (sigma = density/sqrt(h)), axis y (east) [rad/s]" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/h" start="0.0"/>
    <Float64 name="gyro.noise_input.z" valueReference="38" description="Gyro error input: noise signal, held over each step (sigma = density/sqrt(h)), axis z (down) [rad/s]" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/h" start="0.0"/>
    <Float64 name="accel.bias_input.x" valueReference="39" description="Accelerometer error input: bias signal, held over each step, axis x (north) [m/s2]" causality="input" variability="continuous" unit="m/s2" displayUnit="ug" start="0.0"/>
    <Float64 name="accel.bias_input.y" valueReference="40" description="Accelerometer error input: bias signal, held over each step, axis y (east) [m/s2]" causality="input" variability="continuous" unit="m/s2" displayUnit="ug" start="0.0"/>
    <Float64 name="accel.bias_input.z" valueReference="41" description="Accelerometer error input: bias signal, held over each step, axis z (down) [m/s2]" causality="input" variability="continuous" unit="m/s2" displayUnit="ug" start="0.0"/>
    <Float64 name="accel.noise_input.x" valueReference="42" description="Accelerometer error input: noise signal, held over each step (sigma = density/sqrt(h)), axis x (north) [m/s2]" causality="input" variability="continuous" unit="m/s2" displayUnit="ug" start="0.0"/>
    <Float64 name="accel.noise_input.y" valueReference="43" description="Accelerometer error input: noise signal, held over each step (sigma = density/sqrt(h)), axis y (east) [m/s2]" causality="input" variability="continuous" unit="m/s2" displayUnit="ug" start="0.0"/>
    <Float64 name="accel.noise_input.z" valueReference="44" description="Accelerometer error input: noise signal, held over each step (sigma = density/sqrt(h)), axis z (down) [m/s2]" causality="input" variability="continuous" unit="m/s2" displayUnit="ug" start="0.0"/>
    <Float64 name="attitude_error.north" valueReference="45" description="Attitude error phi, north [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="attitude_error.east" valueReference="46" description="Attitude error phi, east [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="attitude_error.down" valueReference="47" description="Attitude error phi, down [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="attitude_error.roll" valueReference="48" description="Roll error, computed minus true (= -phi north) [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="attitude_error.pitch" valueReference="49" description="Pitch error, computed minus true (= -phi east) [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="attitude_error.heading" valueReference="50" description="Heading error, computed minus true (= -phi down) [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="velocity_error.north" valueReference="51" description="Velocity error, north [m/s]" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="velocity_error.east" valueReference="52" description="Velocity error, east [m/s]" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="velocity_error.down" valueReference="53" description="Velocity error, down [m/s]" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="position_error.north" valueReference="54" description="Position error, north [m]" causality="output" variability="continuous" unit="m"/>
    <Float64 name="position_error.east" valueReference="55" description="Position error, east [m]" causality="output" variability="continuous" unit="m"/>
    <Float64 name="position_error.down" valueReference="56" description="Position error, down [m]" causality="output" variability="continuous" unit="m"/>
    <Float64 name="gyro.total_error.x" valueReference="57" description="Gyro error now, axis x (north): bias, inputs and bias states, white noise excluded [rad/s]" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/h"/>
    <Float64 name="gyro.total_error.y" valueReference="58" description="Gyro error now, axis y (east): bias, inputs and bias states, white noise excluded [rad/s]" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/h"/>
    <Float64 name="gyro.total_error.z" valueReference="59" description="Gyro error now, axis z (down): bias, inputs and bias states, white noise excluded [rad/s]" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/h"/>
    <Float64 name="accel.total_error.x" valueReference="60" description="Accelerometer error now, axis x (north): bias, inputs and bias states, white noise excluded [m/s2]" causality="output" variability="continuous" unit="m/s2" displayUnit="ug"/>
    <Float64 name="accel.total_error.y" valueReference="61" description="Accelerometer error now, axis y (east): bias, inputs and bias states, white noise excluded [m/s2]" causality="output" variability="continuous" unit="m/s2" displayUnit="ug"/>
    <Float64 name="accel.total_error.z" valueReference="62" description="Accelerometer error now, axis z (down): bias, inputs and bias states, white noise excluded [m/s2]" causality="output" variability="continuous" unit="m/s2" displayUnit="ug"/>
    <Float64 name="position_error.horizontal" valueReference="63" description="Horizontal position error sqrt(north^2 + east^2) [m]" causality="output" variability="continuous" unit="m"/>
    <Float64 name="sigma.attitude.north" valueReference="64" description="Predicted 1-sigma of the attitude error, north [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="sigma.attitude.east" valueReference="65" description="Predicted 1-sigma of the attitude error, east [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="sigma.attitude.down" valueReference="66" description="Predicted 1-sigma of the attitude error, down [rad]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="sigma.velocity.north" valueReference="67" description="Predicted 1-sigma of the velocity error, north [m/s]" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="sigma.velocity.east" valueReference="68" description="Predicted 1-sigma of the velocity error, east [m/s]" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="sigma.velocity.down" valueReference="69" description="Predicted 1-sigma of the velocity error, down [m/s]" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="sigma.position.north" valueReference="70" description="Predicted 1-sigma of the position error, north [m]" causality="output" variability="continuous" unit="m"/>
    <Float64 name="sigma.position.east" valueReference="71" description="Predicted 1-sigma of the position error, east [m]" causality="output" variability="continuous" unit="m"/>
    <Float64 name="sigma.position.down" valueReference="72" description="Predicted 1-sigma of the position error, down [m]" causality="output" variability="continuous" unit="m"/>
    <Float64 name="sigma.position.horizontal" valueReference="73" description="Predicted horizontal position error DRMS, sqrt(sigma north^2 + sigma east^2): the RMS of position_error.horizontal [m]" causality="output" variability="continuous" unit="m"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="48" dependencies=""/>
    <Output valueReference="49" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies=""/>
    <Output valueReference="53" dependencies=""/>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="61" dependencies=""/>
    <Output valueReference="62" dependencies=""/>
    <Output valueReference="63" dependencies=""/>
    <Output valueReference="64" dependencies=""/>
    <Output valueReference="65" dependencies=""/>
    <Output valueReference="66" dependencies=""/>
    <Output valueReference="67" dependencies=""/>
    <Output valueReference="68" dependencies=""/>
    <Output valueReference="69" dependencies=""/>
    <Output valueReference="70" dependencies=""/>
    <Output valueReference="71" dependencies=""/>
    <Output valueReference="72" dependencies=""/>
    <Output valueReference="73" dependencies=""/>
    <InitialUnknown valueReference="45" dependencies="17"/>
    <InitialUnknown valueReference="46" dependencies="18"/>
    <InitialUnknown valueReference="47" dependencies="19"/>
    <InitialUnknown valueReference="48" dependencies="17"/>
    <InitialUnknown valueReference="49" dependencies="18"/>
    <InitialUnknown valueReference="50" dependencies="19"/>
    <InitialUnknown valueReference="51" dependencies="20"/>
    <InitialUnknown valueReference="52" dependencies="21"/>
    <InitialUnknown valueReference="53" dependencies="22 30"/>
    <InitialUnknown valueReference="54" dependencies="23"/>
    <InitialUnknown valueReference="55" dependencies="24"/>
    <InitialUnknown valueReference="56" dependencies="25 30"/>
    <InitialUnknown valueReference="57" dependencies="2 3 6 10 31 32 33 36"/>
    <InitialUnknown valueReference="58" dependencies="2 3 7 10 31 32 34 37"/>
    <InitialUnknown valueReference="59" dependencies="2 3 8 10 31 32 35 38"/>
    <InitialUnknown valueReference="60" dependencies="2 3 10 11 14 31 32 39 42"/>
    <InitialUnknown valueReference="61" dependencies="2 3 10 11 15 31 32 40 43"/>
    <InitialUnknown valueReference="62" dependencies="2 3 10 11 16 31 32 41 44"/>
    <InitialUnknown valueReference="63" dependencies="23 24"/>
    <InitialUnknown valueReference="64" dependencies=""/>
    <InitialUnknown valueReference="65" dependencies=""/>
    <InitialUnknown valueReference="66" dependencies=""/>
    <InitialUnknown valueReference="67" dependencies=""/>
    <InitialUnknown valueReference="68" dependencies=""/>
    <InitialUnknown valueReference="69" dependencies=""/>
    <InitialUnknown valueReference="70" dependencies=""/>
    <InitialUnknown valueReference="71" dependencies=""/>
    <InitialUnknown valueReference="72" dependencies=""/>
    <InitialUnknown valueReference="73" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>

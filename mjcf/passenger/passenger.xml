<!--
  Passenger-and-seat model of Chapter 2 (25 DOF + a driven 3-DOF seat track).
  GENERATED from ridecomfort_mj/passenger/parameters.py by `python -m ridecomfort_mj.passenger_model`;
  do not edit by hand (tests/test_parameters.py fails when this file is out of date).
  Frame: x posterior (toward the backrest), y to the passenger's right, z up; origin at the
  seat base in the hip cushion. Units SI. See docs/passenger.md and mjcf/passenger/README.md.
-->
<mujoco model="passenger">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="0.001" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <size nkey="1"/>

  <statistic extent="1" center="0 0 0.4"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" mass="0"/>
    </default>
    <default class="unilateral">
      <general group="3" ctrllimited="false" forcelimited="true" biastype="affine" gainprm="0"/>
    </default>
    <default class="seat_actuator">
      <general group="1" ctrlrange="-100000 100000" ctrllimited="true"/>
    </default>
  </default>

  <worldbody>
    <camera name="side" quat="0.707107 0.707107 0 0" pos="-0.12 -2.5 0.41" fovy="30"/>
    <body name="seat_track" gravcomp="1">
      <inertial pos="0 0 0" mass="100000" diaginertia="100000 100000 100000"/>
      <joint name="seat_track_x" type="slide" axis="-1 0 0"/>
      <joint name="seat_track_z" type="slide"/>
      <joint name="seat_track_pitch" axis="0 -1 0"/>
      <geom name="seat_pan" class="visual" size="0.24 0.22 0.02" pos="-0.16 0 -0.045" type="box" rgba="0.2 0.25 0.35 1"/>
      <geom name="backrest" class="visual" size="0.02 0.22 0.36" pos="0.0741 0 0.4" type="box" rgba="0.2 0.25 0.35 1"/>
      <site name="seat_base" size="0.01" rgba="1 0 0 1"/>
      <site name="backrest_lumbar_anchor" pos="10.0061 0 0.2125" group="4"/>
      <site name="backrest_lumbar_surface" size="0.012" pos="0.0061 0 0.2125" group="2" rgba="0.3 0.6 1 1"/>
      <site name="backrest_thorax_anchor" pos="10.0541 0 0.4389" group="4"/>
      <site name="backrest_thorax_surface" size="0.012" pos="0.0541 0 0.4389" group="2" rgba="0.3 0.6 1 1"/>
      <site name="acc_seat_track" size="0.004" group="4"/>
      <body name="cushion" pos="0 0 -0.00647351">
        <inertial pos="0 0 0" mass="13.6" diaginertia="0.001 0.001 0.001"/>
        <joint name="seat_cushion" type="slide" ref="0.00647351" pos="0 0 0.00647351" axis="0 0 -1"/>
        <geom name="cushion_pad" class="visual" size="0.22 0.2 0.012" pos="-0.14 0 -0.013" type="box" rgba="0.35 0.4 0.55 1"/>
        <site name="acc_cushion" size="0.008"/>
        <site name="disc_PelvisSeat_bottom" size="0.003" group="5"/>
        <body name="pelvis" pos="-0.0243499 0 0.107068" quat="0.999568 0 -0.0294015 0">
          <inertial pos="0 0 0" mass="8.1541" diaginertia="0.03 0.03 0.03"/>
          <joint name="disc_PelvisSeat_axial" type="slide" stiffness="300000" ref="0.0012096" damping="1200" pos="0.0180245 0 -0.108351" axis="0.097588 0 -0.995227"/>
          <joint name="disc_PelvisSeat_shear" type="slide" stiffness="200000" ref="-0.000834494" damping="1200" pos="0.0181426 0 -0.109555" axis="0.995227 0 0.097588"/>
          <joint name="disc_PelvisSeat_rotary" stiffness="700" ref="-0.0588115" damping="1.2" pos="0.0173121 0 -0.109636" axis="0 1 0"/>
          <geom name="pelvis_geom" class="visual" size="0.07 0.12 0.045" quat="0.92388 0 -0.382683 0" type="ellipsoid" rgba="0.85 0.75 0.6 1"/>
          <site name="disc_PelvisSeat_center" size="0.006" pos="0.0173121 0 -0.109636" group="2" rgba="0.9 0.3 0.2 1"/>
          <site name="disc_PelvisSeat_top" size="0.003" pos="0.0173241 0 -0.109672" group="5"/>
          <site name="cg_pelvis" group="4"/>
          <site name="disc_L5S1_bottom" size="0.003" pos="-0.0265165 0 0.0265165" group="5"/>
          <site name="multifidus_L5_pelvis" size="0.004" pos="0.0584006 0 -0.0334463" group="2" rgba="0.7 0.1 0.1 1"/>
          <site name="multifidus_L4_pelvis" size="0.004" pos="0.0565217 0 -0.0325014" group="2" rgba="0.7 0.1 0.1 1"/>
          <site name="multifidus_L3_pelvis" size="0.004" pos="0.0525136 0 -0.0314287" group="2" rgba="0.7 0.1 0.1 1"/>
          <site name="multifidus_L2_pelvis" size="0.004" pos="0.0470378 0 -0.0199664" group="2" rgba="0.7 0.1 0.1 1"/>
          <site name="multifidus_L1_pelvis" size="0.004" pos="0.0451943 0 -0.0125335" group="2" rgba="0.7 0.1 0.1 1"/>
          <site name="longissimus_pelvis" size="0.004" pos="0.0322732 0 -0.0302007" group="2" rgba="0.7 0.1 0.1 1"/>
          <body name="L5" pos="-0.039537 0 0.0417459" quat="0.99887 0 -0.0475342 0">
            <inertial pos="0 0 0" mass="2.1243" diaginertia="0.00546 0.00546 0.00546"/>
            <joint name="disc_L5S1_axial" type="slide" stiffness="510000" ref="0.000336947" damping="1200" pos="0.0105863 0 -0.0130767" axis="0.503812 0 -0.863813"/>
            <joint name="disc_L5S1_shear" type="slide" stiffness="45000" ref="-0.00615047" damping="1200" pos="0.0107561 0 -0.0133677" axis="0.863813 0 0.503812"/>
            <joint name="disc_L5S1_rotary" stiffness="75" ref="-0.0951043" damping="1.2" pos="0.00544322 0 -0.0164664" axis="0 1 0"/>
            <geom name="L5_geom" class="visual" size="0.022 0.0139" quat="0.988228 0 -0.152986 0" type="cylinder" rgba="0.95 0.93 0.85 1"/>
            <site name="disc_L5S1_center" size="0.006" pos="0.00544322 0 -0.0164664" group="2" rgba="0.9 0.3 0.2 1"/>
            <site name="disc_L5S1_top" size="0.003" pos="0.00420294 0 -0.0132494" group="5"/>
            <site name="cg_L5" group="4"/>
            <site name="disc_L4L5_bottom" size="0.003" pos="-0.00420294 0 0.0132494" group="5"/>
            <site name="acc_L5" size="0.004" group="4"/>
            <site name="multifidus_L5_vertebra" size="0.004" pos="0.0632445 0 0.00265073" group="2" rgba="0.7 0.1 0.1 1"/>
            <body name="L4" pos="-0.0171981 0 0.0337692" quat="0.999879 0 0.0155553 0">
              <inertial pos="0 0 0" mass="2.0367" diaginertia="0.0052 0.0052 0.0052"/>
              <joint name="disc_L4L5_axial" type="slide" stiffness="450000" ref="0.000466606" damping="1200" pos="0.0113099 0 -0.0161617" axis="0.317965 0 -0.948103"/>
              <joint name="disc_L4L5_shear" type="slide" stiffness="30000" ref="-0.00733536" damping="1200" pos="0.0114582 0 -0.0166041" axis="0.948103 0 0.317965"/>
              <joint name="disc_L4L5_rotary" stiffness="80" ref="0.0311119" damping="1.2" pos="0.00450357 0 -0.0189364" axis="0 1 0"/>
              <geom name="L4_geom" class="visual" size="0.022 0.0151" quat="0.997053 0 -0.076719 0" type="cylinder" rgba="0.95 0.93 0.85 1"/>
              <site name="disc_L4L5_center" size="0.006" pos="0.00450357 0 -0.0189364" group="2" rgba="0.9 0.3 0.2 1"/>
              <site name="disc_L4L5_top" size="0.003" pos="0.00231009 0 -0.0149222" group="5"/>
              <site name="cg_L4" group="4"/>
              <site name="disc_L3L4_bottom" size="0.003" pos="-0.00231009 0 0.0149222" group="5"/>
              <site name="multifidus_L4_vertebra" size="0.004" pos="0.0676983 0 -0.011086" group="2" rgba="0.7 0.1 0.1 1"/>
              <body name="L3" pos="-0.00533711 0 0.0388329" quat="0.998464 0 0.0554013 0">
                <inertial pos="0 0 0" mass="1.971" diaginertia="0.00541 0.00541 0.00541"/>
                <joint name="disc_L3L4_axial" type="slide" stiffness="525000" ref="0.00045627" damping="1200" pos="0.00426499 0 -0.0183714" axis="0.170255 0 -0.9854"/>
                <joint name="disc_L3L4_shear" type="slide" stiffness="30000" ref="-0.00514861" damping="1200" pos="0.00434267 0 -0.018821" axis="0.9854 0 0.170255"/>
                <joint name="disc_L3L4_rotary" stiffness="100" ref="0.110859" damping="1.2" pos="-0.000730771 0 -0.0196975" axis="0 1 0"/>
                <geom name="L3_geom" class="visual" size="0.022 0.0146" quat="0.998583 0 0.0532074 0" type="cylinder" rgba="0.95 0.93 0.85 1"/>
                <site name="disc_L3L4_center" size="0.006" pos="-0.000730771 0 -0.0196975" group="2" rgba="0.9 0.3 0.2 1"/>
                <site name="disc_L3L4_top" size="0.003" pos="-0.00155146 0 -0.0145173" group="5"/>
                <site name="cg_L3" group="4"/>
                <site name="disc_L2L3_bottom" size="0.003" pos="0.00155146 0 0.0145173" group="5"/>
                <site name="acc_L3" size="0.004" group="4"/>
                <site name="multifidus_L3_vertebra" size="0.004" pos="0.0690467 0 -0.0224346" group="2" rgba="0.7 0.1 0.1 1"/>
                <site name="backrest_lumbar_contact" size="0.008" pos="0.0699 0 -0.0193" group="2" rgba="0.2 0.5 1 1"/>
                <body name="L2" pos="0.00645352 0 0.0383202" quat="0.998362 0 0.0572142 0">
                  <inertial pos="0 0 0" mass="1.8907" diaginertia="0.00591 0.00591 0.00591"/>
                  <joint name="disc_L2L3_axial" type="slide" stiffness="600000" ref="0.000418057" damping="1200" pos="-0.00317363 0 -0.0188145" axis="-0.0224008 0 -0.999749"/>
                  <joint name="disc_L2L3_shear" type="slide" stiffness="35000" ref="-0.00106599" damping="1200" pos="-0.00318299 0 -0.0192325" axis="0.999749 0 -0.0224008"/>
                  <joint name="disc_L2L3_rotary" stiffness="120" ref="0.114491" damping="1.2" pos="-0.00424872 0 -0.0192086" axis="0 1 0"/>
                  <geom name="L2_geom" class="visual" size="0.022 0.0145" quat="0.986714 0 0.162465 0" type="cylinder" rgba="0.95 0.93 0.85 1"/>
                  <site name="disc_L2L3_center" size="0.006" pos="-0.00424872 0 -0.0192086" group="2" rgba="0.9 0.3 0.2 1"/>
                  <site name="disc_L2L3_top" size="0.003" pos="-0.00464889 0 -0.0137345" group="5"/>
                  <site name="cg_L2" group="4"/>
                  <site name="disc_L1L2_bottom" size="0.003" pos="0.00464889 0 0.0137345" group="5"/>
                  <site name="multifidus_L2_vertebra" size="0.004" pos="0.0634216 0 -0.0209747" group="2" rgba="0.7 0.1 0.1 1"/>
                  <body name="L1" pos="0.0152965 0 0.0360545" quat="0.998957 0 0.0456652 0">
                    <inertial pos="0 0 0" mass="1.825" diaginertia="0.0064 0.0064 0.0064"/>
                    <joint name="disc_L1L2_axial" type="slide" stiffness="620000" ref="0.000376399" damping="1200" pos="-0.00771937 0 -0.0175633" axis="-0.240778 0 -0.97058"/>
                    <joint name="disc_L1L2_shear" type="slide" stiffness="40000" ref="0.000841723" damping="1200" pos="-0.00781 0 -0.0179286" axis="0.97058 0 -0.240778"/>
                    <joint name="disc_L1L2_rotary" stiffness="140" ref="0.0913622" damping="1.2" pos="-0.00699304 0 -0.0181313" axis="0 1 0"/>
                    <geom name="L1_geom" class="visual" size="0.022 0.0138" quat="0.977966 0 0.208765 0" type="cylinder" rgba="0.95 0.93 0.85 1"/>
                    <site name="disc_L1L2_center" size="0.006" pos="-0.00699304 0 -0.0181313" group="2" rgba="0.9 0.3 0.2 1"/>
                    <site name="disc_L1L2_top" size="0.003" pos="-0.00563496 0 -0.0125971" group="5"/>
                    <site name="cg_L1" group="4"/>
                    <site name="disc_TL1_bottom" size="0.003" pos="0.00563496 0 0.0125971" group="5"/>
                    <site name="multifidus_L1_vertebra" size="0.004" pos="0.0629007 0 -0.0278737" group="2" rgba="0.7 0.1 0.1 1"/>
                    <body name="thorax" pos="0.0464979 0 0.194778" quat="0.999474 0 0.0324173 0">
                      <inertial pos="0 0 0" mass="16.0746" diaginertia="0.125 0.125 0.125"/>
                      <joint name="disc_TL1_axial" type="slide" stiffness="640000" ref="0.000341297" damping="1200" pos="-0.0274673 0 -0.180142" axis="-0.109031 0 -0.994038"/>
                      <joint name="disc_TL1_shear" type="slide" stiffness="50000" ref="0.000220825" damping="1200" pos="-0.0275045 0 -0.180481" axis="0.994038 0 -0.109031"/>
                      <joint name="disc_TL1_rotary" stiffness="160" ref="0.0648461" damping="1.2" pos="-0.027285 0 -0.180505" axis="0 1 0"/>
                      <geom name="thorax_geom" class="visual" size="0.1 0.15 0.19" quat="0.992546 0 -0.121869 0" type="ellipsoid" rgba="0.8 0.6 0.55 1"/>
                      <site name="disc_TL1_center" size="0.006" pos="-0.027285 0 -0.180505" group="2" rgba="0.9 0.3 0.2 1"/>
                      <site name="disc_TL1_top" size="0.003" pos="-0.025505 0 -0.176307" group="5"/>
                      <site name="cg_thorax" group="4"/>
                      <site name="disc_Neck_bottom" size="0.003" pos="-0.0451157 0 0.261967" group="5"/>
                      <site name="longissimus_vertebra" size="0.004" pos="0.069094 0 -0.164368" group="2" rgba="0.7 0.1 0.1 1"/>
                      <site name="backrest_thorax_contact" size="0.008" pos="0.0648 0 -0.0668" group="2" rgba="0.2 0.5 1 1"/>
                      <body name="head" pos="-0.0448323 0 0.26193" quat="0.999998 0 0.00185107 0">
                        <inertial pos="0 0 0" mass="5.0662" diaginertia="0.02934 0.02934 0.02934"/>
                        <joint name="disc_Neck_axial" type="slide" stiffness="1250000" ref="3.9606e-05" damping="1200" pos="-0.0152035 0 -0.0587957" axis="0.173655 0 -0.984807"/>
                        <joint name="disc_Neck_shear" type="slide" stiffness="30000" ref="0.00014546" damping="1200" pos="-0.0151966 0 -0.0588347" axis="0.984807 0 0.173655"/>
                        <joint name="disc_Neck_rotary" stiffness="400" ref="0.00370213" damping="1.2" pos="-0.0150533 0 -0.0588095" axis="0 1 0"/>
                        <geom name="head_geom" class="visual" size="0.085 0.075 0.1" quat="0.992115 0 0.125333 0" type="ellipsoid" rgba="0.9 0.75 0.65 1"/>
                        <site name="disc_Neck_center" size="0.006" pos="-0.0150533 0 -0.0588095" group="2" rgba="0.9 0.3 0.2 1"/>
                        <site name="disc_Neck_top" size="0.003" pos="-0.030191 0 -0.117586" group="5"/>
                        <site name="cg_head" group="4"/>
                        <site name="acc_head" size="0.004" group="4"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="multifidus_L5" rgba="0.75 0.15 0.15 1" springlength="0.0870453">
      <site site="multifidus_L5_pelvis"/>
      <site site="multifidus_L5_vertebra"/>
    </spatial>
    <spatial name="multifidus_L4" rgba="0.75 0.15 0.15 1" springlength="0.108911">
      <site site="multifidus_L4_pelvis"/>
      <site site="multifidus_L4_vertebra"/>
    </spatial>
    <spatial name="multifidus_L3" rgba="0.75 0.15 0.15 1" springlength="0.134573">
      <site site="multifidus_L3_pelvis"/>
      <site site="multifidus_L3_vertebra"/>
    </spatial>
    <spatial name="multifidus_L2" rgba="0.75 0.15 0.15 1" springlength="0.162285">
      <site site="multifidus_L2_pelvis"/>
      <site site="multifidus_L2_vertebra"/>
    </spatial>
    <spatial name="multifidus_L1" rgba="0.75 0.15 0.15 1" springlength="0.183754">
      <site site="multifidus_L1_pelvis"/>
      <site site="multifidus_L1_vertebra"/>
    </spatial>
    <spatial name="longissimus" rgba="0.75 0.15 0.15 1" springlength="0.265507">
      <site site="longissimus_pelvis"/>
      <site site="longissimus_vertebra"/>
    </spatial>
    <spatial name="backrest_lumbar" width="0.002" rgba="0.2 0.5 1 0" springlength="10">
      <site site="backrest_lumbar_anchor"/>
      <site site="backrest_lumbar_contact"/>
    </spatial>
    <spatial name="backrest_thorax" width="0.002" rgba="0.2 0.5 1 0" springlength="10">
      <site site="backrest_thorax_anchor"/>
      <site site="backrest_thorax_contact"/>
    </spatial>
  </tendon>

  <actuator>
    <general name="drive_U_s" joint="seat_track_x" biastype="affine" gainprm="100000"/>
    <general name="drive_W_s" joint="seat_track_z" biastype="affine" gainprm="100000" biasprm="517.405"/>
    <general name="drive_omega_p" joint="seat_track_pitch" biastype="affine" gainprm="100000" biasprm="-6.87341"/>
    <general name="F_cH" class="seat_actuator" joint="seat_cushion" gear="-1"/>
    <general name="F_cL" class="seat_actuator" tendon="backrest_lumbar"/>
    <general name="F_cT" class="seat_actuator" tendon="backrest_thorax"/>
    <general name="muscle_multifidus_L5" class="unilateral" tendon="multifidus_L5" forcerange="-1000000000 0" biasprm="65.2168 -749.228 -46.2778"/>
    <general name="muscle_multifidus_L4" class="unilateral" tendon="multifidus_L4" forcerange="-1000000000 0" biasprm="59.371 -545.134 -38.6521"/>
    <general name="muscle_multifidus_L3" class="unilateral" tendon="multifidus_L3" forcerange="-1000000000 0" biasprm="43.2952 -321.722 -29.2107"/>
    <general name="muscle_multifidus_L2" class="unilateral" tendon="multifidus_L2" forcerange="-1000000000 0" biasprm="29.0461 -178.982 -21.339"/>
    <general name="muscle_multifidus_L1" class="unilateral" tendon="multifidus_L1" forcerange="-1000000000 0" biasprm="17.8113 -96.9302 -15.4283"/>
    <general name="muscle_longissimus" class="unilateral" tendon="longissimus" forcerange="-1000000000 0" biasprm="116.273 -437.926 -97.3259"/>
    <general name="cushion_contact" class="unilateral" joint="seat_cushion" forcerange="-1000000000 0" biasprm="0 -80000 -1350"/>
    <general name="backrest_lumbar_contact" class="unilateral" tendon="backrest_lumbar" forcerange="0 1000000000" biasprm="802800 -80000 -1350"/>
    <general name="backrest_thorax_contact" class="unilateral" tendon="backrest_thorax" forcerange="0 1000000000" biasprm="800000 -80000 -1350"/>
  </actuator>

  <sensor>
    <jointpos joint="disc_PelvisSeat_axial" name="q_PelvisSeat_axial"/>
    <jointpos joint="disc_PelvisSeat_shear" name="q_PelvisSeat_shear"/>
    <jointpos joint="disc_PelvisSeat_rotary" name="q_PelvisSeat_rotary"/>
    <jointpos joint="disc_L5S1_axial" name="q_L5S1_axial"/>
    <jointpos joint="disc_L5S1_shear" name="q_L5S1_shear"/>
    <jointpos joint="disc_L5S1_rotary" name="q_L5S1_rotary"/>
    <jointpos joint="disc_L4L5_axial" name="q_L4L5_axial"/>
    <jointpos joint="disc_L4L5_shear" name="q_L4L5_shear"/>
    <jointpos joint="disc_L4L5_rotary" name="q_L4L5_rotary"/>
    <jointpos joint="disc_L3L4_axial" name="q_L3L4_axial"/>
    <jointpos joint="disc_L3L4_shear" name="q_L3L4_shear"/>
    <jointpos joint="disc_L3L4_rotary" name="q_L3L4_rotary"/>
    <jointpos joint="disc_L2L3_axial" name="q_L2L3_axial"/>
    <jointpos joint="disc_L2L3_shear" name="q_L2L3_shear"/>
    <jointpos joint="disc_L2L3_rotary" name="q_L2L3_rotary"/>
    <jointpos joint="disc_L1L2_axial" name="q_L1L2_axial"/>
    <jointpos joint="disc_L1L2_shear" name="q_L1L2_shear"/>
    <jointpos joint="disc_L1L2_rotary" name="q_L1L2_rotary"/>
    <jointpos joint="disc_TL1_axial" name="q_TL1_axial"/>
    <jointpos joint="disc_TL1_shear" name="q_TL1_shear"/>
    <jointpos joint="disc_TL1_rotary" name="q_TL1_rotary"/>
    <jointpos joint="disc_Neck_axial" name="q_Neck_axial"/>
    <jointpos joint="disc_Neck_shear" name="q_Neck_shear"/>
    <jointpos joint="disc_Neck_rotary" name="q_Neck_rotary"/>
    <jointpos joint="seat_cushion" name="q_seat_cushion"/>

    <tendonpos tendon="backrest_lumbar" name="length_backrest_lumbar"/>

    <tendonpos tendon="backrest_thorax" name="length_backrest_thorax"/>

    <tendonpos tendon="multifidus_L5" name="length_multifidus_L5"/>

    <tendonpos tendon="multifidus_L4" name="length_multifidus_L4"/>

    <tendonpos tendon="multifidus_L3" name="length_multifidus_L3"/>

    <tendonpos tendon="multifidus_L2" name="length_multifidus_L2"/>

    <tendonpos tendon="multifidus_L1" name="length_multifidus_L1"/>

    <tendonpos tendon="longissimus" name="length_longissimus"/>
    <framelinacc objtype="site" objname="acc_seat_track" name="acc_seat_track"/>
    <framelinacc objtype="site" objname="acc_cushion" name="acc_cushion"/>
    <framelinacc objtype="site" objname="acc_L5" name="acc_L5"/>
    <framelinacc objtype="site" objname="acc_L3" name="acc_L3"/>
    <framelinacc objtype="site" objname="acc_head" name="acc_head"/>
    <accelerometer site="acc_seat_track" name="accelerometer_seat_track"/>

    <actuatorfrc actuator="muscle_multifidus_L5" name="force_muscle_multifidus_L5"/>

    <actuatorfrc actuator="muscle_multifidus_L4" name="force_muscle_multifidus_L4"/>

    <actuatorfrc actuator="muscle_multifidus_L3" name="force_muscle_multifidus_L3"/>

    <actuatorfrc actuator="muscle_multifidus_L2" name="force_muscle_multifidus_L2"/>

    <actuatorfrc actuator="muscle_multifidus_L1" name="force_muscle_multifidus_L1"/>

    <actuatorfrc actuator="muscle_longissimus" name="force_muscle_longissimus"/>

    <actuatorfrc actuator="cushion_contact" name="force_cushion_contact"/>

    <actuatorfrc actuator="backrest_lumbar_contact" name="force_backrest_lumbar_contact"/>

    <actuatorfrc actuator="backrest_thorax_contact" name="force_backrest_thorax_contact"/>

    <actuatorfrc actuator="F_cH" name="force_F_cH"/>

    <actuatorfrc actuator="F_cL" name="force_F_cL"/>

    <actuatorfrc actuator="F_cT" name="force_F_cT"/>
    <jointvel joint="seat_track_x" name="vel_seat_track_x"/>
    <jointvel joint="seat_track_z" name="vel_seat_track_z"/>
    <jointvel joint="seat_track_pitch" name="vel_seat_track_pitch"/>
  </sensor>

  <keyframe>
    <key name="seated"/>
  </keyframe>
</mujoco>

<!--
  Full-car ride and handling model of the spec, Chapter 3 (Fig. 18), ISO 8855 frame:
  x forward, y left, z up. Every number is Table 13 or derived by Eq. 65-70 from it
  (derivations inline); "assumed" values carry their reason. See README.md beside this file.
  The tyres are NOT in this file: vertical tyre springs and Dugoff horizontal forces act
  through a physics callback (ridecomfort_mj/tire.py) against the road height under each
  wheel. No geom collides (all visual), so the model has no contacts at all.
  The numbers are also held by ridecomfort_mj.vehicle.VehicleParameters; a test compiles
  this file and checks, field by field, that they agree.
-->
<mujoco model="ridecomfort_car">
  <compiler angle="radian" autolimits="true"/>
  <!-- assumed: 1 ms resolves the 10.5 Hz wheel hop (Table 13) with ~95 steps per period and
       keeps the explicit tyre-slip dynamics stable (see tire.py, V_REGULARIZATION). -->
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 -9.81"/>

  <default>
    <default class="car">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="suspension">
        <joint type="slide" axis="0 0 1"/>
      </default>
      <default class="steer">
        <joint type="hinge" axis="0 0 1" range="-0.6 0.6"/>
      </default>
      <default class="spin">
        <joint type="hinge" axis="0 1 0"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="car_paint" rgba="0.15 0.3 0.6 0.6"/>
    <material name="tyre_rubber" rgba="0.08 0.08 0.08 1"/>
    <material name="rim_metal" rgba="0.7 0.7 0.7 1"/>
    <material name="seat_fabric" rgba="0.5 0.35 0.2 1"/>
  </asset>

  <worldbody>
    <!-- Chassis = sprung mass, origin at its CG (spec's coordinate origin, Sec. 3).
         At rest on a flat road the CG is at h = 0.54 m (Table 13) above the road.
         Eq. 65: m_s = M m_ratio/(1+m_ratio) = 1372.97*6/7 = 1176.8314 kg.
         J_r, J_p, J_y = 663, 3235, 3832 kg m^2 (Table 13; the sprung body's, Sec. 3). -->
    <body name="chassis" pos="0 0 0.54" childclass="car">
      <freejoint name="chassis_free"/>
      <inertial pos="0 0 0" mass="1176.8314" diaginertia="663 3235 3832"/>
      <site name="cg" pos="0 0 0" size="0.03" rgba="1 0 0 1" group="3"/>
      <!-- Seat tracks (mid-point of each seat's rails on the floor). Fig. 34 is missing;
           assumed plausible sedan package: front seat tracks 1.25 m behind the front axle
           (x = a - 1.25 = -0.1186), rear seat tracks 0.90 m further back (x = -1.0186,
           0.65 m ahead of the rear axle), seat centrelines +-0.37 m from the car centre,
           floor 0.29 m above the road (z = 0.29 - h = -0.25). Editable via MjSpec
           (ridecomfort_mj.vehicle.SeatTrackPositions). -->
      <site name="seat_track_fl" pos="-0.1186 0.37 -0.25" size="0.02" rgba="1 1 0 1" group="3"/>
      <site name="seat_track_fr" pos="-0.1186 -0.37 -0.25" size="0.02" rgba="1 1 0 1" group="3"/>
      <site name="seat_track_rl" pos="-1.0186 0.37 -0.25" size="0.02" rgba="1 1 0 1" group="3"/>
      <site name="seat_track_rr" pos="-1.0186 -0.37 -0.25" size="0.02" rgba="1 1 0 1" group="3"/>
      <!-- Visual body shell, assumed: 4.8 x 1.8 m, its roof 1.52 m above the road (z 0.98
           from the CG), 0.1 m above the top of the seated passenger's head (1.42 m; the
           scene test checks the clearance). -->
      <geom name="body_lower" class="visual" type="box" size="2.4 0.9 0.25"
            pos="-0.2 0 0.0" material="car_paint"/>
      <geom name="body_cabin" class="visual" type="box" size="1.3 0.8 0.365"
            pos="-0.55 0 0.615" material="car_paint"/>
      <!-- Visual seats (cushion + backrest) over each seat track, assumed sizes. -->
      <geom name="seat_cushion_fl" class="visual" type="box" size="0.25 0.24 0.06"
            pos="-0.1186 0.37 -0.05" material="seat_fabric"/>
      <geom name="seat_back_fl" class="visual" type="box" size="0.05 0.24 0.32"
            pos="-0.40 0.37 0.28" euler="0 -0.35 0" material="seat_fabric"/>
      <geom name="seat_cushion_fr" class="visual" type="box" size="0.25 0.24 0.06"
            pos="-0.1186 -0.37 -0.05" material="seat_fabric"/>
      <geom name="seat_back_fr" class="visual" type="box" size="0.05 0.24 0.32"
            pos="-0.40 -0.37 0.28" euler="0 -0.35 0" material="seat_fabric"/>
      <geom name="seat_cushion_rl" class="visual" type="box" size="0.25 0.24 0.06"
            pos="-1.0186 0.37 -0.05" material="seat_fabric"/>
      <geom name="seat_back_rl" class="visual" type="box" size="0.05 0.24 0.32"
            pos="-1.30 0.37 0.28" euler="0 -0.35 0" material="seat_fabric"/>
      <geom name="seat_cushion_rr" class="visual" type="box" size="0.25 0.24 0.06"
            pos="-1.0186 -0.37 -0.05" material="seat_fabric"/>
      <geom name="seat_back_rr" class="visual" type="box" size="0.05 0.24 0.32"
            pos="-1.30 -0.37 0.28" euler="0 -0.35 0" material="seat_fabric"/>

      <!-- Corners. Wheel centre at (x, +-w/2, -(h - R_t)) from the CG (Eq. 49):
           a = L (a/b)/(1 + a/b) = 2.805*0.676/1.676 = 1.13137 m, b = L - a = 1.67363 m,
           w/2 = 1.615/2 = 0.8075 m, h - R_t = 0.54 - 0.313 = 0.227 m (Table 13).
           Unsprung mass per corner, Eq. 65: m_t = (M - m_s)/4 = 49.0346 kg, split into
           the knuckle (27.03464 kg) and the spinning wheel (22 kg, assumed: tyre + rim of
           a full-size sedan).
           Suspension slide q > 0 in compression (spec's sign convention, Sec. 3.7).
           Front corner, Eq. 66: m_sf = (1/2)(b/L) m_s = 351.0834 kg;
             Eq. 68: k_f = m_sf (2 pi 1.120485)^2 = 17401.32 N/m;
             Eq. 69: b_f = 2*0.42*m_sf*(2 pi 1.120485) = 2076.23 N s/m;
             Eq. 72: preload q_f0 = m_sf g / k_f = 0.1979234 m -> springref = -0.1979234.
           Rear corner: m_sr = (1/2)(a/L) m_s = 237.3324 kg;
             k_r = m_sr (2 pi 1.167136)^2 = 12763.20 N/m;
             b_r = 2*0.47*m_sr*(2 pi 1.167136) = 1636.01 N s/m;
             q_r0 = m_sr g / k_r = 0.1824174 m -> springref = -0.1824174.
           Wheel spin inertia J_t = 1.965 kg m^2 (Table 13); the wheel's inertia about
           its diameters 1.05 kg m^2 (assumed: thin ring J_t/2 plus tyre width). -->
      <body name="knuckle_fl" pos="1.13137 0.8075 -0.227">
        <joint name="susp_fl" class="suspension" stiffness="17401.32" damping="2076.23"
               springref="-0.1979234"/>
        <joint name="steer_fl" class="steer"/>
        <inertial pos="0 0 0" mass="27.03464" diaginertia="0.2 0.2 0.2"/>
        <geom name="knuckle_fl_visual" class="visual" type="box" size="0.05 0.05 0.08"
              pos="0 -0.12 0" material="rim_metal"/>
        <body name="wheel_fl">
          <joint name="spin_fl" class="spin"/>
          <inertial pos="0 0 0" mass="22" diaginertia="1.05 1.965 1.05"/>
          <geom name="tyre_fl" class="visual" type="cylinder" size="0.313 0.1"
                euler="1.5707963 0 0" material="tyre_rubber"/>
          <!-- the rim: one spoke, hub to 0.2 m; a pattern that repeats once a revolution is
               unambiguous on video below half a revolution per frame (a two-ended bar
               aliased at 25 m/s, 30 fps: 0.42 rev/frame); render/cameras.py WHEEL_ALIAS_LIMIT -->
          <geom name="rim_fl" class="visual" type="box" size="0.1 0.101 0.03" pos="0.1 0 0"
                material="rim_metal"/>
        </body>
      </body>
      <body name="knuckle_fr" pos="1.13137 -0.8075 -0.227">
        <joint name="susp_fr" class="suspension" stiffness="17401.32" damping="2076.23"
               springref="-0.1979234"/>
        <joint name="steer_fr" class="steer"/>
        <inertial pos="0 0 0" mass="27.03464" diaginertia="0.2 0.2 0.2"/>
        <geom name="knuckle_fr_visual" class="visual" type="box" size="0.05 0.05 0.08"
              pos="0 0.12 0" material="rim_metal"/>
        <body name="wheel_fr">
          <joint name="spin_fr" class="spin"/>
          <inertial pos="0 0 0" mass="22" diaginertia="1.05 1.965 1.05"/>
          <geom name="tyre_fr" class="visual" type="cylinder" size="0.313 0.1"
                euler="1.5707963 0 0" material="tyre_rubber"/>
          <geom name="rim_fr" class="visual" type="box" size="0.1 0.101 0.03" pos="0.1 0 0"
                material="rim_metal"/>
        </body>
      </body>
      <body name="knuckle_rl" pos="-1.67363 0.8075 -0.227">
        <joint name="susp_rl" class="suspension" stiffness="12763.20" damping="1636.01"
               springref="-0.1824174"/>
        <inertial pos="0 0 0" mass="27.03464" diaginertia="0.2 0.2 0.2"/>
        <geom name="knuckle_rl_visual" class="visual" type="box" size="0.05 0.05 0.08"
              pos="0 -0.12 0" material="rim_metal"/>
        <body name="wheel_rl">
          <joint name="spin_rl" class="spin"/>
          <inertial pos="0 0 0" mass="22" diaginertia="1.05 1.965 1.05"/>
          <geom name="tyre_rl" class="visual" type="cylinder" size="0.313 0.1"
                euler="1.5707963 0 0" material="tyre_rubber"/>
          <geom name="rim_rl" class="visual" type="box" size="0.1 0.101 0.03" pos="0.1 0 0"
                material="rim_metal"/>
        </body>
      </body>
      <body name="knuckle_rr" pos="-1.67363 -0.8075 -0.227">
        <joint name="susp_rr" class="suspension" stiffness="12763.20" damping="1636.01"
               springref="-0.1824174"/>
        <inertial pos="0 0 0" mass="27.03464" diaginertia="0.2 0.2 0.2"/>
        <geom name="knuckle_rr_visual" class="visual" type="box" size="0.05 0.05 0.08"
              pos="0 0.12 0" material="rim_metal"/>
        <body name="wheel_rr">
          <joint name="spin_rr" class="spin"/>
          <inertial pos="0 0 0" mass="22" diaginertia="1.05 1.965 1.05"/>
          <geom name="tyre_rr" class="visual" type="cylinder" size="0.313 0.1"
                euler="1.5707963 0 0" material="tyre_rubber"/>
          <geom name="rim_rr" class="visual" type="box" size="0.1 0.101 0.03" pos="0.1 0 0"
                material="rim_metal"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- Anti-roll bars as linear springs on the left-right difference of suspension travel.
         Eq. 70: k_tau_f = 1468.785 N m/deg * (180/pi) - 2 k_f (w/2)^2 = 61461.9 N m/rad;
         a body roll phi gives a travel difference w phi, so the bar's linear rate is
         k_arb_f = k_tau_f / w^2 = 61461.9 / 1.615^2 = 23564.65 N/m, which makes the axle's
         total roll stiffness exactly Table 13's. Rear: k_tau_r = 1089.494*(180/pi)
         - 2 k_r (w/2)^2 = 45778.8 N m/rad -> k_arb_r = 17551.69 N/m. (Eq. 52-53 taken
         literally with the lever l_a = 0.4572 m would give (w/l_a)^2 = 12.5 times that
         roll stiffness, contradicting Table 13's totals; see README.) -->
    <fixed name="arb_front" stiffness="23564.65" springlength="0">
      <joint joint="susp_fl" coef="1"/>
      <joint joint="susp_fr" coef="-1"/>
    </fixed>
    <fixed name="arb_rear" stiffness="17551.69" springlength="0">
      <joint joint="susp_rl" coef="1"/>
      <joint joint="susp_rr" coef="-1"/>
    </fixed>
  </tendon>

  <actuator>
    <!-- Steering: stiff position servos on the front steer hinges, ctrl = delta [rad].
         assumed: kp = 2e4 N m/rad against ~1.1 kg m^2 steered inertia gives ~21 Hz, far
         above the yaw dynamics; kv = 200 N m s/rad (implicit) gives damping ratio ~0.7. -->
    <position name="steer_fl" joint="steer_fl" kp="20000" kv="200" ctrlrange="-0.6 0.6"/>
    <position name="steer_fr" joint="steer_fr" kp="20000" kv="200" ctrlrange="-0.6 0.6"/>
    <!-- Wheel torques tau_t per corner (Sec. 3.2, Eq. 57), ctrl in N m; the reaction acts
         on the knuckle, hence on the sprung mass. assumed range: +-3000 N m. -->
    <motor name="drive_fl" joint="spin_fl" ctrlrange="-3000 3000"/>
    <motor name="drive_fr" joint="spin_fr" ctrlrange="-3000 3000"/>
    <motor name="drive_rl" joint="spin_rl" ctrlrange="-3000 3000"/>
    <motor name="drive_rr" joint="spin_rr" ctrlrange="-3000 3000"/>
  </actuator>

  <sensor>
    <!-- Kinematic (gravity-free) accelerations and velocities in world coordinates, and the
         chassis angular velocity; vehicle.py rotates them into the chassis frame. -->
    <framelinacc name="acc_cg" objtype="site" objname="cg"/>
    <framelinvel name="vel_cg" objtype="site" objname="cg"/>
    <frameangvel name="angvel_chassis" objtype="site" objname="cg"/>
    <frameangacc name="angacc_chassis" objtype="site" objname="cg"/>
    <framelinacc name="acc_seat_track_fl" objtype="site" objname="seat_track_fl"/>
    <framelinacc name="acc_seat_track_fr" objtype="site" objname="seat_track_fr"/>
    <framelinacc name="acc_seat_track_rl" objtype="site" objname="seat_track_rl"/>
    <framelinacc name="acc_seat_track_rr" objtype="site" objname="seat_track_rr"/>
    <framelinvel name="vel_seat_track_fl" objtype="site" objname="seat_track_fl"/>
    <framelinvel name="vel_seat_track_fr" objtype="site" objname="seat_track_fr"/>
    <framelinvel name="vel_seat_track_rl" objtype="site" objname="seat_track_rl"/>
    <framelinvel name="vel_seat_track_rr" objtype="site" objname="seat_track_rr"/>
  </sensor>
</mujoco>

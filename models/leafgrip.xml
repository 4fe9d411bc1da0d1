<!--
  leafgrip: the static part of the two-finger leaf-spring gripper (docs/model.md conventions).

  What lives here: solver options, default classes, materials, the fixed frame that carries the
  left supports and the drive carriage that carries the right ones. What the builder adds in code
  (sim/model.py, with mujoco.MjSpec): the supports of each finger, the finger rods (1D flex with
  box-section elasticity), the object, and the positions that depend on the finger length L.

  Units: SI (m, kg, s, N). Frame: the gripper axis is +x, fingers bend in the x-y plane, the strip
  width w is along z. Gravity is off: the analytic model has no distributed load.
-->
<mujoco model="leafgrip">
  <compiler angle="radian" autolimits="true"/>

  <!--
    discrete: the only integrator that treats rod elasticity implicitly (implicit/implicitfast reject
    it, Euler needs dt of a few microseconds). Newton with a tight tolerance: the static answer is
    what is measured. ccd_tolerance 1e-10 m: the default 1e-6 m gave wrong-sign contact normals at
    sub-micrometre penetration (docs/mujoco-rods.md). The timestep is set by SimSettings.
  -->
  <option integrator="discrete" solver="Newton" tolerance="1e-10" iterations="200" ls_iterations="50"
          gravity="0 0 0" cone="elliptic" ccd_tolerance="1e-10" timestep="0.001"/>

  <default>
    <default class="leafgrip">
      <!--
        Equalities (supports, the drive, the inextensible edges): solref 2e-4 s is below the
        2 dt floor that MuJoCo's refsafe applies, so the effective time constant is 2 dt; with
        impedance 0.9999 and mass-scaled vertices the residual violation is below 1e-9 m per
        newton (SimSettings.mass_scale).
      -->
      <equality solref="2e-4 1" solimp="0.9999 0.9999 0.001 0.5 2"/>
      <default class="support">
        <geom type="box" contype="0" conaffinity="0" group="1" material="support"/>
      </default>
      <default class="object">
        <!-- Objects collide with the fingers only: fingers have contype 1, conaffinity 0. -->
        <geom contype="0" conaffinity="1" condim="3" solref="2e-4 1" solimp="0.9999 0.9999 0.001 0.5 2"
              material="object" group="2"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="support" rgba="0.35 0.37 0.40 1"/>
    <material name="carriage" rgba="0.20 0.45 0.70 1"/>
    <material name="object" rgba="0.90 0.55 0.15 1"/>
    <material name="finger" rgba="0.10 0.12 0.16 1"/>
  </asset>

  <worldbody>
    <!-- Fixed frame at x = 0: holds the bases of left-based fingers (and the drive end of a
         transposed lower finger). The plate sits behind the base, outside the gripping zone. -->
    <body name="frame" childclass="leafgrip">
      <geom name="frame_plate" class="support" pos="-0.004 0 0" size="0.002 0.02 0.006"/>
    </body>

    <!-- Drive carriage: slides along x; the builder puts it at x = L (stroke 0) and the drive
         equality prescribes x_drive = L - d. Heavy, so that its equality is stiff. -->
    <body name="drive" childclass="leafgrip" pos="0.1 0 0">
      <inertial pos="0 0 0" mass="1000" diaginertia="1 1 1"/>
      <joint name="drive_x" type="slide" axis="1 0 0"/>
      <geom name="drive_plate" class="support" material="carriage" pos="0.004 0 0" size="0.002 0.02 0.006"/>
    </body>
  </worldbody>

  <equality>
    <!-- Prescribed drive motion: qpos(drive_x) = polycoef[0], updated every step (the stroke ramp). -->
    <joint name="drive" class="leafgrip" joint1="drive_x" polycoef="0 0 0 0 0"/>
  </equality>
</mujoco>

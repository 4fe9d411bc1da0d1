<!--
  leafgrip scene: the gripper (leafgrip.xml) with lights, a backdrop and the fixed camera that the
  clips use. Sizes are for the default 100 mm finger; sim/model.py scales the camera distance with L.
-->
<mujoco model="leafgrip scene">
  <include file="leafgrip.xml"/>

  <statistic center="0.045 0 0" extent="0.12"/>

  <visual>
    <headlight diffuse="0.3 0.3 0.3" ambient="0.25 0.25 0.25" specular="0 0 0"/>
    <global offwidth="1280" offheight="720"/>
    <rgba haze="0.15 0.25 0.35 1"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <!-- texuniform with texrepeat 100 draws a 20 mm grid behind the strips (measured: lines 48 pixels
         apart in a 640 x 360 clip, 0.414 mm a pixel in the backdrop's plane, sim.render.metres_per_pixel). -->
    <texture type="2d" name="backdrop" builtin="checker" mark="edge" rgb1="0.85 0.87 0.9" rgb2="0.85 0.87 0.9"
             markrgb="0.6 0.64 0.7" width="300" height="300"/>
    <material name="backdrop" texture="backdrop" texuniform="true" texrepeat="100 100" reflectance="0"/>
  </asset>

  <worldbody>
    <light pos="0.05 0 0.4" dir="0 0 -1" directional="true" diffuse="0.45 0.45 0.45" specular="0.1 0.1 0.1"/>
    <!-- Backdrop behind the strips (z below -w/2), visual only. -->
    <geom name="backdrop" type="plane" size="0.3 0.3 0.01" pos="0.05 0 -0.02" material="backdrop"
          contype="0" conaffinity="0" group="0"/>
    <!-- Looking down -z onto the x-y plane, centred on the lens of the default gripper. -->
    <camera name="front" pos="0.045 0 0.16" xyaxes="1 0 0 0 1 0" fovy="45"/>
  </worldbody>
</mujoco>

<?xml version="1.0"?>
<robot name="bh262">
  <!--
    BarrettHand BH8-262. Written for ecgrasp from /work/shared/robot-facts.md section 2; no
    URDF/XML was copied. Units: m, rad, kg, kg m^2. Most numbers describe the mechanically
    similar BH8-280 ([JHU] hand model, [AALTO]); they are the best we have for the 262.

    bh_palm: origin on the hand mount face (on the WAM flange), +z = approach direction out
    of the palm, F3 on the +y side [JHU]. F1 (x < 0) and F2 (x > 0) sit opposite F3 at
    spread 0 and swing symmetrically towards F3 as the spread grows to pi.

    Link constants (Craig DH, [MAN262] Table 9, values [AALTO]):
      Aw = 0.025 (palm centre to F1/F2 spread axis) [AALTO]; [JHU], [GIT], [ORV] agree.
      A1 = 0.050 (spread axis to proximal flexion axis) [AALTO]; [JHU], [GIT], [ORV] agree.
      A2 = 0.070 (proximal link) [AALTO], [GIT], [ORV]; [JHU] 0.06994 with a 0.003 lateral
           offset. We use 0.070 and no lateral offset.
      A3 = 0.050 (distal axis to fingertip point) [AALTO], [JHU]; [GIT] 0.055.
      D3 = 0.0095 [AALTO]: lateral offset of the manual's tip frame; not used for bh_fk_tip,
           which is the fingertip point on the distal link's axis ([JHU] (0.05, 0, 0)).
      Dw = 0.0754: mount face to the finger flexion plane. Sources: 0.076 for the BH8-280
           [AALTO]; 0.0754 implied by [JHU] (spread origin z 0.0415 + flexion origin z
           0.0339; F3 flexion axis z 0.0754); 0.084 reported for the BH8-262 manual's table
           but NOT verified. We choose 0.0754 because every other palm number we have
           (collision boxes, palm contact surface z = 0.080, grasp point z = 0.120, masses,
           COMs) comes from the same [JHU] model and is only consistent with it: with 0.084
           the knuckles would float 4 mm above the palm plate. 0.076 [AALTO] differs by
           0.6 mm. Revisit if the 262 manual's 84 mm is confirmed (shift every finger origin
           by +0.0086 in z).
      Phi2 = 0 [AALTO].
      Phi3 = 42 deg = 0.7330383 rad: fixed pre-bend of the distal link, in the distal joint
           origin (rpy about the flexion axis). [MAN262]/[AALTO] 42 deg, chosen because it
           is the manufacturer's value; [JHU] 45, [GIT] 40, [ORV] 50 deg.

    Coupling. bh_spread_2 mimics bh_spread_1 (multiplier 1; the mirror image comes from
    F1's axis being -z). Each distal joint mimics its proximal joint with multiplier 0.3333
    (TorqueSwitch engaged: distal(rel) = proximal / 3, [LB] J2_RATIO 125 / J3_RATIO 375,
    [GIT], [ORV]). After breakaway the distal joint moves alone; a simulator can drop the
    mimic and drive bh_f*_dist directly within its own limits.

    Ranges: spread 0..pi [JHU], [GIT]; proximal 0..140 deg = 2.443461 rad [JHU], [ORV]
    ([GIT] 144); distal (relative to the proximal link) 0..48 deg = 0.837758 rad [JHU].
    Velocity and effort limits of the hand: NO SOURCE. The numbers are placeholders that
    urdfdom requires: velocity 2.0 rad/s; effort 2.0 N m, about the 2 kg per-finger load
    limit [WIKI262S] (19.6 N) at a 0.1 m lever. Do not use them as hardware limits.

    Masses and inertias: palm, distal link [JHU]. Knuckle (spread) link and proximal link
    masses [JHU]; their COMs and inertias are NOT in our sources: we use a uniform solid box
    of the collision box (COM at the box centre). Geometry: boxes and cylinders from the
    [JHU] collision primitives (robot-facts 2.3); the proximal link box width 0.024 (along
    the flexion axis) is the knuckle box's, our choice, as [JHU]'s 0.006 spine is only a
    part of that link.
  -->
  <link name="bh_palm">
    <inertial>
      <!-- [JHU] palm -->
      <origin xyz="-5.1098e-5 0.0050433 0.036671" rpy="0 0 0"/>
      <mass value="0.50573"/>
      <inertia ixx="3.8374e-5" iyy="2.2405e-4" izz="2.0045e-4"
               ixy="-5.604e-8" ixz="-4.2034e-5" iyz="1.3283e-7"/>
    </inertial>
    <visual>
      <!-- wrist/base cylinder [JHU] -->
      <origin xyz="0 0 0.02029" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.042"/></geometry>
    </visual>
    <visual>
      <!-- palm plate [JHU]; its top face is the palm contact surface z = 0.0785 ([JHU] 0.080) -->
      <origin xyz="0 0 0.07243" rpy="0 0 0"/>
      <geometry><box size="0.076 0.046 0.012"/></geometry>
    </visual>
    <visual>
      <!-- palm spine [JHU] -->
      <origin xyz="0 0.01105 0.05768" rpy="0 0 0"/>
      <geometry><box size="0.024 0.108 0.033"/></geometry>
    </visual>
    <visual>
      <!-- F3 knuckle, axis along the F3 flexion axis (palm x) [JHU] -->
      <origin xyz="0 0.05 0.07527" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
    </visual>
    <collision>
      <!-- wrist/base cylinder [JHU] -->
      <origin xyz="0 0 0.02029" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.042"/></geometry>
    </collision>
    <collision>
      <!-- palm plate [JHU]; its top face is the palm contact surface z = 0.0785 ([JHU] 0.080) -->
      <origin xyz="0 0 0.07243" rpy="0 0 0"/>
      <geometry><box size="0.076 0.046 0.012"/></geometry>
    </collision>
    <collision>
      <!-- palm spine [JHU] -->
      <origin xyz="0 0.01105 0.05768" rpy="0 0 0"/>
      <geometry><box size="0.024 0.108 0.033"/></geometry>
    </collision>
    <collision>
      <!-- F3 knuckle, axis along the F3 flexion axis (palm x) [JHU] -->
      <origin xyz="0 0.05 0.07527" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
    </collision>
  </link>

  <!-- The "grasp reference point" z = 0.120 from the palm origin [JHU]; 0.040 in front of the
       palm surface. Same orientation as bh_palm. -->
  <joint name="bh_grasp_frame_joint" type="fixed">
    <parent link="bh_palm"/>
    <child link="bh_grasp_frame"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="bh_grasp_frame"/>

  <!-- F1 spread: origin (-Aw, 0, 0.0415) rpy (0, 0, -pi/2) [JHU], axis 0 0 -1 so that F1 and
       F2 swing mirrored. -->
  <joint name="bh_spread_1" type="revolute">
    <parent link="bh_palm"/>
    <child link="bh_f1_knuckle"/>
    <origin xyz="-0.025 0 0.0415" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141592653589793" velocity="2.0" effort="2.0"/>
  </joint>

  <link name="bh_f1_knuckle">
    <inertial>
      <!-- mass [JHU]; COM and inertia: uniform box of the collision box (ours) -->
      <origin xyz="0.03217 0 0.01674" rpy="0 0 0"/>
      <mass value="0.14109"/>
      <inertia ixx="1.9576e-05" iyy="6.4020e-05" izz="5.7988e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.03217 0 0.01674" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.03217 0 0.01674" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
    </collision>
  </link>

  <!-- F1 proximal flexion: (A1, 0, Dw - 0.0415) = (0.05, 0, 0.0339) rpy (pi/2, 0, 0) [JHU]. -->
  <joint name="bh_f1_prox" type="revolute">
    <parent link="bh_f1_knuckle"/>
    <child link="bh_f1_proximal"/>
    <origin xyz="0.05 0 0.0339" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443461" velocity="2.0" effort="2.0"/>
  </joint>

  <link name="bh_f1_proximal">
    <inertial>
      <!-- mass [JHU]; COM and inertia: uniform box of the collision box (ours) -->
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062139"/>
      <inertia ixx="4.8520e-06" iyy="2.8356e-05" izz="2.7243e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </collision>
  </link>

  <!-- F1 distal: (A2, 0, 0), pre-bend Phi3 = 42 deg about the flexion axis [MAN262]/[AALTO];
       coupled at 1/3 of the proximal angle. -->
  <joint name="bh_f1_dist" type="revolute">
    <parent link="bh_f1_proximal"/>
    <child link="bh_f1_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0.7330383"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.837758" velocity="2.0" effort="2.0"/>
    <mimic joint="bh_f1_prox" multiplier="0.3333" offset="0"/>
  </joint>

  <link name="bh_f1_distal">
    <inertial>
      <!-- [JHU] distal link -->
      <origin xyz="0.022825 0.0010491 0.0004203" rpy="0 0 0"/>
      <mass value="0.041377"/>
      <inertia ixx="3.1582e-6" iyy="3.8376e-5" izz="3.7275e-5"
               ixy="1.4308e-6" ixz="1.0106e-7" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.023"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.023"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0065" length="0.023"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0065" length="0.023"/></geometry>
    </collision>
  </link>

  <!-- Fingertip point (A3, 0, 0) [AALTO], [JHU]. -->
  <joint name="bh_f1_tip_joint" type="fixed">
    <parent link="bh_f1_distal"/>
    <child link="bh_f1_tip"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bh_f1_tip"/>

  <!-- F2 spread: origin (+Aw, 0, 0.0415) rpy (0, 0, -pi/2) [JHU], axis 0 0 1 so that F1 and
       F2 swing mirrored. -->
  <joint name="bh_spread_2" type="revolute">
    <parent link="bh_palm"/>
    <child link="bh_f2_knuckle"/>
    <origin xyz="0.025 0 0.0415" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.141592653589793" velocity="2.0" effort="2.0"/>
    <mimic joint="bh_spread_1" multiplier="1" offset="0"/>
  </joint>

  <link name="bh_f2_knuckle">
    <inertial>
      <!-- mass [JHU]; COM and inertia: uniform box of the collision box (ours) -->
      <origin xyz="0.03217 0 0.01674" rpy="0 0 0"/>
      <mass value="0.14109"/>
      <inertia ixx="1.9576e-05" iyy="6.4020e-05" izz="5.7988e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.03217 0 0.01674" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.03217 0 0.01674" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
    </collision>
  </link>

  <!-- F2 proximal flexion: (A1, 0, Dw - 0.0415) = (0.05, 0, 0.0339) rpy (pi/2, 0, 0) [JHU]. -->
  <joint name="bh_f2_prox" type="revolute">
    <parent link="bh_f2_knuckle"/>
    <child link="bh_f2_proximal"/>
    <origin xyz="0.05 0 0.0339" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443461" velocity="2.0" effort="2.0"/>
  </joint>

  <link name="bh_f2_proximal">
    <inertial>
      <!-- mass [JHU]; COM and inertia: uniform box of the collision box (ours) -->
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062139"/>
      <inertia ixx="4.8520e-06" iyy="2.8356e-05" izz="2.7243e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </collision>
  </link>

  <!-- F2 distal: (A2, 0, 0), pre-bend Phi3 = 42 deg about the flexion axis [MAN262]/[AALTO];
       coupled at 1/3 of the proximal angle. -->
  <joint name="bh_f2_dist" type="revolute">
    <parent link="bh_f2_proximal"/>
    <child link="bh_f2_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0.7330383"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.837758" velocity="2.0" effort="2.0"/>
    <mimic joint="bh_f2_prox" multiplier="0.3333" offset="0"/>
  </joint>

  <link name="bh_f2_distal">
    <inertial>
      <!-- [JHU] distal link -->
      <origin xyz="0.022825 0.0010491 0.0004203" rpy="0 0 0"/>
      <mass value="0.041377"/>
      <inertia ixx="3.1582e-6" iyy="3.8376e-5" izz="3.7275e-5"
               ixy="1.4308e-6" ixz="1.0106e-7" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.023"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.023"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0065" length="0.023"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0065" length="0.023"/></geometry>
    </collision>
  </link>

  <!-- Fingertip point (A3, 0, 0) [AALTO], [JHU]. -->
  <joint name="bh_f2_tip_joint" type="fixed">
    <parent link="bh_f2_distal"/>
    <child link="bh_f2_tip"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bh_f2_tip"/>

  <!-- F3 proximal flexion: (0, A1, Dw) = (0, 0.05, 0.0754) rpy (pi/2, 0, pi/2) [JHU]; no spread. -->
  <joint name="bh_f3_prox" type="revolute">
    <parent link="bh_palm"/>
    <child link="bh_f3_proximal"/>
    <origin xyz="0 0.05 0.0754" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443461" velocity="2.0" effort="2.0"/>
  </joint>

  <link name="bh_f3_proximal">
    <inertial>
      <!-- mass [JHU]; COM and inertia: uniform box of the collision box (ours) -->
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062139"/>
      <inertia ixx="4.8520e-06" iyy="2.8356e-05" izz="2.7243e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </collision>
  </link>

  <!-- F3 distal: (A2, 0, 0), pre-bend Phi3 = 42 deg about the flexion axis [MAN262]/[AALTO];
       coupled at 1/3 of the proximal angle. -->
  <joint name="bh_f3_dist" type="revolute">
    <parent link="bh_f3_proximal"/>
    <child link="bh_f3_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0.7330383"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.837758" velocity="2.0" effort="2.0"/>
    <mimic joint="bh_f3_prox" multiplier="0.3333" offset="0"/>
  </joint>

  <link name="bh_f3_distal">
    <inertial>
      <!-- [JHU] distal link -->
      <origin xyz="0.022825 0.0010491 0.0004203" rpy="0 0 0"/>
      <mass value="0.041377"/>
      <inertia ixx="3.1582e-6" iyy="3.8376e-5" izz="3.7275e-5"
               ixy="1.4308e-6" ixz="1.0106e-7" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.023"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.023"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0065" length="0.023"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0065" length="0.023"/></geometry>
    </collision>
  </link>

  <!-- Fingertip point (A3, 0, 0) [AALTO], [JHU]. -->
  <joint name="bh_f3_tip_joint" type="fixed">
    <parent link="bh_f3_distal"/>
    <child link="bh_f3_tip"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bh_f3_tip"/>
</robot>

<?xml version="1.0"?>
<robot name="wam7">
  <!--
    Barrett WAM 7-DOF (wrist variant, config wam7w). Written for ecgrasp from
    /work/shared/robot-facts.md; no URDF/XML was copied. Units: m, rad, kg, kg m^2.

    Kinematics. Joint origins follow the [JHU] table (robot-facts 1.2), which reproduces the
    [LB] standard-DH table (robot-facts 1.1, A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)):
    the origin of joint i+1 in wam_link<i> is Tz(d_i) Tx(a_i) Rx(alpha_i), except that
    [JHU] folds d5 = 0.30 into the J5 origin (Tx(a4) Rx(alpha4) Tz(d5) = xyz (-0.045, -0.30, 0),
    rpy (pi/2, 0, 0)), which is the same transform because Tz(d5) commutes with Rz(theta5).
    Checked in test/robot/robot_model_test.cc against the DH table at random configurations.
    wam_link<i> therefore has its z axis on joint i, and the DH frame i is
      wam_link1..3, 6: X_LD = Tz(d_i) Tx(a_i) Rx(alpha_i) (= the next joint's origin),
      wam_link4: X_LD = Tx(-0.045) Rx(+pi/2),  wam_link5: X_LD = Rx(-pi/2),
      wam_link7: X_LD = Tz(d7).
    The DH base frame is at the J1/J2 axis intersection, 0.346 m above the mounting plane
    (origin of wam_base) [JHU], [ORV].
    The tool flange is at z = d7 = 0.0609 m in wam_link7 [LB]; [JHU] mounts the hand at 0.060.
    We use [LB]'s 0.0609 (the kinematic table the Barrett controller itself uses).

    Limits. Position limits [JHU] (more conservative than [ORV] on J1, J3 and J7; J7 is
    reduced from the nominal 3.0 for safety per the [JHU] comment). Velocity limits [ORV]
    (the [JHU] values are simulation settings). Effort limits [JHU] (simulation values; no
    hardware torque limit in our sources).

    Dynamics. Masses, COMs and inertias (about the COM) from [LB] wam7w.conf "dynamics"
    (Sept 2008), given in DH frame i; each <inertial> origin is X_LD applied to the [LB] COM,
    with rpy = the rotation of X_LD, so the [LB] tensor is used unchanged. [JHU] and [ORV] cut
    the links differently and give other masses (robot-facts 1.4); we use [LB] for all seven
    so that every link follows one partition. wam_base carries no <inertial>: it is fixed to
    the world, and no source gives its COM ([ORV] gives 10 kg).

    Geometry. Collision and visual shapes are boxes and cylinders only, a rough envelope that
    is OUR OWN ESTIMATE (no source gives the WAM's shape as primitives): lengths follow the
    DH offsets, radii are guesses of about 4 to 10 cm.
  -->
  <link name="wam_base">
    <visual>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.28 0.28 0.18"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.28 0.28 0.18"/></geometry>
    </collision>
  </link>

  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link1"/>
    <!-- base to J1/J2 intersection 0.346 [JHU]; [ORV] -0.346 -->
    <origin xyz="0 0 0.346" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="1.5708" effort="60"/>
  </joint>

  <link name="wam_link1">
    <inertial>
      <!-- [LB] link 1: COM (-0.00443, 0.12189, -0.00066) in DH frame 1; X_LD = Rx(-pi/2) -->
      <origin xyz="-0.00443 -0.00066 -0.12189" rpy="-1.5707963267948966 0 0"/>
      <mass value="10.7677"/>
      <inertia ixx="0.13488033" iyy="0.11328369" izz="0.09046330"
               ixy="-0.00213041" ixz="-0.00012485" iyz="0.00068555"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.25"/></geometry>
    </collision>
  </link>

  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <!-- DH row 1: a = 0, alpha = -pi/2, d = 0 [LB]; [JHU] same -->
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.985" upper="1.985" velocity="1.0472" effort="60"/>
  </joint>

  <link name="wam_link2">
    <inertial>
      <!-- [LB] link 2: COM (-0.00237, 0.03106, 0.01542) in DH frame 2; X_LD = Rx(+pi/2) -->
      <origin xyz="-0.00237 -0.01542 0.03106" rpy="1.5707963267948966 0 0"/>
      <mass value="3.8749"/>
      <inertia ixx="0.02140958" iyy="0.01377875" izz="0.01558906"
               ixy="0.00027172" ixz="0.00002461" iyz="-0.00181920"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.15"/></geometry>
    </collision>
  </link>

  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <!-- DH row 2: a = 0, alpha = +pi/2, d = 0 [LB]; [JHU] same -->
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.0944" effort="45"/>
  </joint>

  <link name="wam_link3">
    <inertial>
      <!-- [LB] link 3: COM (-0.03826, 0.20751, 0.00003) in DH frame 3;
           X_LD = Tz(0.55) Tx(0.045) Rx(-pi/2) -->
      <origin xyz="0.00674 0.00003 0.34249" rpy="-1.5707963267948966 0 0"/>
      <mass value="1.8023"/>
      <inertia ixx="0.05911077" iyy="0.00324550" izz="0.05927043"
               ixy="-0.00249612" ixz="0.00000738" iyz="-0.00001767"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
    </collision>
  </link>

  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <!-- DH row 3: a = 0.045, alpha = -pi/2, d = 0.550 [LB]; [JHU] same -->
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [JHU] -0.9 / pi; [ORV] -50 / 180 deg -->
    <limit lower="-0.9" upper="3.141592653589793" velocity="2.0944" effort="20"/>
  </joint>

  <link name="wam_link4">
    <inertial>
      <!-- [LB] link 4: COM (0.00553408, 0.00006822, 0.11927695) in DH frame 4;
           X_LD = Tx(-0.045) Rx(+pi/2) -->
      <origin xyz="-0.03946592 -0.11927695 0.00006822" rpy="1.5707963267948966 0 0"/>
      <mass value="2.17266212"/>
      <inertia ixx="0.01067491" iyy="0.01058659" izz="0.00282036"
               ixy="0.00004503" ixz="-0.00135557" iyz="-0.00011002"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.045 -0.17 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.26"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.045 -0.17 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.26"/></geometry>
    </collision>
  </link>

  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <!-- DH row 4 (a = -0.045, alpha = +pi/2, d = 0) followed by d5 = 0.300 [LB]:
         Tx(-0.045) Rx(pi/2) Tz(0.3) = xyz (-0.045, -0.3, 0), rpy (pi/2, 0, 0) [JHU] -->
    <origin xyz="-0.045 -0.3 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.8" upper="1.3" velocity="4.1888" effort="5"/>
  </joint>

  <link name="wam_link5">
    <inertial>
      <!-- [LB] link 5: COM (0.00005483, 0.02886286, 0.00148493) in DH frame 5;
           X_LD = Rx(-pi/2) -->
      <origin xyz="0.00005483 0.00148493 -0.02886286" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.35655692"/>
      <inertia ixx="0.00037112" iyy="0.00019434" izz="0.00038209"
               ixy="-0.00000008" ixz="-0.00000003" iyz="-0.00001613"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>

  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <!-- DH row 5 remainder: a = 0, alpha = -pi/2 [LB]; [JHU] same -->
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707" upper="1.5707" velocity="4.1888" effort="5"/>
  </joint>

  <link name="wam_link6">
    <inertial>
      <!-- [LB] link 6: COM (-0.00005923, -0.01686123, 0.02419052) in DH frame 6;
           X_LD = Rx(+pi/2) -->
      <origin xyz="-0.00005923 -0.02419052 -0.01686123" rpy="1.5707963267948966 0 0"/>
      <mass value="0.40915886"/>
      <inertia ixx="0.00054889" iyy="0.00023846" izz="0.00045133"
               ixy="0.00000019" ixz="-0.00000010" iyz="-0.00004430"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>

  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <!-- DH row 6: a = 0, alpha = +pi/2, d = 0 [LB]; [JHU] same -->
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [JHU] +-2.95 (nominal 3.0, reduced for safety); [ORV] +-172 deg -->
    <limit lower="-2.95" upper="2.95" velocity="1.0472" effort="5"/>
  </joint>

  <link name="wam_link7">
    <inertial>
      <!-- [LB] link 7: COM (0.00014836, 0.00007252, -0.00335185) in DH frame 7;
           X_LD = Tz(0.0609) -->
      <origin xyz="0.00014836 0.00007252 0.05754815" rpy="0 0 0"/>
      <mass value="0.07548270"/>
      <inertia ixx="0.00003911" iyy="0.00003877" izz="0.00007614"
               ixy="0.00000019" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <!-- flange disc; its face is the tool flange at z = d7 = 0.0609 [LB] -->
      <origin xyz="0 0 0.0509" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0509" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.02"/></geometry>
    </collision>
  </link>
</robot>

<?xml version="1.0" encoding="utf-8"?>
<!-- A double pendulum as a CAD exporter writes it: noise in the last digits. -->
<robot name="cad_pendulum">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.0249999999998" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0052" ixy="0" ixz="0" iyy="0.0052" iyz="0" izz="0.0078"/>
    </inertial>
  </link>
  <link name="upper_link">
    <inertial>
      <origin xyz="2.60208521396521E-13 -0.0125 -0.20000000000013" rpy="0 0 0"/>
      <mass value="1.1826"/>
      <inertia ixx="0.0158011722" ixy="-1.04083408558608E-13" ixz="3.0531133177192E-13"
               iyy="0.0159267114" iyz="1.21430643318376E-13" izz="0.000374891"/>
    </inertial>
  </link>
  <link name="lower_link">
    <inertial>
      <origin xyz="-1.0001234E-12 1.89626326467498E-10 -0.149999999999" rpy="0 0 0"/>
      <mass value="0.0412"/>
      <inertia ixx="0.000309217" ixy="1.3552527156069E-14" ixz="-2.16840434497101E-13"
               iyy="0.000309405" iyz="-6.7762635780344E-15" izz="1.2155E-06"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.05" rpy="1.5707963267949 0 0"/>
    <parent link="base_link"/>
    <child link="upper_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="30" velocity="8"/>
  </joint>
  <joint name="elbow" type="revolute">
    <origin xyz="0 -0.025 -0.4" rpy="0 0 0"/>
    <parent link="upper_link"/>
    <child link="lower_link"/>
    <axis xyz="0 1.0000000000001E-13 1"/>
    <limit lower="-2.6" upper="2.6" effort="10" velocity="10"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <parent link="lower_link"/>
    <child link="tip"/>
  </joint>
</robot>

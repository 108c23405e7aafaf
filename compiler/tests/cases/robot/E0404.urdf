<robot name="two_arms">
  <link name="base"/><link name="left"/><link name="right"/>
  <joint name="left_j" type="revolute">
    <parent link="base"/><child link="left"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="right_j" type="revolute">
    <parent link="base"/><child link="right"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>

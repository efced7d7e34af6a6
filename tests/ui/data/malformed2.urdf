<robot name="broken">
  <link name="base"></link>
  <link name="link1"></joint>
</robot>

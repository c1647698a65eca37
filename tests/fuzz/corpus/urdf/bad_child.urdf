<robot name="bad"><link name="a"/><joint name="j" type="revolute"><parent link="a"/><child link="missing"/></joint></robot>

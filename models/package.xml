<?xml version="1.0"?>
<!-- Lets package://drake_admittance_models/lwr4plus.urdf resolve once this folder is
     registered with a Drake PackageMap (drake_admittance.robot.AddLwr4Plus does it). -->
<package format="2">
  <name>drake_admittance_models</name>
  <version>0.1.0</version>
  <description>KUKA LWR 4+ robot description with a hand-guiding handle, shipped with drake_admittance.</description>
  <maintainer email="drake-admittance@example.com">drake_admittance developers</maintainer>
  <license>BSD-3-Clause</license>
</package>

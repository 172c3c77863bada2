<?xml version="1.0"?>
<package format="2">
  <name>drake_dcg</name>
  <version>0.1.0</version>
  <description>Robots, objects and scenes of drake_dcg, reached as package://drake_dcg/...</description>
  <maintainer email="drake-dcg@example.invalid">drake_dcg developers</maintainer>
  <license>BSD-3-Clause</license>
</package>

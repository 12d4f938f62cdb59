<?xml version="1.0" encoding="utf-8"?>
<!-- Written for cdpr_fast's tests in the XML format of CASPR (darwinlau/CASPR, BSD-3-Clause):
     not a copy of a CASPR file. A point mass on a translational (T_XYZ) joint, 4 cables. -->
<bodies_system>
    <links display_range="-3 3 -3 3 0 3" view_angle="-37 32">
      <link_rigid num="1" name="Point mass">
        <joint type="T_XYZ" q_initial="0.5 -0.25 1.0" q_min="-2 -2 0" q_max="2 2 3"/>
        <physical>
          <mass>8.0</mass>
          <com_location>0.0 0.0 0.0</com_location>
          <end_location>0.0 0.0 0.0</end_location>
          <inertia ref="com">
            <Ixx>0.0</Ixx>
            <Iyy>0.0</Iyy>
            <Izz>0.0</Izz>
            <Ixy>0.0</Ixy>
            <Ixz>0.0</Ixz>
            <Iyz>0.0</Iyz>
          </inertia>
        </physical>
        <parent>
          <num>0</num>
          <location>0.0 0.0 0.0</location>
        </parent>
      </link_rigid>
    </links>
</bodies_system>

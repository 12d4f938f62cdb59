<?xml version="1.0" encoding="utf-8"?>
<!-- Written for cdpr_fast's tests in the XML format of CASPR (darwinlau/CASPR, BSD-3-Clause):
     not a copy of a CASPR file. A 6-DOF box whose inertia is given about the joint (ref="joint") and whose
     attachments are given from its centre of mass (attachment_reference="com"). -->
<bodies_system>
    <links display_range="-2 2 -2 2 0 3" view_angle="-37 32">
      <link_rigid num="1" name="Offset box">
        <joint type="SPATIAL_EULER_XYZ" q_initial="0.1 0.2 1.0 0.1 -0.2 0.3" q_min="-1 -1 0 -1 -1 -1" q_max="1 1 2 1 1 1"/>
        <physical>
          <mass>4.0</mass>
          <com_location>0.1 -0.2 0.3</com_location>
          <end_location>0.0 0.0 0.0</end_location>
          <inertia ref="joint">
            <Ixx>1.0</Ixx>
            <Iyy>2.0</Iyy>
            <Izz>3.0</Izz>
            <Ixy>-0.1</Ixy>
            <Ixz>0.2</Ixz>
            <Iyz>0.05</Iyz>
          </inertia>
        </physical>
        <parent>
          <num>0</num>
          <location>0.0 0.0 0.0</location>
        </parent>
      </link_rigid>
    </links>
</bodies_system>

<?xml version="1.0" encoding="utf-8"?>
<!-- Written for cdpr_fast's tests in the XML format of CASPR (darwinlau/CASPR, BSD-3-Clause):
     not a copy of a CASPR file. A cable set with an elastic cable type (cable_linear_spring) that cdpr_fast does not
     import: its material comes from the caller. Used with CoGiRo/CoGiRo_bodies.xml. -->
<cables default_cable_set="springs">
  <cable_set id="springs">
    <cable_linear_spring name="spring 1" attachment_reference="joint">
      <properties>
        <force_min>100.0</force_min>
        <force_max>5000.0</force_max>
        <K>10000</K>
        <length_offset>0.0</length_offset>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-7.1775 -5.4361 5.3911</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.5032 -0.4928 0.0</location>
        </attachment>
      </attachments>
    </cable_linear_spring>
  </cable_set>
</cables>

<?xml version="1.0" encoding="utf-8"?>
<!-- Written for cdpr_fast's tests in the XML format of CASPR (darwinlau/CASPR, BSD-3-Clause):
     not a copy of a CASPR file. A point mass under 4 cables of diameter 3 mm. -->
<cables default_cable_set="square">
  <cable_set id="square">
    <cable_ideal name="cable 1" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>2000.0</force_max>
        <diameter>0.003</diameter>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-2.0 -2.0 3.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0 0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 2" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>2000.0</force_max>
        <diameter>0.003</diameter>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>2.0 -2.0 3.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0 0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 3" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>2000.0</force_max>
        <diameter>0.003</diameter>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>2.0 2.0 3.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0 0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 4" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>2000.0</force_max>
        <diameter>0.003</diameter>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-2.0 2.0 3.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0 0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
  </cable_set>
</cables>

<?xml version="1.0" encoding="utf-8"?>
<!-- Written for cdpr_fast's tests in the XML format of CASPR (darwinlau/CASPR, BSD-3-Clause):
     not a copy of a CASPR file. Attachments from the centre of mass (0.1, -0.2, 0.3). -->
<cables default_cable_set="eight">
  <cable_set id="eight">
    <cable_ideal name="c1" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-2 -2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.3 -0.1 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="c2" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-2 -2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.2 -0.2 -0.5</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="c3" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>2 -2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.1 -0.1 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="c4" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>2 -2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 -0.3 -0.5</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="c5" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>2 2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.1 0.4 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="c6" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>2 2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.3 -0.5</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="c7" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-2 2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.3 0.4 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="c8" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>3000.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-2 2 3</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.2 0.3 -0.5</location>
        </attachment>
      </attachments>
    </cable_ideal>
  </cable_set>
</cables>

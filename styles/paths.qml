<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis version="3.22.0" styleCategories="Symbology|Labeling" labelsEnabled="1">
  <renderer-v2 type="RuleRenderer" symbollevels="0" enableorderby="0" forceraster="0">
    <rules key="root">
      <rule key="ok" symbol="0" label="path" filter="&quot;status&quot; = &apos;ok&apos; AND &quot;runouts_failed&quot; = 0"/>
      <rule key="part" symbol="1" label="some scenarios do not stand" filter="&quot;status&quot; = &apos;ok&apos; AND &quot;runouts_failed&quot; &gt; 0"/>
      <rule key="failed" symbol="2" label="failed path" filter="&quot;status&quot; &lt;&gt; &apos;ok&apos;"/>
    </rules>
    <symbols>
      <symbol type="line" name="0" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="90,90,90,255"/>
          <prop k="line_width" v="0.6"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;90,90,90,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="line" name="1" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="200,60,0,255"/>
          <prop k="line_width" v="0.6"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;200,60,0,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="line" name="2" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="220,0,0,255"/>
          <prop k="line_width" v="0.6"/>
          <prop k="capstyle" v="flat"/>
          <prop k="line_style" v="dash"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;220,0,0,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
    </symbols>
  </renderer-v2>
  <labeling type="simple">
    <settings calloutType="simple">
      <text-style fieldName="&quot;name&quot; || CASE WHEN &quot;status&quot; &lt;&gt; &apos;ok&apos; THEN &apos; (failed: see paths.csv)&apos; WHEN &quot;runouts_failed&quot; = 1 THEN &apos; (1 scenario does not stand)&apos; WHEN &quot;runouts_failed&quot; &gt; 1 THEN &apos; (&apos; || &quot;runouts_failed&quot; || &apos; scenarios do not stand)&apos; ELSE &apos;&apos; END" isExpression="1" fontSize="8" fontSizeUnit="Point" textColor="35,35,35,255" textOpacity="1">
        <text-buffer bufferDraw="1" bufferSize="0.8" bufferSizeUnits="MM" bufferColor="255,255,255,255" bufferOpacity="0.85" bufferJoinStyle="128" bufferNoFill="1"/>
      </text-style>
      <placement placement="2" placementFlags="10" dist="1" distUnits="MM" repeatDistance="0" repeatDistanceUnits="MM" overrunDistance="20" overrunDistanceUnit="MM"/>
      <rendering obstacle="0" obstacleFactor="1" obstacleType="1" displayAll="0" upsidedownLabels="0" drawLabels="1"/>
          <dd_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="Show" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="NOT (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;))"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </dd_properties>
    </settings>
  </labeling>
</qgis>

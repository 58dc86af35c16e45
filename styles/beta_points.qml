<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis version="3.22.0" styleCategories="Symbology|Labeling" labelsEnabled="1">
  <renderer-v2 type="singleSymbol" symbollevels="0" enableorderby="0" forceraster="0">
    <symbols>
      <symbol type="marker" name="0" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,90,200,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
          <prop k="name" v="triangle"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;0,90,200,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;35,35,35,255&apos; END"/>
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
      <text-style fieldName="name" isExpression="0" fontSize="8" fontSizeUnit="Point" textColor="35,35,35,255" textOpacity="1">
        <text-buffer bufferDraw="1" bufferSize="0.8" bufferSizeUnits="MM" bufferColor="255,255,255,255" bufferOpacity="0.85" bufferJoinStyle="128" bufferNoFill="1"/>
      </text-style>
      <placement placement="0" placementFlags="0" dist="1.5" distUnits="MM" repeatDistance="0" repeatDistanceUnits="MM" overrunDistance="0" overrunDistanceUnit="MM"/>
      <rendering obstacle="1" obstacleFactor="1" obstacleType="1" displayAll="0" upsidedownLabels="0" drawLabels="1"/>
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

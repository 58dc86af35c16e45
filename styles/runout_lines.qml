<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis version="3.22.0" styleCategories="Symbology|Labeling" labelsEnabled="1">
  <renderer-v2 type="categorizedSymbol" attr="scenario_rank" symbollevels="0" enableorderby="1" forceraster="0">
    <categories>
      <category value="1" symbol="0" label="p=0.5" render="true"/>
      <category value="2" symbol="1" label="p=0.8" render="true"/>
      <category value="3" symbol="2" label="p=0.9" render="true"/>
      <category value="4" symbol="3" label="p=0.95" render="true"/>
      <category value="5" symbol="4" label="p=0.99" render="true"/>
    </categories>
    <symbols>
      <symbol type="line" name="0" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="0,170,130,255"/>
          <prop k="line_width" v="0.9"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;0,170,130,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              <Option name="outlineStyle" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN coalesce(attribute($currentfeature, &apos;standing&apos;), &apos;ok&apos;) &lt;&gt; &apos;ok&apos; THEN &apos;dash&apos; ELSE &apos;solid&apos; END"/>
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
          <prop k="line_color" v="0,130,190,255"/>
          <prop k="line_width" v="0.9"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;0,130,190,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              <Option name="outlineStyle" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN coalesce(attribute($currentfeature, &apos;standing&apos;), &apos;ok&apos;) &lt;&gt; &apos;ok&apos; THEN &apos;dash&apos; ELSE &apos;solid&apos; END"/>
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
          <prop k="line_color" v="130,50,170,255"/>
          <prop k="line_width" v="0.9"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;130,50,170,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              <Option name="outlineStyle" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN coalesce(attribute($currentfeature, &apos;standing&apos;), &apos;ok&apos;) &lt;&gt; &apos;ok&apos; THEN &apos;dash&apos; ELSE &apos;solid&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="line" name="3" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="90,0,110,255"/>
          <prop k="line_width" v="0.9"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;90,0,110,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              <Option name="outlineStyle" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN coalesce(attribute($currentfeature, &apos;standing&apos;), &apos;ok&apos;) &lt;&gt; &apos;ok&apos; THEN &apos;dash&apos; ELSE &apos;solid&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="line" name="4" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="30,0,50,255"/>
          <prop k="line_width" v="0.9"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;30,0,50,255&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              <Option name="outlineStyle" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN coalesce(attribute($currentfeature, &apos;standing&apos;), &apos;ok&apos;) &lt;&gt; &apos;ok&apos; THEN &apos;dash&apos; ELSE &apos;solid&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
    </symbols>
    <orderby>
      <orderByClause asc="1" nullsFirst="0">&quot;scenario_rank&quot;</orderByClause>
    </orderby>
  </renderer-v2>
  <labeling type="simple">
    <settings calloutType="simple">
      <text-style fieldName="CASE WHEN attribute(@atlas_feature, &apos;kind&apos;) = &apos;overview&apos; THEN &quot;path_id&quot; || &apos; &apos; || replace(&quot;scenario&quot;, &apos;=&apos;, &apos; &apos;) ELSE replace(&quot;scenario&quot;, &apos;=&apos;, &apos; &apos;) || &apos; · α = &apos; || format_number(&quot;alpha_deg&quot;, 1) || &apos;°&apos; || CASE WHEN &quot;standing&quot; = &apos;outside-model&apos; THEN &apos; · outside the model&apos; WHEN &quot;standing&quot; = &apos;no-speeds&apos; THEN &apos; · no speeds&apos; ELSE &apos;&apos; END || CASE WHEN &quot;extended_m&quot; &gt; 0 THEN &apos; · on the extension&apos; ELSE &apos;&apos; END END" isExpression="1" fontSize="8" fontSizeUnit="Point" textColor="35,35,35,255" textOpacity="1">
        <text-buffer bufferDraw="1" bufferSize="0.8" bufferSizeUnits="MM" bufferColor="255,255,255,255" bufferOpacity="0.85" bufferJoinStyle="128" bufferNoFill="1"/>
      </text-style>
      <placement placement="2" placementFlags="10" dist="0.3" distUnits="MM" repeatDistance="0" repeatDistanceUnits="MM" overrunDistance="80" overrunDistanceUnit="MM"/>
      <rendering obstacle="1" obstacleFactor="1" obstacleType="1" displayAll="1" upsidedownLabels="0" drawLabels="1"/>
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

<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis version="3.22.0" styleCategories="Symbology|Labeling" labelsEnabled="0">
  <renderer-v2 type="categorizedSymbol" attr="scenario_rank" symbollevels="0" enableorderby="1" forceraster="0">
    <categories>
      <category value="1" symbol="0" label="p=0.5" render="true"/>
      <category value="2" symbol="1" label="p=0.8" render="true"/>
      <category value="3" symbol="2" label="p=0.9" render="true"/>
      <category value="4" symbol="3" label="p=0.95" render="true"/>
      <category value="5" symbol="4" label="p=0.99" render="true"/>
    </categories>
    <symbols>
      <symbol type="marker" name="0" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,170,130,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;0,170,130,255&apos; END"/>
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
      <symbol type="marker" name="1" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,130,190,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;0,130,190,255&apos; END"/>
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
      <symbol type="marker" name="2" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="130,50,170,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;130,50,170,255&apos; END"/>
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
      <symbol type="marker" name="3" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="90,0,110,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;90,0,110,255&apos; END"/>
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
      <symbol type="marker" name="4" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="30,0,50,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;30,0,50,255&apos; END"/>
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
    <orderby>
      <orderByClause asc="1" nullsFirst="0">&quot;scenario_rank&quot;</orderByClause>
    </orderby>
  </renderer-v2>
</qgis>

<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis version="3.22.0" styleCategories="Symbology|Labeling" labelsEnabled="0">
  <renderer-v2 type="categorizedSymbol" attr="class_index" symbollevels="0" enableorderby="0" forceraster="0">
    <categories>
      <category value="0" symbol="0" label="0-3 kPa" render="true"/>
      <category value="1" symbol="1" label="3-30 kPa" render="true"/>
      <category value="2" symbol="2" label="30+ kPa" render="true"/>
    </categories>
    <symbols>
      <symbol type="line" name="0" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="255,230,0,255"/>
          <prop k="line_width" v="1.4"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;255,230,0,255&apos; END"/>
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
          <prop k="line_color" v="0,112,255,255"/>
          <prop k="line_width" v="1.4"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;0,112,255,255&apos; END"/>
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
          <prop k="line_color" v="230,0,0,255"/>
          <prop k="line_width" v="1.4"/>
          <prop k="capstyle" v="flat"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="outlineColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;165,165,165,140&apos; ELSE &apos;230,0,0,255&apos; END"/>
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
</qgis>

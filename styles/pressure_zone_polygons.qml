<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis version="3.22.0" styleCategories="Symbology|Labeling" labelsEnabled="0">
  <renderer-v2 type="RuleRenderer" symbollevels="0" enableorderby="0" forceraster="0">
    <rules key="root">
      <rule key="s0" label="p=0.5" filter="&quot;scenario&quot; = &apos;p=0.5&apos;" checkstate="0">
        <rule key="s0c0" symbol="0" label="0-3 kPa" filter="&quot;class_index&quot; = 0"/>
        <rule key="s0c1" symbol="1" label="3-30 kPa" filter="&quot;class_index&quot; = 1"/>
        <rule key="s0c2" symbol="2" label="30+ kPa" filter="&quot;class_index&quot; = 2"/>
      </rule>
      <rule key="s1" label="p=0.8" filter="&quot;scenario&quot; = &apos;p=0.8&apos;" checkstate="0">
        <rule key="s1c0" symbol="3" label="0-3 kPa" filter="&quot;class_index&quot; = 0"/>
        <rule key="s1c1" symbol="4" label="3-30 kPa" filter="&quot;class_index&quot; = 1"/>
        <rule key="s1c2" symbol="5" label="30+ kPa" filter="&quot;class_index&quot; = 2"/>
      </rule>
      <rule key="s2" label="p=0.9" filter="&quot;scenario&quot; = &apos;p=0.9&apos;" checkstate="0">
        <rule key="s2c0" symbol="6" label="0-3 kPa" filter="&quot;class_index&quot; = 0"/>
        <rule key="s2c1" symbol="7" label="3-30 kPa" filter="&quot;class_index&quot; = 1"/>
        <rule key="s2c2" symbol="8" label="30+ kPa" filter="&quot;class_index&quot; = 2"/>
      </rule>
      <rule key="s3" label="p=0.95" filter="&quot;scenario&quot; = &apos;p=0.95&apos;" checkstate="0">
        <rule key="s3c0" symbol="9" label="0-3 kPa" filter="&quot;class_index&quot; = 0"/>
        <rule key="s3c1" symbol="10" label="3-30 kPa" filter="&quot;class_index&quot; = 1"/>
        <rule key="s3c2" symbol="11" label="30+ kPa" filter="&quot;class_index&quot; = 2"/>
      </rule>
      <rule key="s4" label="p=0.99" filter="&quot;scenario&quot; = &apos;p=0.99&apos;">
        <rule key="s4c0" symbol="12" label="0-3 kPa" filter="&quot;class_index&quot; = 0"/>
        <rule key="s4c1" symbol="13" label="3-30 kPa" filter="&quot;class_index&quot; = 1"/>
        <rule key="s4c2" symbol="14" label="30+ kPa" filter="&quot;class_index&quot; = 2"/>
      </rule>
    </rules>
    <symbols>
      <symbol type="fill" name="0" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="255,230,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;255,230,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="1" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,112,255,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;0,112,255,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="2" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="230,0,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;230,0,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="3" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="255,230,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;255,230,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="4" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,112,255,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;0,112,255,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="5" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="230,0,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;230,0,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="6" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="255,230,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;255,230,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="7" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,112,255,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;0,112,255,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="8" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="230,0,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;230,0,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="9" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="255,230,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;255,230,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="10" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,112,255,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;0,112,255,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="11" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="230,0,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;230,0,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="12" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="255,230,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;255,230,0,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="13" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="0,112,255,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;0,112,255,150&apos; END"/>
                <Option name="type" type="int" value="3"/>
              </Option>
              </Option>
              <Option name="type" type="QString" value="collection"/>
            </Option>
          </data_defined_properties>
        </layer>
      </symbol>
      <symbol type="fill" name="14" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleFill" enabled="1" locked="0" pass="0">
          <prop k="color" v="230,0,0,150"/>
          <prop k="outline_style" v="no"/>
          <data_defined_properties>
            <Option type="Map">
              <Option name="name" type="QString" value=""/>
              <Option name="properties" type="Map">
              <Option name="fillColor" type="Map">
                <Option name="active" type="bool" value="true"/>
                <Option name="expression" type="QString" value="CASE WHEN (attribute(@atlas_feature, &apos;kind&apos;) = &apos;path&apos; AND attribute($currentfeature, &apos;kind&apos;) IS NULL AND &quot;path_id&quot; IS NOT attribute(@atlas_feature, &apos;path_id&apos;)) THEN &apos;190,190,190,70&apos; ELSE &apos;230,0,0,150&apos; END"/>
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

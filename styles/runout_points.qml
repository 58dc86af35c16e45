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
          <prop k="color" v="188,189,220,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
        </layer>
      </symbol>
      <symbol type="marker" name="1" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="158,154,200,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
        </layer>
      </symbol>
      <symbol type="marker" name="2" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="128,125,186,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
        </layer>
      </symbol>
      <symbol type="marker" name="3" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="106,81,163,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
        </layer>
      </symbol>
      <symbol type="marker" name="4" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleMarker" enabled="1" locked="0" pass="0">
          <prop k="color" v="63,0,125,255"/>
          <prop k="size" v="2.6"/>
          <prop k="outline_color" v="35,35,35,255"/>
        </layer>
      </symbol>
    </symbols>
    <orderby>
      <orderByClause asc="1" nullsFirst="0">&quot;scenario_rank&quot;</orderByClause>
    </orderby>
  </renderer-v2>
</qgis>

<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis version="3.28.0" styleCategories="Symbology|Labeling">
  <renderer-v2 type="singleSymbol" symbollevels="0" enableorderby="0" forceraster="0">
    <symbols>
      <symbol type="line" name="0" alpha="1" clip_to_extent="1" force_rhr="0">
        <layer class="SimpleLine" enabled="1" locked="0" pass="0">
          <prop k="line_color" v="20,20,20,255"/>
          <prop k="line_width" v="1.4"/>
          <prop k="capstyle" v="flat"/>
          <prop k="line_style" v="dash"/>
        </layer>
      </symbol>
    </symbols>
  </renderer-v2>
</qgis>

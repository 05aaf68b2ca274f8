<scene version="3.0.0">
  <default name="spp" value="2"/>
  <integrator type="path"><integer name="max_depth" value="3"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/><string name="fov_axis" value="y"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/><rfilter type="tent"/></film>
  </sensor>
  <bsdf type="twosided" id="white"><bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></bsdf>
  <shape type="obj"><string name="filename" value="quad.obj"/><ref id="white"/></shape>
  <shape type="cube"><transform name="to_world"><scale value="0.3"/><rotate y="1" angle="30"/></transform>
    <bsdf type="dielectric"><string name="int_ior" value="water"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><translate z="2"/></transform><boolean name="flip_normals" value="true"/>
    <emitter type="area"><spectrum name="radiance" value="400:1, 700:2"/></emitter></shape>
  <emitter type="point"><rgb name="intensity" value="1, 2, 3"/><point name="position" value="0, 1, 1"/></emitter>
</scene>

<scene>
	<integrator type="normals"/>
	<sampler type="independent"><integer name="sampleCount" value="1"/></sampler>
	<camera type="perspective"><integer name="width" value="3"/><integer name="height" value="2"/><rfilter type="tent"/></camera>
	<mesh type="obj"><string name="filename" value="quad.obj"/></mesh>
</scene>

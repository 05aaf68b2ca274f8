<scene>
	<integrator type="whitted"/>
	<camera type="perspective"><integer name="width" value="4"/><integer name="height" value="4"/></camera>
	<mesh type="obj"><string name="filename" value="tetra.obj"/><bsdf type="dielectric"/></mesh>
	<mesh type="obj"><string name="filename" value="quad.obj"/><bsdf type="roughconductor"><float name="alpha" value="0.3"/></bsdf>
		<emitter type="area"><color name="radiance" value="1, 1, 1"/></emitter></mesh>
</scene>

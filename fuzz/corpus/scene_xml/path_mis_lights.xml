<scene>
	<integrator type="path_mis"><integer name="maxDepth" value="5"/></integrator>
	<camera type="perspective">
		<transform name="toWorld"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
		<integer name="width" value="6"/><integer name="height" value="4"/>
	</camera>
	<mesh type="obj"><string name="filename" value="quad.obj"/>
		<bsdf type="microfacet"><float name="alpha" value="0.2"/><color name="kd" value="0.3, 0.3, 0.3"/></bsdf>
	</mesh>
	<mesh type="obj"><string name="filename" value="tetra.obj"/>
		<transform name="toWorld"><translate value="0, 0, 1"/></transform>
		<emitter type="area"><color name="radiance" value="2, 2, 2"/></emitter>
	</mesh>
	<emitter type="point"><point name="position" value="0, 1, 2"/><color name="power" value="5, 5, 5"/></emitter>
	<emitter type="distantdisk"><color name="radiance" value="0.5, 0.5, 0.5"/><float name="thetaA" value="30"/></emitter>
</scene>

<scene>
	<integrator type="ao"/>
	<sampler type="independent">
		<integer name="sampleCount" value="2"/>
	</sampler>
	<camera type="perspective">
		<transform name="toWorld">
			<lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/>
		</transform>
		<float name="fov" value="40"/>
		<integer name="width" value="8"/>
		<integer name="height" value="6"/>
		<rfilter type="gaussian"/>
	</camera>
	<mesh type="obj">
		<string name="filename" value="quad.obj"/>
		<bsdf type="diffuse">
			<color name="albedo" value="0.7, 0.7, 0.7"/>
		</bsdf>
	</mesh>
</scene>

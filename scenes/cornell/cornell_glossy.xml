<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box of cornell.xml with glossy blocks (Nori's microfacet BSDF, a rough
     dielectric coating over a diffuse base) and a glossy floor: lanes' glossy scene for the
     samplers' convergence table of lanes_bench. -->
<scene>
	<integrator type="path_mis"/>

	<sampler type="independent">
		<integer name="sampleCount" value="64"/>
	</sampler>

	<camera type="perspective">
		<transform name="toWorld">
			<lookat origin="2.78, 2.73, -8.0" target="2.78, 2.73, -7.99" up="0, 1, 0"/>
		</transform>
		<float name="fov" value="39.3"/>
		<integer name="width" value="512"/>
		<integer name="height" value="512"/>
	</camera>

	<mesh type="obj">
		<string name="filename" value="floor.obj"/>
		<bsdf type="microfacet"><float name="alpha" value="0.25"/><color name="kd" value="0.5, 0.49, 0.47"/></bsdf>
	</mesh>
	<mesh type="obj">
		<string name="filename" value="left.obj"/>
		<bsdf type="diffuse"><color name="albedo" value="0.63, 0.065, 0.05"/></bsdf>
	</mesh>
	<mesh type="obj">
		<string name="filename" value="right.obj"/>
		<bsdf type="diffuse"><color name="albedo" value="0.14, 0.45, 0.091"/></bsdf>
	</mesh>
	<mesh type="obj">
		<string name="filename" value="short_block.obj"/>
		<bsdf type="microfacet"><float name="alpha" value="0.1"/><color name="kd" value="0.2, 0.3, 0.6"/></bsdf>
	</mesh>
	<mesh type="obj">
		<string name="filename" value="tall_block.obj"/>
		<bsdf type="microfacet"><float name="alpha" value="0.2"/><color name="kd" value="0.05, 0.05, 0.05"/></bsdf>
	</mesh>
	<mesh type="obj">
		<string name="filename" value="light.obj"/>
		<bsdf type="diffuse"><color name="albedo" value="0.78, 0.78, 0.78"/></bsdf>
		<emitter type="area"><color name="radiance" value="17, 12, 4"/></emitter>
	</mesh>
</scene>

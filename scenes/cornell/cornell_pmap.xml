<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box (geometry from the Cornell University Program of Computer Graphics
     measurements, in metres; RGB reflectances and light radiance as commonly used) under the
     photon mapper, 5M photons, one sample a pixel: lanes' scene for the photon gather's speed. -->
<scene>
	<integrator type="photonmapper">
		<integer name="photonCount" value="5000000"/>
		<float name="photonRadius" value="0.1"/>
	</integrator>

	<sampler type="independent">
		<integer name="sampleCount" value="1"/>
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
		<bsdf type="diffuse"><color name="albedo" value="0.725, 0.71, 0.68"/></bsdf>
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
		<bsdf type="diffuse"><color name="albedo" value="0.725, 0.71, 0.68"/></bsdf>
	</mesh>
	<mesh type="obj">
		<string name="filename" value="tall_block.obj"/>
		<bsdf type="diffuse"><color name="albedo" value="0.725, 0.71, 0.68"/></bsdf>
	</mesh>
	<mesh type="obj">
		<string name="filename" value="light.obj"/>
		<bsdf type="diffuse"><color name="albedo" value="0.78, 0.78, 0.78"/></bsdf>
		<emitter type="area"><color name="radiance" value="17, 12, 4"/></emitter>
	</mesh>
</scene>

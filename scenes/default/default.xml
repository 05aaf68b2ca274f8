<?xml version="1.0" encoding="utf-8"?>
<!-- The scene `make render` draws: a torus knot on a ground plane under ambient occlusion.
     knot.obj is written by scenes/make_default_scene.cpp. -->
<scene>
	<integrator type="ao"/>

	<sampler type="independent">
		<integer name="sampleCount" value="32"/>
	</sampler>

	<camera type="perspective">
		<transform name="toWorld">
			<lookat origin="0, 2.3, 4.4" target="0, 0.3, 0" up="0, 1, 0"/>
		</transform>
		<float name="fov" value="38"/>
		<integer name="width" value="768"/>
		<integer name="height" value="432"/>
		<rfilter type="gaussian"/>
	</camera>

	<mesh type="obj">
		<string name="filename" value="knot.obj"/>
		<bsdf type="diffuse">
			<color name="albedo" value="0.7, 0.7, 0.7"/>
		</bsdf>
	</mesh>
</scene>

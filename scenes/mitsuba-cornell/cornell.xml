<?xml version="1.0" encoding="utf-8"?>
<!-- A Cornell box in Mitsuba 3's scene format, made for lanes: the box [-1, 1]^3 of Mitsuba's
     built-in rectangles, a ceiling light, and three analytic spheres (rough metal, glass and
     diffuse). Render it with `lanes render scenes/mitsuba-cornell/cornell.xml`; `-D spp=N` and
     `-D res=N` change the samples per pixel and the image size. -->
<scene version="3.0.0">
	<default name="spp" value="64"/>
	<default name="res" value="256"/>

	<integrator type="path">
		<integer name="max_depth" value="8"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="39.3"/>
		<transform name="to_world">
			<lookat origin="0, 0, 3.85" target="0, 0, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="$spp"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="$res"/>
			<integer name="height" value="$res"/>
			<rfilter type="gaussian"/>
		</film>
	</sensor>

	<bsdf type="twosided" id="white">
		<bsdf type="diffuse"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>
	</bsdf>
	<bsdf type="twosided" id="red">
		<bsdf type="diffuse"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
	</bsdf>
	<bsdf type="twosided" id="green">
		<bsdf type="diffuse"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>
	</bsdf>

	<!-- The light: a rectangle just below the ceiling, facing down. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.25" y="0.2"/>
			<rotate x="1" angle="90"/>
			<translate y="0.99"/>
		</transform>
		<bsdf type="diffuse"><rgb name="reflectance" value="0.78"/></bsdf>
		<emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter>
	</shape>

	<shape type="rectangle" id="floor">
		<transform name="to_world"><rotate x="1" angle="-90"/><translate y="-1"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle" id="ceiling">
		<transform name="to_world"><rotate x="1" angle="90"/><translate y="1"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle" id="back">
		<transform name="to_world"><translate z="-1"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle" id="left">
		<transform name="to_world"><rotate y="1" angle="90"/><translate x="-1"/></transform>
		<ref id="red"/>
	</shape>
	<shape type="rectangle" id="right">
		<transform name="to_world"><rotate y="1" angle="-90"/><translate x="1"/></transform>
		<ref id="green"/>
	</shape>

	<shape type="sphere">
		<point name="center" x="-0.45" y="-0.65" z="-0.3"/>
		<float name="radius" value="0.35"/>
		<bsdf type="roughconductor">
			<string name="distribution" value="ggx"/>
			<float name="alpha" value="0.15"/>
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="0.45" y="-0.7" z="0.25"/>
		<float name="radius" value="0.3"/>
		<bsdf type="dielectric"/>
	</shape>
	<shape type="sphere">
		<transform name="to_world"><scale value="0.18"/><translate x="0.1" y="-0.82" z="-0.55"/></transform>
		<ref id="white"/>
	</shape>
</scene>

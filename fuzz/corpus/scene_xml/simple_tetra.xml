<?xml version="1.0"?>
<scene>
	<integrator type="simple">
		<point name="position" value="2, 3, 4"/>
		<color name="energy" value="100, 100, 100"/>
	</integrator>
	<camera type="perspective">
		<transform name="toWorld">
			<scale value="1, 1, -1"/>
			<rotate axis="0, 1, 0" angle="30"/>
			<translate value="0.3, 0.3, 3"/>
			<matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
		</transform>
		<integer name="width" value="7"/>
		<integer name="height" value="5"/>
		<float name="nearClip" value="0.01"/>
		<float name="farClip" value="100"/>
		<rfilter type="mitchell">
			<float name="radius" value="2"/>
			<float name="B" value="0.3"/>
			<float name="C" value="0.3"/>
		</rfilter>
	</camera>
	<mesh type="obj">
		<string name="filename" value="tetra.obj"/>
		<transform name="toWorld"><scale value="0.5"/></transform>
		<bsdf type="microfacet">
			<float name="alpha" value="0.2"/>
			<color name="kd" value="0.2, 0.3, 0.4"/>
		</bsdf>
		<emitter type="area"><color name="radiance" value="1, 1, 1"/></emitter>
	</mesh>
	<emitter type="point">
		<point name="position" value="0, 4, 0"/>
		<color name="power" value="10, 10, 10"/>
	</emitter>
</scene>

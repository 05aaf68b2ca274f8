<scene>
	<integrator type="av"><float name="length" value="0.5"/></integrator>
	<camera type="perspective">
		<integer name="width" value="4"/><integer name="height" value="4"/>
		<boolean name="unused" value="true"/>
		<rfilter type="box"/>
	</camera>
	<mesh type="obj"><string name="filename" value="quad.obj"/><bsdf type="mirror"/></mesh>
	<mesh type="obj"><string name="filename" value="tetra.obj"/><bsdf type="dielectric"><float name="intIOR" value="1.3"/></bsdf></mesh>
	<emitter type="distantdisk"><color name="radiance" value="1,1,1"/><float name="thetaA" value="10"/></emitter>
</scene>

<test type="ttest">
	<string name="references" value="0.5"/>
	<float name="significanceLevel" value="0.01"/>
	<integer name="sampleCount" value="100"/>
	<scene>
		<integrator type="ao"/>
		<camera type="perspective"><integer name="width" value="2"/><integer name="height" value="2"/></camera>
		<mesh type="obj"><string name="filename" value="quad.obj"/></mesh>
	</scene>
</test>

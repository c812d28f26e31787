# The starter template (student_template/gouraud/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them gets this hint.
hint: "is still the starter template's: only the ambient term lightAmbient·materialAmbient is lit. Still missing: the diffuse and specular terms (the TODO in shader.vert). Start with the diffuse term max(n·l, 0)·lightDiffuse·materialDiffuse, n = normalize(normalMatrix · vertexNormal)"

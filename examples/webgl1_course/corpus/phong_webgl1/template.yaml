# The starter template (student_template/phong_webgl1/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them gets this hint.
hint: "is still the starter template's: only the ambient term uMaterialColor·uAmbientColor is drawn. Still missing: the diffuse and specular terms (the TODO in shader.frag). Start with the diffuse term max(n·l, 0)·uPointLightingDiffuseColor, l from the fragment to uPointLightingLocation"

# The starter template (student_template/pbr/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: only the ambient term ambient·base_color is drawn, without the tone map or the gamma. Still missing: each light's Cook-Torrance terms (D, G and F in distribution(), geometry() and fresnel(), the diffuse kd·base_color/π), the Reinhard tone map and gamma 2.2, and the normal matrix (the TODO in shader.vert). Start with distribution()"

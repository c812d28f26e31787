# The starter template (student_template/blinn_phong/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: only the ambient term Ka·Ia is drawn. Still missing: the diffuse and specular terms (the TODOs in shader.frag) and the normal matrix (the TODO in shader.vert). Start with the diffuse term Kd·Id·max(l·n, 0), with the light brought to eye space by view_matrix"

# The starter template (student_template/moving_light/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: only the ambient term Ka·Ia is drawn, so the moving light lights nothing. Still missing: the diffuse and specular terms from this frame's light_position (the TODOs in shader.frag) and the normal matrix (the TODO in shader.vert). Start with the diffuse term Kd·Id·max(l·n, 0), with light_position brought to eye space by view_matrix"

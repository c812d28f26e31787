# The starter template (student_template/multi_light/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: only the first light's ambient term Ka·Ia[0] is drawn. Still missing: the loop over the num_lights lights, each adding its own ambient, diffuse and specular terms (the TODOs in shader.frag), and the normal matrix (the TODO in shader.vert). Start with the loop and one light's diffuse term, with each light brought to eye space by view_matrix"

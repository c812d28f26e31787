# The starter template (student_template/cel/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: only the ambient term Ka·Ia is drawn. Still missing: the diffuse bands floor(max(l·n, 0)·cel_levels) / cel_levels and the hard-edged highlight (the TODOs in shader.frag) and the normal matrix (the TODO in shader.vert). Start with the bands, with the light brought to eye space by view_matrix"

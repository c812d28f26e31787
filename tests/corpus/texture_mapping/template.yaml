# The starter template (student_template/texture_mapping/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: only the textured ambient term Ka·Ia·D is drawn. Still missing: the specular map, the light in eye space with l, v and h, and the diffuse and specular terms (the TODOs in shader.frag). Start with the diffuse term Kd·D·Id·max(l·n, 0)"

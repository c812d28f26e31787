# The starter template (student_template/toon_ramp/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: only the ambient term Ka·Ia is drawn. Still missing: the light in eye space with l, v and h, the band colour looked up in diffuse_ramp at u = max(l·n, 0), v = 0.5, and the hard highlight (the TODOs in shader.frag). Start with the ramp lookup"

# The starter template (student_template/bump_mapping/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: Blinn-Phong with the geometric normal, the normal map unread. Still missing: the TBN basis (T made perpendicular to N and normalised, B from N, T and the sign etangent.w), the map's texel remapped from [0, 1] to [-1, 1] and carried to eye space (the TODOs in shader.frag), and the tangent moved to eye space (the TODO in shader.vert). Start with the basis"

# The starter template (student_template/environment_map/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: Blinn-Phong only, no reflection. Still missing: the reflected ray (the ray from the eye to the fragment, mirrored about n with reflect(), in world space), its env_map lookup mixed with Blinn-Phong by reflectivity (the TODOs in shader.frag), and the normal matrix (the TODO in shader.vert). Start with the reflected ray"

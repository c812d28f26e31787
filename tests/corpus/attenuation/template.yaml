# The starter template (student_template/attenuation/) as the diagnosis sees it: `grader calibrate
# --write-mistakes` stores its renders beside the mistakes'; a render still like them (or the
# template's files unchanged) gets this hint, and no mistake's (grader/diagnosis.py).
hint: "is still the starter template's: every light is unattenuated Blinn-Phong (distance_attenuation() and spot_factor() still return 1). Still missing: 1 / (kc + kl·d + kq·d²) with d from the fragment to the light, the spot factor (1 for spot_cutoff 180, (−l·s)^spot_exponent inside the cone, 0 outside) and the normal matrix (the TODO in shader.vert). Start with distance_attenuation()"

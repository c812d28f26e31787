# What a scene's "tests" text (assignments/*.yaml; students read it when the scene fails) may claim, and the
# mistakes of this corpus behind each claim. `grader calibrate` looks for every claim's words in every scene's
# text (case-insensitive, any one of them): a text that makes a claim must be true, i.e. at least one of the
# claim's mistakes (those this assignment's corpus has) fails that scene, or calibrate flags it and exits 1.
# A text that makes no claim listed here is not checked, and calibrate says so (docs/assignments.md,
# "Scene texts: claims.yaml"). Add a claim when you write a text that says what a scene shows.
claims:
  - words: ["eye space"]
    mistakes: [light_not_in_eye_space]
  - words: ["re-normalised", "normalize()"]
    mistakes: [normal_not_normalised]
  - words: ["inverse transpose"]
    mistakes: [normal_model_view]

# The PrairieLearn grading image: the same system packages and setup script as the Gradescope bundle.
# Build and push it (docker build -t YOURORG/shader-grader:VERSION . && docker push ...), then name it
# in the question's info.json (externalGradingOptions.image); the entrypoint is /grader/run_prairielearn.
FROM debian:12-slim
COPY . /grader
RUN GRADER_VENV=/grader/venv bash /grader/setup.sh && rm -rf /var/lib/apt/lists/*

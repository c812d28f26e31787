#!/usr/bin/env bash
# make clean-machine-test: the platform bundles on a machine that has nothing but a minimal Debian 12.
#
# A fresh `debootstrap --variant=minbase` root (no Python, no Mesa), the exported Gradescope bundle
# unzipped into a fake /autograder tree, its real setup.sh run in a chroot (apt, pip from PyPI, then
# `grader reference verify`), and its real run_autograder on a correct and a failing submission.
# Then the PrairieLearn image's steps (the Dockerfile runs the same setup.sh into /grader) and its
# entrypoint on a fake /grade tree. Needs root, network to Debian and PyPI; takes minutes
# (docs/batch-grading.md has the timings). Docker does not run here, so the Dockerfile itself is not
# built: its one RUN line is what this script runs.
set -euo pipefail
cd "$(dirname "$0")/.."
HOME_DIR="$(pwd)"
WORK="${CLEAN_MACHINE_DIR:-$HOME_DIR/build/clean-machine}"
# the Debian mirror: DEBIAN_MIRROR, else the one this machine's own apt uses for Debian's main archive
# (deb822 "URIs:" or one-line "deb URL suite" entries); nothing is assumed about the network
host_mirror() {
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    sed -nE -e 's/^URIs:[[:space:]]*([^[:space:]]+).*/\1/p' -e 's/^deb[[:space:]]+(\[[^]]*\][[:space:]]+)?([^[:space:]]+).*/\2/p' "$f"
  done | grep -E '/debian/?$' | head -n 1 || true
}
MIRROR="${DEBIAN_MIRROR:-$(host_mirror)}"
[ -n "$MIRROR" ] || { echo "clean-machine-test: no Debian mirror in this machine's apt sources: set DEBIAN_MIRROR=URL" >&2; exit 2; }
PY="$HOME_DIR/.venv/bin/python"
R="$WORK/root"

[ "$(id -u)" = 0 ] || { echo "clean-machine-test: needs root (debootstrap, chroot)" >&2; exit 2; }
command -v debootstrap >/dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap; }

step_start=0
step() { step_start=$(date +%s); echo; echo "== $*"; }
took() { echo "   ($(( $(date +%s) - step_start )) s)"; }

cleanup() {
  for m in dev/pts dev proc sys; do mountpoint -q "$R/$m" 2>/dev/null && umount -l "$R/$m" || true; done
}
trap cleanup EXIT
cleanup
rm -rf "$WORK"
mkdir -p "$WORK"
total_start=$(date +%s)

step "debootstrap --variant=minbase bookworm"
debootstrap --variant=minbase bookworm "$R" "$MIRROR" > "$WORK/debootstrap.log" 2>&1 || { tail -20 "$WORK/debootstrap.log"; exit 1; }
for tool in python3 glxinfo; do
  if chroot "$R" sh -c "command -v $tool" >/dev/null 2>&1; then echo "the fresh root already has $tool" >&2; exit 1; fi
done
took

mount -t proc proc "$R/proc"
mount --bind /dev "$R/dev"
mount --bind /dev/pts "$R/dev/pts"
mount -t sysfs sysfs "$R/sys"
cp /etc/resolv.conf "$R/etc/resolv.conf"
# pip in the root trusts what the host trusts (a network that re-signs TLS has its CA there); the root
# gets no other file from the host
CHROOT_ENV=(env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root)
if [ -s /etc/ssl/certs/ca-certificates.crt ]; then
  mkdir -p "$R/etc/ssl/host" && cp /etc/ssl/certs/ca-certificates.crt "$R/etc/ssl/host/ca-certificates.crt"
  CHROOT_ENV+=(PIP_CERT=/etc/ssl/host/ca-certificates.crt)
fi

step "grader export gradescope / prairielearn (this checkout)"
"$PY" -m grader export gradescope --out "$WORK/autograder.zip"
"$PY" -m grader export prairielearn --out "$WORK/prairielearn"
# unzip as Gradescope does, keeping the executable bits
"$PY" - "$WORK/autograder.zip" "$R/autograder/source" <<'EOF'
import os, sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as zf:
    for info in zf.infolist():
        path = zf.extract(info, sys.argv[2])
        os.chmod(path, (info.external_attr >> 16) & 0o777 or 0o644)
EOF
took

step "Gradescope: setup.sh in the chroot (apt, pip, reference verify)"
chroot "$R" "${CHROOT_ENV[@]}" bash /autograder/source/setup.sh > "$WORK/setup.log" 2>&1 \
  || { tail -40 "$WORK/setup.log"; echo "setup.sh failed (log: $WORK/setup.log)" >&2; exit 1; }
grep -E "^(OpenGL:|stored by|fresh render by)" "$WORK/setup.log" || true
echo "   reference verify: $(grep -c '^OK' "$WORK/setup.log") scenes OK, $(grep -cE '^(DIFFERS|STALE)' "$WORK/setup.log" || true) not"
took

grade_submission() {  # $1: label, then pairs assignment=folder of shaders
  local label="$1"; shift
  rm -rf "$R/autograder/submission" "$R/autograder/results"
  mkdir -p "$R/autograder/submission" "$R/autograder/results"
  for pair in "$@"; do
    mkdir -p "$R/autograder/submission/${pair%%=*}"
    cp "${pair#*=}"/shader.vert "${pair#*=}"/shader.frag "$R/autograder/submission/${pair%%=*}/"
  done
  chroot "$R" "${CHROOT_ENV[@]}" bash /autograder/source/run_autograder \
    > "$WORK/run_autograder-$label.log" 2>&1
  cp "$R/autograder/results/results.json" "$WORK/results-$label.json"
  # what this checkout gives the same files, as the entrypoint asks: the clean machine must agree
  rm -rf "$WORK/submission-$label" && cp -a "$R/autograder/submission" "$WORK/submission-$label"
  "$PY" -m grader check "$WORK/submission-$label" --gradescope "$WORK/expected-$label.json" --view instructor \
    --worker-per-assignment > /dev/null 2>&1 || true
}

step "Gradescope: run_autograder on a correct submission (every assignment's reference solution)"
solutions=()
for d in reference/solutions/*/; do a="$(basename "$d")"; solutions+=("$a=reference/solutions/$a"); done
grade_submission correct "${solutions[@]}"
took

step "Gradescope: run_autograder on a failing submission (student_template/: no scene passes)"
templates=()
for d in student_template/*/; do a="$(basename "$d")"; templates+=("$a=student_template/$a"); done
grade_submission failing "${templates[@]}"
took

step "PrairieLearn: the Dockerfile's RUN line (setup.sh into /grader) in the same root"
cp -a "$WORK/prairielearn/image" "$R/grader"
chroot "$R" "${CHROOT_ENV[@]}" GRADER_VENV=/grader/venv bash /grader/setup.sh \
  > "$WORK/setup-prairielearn.log" 2>&1 || { tail -40 "$WORK/setup-prairielearn.log"; exit 1; }
took

step "PrairieLearn: /grader/run_prairielearn on a fake /grade tree (correct, then failing, blinn_phong)"
for label in correct failing; do
  rm -rf "$R/grade" && mkdir -p "$R/grade/student" "$R/grade/tests"
  cp "$WORK/prairielearn/questions/blinn_phong/tests/assignment" "$R/grade/tests/"
  src=reference/solutions/blinn_phong; [ "$label" = failing ] && src=student_template/blinn_phong
  cp "$src/shader.vert" "$src/shader.frag" "$R/grade/student/"
  chroot "$R" "${CHROOT_ENV[@]}" /grader/run_prairielearn \
    > "$WORK/run_prairielearn-$label.log" 2>&1
  cp "$R/grade/results/results.json" "$WORK/prairielearn-$label.json"
  "$PY" -m grader check "$R/grade/student" --assignment blinn_phong --prairielearn "$WORK/expected-pl-$label.json" \
    --view instructor > /dev/null 2>&1 || true
done
took

step "check the results"
"$PY" - "$WORK" <<'EOF'
import json, sys
from pathlib import Path
work = Path(sys.argv[1])
ok = json.loads((work / "results-correct.json").read_text())
bad = json.loads((work / "results-failing.json").read_text())
top = sum(t["max_score"] for t in ok["tests"])
assert ok["tests"] and ok["score"] == top and all(t["status"] == "passed" for t in ok["tests"]), ok["output"]
assert bad["tests"] and bad["score"] < 0.01 * top and all(t["status"] == "failed" for t in bad["tests"]), bad["output"]
assert "autograder failed" not in ok["output"] + bad["output"]


def tests(doc):
    return [(t["name"], t["score"], t["max_score"], t["status"]) for t in doc["tests"]]


# the same result on every machine: the clean root's grades are this checkout's, test by test
for label, doc in (("correct", ok), ("failing", bad)):
    here = json.loads((work / f"expected-{label}.json").read_text())
    assert (doc["score"], tests(doc)) == (here["score"], tests(here)), f"{label}: the clean machine graded otherwise"
pl_ok = json.loads((work / "prairielearn-correct.json").read_text())
pl_bad = json.loads((work / "prairielearn-failing.json").read_text())
assert pl_ok["gradable"] and pl_ok["score"] == 1.0, pl_ok["message"]
assert pl_bad["gradable"] and pl_bad["score"] < 0.05, pl_bad["message"]
for label, doc in (("correct", pl_ok), ("failing", pl_bad)):
    here = json.loads((work / f"expected-pl-{label}.json").read_text())
    assert (doc["score"], [(t["name"], t["points"]) for t in doc["tests"]]) == \
        (here["score"], [(t["name"], t["points"]) for t in here["tests"]]), f"PrairieLearn {label}: graded otherwise"
print(f"   Gradescope: correct {ok['score']:g}/{top:g}, failing {bad['score']:g}/{top:g} "
      f"({sum(t['status'] == 'failed' for t in bad['tests'])} failed tests), both as this checkout grades them")
print(f"   PrairieLearn: correct score {pl_ok['score']:g}, failing {pl_bad['score']:.3f} ({pl_bad['message']}), "
      f"both as this checkout grades them")
EOF
echo
echo "clean-machine-test: passed in $(( $(date +%s) - total_start )) s (logs and results in $WORK)"

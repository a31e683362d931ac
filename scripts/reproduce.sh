#!/usr/bin/env bash
# The main job: installs dependencies, builds, and reproduces Section 4 of the paper into ./out
# (or the directory given): out/reproduce/report.md with its figures, tables and runs
# (docs/experiments.md), the same report for the walking extension (out/reproduce-walking:
# actuated stance toe, all six steps land; docs/experiments.md, "Walking (extension)"), the
# model report (the robot at the paper's initial posture), and RABBIT holding its standing
# posture (out/reproduce-rabbit: the robots-as-data check, docs/robot-file.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${1:-out}
mkdir -p "$out/model"
q0=1.92,1.92,1.57,0,0,0,0,1.57,1.92
build/bin/biped model --q "$q0" --svg "$out/model/upright_posture.svg" > "$out/model/upright.json"
echo "reproduce: model report in $out/model (upright.json, upright_posture.svg)"
build/bin/biped reproduce --out "$out/reproduce"
echo "reproduce: Section 4 report in $out/reproduce/report.md"
build/bin/biped reproduce --config experiments/scenarios/walking.toml --out "$out/reproduce-walking"
echo "reproduce: walking extension report in $out/reproduce-walking/report.md"
# Robots as data: RABBIT (biped/robots/rabbit.toml) holding its standing posture on its passive
# foot with the same three controllers (docs/robot-file.md, "Adding a robot").
build/bin/biped reproduce --config experiments/scenarios/rabbit_hold.toml --out "$out/reproduce-rabbit"
echo "reproduce: RABBIT hold report in $out/reproduce-rabbit/report.md"

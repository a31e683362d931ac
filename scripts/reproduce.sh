#!/usr/bin/env bash
# The main job: installs dependencies, builds, and reproduces Section 4 of the paper into ./out
# (or the directory given): out/reproduce/report.md with its figures, tables and runs
# (docs/experiments.md), the same report for the walking extension (out/reproduce-walking:
# actuated stance toe, all six steps land; docs/experiments.md, "Walking (extension)"), the
# model report (the robot at the paper's initial posture), RABBIT holding its standing posture
# (out/reproduce-rabbit: the robots-as-data check, docs/robot-file.md), and the walks with the
# passive stance toe on gaits designed for the zero dynamics (docs/gaits.md): the paper's robot on
# its toe tips (out/reproduce-passive-toe), RABBIT under the paper's uncertainty level
# (out/reproduce-rabbit-walk) and from rest (out/reproduce-rabbit-from-rest), and the steps walked
# against the uncertainty level for both robots (out/walk-uncertainty-<robot>).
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
# Passive-toe walking (docs/gaits.md): 20 steps each (50 in the sweeps), the time series at 1 kHz
# (record_every = 4 control samples, and the first of every step).
build/bin/biped reproduce --config experiments/scenarios/nine_link_walk.toml --set gait.steps=20 --set record_every=4 \
  --out "$out/reproduce-passive-toe"
echo "reproduce: passive-toe walk of the nine-link robot in $out/reproduce-passive-toe/report.md"
# The former nine-link gait (no torque limits in its design: 12 kN m at the knee), for the side by
# side of "Limits and cost" (its commands pass every limit, so the actuators apply them unlimited).
build/bin/biped reproduce --config experiments/scenarios/nine_link_walk.toml --set gait.steps=20 --set record_every=4 \
  --set gait.file=gaits/periodic/nine_link_unlimited.toml --set actuator_limits=none \
  --out "$out/reproduce-passive-toe-former"
echo "reproduce: the former passive-toe gait of the nine-link robot in $out/reproduce-passive-toe-former/report.md"
build/bin/biped reproduce --config experiments/scenarios/rabbit_walk.toml --set alpha=1 --set beta=1 \
  --set gait.steps=20 --set record_every=4 --out "$out/reproduce-rabbit-walk"
echo "reproduce: RABBIT walking at alpha = beta = 1 in $out/reproduce-rabbit-walk/report.md"
build/bin/biped reproduce --config experiments/scenarios/rabbit_walk.toml --set gait.start=rest \
  --set gait.steps=20 --set record_every=4 --out "$out/reproduce-rabbit-from-rest"
echo "reproduce: RABBIT walking from rest in $out/reproduce-rabbit-from-rest/report.md"
for robot in nine_link rabbit; do
  rm -rf "$out/walk-uncertainty-$robot"
  build/bin/biped sweep "experiments/sweeps/${robot}_walk_uncertainty.toml" --out "$out/walk-uncertainty-$robot" --jobs 2
  build/bin/biped sweep plot "$out/walk-uncertainty-$robot" --x uncertainty --metric steps_completed --linear-y \
    --out "$out/walk-uncertainty-$robot/steps_walked.png"
  echo "reproduce: steps walked against uncertainty, $robot: $out/walk-uncertainty-$robot/steps_walked.png"
done
# The observer study (docs/experiments.md, "Observer study"): the SRWNN's adaptation gain lambda
# from the paper's 0.01 to divergence, both gradient forms, the robust modifications, the
# normalized law, input and output scaling, in single support and on the 50-step passive-toe walks
# (288 runs on the closed-form plant, then the tables and one figure: 1 min 21 s wall, 87 s CPU,
# measured on a shared 2-core machine at load 3-5).
study="$out/observer-study"
for sweep in lambda options rabbit_walk nine_link_walk; do
  rm -rf "$study/${sweep//_/-}"
  build/bin/biped sweep "experiments/sweeps/observer_$sweep.toml" --out "$study/${sweep//_/-}" --jobs 2
done
/usr/bin/python3 experiments/report/observer_study.py "$study"
echo "reproduce: observer study in $study/observer_study.md, observer_study.png"
# The frontier of the nine-link robot's gaits (docs/gaits.md, "The frontier"): the least peak
# torque over step lengths 0.1-0.5 m and speeds 0.2-1.0 m/s, 25 collocation designs (about an
# hour on 2 cores; a killed run resumes where it stopped).
/usr/bin/python3 experiments/report/gait_frontier.py --biped build/bin/biped --robot nine_link \
  --robot-file biped/robots/nine_link.toml --config gaits/periodic/nine_link.frontier.design.toml \
  --out "$out/frontier-nine-link" --jobs 2
echo "reproduce: the frontier in $out/frontier-nine-link/frontier.csv, frontier.png"

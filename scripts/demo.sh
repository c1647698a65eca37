#!/usr/bin/env bash
# Installs everything, then runs the main job: the paper's section 5.2 scenario (the humanoid
# walking sideways on a 45-degree slope, hands on a ledge) in MuJoCo with the whole-body controller
# in the loop, written to results/slope/ (report.html, summary.json, figures, log.npz, model.xml);
# then Table 1 and the Fig. 4 heatmap of the DBM core.
#
# The default run gives the ledge's strip the ledge's own friction (mu = 0.8): with the paper's
# mu = 0.2 strip the robot falls after the first step in MuJoCo (issue 15 is open on it); run
# `.venv/bin/dynbal scenario slope -o results/slope-mu02` to see that run and its report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
mkdir -p results
MUJOCO_GL=${MUJOCO_GL:-egl} .venv/bin/dynbal scenario slope --patch-mu 0.8 -o results/slope
echo "wrote $(pwd)/results/slope/report.html"
.venv/bin/dynbal table
.venv/bin/dynbal heatmap -o results/heatmap.png
echo "wrote $(pwd)/results/heatmap.png"

#!/usr/bin/env bash
# Installs everything, then runs the main job: the paper's section 5.2 scenario (the humanoid
# walking sideways on a 45-degree slope, hands on a ledge) in MuJoCo with the whole-body controller
# in the loop, written to results/slope/ (report.html, summary.json, figures, log.npz, model.xml);
# then Table 1 and the Fig. 4 heatmap of the DBM core.
#
# The slope's ledge has the paper's mu = 0.2 strip; 30 planned limb moves walk about 1.1 m sideways
# (about a minute on an idle 2-core machine).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
mkdir -p results
MUJOCO_GL=${MUJOCO_GL:-egl} .venv/bin/dynbal scenario slope --scene-steps 30 -o results/slope
echo "wrote $(pwd)/results/slope/report.html"
.venv/bin/dynbal table
.venv/bin/dynbal heatmap -o results/heatmap.png
echo "wrote $(pwd)/results/heatmap.png"

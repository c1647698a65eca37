#!/usr/bin/env bash
# Installs everything, then runs the main job on the built-in default foot:
# Table 1 of the paper and the Fig. 4 yaw-torque heatmap (written to heatmap.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
.venv/bin/dynbal table
.venv/bin/dynbal heatmap -o heatmap.png
echo "wrote $(pwd)/heatmap.png"

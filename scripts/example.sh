#!/usr/bin/env bash
# The first README command: install what is missing, build, and run the main
# job on the bundled example (a generated factory map).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
build/engine/taws roadmap --map examples/factory/factory.yaml --robot-radius 0.2 \
  --out out/factory.taws --svg out/factory-roadmap.svg
echo "example: roadmap picture in out/factory-roadmap.svg"

#!/usr/bin/env bash
# The first README command: install what is missing, build, and run the main
# job on the bundled example, a factory made by `taws generate-map`: deliver a
# work-piece through three machines, never stopping in a doorway, avoiding the
# first-aid spots.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
build/engine/taws plan examples/factory/factory-delivery.yaml \
  --json out/factory-delivery.json --svg out/factory-delivery.svg --plan out/factory-delivery.plan
echo "example: the plan is in out/factory-delivery.plan, the picture in out/factory-delivery.svg"

#!/bin/sh
# Writes the two-level test courtyard (src/scene/courtyard.cpp) as tests/data/courtyard/courtyard.glb
# with the built `meridian`. tests/scene/test_courtyard.cpp checks that the committed file is what
# the generator makes, so run this after changing the generator.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${MERIDIAN_BIN:-$root/build/bin/meridian}
"$bin" export-scene --scene courtyard --out "$root/tests/data/courtyard/courtyard.glb"

#!/usr/bin/env bash
# Installs the Debian packages Meridian needs, and only those that are missing.
# Idempotent: prints what it installs, and prints one line and does nothing when all is present.
#   scripts/install-deps.sh [--pathtracer]
# --pathtracer: also Blender (Cycles) and numpy for its glTF importer (about 170 packages more),
# which only the check of the ambient light against an outside path tracer needs:
# `make pathtracer`, docs/baker.md, "Against Cycles".
set -euo pipefail

packages=(
  cmake g++ ninja-build pkg-config make
  libvulkan-dev libvulkan-volk-dev glslc glslang-tools spirv-tools libspirv-cross-c-shared-dev
  mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  libembree-dev libtbb-dev librecast-dev
  libglm-dev libtinygltf-dev libstb-dev libtinyexr-dev
  libdraco-dev libmeshoptimizer-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libglfw3-dev libimgui-dev xvfb xauth
  time
  slurm-wlm munge
  assimp-testmodels
  clang libclang-rt-14-dev
  python3
  chromium
  librenderdoc librenderdoc-dev
)
if [ "${1:-}" = "--pathtracer" ]; then
  packages+=(blender python3-numpy)
elif [ $# -gt 0 ]; then
  echo "usage: scripts/install-deps.sh [--pathtracer]" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: must run as root to install packages (missing: ${missing[*]})" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"

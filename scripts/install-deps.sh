#!/usr/bin/env bash
# Installs mtpsim's build and test dependencies from Debian 12 packages (run as root).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libglm-dev libeigen3-dev
  libusb-1.0-0-dev libhidapi-dev libpcap-dev zlib1g-dev
  libopenimageio-dev
  catch2 libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libtinyobjloader-dev libmeshoptimizer-dev
  libhwy-dev      # render/: the SIMD traverse and depth test (Google Highway), one source for every ISA
  libosmesa6-dev  # bench/render_bench: Mesa llvmpipe beside the rasterizer (optional in CMake)
  clang-14 libclang-rt-14-dev python3  # the fuzz targets (scripts/fuzz.sh)
  clang-format-14  # scripts/check-format.sh: CI checks the tree with this version, not the machine's
  python3-matplotlib  # plots drawn from the CSVs (scripts/plot_predict.py, plot_results.py: predict, plot)
  libsqlite3-dev  # mtpsim sweep and merge: a sweep's results in one SQLite database
  parallel        # GNU parallel: the sweep's shards run side by side (tests/app/sweep_shard_test.cpp)
  slurm-wlm munge  # a private single-node Slurm for the job-array test (scripts/slurm-local.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"

#!/usr/bin/env bash
# Installs every Debian 12 package omnilrf needs to build, test, benchmark and run.
# Idempotent: packages already present are not touched (apt-get update runs only when something
# is missing). Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git python3
  libeigen3-dev libceres-dev libnlopt-cxx-dev libopencv-dev zlib1g-dev
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev libpagmo-dev
  clang-14 libclang-rt-14-dev clang-format parallel valgrind
  slurm-wlm munge
  curl
  librosbag-storage-dev libroscpp-core-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev
  libgeometry-msgs-dev
  pybind11-dev python3-dev python3-numpy
  # The peers (solvers/peers): the field's own scan matchers behind ScanMatcher. MRPT's slam
  # module (CICP) and what it needs, not the whole libmrpt-dev metapackage.
  libpcl-dev libmrpt-slam-dev libopen3d-dev
)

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

if [ "$(id -u)" -eq 0 ]; then
  sudo_cmd=()
elif command -v sudo >/dev/null 2>&1; then
  sudo_cmd=(sudo)
else
  echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
  "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian 12 packages steadyhand needs to build, test and run.
# Idempotent: prints nothing and changes nothing when every package is already installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libbullet-dev libsdl2-dev libosmesa6-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libzstd-dev
  libspnav-dev libsdl2-ttf-dev fonts-dejavu-core libpng-dev python3-glad
  clang libfuzzer-14-dev libclang-rt-14-dev clang-format ccache
  xvfb xauth
  pybind11-dev python3-dev python3-numpy python3-pytest python3-mypy python3-pandas
  python3-scipy python3-statsmodels python3-matplotlib
  slurmd slurmctld slurm-client munge python3-distributed
  libhdf5-dev python3-h5py
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps.sh: missing packages (${missing[*]}); run as root, e.g. sudo scripts/install-deps.sh" >&2
  exit 1
fi

echo "install-deps.sh: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

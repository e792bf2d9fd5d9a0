#!/usr/bin/env bash
# Install the Debian packages hoplite needs to build and test. Safe to run again: packages
# already installed are not fetched again. Needs root (or sudo).
#   install-deps.sh           what the build and the tests need (OpenMPI: hoplite-mpi)
#   install-deps.sh --long    and what the long tests need (-Dlong_tests=true: a single-node
#                             Slurm, munge + slurmctld + slurmd, started by its test)
set -euo pipefail
pkgs=(meson ninja-build pkg-config gcc cmake
      libxml2-dev libcjson-dev libudunits2-dev udunits-bin libsundials-dev
      libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core libnlopt-dev
      clang libclang-rt-14-dev python3 python3-dev python3-numpy python3-pytest
      libmatio-dev python3-scipy python3-h5py libmicrohttpd-dev chromium
      openmpi-bin libopenmpi-dev)
if [ "${1:-}" = "--long" ]; then
  pkgs+=(munge slurmctld slurmd slurm-client)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# Installs the Debian 12 packages drumseg needs, when missing.
# usage: .setup/deps.sh [build|bench]
#   build: compiler, CMake and the -dev libraries (default)
#   bench: also LAMMPS and OpenMPI, for the side-by-side speed comparison of `make bench`
# As root it runs apt-get; otherwise it prints the exact command and exits 1.
set -eu
want=(g++ make cmake pkg-config libeigen3-dev libhdf5-dev hdf5-tools libvtk9-dev libosmesa6-dev
      libyaml-cpp-dev libgtest-dev libcli11-dev)
if [ "${1:-build}" = bench ]; then want+=(lammps openmpi-bin); fi

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "drumseg: missing Debian packages: ${missing[*]}" >&2
  echo "drumseg: install them as root, then run make again:" >&2
  echo "    sudo apt-get update && sudo $cmd" >&2
  exit 1
fi
echo "drumseg: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
$cmd

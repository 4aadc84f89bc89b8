#!/usr/bin/env bash
# Installs the Debian 12 packages dockplan builds and tests with. Idempotent: when every package is
# already installed it touches nothing (no apt-get at all). Run as root (or with sudo available).
# cyclonedds-dev and cyclonedds-tools (idlc) are for the tests only: the interoperability test
# builds a client against Eclipse Cyclone DDS (tests/interop). clang builds the libFuzzer targets and
# the ASan+UBSan units; libclang-rt-14-dev holds their runtimes (clang only recommends it, and
# recommends are not installed).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libceres-dev coinor-libipopt-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev libcgal-dev libgmp-dev libmpfr-dev libfcl-dev libassimp-dev liborocos-kdl-dev
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless libssl-dev openssl
  cyclonedds-dev cyclonedds-tools
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libtbb-dev libfmt-dev libboost-dev
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev librapidcheck-dev
  iproute2 util-linux
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
# Another apt (an unattended upgrade, a second shell) holds the dpkg lock: wait for it, bounded,
# and say so, instead of failing at once with "Could not get lock".
apt_options=(-o DPkg::Lock::Timeout=600)
locks=(/var/lib/dpkg/lock-frontend /var/lib/dpkg/lock /var/lib/apt/lists/lock)
if command -v fuser >/dev/null 2>&1; then
  waited=0
  while fuser "${locks[@]}" >/dev/null 2>&1 && [ "$waited" -lt 600 ]; do
    [ "$waited" -eq 0 ] && echo "install-deps: another apt/dpkg is running; waiting for its lock (up to 10 min)"
    sleep 5
    waited=$((waited + 5))
  done
fi
$SUDO apt-get "${apt_options[@]}" update -qq
$SUDO apt-get "${apt_options[@]}" install -y -qq --no-install-recommends "${missing[@]}"

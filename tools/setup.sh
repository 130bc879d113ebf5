#!/usr/bin/env bash
# Installs servoflow's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped by apt-get. Run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libyaml-cpp-dev libspdlog-dev libfmt-dev
  libboost-dev libboost-filesystem-dev
  libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev liburdfdom-dev   # components/chain: KDL algorithms, URDF parsing
  gnuplot-nox   # plots (servoflow plot / experiment): its pngcairo and svg terminals work headless
  clang libclang-rt-14-dev   # the board protocol fuzz target (libFuzzer)
  libcpp-httplib-dev   # servoflow view's web server
  libwebsocketpp-dev libboost-system-dev   # servoflow bridge: the Foxglove WebSocket protocol (over Boost.Asio)
  libzstd-dev zlib1g-dev   # MCAP recordings: zstd-compressed chunks, CRC-32
  chromium             # servoflow view's test drives it headless
  libssl-dev           # servoflow security: credentials made and checked with libcrypto
  iproute2 tcpdump     # multi-host tests in network namespaces; the capture check of DDS Security
  slurm-wlm munge      # the Slurm executor's test starts a single-node cluster (slurmctld, slurmd, munged)
)
# npm installs the view's plot library (uPlot) into the build tree. A machine that already has
# Node.js with npm (from elsewhere than Debian) keeps it; Debian's npm would conflict with it.
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"

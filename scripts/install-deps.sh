#!/usr/bin/env bash
# Installs every Debian package wadc-dds builds, tests and plots with (Debian 12).
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake clang-format \
  libfastrtps-dev libfastcdr-dev fastddsgen \
  libeigen3-dev liblbfgspp-dev libtinyxml2-dev libsundials-dev libyaml-cpp-dev \
  googletest libgtest-dev libbenchmark-dev \
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libssl-dev openssl \
  python3 python3-matplotlib python3-numpy python3-scipy python3-yaml \
  tshark libsqlite3-dev libsqlitecpp-dev

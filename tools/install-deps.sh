#!/usr/bin/env bash
# Installs the Debian packages qsplan builds and tests with, only those that are missing.
set -euo pipefail
packages=(cmake ninja-build g++ clang-14 libclang-rt-14-dev
          libeigen3-dev libccd-dev libfcl-dev nlohmann-json3-dev doctest-dev libexpected-dev
          libompl-dev ompl-demos parallel python3 libjs-three chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

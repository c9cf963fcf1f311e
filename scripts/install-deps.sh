#!/usr/bin/env bash
# Installs every build and test dependency of hush from Debian 12 packages.
# Idempotent: packages already present are left alone; nothing is downloaded
# from anywhere but the Debian archive.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev coinor-libipopt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  libbox2d-dev libopencv-dev libosmesa6-dev
  libopencv-contrib-dev fonts-dejavu-core    # render/: cv::freetype text with DejaVu Sans
  libplplot-dev plplot-driver-cairo          # render/: plots as PNG (PLplot's pngcairo device)
  libavformat-dev libavcodec-dev libavutil-dev  # render/: H.264 MP4 videos
  libswscale-dev  # tests/render/video_test: decoded frames back to BGR
  openmpi-bin libopenmpi-dev  # hush sweep / evaluate over MPI ranks (libhush_mpi.so, mpirun tests)
  pybind11-dev python3-pybind11 python3-numpy python3-pytest  # python/: the module hush, its tests
  chromium  # tests/app/sweep_test: the sweep page's sorting in a browser; scripts/screenshots.sh
  clang libclang-rt-14-dev  # CI's fuzzer: clang++ -fsanitize=fuzzer (libFuzzer is in libclang-rt)
  bindfs  # tests/study/output_directory_test: a FUSE mount without RENAME_EXCHANGE (skipped without)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "install-deps: all ${#packages[@]} packages present"

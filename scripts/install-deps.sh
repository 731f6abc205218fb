#!/usr/bin/env bash
# Installs what asekit needs on Debian 12 (bookworm) with apt-get. Safe to re-run:
# only missing packages are installed. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config python3 git
  libglm-dev libfmt-dev libcli11-dev nlohmann-json3-dev zlib1g-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libuchardet-dev   # code page detection of names and paths (docs/encodings.md)
  clang libclang-rt-14-dev   # libFuzzer target and the sanitizer build
  # Renderer: GL through libepoxy, headless EGL on Mesa (llvmpipe without a GPU), stb_image
  libepoxy-dev libegl-dev libgl-dev libstb-dev libgl1-mesa-dri libegl-mesa0
  # Viewer: GLFW window, Dear ImGui, Xvfb and xdotool (real input) for its tests
  libglfw3-dev libimgui-dev xvfb xauth xdotool
  fonts-nanum       # the viewer's CJK font (Hangul, kana, kanji)
  xdotool           # real mouse and keyboard input for the viewer tests (tests/view/test_inspect.py)
  # Another glTF reader for the tests: f3d (VTK's glTF importer) draws the skinned exports
  f3d
)
if [[ "${ASEKIT_WITH_ASSIMP:-0}" == 1 ]]; then
  packages+=(libassimp-dev assimp-utils)  # only for the side-by-side benchmark
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: everything is already installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

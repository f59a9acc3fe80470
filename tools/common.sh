# Shared by tools/demo and tools/test: install what is missing, then build.
# Sourced, not run. Uses: $ROOT (the repository).

PACKAGES=(cmake g++ make pkg-config libcpp-httplib-dev
  libbullet-dev libqhull-dev libeigen3-dev libopencv-dev libassimp-dev libosmesa6-dev libyaml-cpp-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev)
# Only for tools/test: headless Chromium loads report.html (ctest label "chromium";
# the test skips itself where /usr/bin/chromium is missing); git for the
# revision test (tests/cli/version_test.sh); pybind11, numpy and pytest for
# the Python module and its suite (src/python, tests/python).
TEST_PACKAGES=(chromium git pybind11-dev python3-dev python3-numpy python3-pytest)

# Installs the Debian packages that are not installed yet; silent when none are missing.
install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq >/dev/null
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# build DIR BUILD_TYPE [cmake args...]: configure (once) and build every target.
build() {
  local dir=$1 type=$2
  shift 2
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE="$type" "$@" >/dev/null
  cmake --build "$dir" -j "$(nproc)" -- --no-print-directory >/dev/null
}

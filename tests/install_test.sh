#!/usr/bin/env bash
# Install, relocate, run: installs the build tree into a temporary prefix, moves
# the prefix elsewhere and runs the installed graspcell from a folder with no
# source tree, on its default data paths only (docs/cli.md, "Data folder").
# Then checks that a GRASPCELL_DATA_DIR naming a missing folder, and a binary
# without its share/graspcell, fail with a message saying where they looked.
# Then builds the consumer project (tests/consumer, README.md's "Use it from
# C++" verbatim) from a copy, against the moved prefix's CMake package only,
# and runs the whole loop on the demo scene through it (docs/install.md).
# With PYTHON, the installed Python module runs README.md's "Use it from
# Python" verbatim from the moved prefix (docs/python.md).
# Usage: install_test.sh CMAKE BUILD_DIR CXX_COMPILER [PYTHON]
set -euo pipefail
cmake=$1
build=$(cd "$2" && pwd)
cxx=$3
python=${4:-}
source_dir=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset GRASPCELL_DATA_DIR

fail() { echo "install_test: FAILED: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$tmp/installed" >/dev/null
mv "$tmp/installed" "$tmp/moved"
prefix=$tmp/moved
exe=$prefix/bin/graspcell
mkdir "$tmp/work"
cd "$tmp/work"

"$exe" generate --seed 3 --objects 2 --out s.yaml
grep -qF "$prefix/share/graspcell/grippers/two_one_flat.yaml" s.yaml ||
  fail "s.yaml does not name the relocated prefix's grippers"
"$exe" render s.yaml --out o
for f in settled.json left.png right.png camera.yaml depth_gt.pfm mask_gt.png; do
  [ -s "o/$f" ] || fail "render wrote no o/$f"
done
# The whole loop on the shipped demo scene: default weights and lift protocol.
"$exe" run "$prefix/share/graspcell/scenes/demo.yaml" --out d >/dev/null
for f in grasps.json trial.json summary.json; do
  [ -s "d/$f" ] || fail "run wrote no d/$f"
done

# expect_failure NEEDLE CMD...: CMD exits 2 and its stderr contains NEEDLE.
expect_failure() {
  local needle=$1 status=0
  shift
  "$@" 2>err.txt >/dev/null || status=$?
  [ "$status" -eq 2 ] || fail "$* exited $status, not 2"
  grep -qF "$needle" err.txt || fail "$* said '$(cat err.txt)', not '$needle'"
}
GRASPCELL_DATA_DIR=$tmp/missing expect_failure "GRASPCELL_DATA_DIR=$tmp/missing is not a graspcell data folder" \
  "$exe" generate --seed 3 --objects 2 --out t.yaml
mkdir -p "$tmp/bare/bin"
cp "$exe" "$tmp/bare/bin/"
expect_failure "looked in: GRASPCELL_DATA_DIR (not set); $tmp/bare/share/graspcell" \
  "$tmp/bare/bin/graspcell" generate --seed 3 --objects 2 --out t.yaml
[ ! -e t.yaml ] || fail "a failed generate wrote t.yaml"

version=$("$exe" --version)
[ "$version" = "$("$build/graspcell" --version)" ] || fail "installed --version said '$version', the build tree's differs"

# readme_block SECTION LANG: the first ```LANG block of README.md's "## SECTION".
readme_block() {
  awk -v section="## $1" -v lang="$2" '/^## /{in_section = ($0 == section)} \
    in_section && $0 == "```" lang {copy = 1; next} copy && /^```$/ {exit} copy' "$source_dir/README.md"
}
cp -r "$source_dir/tests/consumer" "$tmp/consumer"
diff <(readme_block "Use it from C++" cmake) "$tmp/consumer/CMakeLists.txt" >/dev/null ||
  fail "README.md's 'Use it from C++' CMake block is not tests/consumer/CMakeLists.txt"
diff <(readme_block "Use it from C++" cpp) "$tmp/consumer/main.cpp" >/dev/null ||
  fail "README.md's 'Use it from C++' C++ block is not tests/consumer/main.cpp"
"$cmake" -S "$tmp/consumer" -B "$tmp/consumer-build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
# The package's include paths and libraries are the prefix's, never the source or build tree's.
grep -qF "$prefix/include" "$tmp/consumer-build/compile_commands.json" ||
  fail "the consumer does not compile against $prefix/include"
! grep -rqsF -e "$source_dir" -e "$build" "$tmp/consumer-build" ||
  fail "the consumer's build names the source or build tree: $(grep -rlF -e "$source_dir" "$tmp/consumer-build")"
"$cmake" --build "$tmp/consumer-build" -j2 >/dev/null
share=$prefix/share/graspcell
"$tmp/consumer-build/lift_best" "$share/scenes/demo.yaml" "$share/scenes/config/weights.yaml" \
  "$share/scenes/config/lift_protocol.yaml" >lift.txt || fail "lift_best failed: $(cat lift.txt)"
[ "$(head -n 1 lift.txt)" = "$version" ] || fail "lift_best says '$(head -n 1 lift.txt)', graspcell --version '$version'"
grep -qE '^best grasp [0-9]+ \(two_one_flat\) at .* m, score 0\.[0-9]+$' lift.txt || fail "lift_best said '$(cat lift.txt)'"
grep -qE '^lifted, rose [0-9.]+ mm$' lift.txt || fail "lift_best did not lift: '$(cat lift.txt)'"
echo "install_test: installed, moved to $prefix and ran from $tmp/work; built and ran the consumer against it:"
cat lift.txt

[ -n "$python" ] || exit 0
# The module finds the data folder from its own place in the prefix, as the program does.
readme_block "Use it from Python" python >example.py
[ -s example.py ] || fail "README.md has no 'Use it from Python' python block"
# Run from P/share/graspcell, which holds scenes/ as the repository's top does.
(cd "$share" && PYTHONPATH=$prefix/lib/python3/dist-packages "$python" "$tmp/work/example.py") >python.txt ||
  fail "example.py failed: $(cat python.txt)"
grep -qF "$(sed -n 's/^\(best grasp [0-9]* (two_one_flat)\).*/\1/p' lift.txt)" python.txt ||
  fail "the module's example said '$(cat python.txt)', the consumer '$(cat lift.txt)'"
echo "install_test: the installed module ran README.md's example:"
cat python.txt

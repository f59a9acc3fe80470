#!/usr/bin/env bash
# Install, relocate, run: installs the build tree into a temporary prefix, moves
# the prefix elsewhere and runs the installed graspcell from a folder with no
# source tree, on its default data paths only (docs/cli.md, "Data folder").
# Then checks that a GRASPCELL_DATA_DIR naming a missing folder, and a binary
# without its share/graspcell, fail with a message saying where they looked.
# Usage: install_test.sh CMAKE BUILD_DIR
set -euo pipefail
cmake=$1
build=$2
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
echo "install_test: installed, moved to $prefix and ran from $tmp/work"

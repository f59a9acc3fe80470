#!/usr/bin/env bash
# graspcell --version names the project version and the git revision it was
# built from; cmake/git_revision.cmake gives a checkout's commit (12 hex
# digits, -dirty when a tracked file differs), and "unknown" outside git and
# for a folder inside some other checkout (docs/install.md, "Version").
# Usage: version_test.sh GRASPCELL VERSION SOURCE_DIR CMAKE GIT
set -euo pipefail
exe=$1
version=$2
source_dir=$3
cmake=$4
git=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() { echo "version_test: FAILED: $*" >&2; exit 1; }

said=$("$exe" --version)
[[ "$said" =~ ^graspcell\ ${version//./\\.}\ \(git\ ([0-9a-f]{12}(-dirty)?|unknown)\)$ ]] ||
  fail "graspcell --version said '$said', not 'graspcell $version (git REVISION)'"
revision=${BASH_REMATCH[1]}
# A copy with no data folder beside it still names its version (and only that).
mkdir "$tmp/bin"
cp "$exe" "$tmp/bin/graspcell"
[ "$(env -u GRASPCELL_DATA_DIR "$tmp/bin/graspcell" --version)" = "$said" ] ||
  fail "without a data folder, --version did not say '$said'"
status=0
env -u GRASPCELL_DATA_DIR "$tmp/bin/graspcell" --help >/dev/null 2>&1 || status=$?
[ "$status" -eq 2 ] || fail "without a data folder, --help exited $status, not 2"
if [ "$("$git" -C "$source_dir" rev-parse --show-toplevel 2>/dev/null)" = "$(cd "$source_dir" && pwd -P)" ]; then
  [ "$revision" != unknown ] || fail "built from a git checkout, --version says 'unknown'"
  "$git" -C "$source_dir" cat-file -e "${revision%-dirty}^{commit}" ||
    fail "--version's revision $revision is no commit of $source_dir"
fi

# expect DIR REVISION [GIT]: cmake/git_revision.cmake, given source folder DIR
# and git program GIT (default: $git), writes version 9.8.7 and REVISION.
echo '@GRASPCELL_VERSION@ @GRASPCELL_GIT_REVISION@' >"$tmp/in"
expect() {
  local got
  "$cmake" -DSOURCE_DIR="$1" -DGIT="${3-$git}" -DVERSION=9.8.7 -DIN="$tmp/in" -DOUT="$tmp/out" \
    -P "$source_dir/cmake/git_revision.cmake"
  got=$(cat "$tmp/out")
  [ "$got" = "9.8.7 $2" ] || fail "git_revision.cmake on $1 (git '${3-$git}') wrote '$got', not '9.8.7 $2'"
}
mkdir "$tmp/plain"
expect "$tmp/plain" unknown
repo=$tmp/repo
mkdir -p "$repo/inner"
"$git" -C "$repo" init -q
echo one >"$repo/tracked.txt"
"$git" -C "$repo" add tracked.txt
"$git" -C "$repo" -c user.name=test -c user.email=test@example.com commit -q -m one
expect "$repo" "$("$git" -C "$repo" rev-parse --short=12 HEAD)"
expect "$repo/inner" unknown
echo two >"$repo/tracked.txt"
expect "$repo" "$("$git" -C "$repo" rev-parse --short=12 HEAD)-dirty"
expect "$repo" unknown ""
echo "version_test: $said"

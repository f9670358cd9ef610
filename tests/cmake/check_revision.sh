#!/usr/bin/env bash
# cmake/BallastRevision.cmake in a scratch git repository: the header names the current commit,
# marks uncommitted changes "-dirty", follows a new commit, and is not rewritten when nothing changed
# (so an unchanged revision rebuilds nothing).
set -euo pipefail
script=$1/cmake/BallastRevision.cmake
input=$1/io/build_info.hpp.in
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "check_revision: $*" >&2; exit 1; }

git -C "$work" init -q repo
repo=$work/repo
git -C "$repo" config user.email ci@ballast && git -C "$repo" config user.name ci
echo one > "$repo/file" && git -C "$repo" add file && git -C "$repo" commit -qm one
header=$work/build_info.hpp
write() { cmake -DSOURCE_DIR="$repo" -DINPUT="$input" -DOUTPUT="$header" -DVERSION=9.8.7 -P "$script"; }
revision() { sed -n 's/^#define BALLAST_GIT_REVISION "\(.*\)"$/\1/p' "$header"; }

write
first=$(git -C "$repo" rev-parse --short HEAD)
[ "$(revision)" = "$first" ] || fail "expected revision $first, header has '$(revision)'"
grep -q '#define BALLAST_VERSION "9.8.7"' "$header" || fail "version not written"

touch -d '2000-01-01' "$header"
write
[ "$(stat -c %Y "$header")" = "$(date -d '2000-01-01' +%s)" ] || fail "header rewritten though the revision is unchanged"

echo two > "$repo/file"
write
[ "$(revision)" = "$first-dirty" ] || fail "expected $first-dirty for a modified tracked file, header has '$(revision)'"

git -C "$repo" commit -qam two
write
second=$(git -C "$repo" rev-parse --short HEAD)
[ "$second" != "$first" ] || fail "the scratch commits have one revision"
[ "$(revision)" = "$second" ] || fail "expected the new commit $second, header has '$(revision)'"

rm -rf "$repo/.git"
write
[ "$(revision)" = "unknown" ] || fail "expected 'unknown' outside git, header has '$(revision)'"
echo "check_revision: ok ($first, $first-dirty, $second, unknown)"

#!/usr/bin/env bash
# .setup/deps.sh with python3-paraview installed and libvtk9-dev missing must stop before apt
# with the conflict named and the ways out, exit 1; with neither it must go on to apt.
# dpkg-query and apt-get are stand-ins on PATH, so nothing is installed or removed.
set -u
src="$(cd "$(dirname "$0")/../.." && pwd)"
fake="$(mktemp -d)"
trap 'rm -rf "$fake"' EXIT
cat >"$fake/dpkg-query" <<'STUB'
#!/usr/bin/env bash
# Every package is installed except those in $MISSING; python3-paraview only when $PARAVIEW=1.
pkg="${@: -1}"
if [ "$pkg" = python3-paraview ]; then
  [ "${PARAVIEW:-0}" = 1 ] && echo "install ok installed" && exit 0
  exit 1
fi
for m in $MISSING; do [ "$m" = "$pkg" ] && exit 1; done
echo "install ok installed"
STUB
printf '#!/bin/sh\necho "apt-get $*" >>"%s/apt.log"\n' "$fake" >"$fake/apt-get"
printf '#!/bin/sh\necho 0\n' >"$fake/id"
chmod +x "$fake"/*
fail() { echo "FAIL: $*"; exit 1; }

out=$(PATH="$fake:$PATH" MISSING="libvtk9-dev" PARAVIEW=1 "$src/.setup/deps.sh" build 2>&1)
rc=$?
[ $rc -eq 1 ] || fail "rc $rc, expected 1: $out"
grep -q "python3-paraview conflicts with python3-vtk9" <<<"$out" || fail "conflict not named: $out"
grep -q "apt-get install --no-install-recommends paraview" <<<"$out" || fail "no way out given: $out"
[ ! -e "$fake/apt.log" ] || fail "apt-get was called: $(cat "$fake/apt.log")"

out=$(PATH="$fake:$PATH" MISSING="libvtk9-dev" PARAVIEW=0 "$src/.setup/deps.sh" build 2>&1)
rc=$?
[ $rc -eq 0 ] || fail "without ParaView: rc $rc: $out"
grep -q "install -y --no-install-recommends libvtk9-dev" "$fake/apt.log" || fail "apt not asked: $(cat "$fake/apt.log")"
echo "PASS"

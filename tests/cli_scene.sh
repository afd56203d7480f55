#!/usr/bin/env bash
# cli_scene.sh — `bristle scene --defaults`: a complete commented scene that is itself
# valid, names every key of the registry (those of docs/scenes.md), and gives the same
# nondimensional problem in both unit systems.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# A fail of its own, unlike lib.sh's: this script counts failures only (no checks count),
# prints them on stdout, and ends with its own summary line.
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

for u in inch-pound si; do
  if ! "$BIN" scene --defaults --units "$u" > "$TMP/$u.scene"; then fail "--units $u: exit $?"; continue; fi
  "$BIN" check "$TMP/$u.scene" > /dev/null 2>&1 || fail "--units $u: the defaults scene does not check"
  grep -q "^units = $u$" "$TMP/$u.scene" || fail "--units $u: units line"
done
# every key documented in docs/scenes.md (table rows "| `key` |") appears in the output
keys=$(awk '/^\| key \|/{t=1; next} !/^\|/{t=0} t && match($0, /^\| `[a-z_]+` \|/){print substr($0, 4, RLENGTH - 6)}' \
  "$SRC/docs/scenes.md" | sort -u)
[ -n "$keys" ] || fail "no keys found in docs/scenes.md"
for k in $keys; do
  grep -qE "^(; )?$k = " "$TMP/inch-pound.scene" || fail "key '$k' missing from --defaults"
done
# the two unit systems describe the same bristle: same Pbar path in a solve
a=$("$BIN" solve "$TMP/inch-pound.scene" --load 0.005 | grep '"Pbar"')
b=$("$BIN" solve "$TMP/si.scene" --load 0.022241108 | grep '"Pbar"')
# (the SI modulus default is 30e6 psi converted exactly; the SI scene's example inertia
# and the load 0.022241108 N are written to 8 digits, so the two agree to ~3e-8)
awk -v a="${a//[!0-9.e-]/}" -v b="${b//[!0-9.e-]/}" 'BEGIN{d=a-b; if(d<0)d=-d; exit !(d < 1e-7*a)}' \
  || fail "inch-pound and SI defaults differ: $a vs $b"
# bad usage
"$BIN" scene > /dev/null 2>&1 && fail "scene without --defaults succeeded" || [ $? -eq 2 ] || fail "scene without --defaults: not exit 2"
"$BIN" scene --defaults --units furlongs > /dev/null 2>&1 && fail "bad --units accepted" || [ $? -eq 2 ] || fail "bad --units: not exit 2"

if [ "$fails" -ne 0 ]; then echo "cli_scene: $fails failed"; exit 1; fi
echo "cli_scene: all passed ($(echo "$keys" | wc -l) keys)"

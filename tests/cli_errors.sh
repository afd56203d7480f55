#!/usr/bin/env bash
# cli_errors.sh — bad input to `bristle`: exit code 2 and a message naming FILE:LINE, the
# key and what was expected; bad command lines; --help / --version.
#
#   bash tests/cli_errors.sh BRISTLE_BINARY SOURCE_DIR        (ctest runs it so)
#
# Every check runs and reports; the script fails (exit 1) when any check failed.
set -euo pipefail

# shellcheck source-path=SCRIPTDIR source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# Local run / show_output / expect_rc, unlike lib.sh's: every command here (not only bristle:
# "$BIN" with its full path, as the messages show it) writes out.txt / err.txt, and
# expect_rc takes the CODE only; expect_line and the others below read those files too.
show_output() {
  sed 's/^/    stdout: /' out.txt >&2
  sed 's/^/    stderr: /' err.txt >&2
}
# run CMD...: RC, out.txt, err.txt; LAST is the command for messages
run() {
  LAST="$*"
  RC=0
  "$@" >out.txt 2>err.txt || RC=$?
}
expect_rc() { # expect_rc CODE
  if [[ $RC == "$1" ]]; then
    pass
  else
    fail "'$LAST': exit code $RC, expected $1"
    show_output
  fi
}
# expect_line PREFIX REGEX: some stderr line starts with PREFIX and matches REGEX (ERE)
expect_line() {
  local prefix=$1 regex=$2 line
  while IFS= read -r line; do
    if [[ $line == "$prefix"* && $line =~ $regex ]]; then
      pass
      return
    fi
  done <err.txt
  fail "'$LAST': no stderr line starting with '$prefix' and matching /$regex/"
  show_output
}
expect_stdout_empty() {
  if [[ ! -s out.txt ]]; then pass; else fail "'$LAST': wrote to stdout on bad input"; show_output; fi
}
expect_stderr_nonempty() {
  if [[ -s err.txt ]]; then pass; else fail "'$LAST': no message on stderr"; fi
}

# A valid scene: every broken one below differs from it in one place.
good() {
  cat <<'EOF'
units = inch-pound
[bristle]
length = 0.286
inertia = 3.0171e-12
[edge]
type = straight
lbar = 0.93
lay_angle = 45
[load]
p_max = 0.005
steps_up = 4
steps_down = 4
EOF
}
good >good.scene
run "$BIN" check good.scene
expect_rc 0

# scene FILE: the text on stdin, verbatim
scene() { cat >"$1"; }

# ---- the scene errors: `check`, `run` and `solve` all exit 2 with FILE:LINE --------
# bad_scene FILE LINE REGEX: every verb exits 2; stderr has 'FILE:LINE: ...' matching REGEX;
# `run` writes no output directory, `solve` prints nothing on stdout.
bad_scene() {
  local file=$1 line=$2 regex=$3
  run "$BIN" check "$file"
  expect_rc 2
  expect_line "$file:$line: " "$regex"
  run "$BIN" run "$file" -o "out-$file"
  expect_rc 2
  expect_line "$file:$line: " "$regex"
  if [[ -e "out-$file/summary.json" ]]; then
    fail "'$LAST': wrote out-$file/summary.json for a bad scene"
  else
    pass
  fi
  run "$BIN" solve "$file" --load 0.001
  expect_rc 2
  expect_line "$file:$line: " "$regex"
  expect_stdout_empty
}

# unknown section (line 4)
scene unknown_section.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[bogus]
x = 1
[load]
p_max = 0.005
EOF
bad_scene unknown_section.scene 4 "bogus.*unknown section|unknown section.*bogus"

# unknown key, with a suggestion (line 4)
scene unknown_key.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
lenght = 0.3
[load]
p_max = 0.005
EOF
bad_scene unknown_key.scene 4 "key 'lenght': .*unknown key.*did you mean 'length'"

# unknown key in the right section of a real key elsewhere (line 5)
scene misplaced_key.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[load]
mu_s = 0.1
p_max = 0.005
EOF
bad_scene misplaced_key.scene 5 "key 'mu_s': .*unknown key"

# missing required key: reported at its section's header (line 2)
scene missing_key.scene <<'EOF'
units = inch-pound
[bristle]
modulus = 30e6
inertia = 3.0171e-12
[load]
p_max = 0.005
EOF
bad_scene missing_key.scene 2 "key 'length': .*missing.*expected a number"

# missing required key whose section is absent altogether (any line, same format)
scene missing_section.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
EOF
run "$BIN" check missing_section.scene
expect_rc 2
expect_line "missing_section.scene:" "^missing_section\.scene:[0-9]+: .*key 'p_max': .*missing.*expected"

# wrong types: a number, an integer, an enum, a boolean
scene wrong_number.scene <<'EOF'
units = inch-pound
[bristle]
length = abc
[load]
p_max = 0.005
EOF
bad_scene wrong_number.scene 3 "key 'length': expected a number.*abc"

scene wrong_integer.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[load]
p_max = 0.005
steps_up = 2.5
EOF
bad_scene wrong_integer.scene 6 "key 'steps_up': expected an integer.*2\.5"

scene wrong_enum.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[edge]
type = curvy
[load]
p_max = 0.005
EOF
bad_scene wrong_enum.scene 5 "key 'type': expected one of .*straight.*curvy"

scene wrong_bool.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[load]
p_max = 0.005
[output]
csv = maybe
EOF
bad_scene wrong_bool.scene 7 "key 'csv': expected .*true.*maybe"

scene wrong_units.scene <<'EOF'
units = furlongs
[bristle]
length = 0.286
[load]
p_max = 0.005
EOF
bad_scene wrong_units.scene 1 "key 'units': expected one of .*inch-pound.*si.*furlongs"

# out of range
scene range_lbar.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[edge]
lbar = 1.5
[load]
p_max = 0.005
EOF
bad_scene range_lbar.scene 5 "key 'lbar': expected a number.*lbar.*1\.5"

scene range_angle.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[edge]
type = straight
lay_angle = 100
[load]
p_max = 0.005
EOF
bad_scene range_angle.scene 6 "key 'lay_angle': expected a number.*90.*100"

scene range_length.scene <<'EOF'
units = inch-pound
[bristle]
length = -0.286
[load]
p_max = 0.005
EOF
bad_scene range_length.scene 3 "key 'length': expected a number.*> ?0.*-0\.286"

scene range_iterations.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[load]
p_max = 0.005
[solver]
max_iterations = 0
EOF
bad_scene range_iterations.scene 7 "key 'max_iterations': expected an integer"

# mu_k > mu_s: a cross-key range, reported at mu_k (line 7)
scene range_friction.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[load]
p_max = 0.005
[friction]
mu_s = 0.1
mu_k = 0.2
EOF
run "$BIN" check range_friction.scene
expect_rc 2
expect_line "range_friction.scene:" "^range_friction\.scene:[78]: .*key 'mu_k': expected"

# `check` reports every error at once, each on its own line
scene many.scene <<'EOF'
units = inch-pound
[bristle]
length = abc
[edge]
type = curvy
[load]
p_max = -1
EOF
run "$BIN" check many.scene
expect_rc 2
expect_line "many.scene:3: " "key 'length': expected"
expect_line "many.scene:5: " "key 'type': expected"
expect_line "many.scene:7: " "key 'p_max': expected"

# not INI at all
printf 'this is not a scene\n' >garbage.scene
run "$BIN" check garbage.scene
expect_rc 2
expect_line "garbage.scene:1: " "."

# ---- files that cannot be read ------------------------------------------------------
run "$BIN" check does-not-exist.scene
expect_rc 2
expect_line "does-not-exist.scene" "cannot open|[Nn]o such file|not found|cannot read"
run "$BIN" run does-not-exist.scene -o out-missing
expect_rc 2
expect_line "does-not-exist.scene" "cannot open|[Nn]o such file|not found|cannot read"
run "$BIN" solve does-not-exist.scene --load 0.001
expect_rc 2
expect_line "does-not-exist.scene" "cannot open|[Nn]o such file|not found|cannot read"
expect_stdout_empty
mkdir -p a-directory.scene
run "$BIN" check a-directory.scene
expect_rc 2
expect_stderr_nonempty

# ---- bad command lines ---------------------------------------------------------------
usage_error() { # usage_error ARGS...: exit 2, a message, nothing on stdout
  run "$BIN" "$@"
  expect_rc 2
  expect_stderr_nonempty
  expect_stdout_empty
}
usage_error
usage_error frobnicate
usage_error frobnicate good.scene
usage_error --frobnicate
usage_error check
usage_error check good.scene extra.scene
usage_error run
usage_error run good.scene --frobnicate
usage_error run good.scene -o
usage_error solve
usage_error solve good.scene
usage_error solve --load 0.001
usage_error solve good.scene --load
usage_error solve good.scene --load abc
usage_error solve good.scene --load 0.001abc
usage_error solve good.scene --load nan
usage_error solve good.scene --load inf
usage_error solve good.scene --load -0.001
usage_error solve good.scene --load 0.001 --stick
usage_error solve good.scene --load 0.001 --stick xyz
usage_error solve good.scene --load 0.001 --frobnicate
run "$BIN" frobnicate
expect_line "" "frobnicate"
run "$BIN" solve good.scene --load abc
expect_line "" "--load.*abc"
run "$BIN" solve good.scene
expect_line "" "--load"
# --stick without an edge to stick to
scene no_edge.scene <<'EOF'
units = inch-pound
[bristle]
length = 0.286
[edge]
type = none
[load]
p_max = 0.005
EOF
usage_error solve no_edge.scene --load 0.001 --stick 0.001

# ---- --help and --version ---------------------------------------------------------------
for flag in --help -h; do
  run "$BIN" "$flag"
  expect_rc 0
  for word in run solve check --load --stick; do
    if grep -q -- "$word" out.txt; then pass; else fail "'$LAST' does not mention '$word'"; fi
  done
  if grep -qi "exit codes" out.txt; then pass; else fail "'$LAST' does not list the exit codes"; fi
  for code in 0 2 3 4 130; do
    if grep -Eq "^[[:space:]]*$code[[:space:]]" out.txt; then
      pass
    else
      fail "'$LAST' does not explain exit code $code"
    fi
  done
done
run "$BIN" --version
expect_rc 0
if grep -Eq '^bristle [0-9]+\.[0-9]+\.[0-9]+' out.txt; then
  pass
else
  fail "'$LAST' prints no 'bristle X.Y.Z'"
  show_output
fi
# the version matches the project's
want=$(sed -n 's/^project(bristle VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")
if [[ -n $want ]] && grep -q "bristle $want" out.txt; then
  pass
else
  fail "'$LAST' does not print the project version '$want'"
fi

finish --all-passed

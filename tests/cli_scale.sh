#!/usr/bin/env bash
# cli_scale.sh — parallel cases, shards and merge (docs/scaling.md):
#
#  * `run --jobs 1|2|3` write the same files: every steps.csv / path.csv and summary.json
#    equal, the measured times aside;
#  * `run --shard K/N` for every K, then `merge` (shards given in any order), equal a
#    whole run; shards may be empty (N > cases);
#  * merge refuses, exit 2 and nothing written: a missing shard, a shard twice,
#    shards of different scenes or of different N, a directory that is not a run,
#    an existing OUT without --force; bad --jobs / --shard values are exit 2;
#  * frames: every PNG of an 8-case sweep at --jobs 3 (two encoder threads) equals --jobs 1's;
#  * merge draws the scene's [plot] figures (identical to a whole run's), but not those of
#    a scene changed since the shards ran;
#  * SIGINT during `run --jobs 2` of a sweep: exit 130, the cases written are the first
#    ones of the scene, the running ones marked interrupted;
#  * the two worked examples of docs/scaling.md, run as written: GNU parallel over 4
#    local processes, and the Slurm array script once per task with SLURM_* set.
#
#   bash tests/cli_scale.sh BRISTLE_BINARY SOURCE_DIR        (ctest runs it so)
set -euo pipefail

# shellcheck source-path=SCRIPTDIR source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
SHOW_STDOUT=0 # a failed expect_rc shows stderr only
probe_plot    # HAVE_PLOT: this build draws figures

# same_run A B: the same cases with the same numbers; time_s (the last column of
# steps.csv, a member of each case in summary.json) and merged_from aside
same_run() {
  local a=$1 b=$2 what=$3 bad=0
  [[ -f $a/summary.json && -f $b/summary.json ]] || { fail "$what: no summary.json"; return; }
  if ! diff <(grep -v '"time_s"' "$a/summary.json") \
            <(sed '/"merged_from": \[/,/\]/d' "$b/summary.json" | grep -v '"time_s"' |
              sed -e '$!N;s/\],\n}$/]\n}/;P;D') >same_run.diff; then
    fail "$what: summary.json differs (see below)"
    head -20 same_run.diff >&2
    return
  fi
  while IFS= read -r -d '' f; do
    local rel=${f#"$a"/} g
    g="$b/$rel"
    if [[ ! -f $g ]]; then bad=1; fail "$what: $rel missing"; continue; fi
    case $rel in
      */steps.csv) cmp -s <(cut -d, -f1-25 "$f") <(cut -d, -f1-25 "$g") || { bad=1; fail "$what: $rel differs"; } ;;
      *) cmp -s "$f" "$g" || { bad=1; fail "$what: $rel differs"; } ;;
    esac
  done < <(find "$a" -name '*.csv' -print0)
  ((bad)) || pass
}

SWEEP="$SRC/scenes/paper/fig9.scene" # 8 cases, slips in two of them

# ---- --jobs: the files of a serial run --------------------------------------------------------
for j in 1 2 3; do
  run_bristle j$j run "$SWEEP" -o j$j --jobs $j --quiet
  expect_rc j$j 0
done
same_run j1 j2 "--jobs 2"
same_run j1 j3 "--jobs 3"
# the messages on stderr come in case order whatever the jobs
run_bristle m1 run "$SWEEP" -o m1 --jobs 1
run_bristle m2 run "$SWEEP" -o m2 --jobs 2
if diff <(grep -o 'case [^:]*:' m1.err) <(grep -o 'case [^:]*:' m2.err) >/dev/null; then pass; else fail "--jobs 2: case messages not in case order"; fi

# ---- --shard + merge ----------------------------------------------------------------------------
for k in 1 2 3; do
  run_bristle s$k run "$SWEEP" -o s$k --shard $k/3 --quiet
  expect_rc s$k 0
done
n2=$(grep -c '"index":' s2/summary.json || true)
if ((n2 == 3 + 1)); then pass; else fail "shard 2/3 of 8 cases: expected 3 cases (+ the shard's index), found $n2 index members"; fi
if grep -q '"index": 1,' s2/summary.json && grep -q '"count": 3' s2/summary.json; then pass; else fail "shard 2/3: summary.json does not record its cases' indices / the shard"; fi
run_bristle merge merge s3 s1 s2 -o merged
expect_rc merge 0
same_run j1 merged "merge of 3 shards"
if grep -q '"merged_from"' merged/summary.json && grep -q '"count": 1' merged/summary.json; then pass; else fail "merged summary: no merged_from / shard 1 of 1"; fi
# case files are hard links where possible
if [[ $(stat -c %h merged/mu_s=0.1,mu_k=0.1/steps.csv) -ge 2 ]]; then pass; else fail "merge copied instead of linking on one file system"; fi
# more shards than cases: empty shards merge too
for k in $(seq 10); do run_bristle e$k run "$SWEEP" -o e$k --shard $k/10 --quiet; done
expect_rc e10 0
run_bristle emerge merge $(seq -f 'e%g' 10) -o emerged
expect_rc emerge 0
same_run j1 emerged "merge of 10 shards, 2 of them empty"

# ---- frames: --jobs 3 (2 PNG encoders) writes every frame as --jobs 1 does ----------------------
{ cat "$SWEEP" | sed -e 's/^steps_up *=.*/steps_up = 20/' -e 's/^steps_down *=.*/steps_down = 20/'
  printf '\n[render]\nwidth = 320\nheight = 240\nframes = 12\ncamera = iso\n'; } >framed.scene
run_bristle fr1 run framed.scene -o fr1 --jobs 1 --quiet
if grep -q "no renderer" fr1.err; then
  pass # a build without the renderer: nothing to compare
else
  expect_rc fr1 0
  run_bristle fr3 run framed.scene -o fr3 --jobs 3 --quiet
  expect_rc fr3 0
  nf=0 bad=0
  for f in fr1/*/frames/*.png; do
    nf=$((nf + 1))
    cmp -s "$f" "fr3/${f#fr1/}" || bad=$((bad + 1))
  done
  if ((nf == 8 * 12 && bad == 0)); then pass; else fail "frames at --jobs 3: $bad of $nf differ from --jobs 1 (expected 96 identical)"; fi
fi

# ---- merge draws the scene's [plot] figures, as a whole run does ---------------------------------
if ((HAVE_PLOT)); then
  { cat "$SWEEP"; printf '\n[plot]\nkinds = loop, hysteresis\nformats = svg\n'; } >plotted.scene
  "$BIN" run plotted.scene -o pwhole --quiet
  for k in 1 2; do "$BIN" run plotted.scene --shard $k/2 -o p$k --quiet; done
  run_bristle pmerge merge p1 p2 -o pmerged
  expect_rc pmerge 0
  if cmp -s pwhole/plots/loop.svg pmerged/plots/loop.svg && cmp -s pwhole/plots/hysteresis.svg pmerged/plots/hysteresis.svg; then
    pass; else fail "merge: the [plot] figures differ from a whole run's"; fi
  echo "; changed" >>plotted.scene
  run_bristle pmerge2 merge p1 p2 -o pmerged2
  expect_rc pmerge2 0
  if [[ ! -e pmerged2/plots ]] && grep -q "not the one the shards ran" pmerge2.err; then pass; else fail "merge drew figures of a changed scene"; fi
fi

# ---- SIGINT during a parallel sweep: the first cases, the running ones interrupted ---------------
sed -e 's/^steps_up *=.*/steps_up = 100000/; s/^steps_down *=.*/steps_down = 100000/' \
    -e 's/^mu_s *=.*/mu_s = 0.01, 0.02, 0.03, 0.04, 0.05, 0.06/' -e 's/^mu_k *=.*/mu_k = 0.005/' \
    "$SRC/scenes/stress/increments-10000.scene" >longsweep.scene
"$BIN" run longsweep.scene -o isweep --jobs 2 --log-json isweep.log >isweep.out 2>isweep.err &
pid=$!
for ((i = 0; i < 600; i++)); do # both workers have started their case
  [[ $(grep -c '"event":"case_start"' isweep.log 2>/dev/null) -ge 2 ]] && grep -q '"event":"increment"' isweep.log && break
  sleep 0.1
done
kill -INT "$pid" 2>/dev/null || true
RC=0
wait "$pid" || RC=$?
if [[ $RC == 130 ]]; then pass; else fail "parallel sweep: exit $RC after SIGINT, expected 130"; fi
# the cases written are the first ones of the scene; the last ones stopped mid-cycle
idx=$(sed -n 's/^      "index": \([0-9]*\),$/\1/p' isweep/summary.json | tr '\n' ' ')
if [[ $idx == "0 1 " || $idx == "0 1 2 " || $idx == "0 1 2 3 " ]]; then pass; else fail "parallel sweep interrupted: case indices '$idx', expected the first 2..4"; fi
if [[ $(grep -c '"interrupted": true' isweep/summary.json) -ge 2 ]]; then pass; else fail "parallel sweep: fewer than the run + 1 case marked interrupted"; fi
if [[ $(find isweep -mindepth 1 -maxdepth 1 -type d | wc -l) == $(wc -w <<<"$idx") ]]; then pass; else fail "parallel sweep: case directories beyond the cases in summary.json"; fi

# ---- refusals -------------------------------------------------------------------------------------
refuse() { # refuse NAME PATTERN ARGS...: exit 2, message matching PATTERN, OUT not made
  local name=$1 pat=$2
  shift 2
  run_bristle "$name" "$@"
  expect_rc "$name" 2
  if grep -q -- "$pat" "$name.err"; then pass; else fail "'$LAST': no message matching '$pat'"; sed 's/^/    stderr: /' "$name.err" >&2; fi
}
refuse miss "missing: 3" merge s1 s2 -o nope
refuse twice "both shard 1/3" merge s1 s1 s2 -o nope
cp -r s3 s3other
sed -i 's/"scene_digest": "fnv1a64:[0-9a-f]*"/"scene_digest": "fnv1a64:0000000000000000"/' s3other/summary.json
refuse scene "different scenes" merge s1 s2 s3other -o nope
refuse nrun "same N" merge s1 e2 -o nope
refuse notrun "summary.json" merge s1 s2 "$SRC/scenes" -o nope
if [[ ! -e nope ]] && ! ls -d nope.tmp-* >/dev/null 2>&1; then pass; else fail "a refused merge left nope or nope.tmp-*"; fi
refuse exists "exists" merge s1 s2 s3 -o merged
run_bristle forced merge s1 s2 s3 -o merged --force
expect_rc forced 0
refuse shard0 "expected K/N" run "$SWEEP" --shard 0/3 -o x
refuse shard4 "expected K/N" run "$SWEEP" --shard 4/3 -o x
refuse shardw "expected K/N" run "$SWEEP" --shard two -o x
refuse jobsn "expected a whole number" run "$SWEEP" --jobs -1 -o x
refuse jobsw "expected a whole number" run "$SWEEP" --jobs many -o x
refuse musage "usage: bristle merge" merge s1

# ---- the worked examples of docs/scaling.md, as written -----------------------------------------
mkdir -p bin
ln -s "$BIN" bin/bristle
export PATH="$TMP/bin:$PATH"
example() { # the sh block after <!-- scaling-example:NAME -->
  awk -v tag="<!-- scaling-example:$1 -->" '
    $0 == tag { on = 1; next }
    on && /^```sh$/ { code = 1; next }
    code && /^```$/ { exit }
    code { print }' "$SRC/docs/scaling.md"
}
mkdir -p ex && cd ex
ln -s "$SRC/scenes" scenes
"$BIN" run scenes/sweep/design-study.scene -o whole --quiet
example gnu-parallel >gnu-parallel.sh
[[ -s gnu-parallel.sh ]] || fail "docs/scaling.md: no gnu-parallel example"
((HAVE_PLOT)) || sed -i '/bristle plot/d' gnu-parallel.sh
if ! command -v parallel >/dev/null 2>&1; then
  fail "GNU parallel is not installed (scripts/setup.sh installs it: apt-get install parallel)"
elif bash -euo pipefail gnu-parallel.sh >gnu.out 2>gnu.err; then
  pass
  same_run whole study "docs/scaling.md GNU parallel example"
  if [[ $(awk -F'\t' 'NR > 1 && $7 == 0' shards/joblog.tsv | wc -l) == 4 ]]; then pass; else fail "joblog: not 4 shards with exit 0"; fi
  if ((HAVE_PLOT)); then [[ -s study/plots/hysteresis.png ]] && pass || fail "example: no study/plots/hysteresis.png"; fi
else
  fail "docs/scaling.md GNU parallel example failed"
  sed 's/^/    /' gnu.err >&2
fi
example slurm >sweep.sbatch
[[ -s sweep.sbatch ]] || fail "docs/scaling.md: no slurm example"
rm -rf shards logs && mkdir shards logs
slurm_ok=1
for k in 1 2 3; do
  SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=2 \
    bash sweep.sbatch >"logs/$k.out" 2>&1 || { slurm_ok=0; sed 's/^/    /' "logs/$k.out" >&2; }
done
if ((slurm_ok)); then pass; else fail "docs/scaling.md Slurm script failed as an array task"; fi
if "$BIN" merge shards/* -o study --force --quiet 2>slurm-merge.err; then
  same_run whole study "docs/scaling.md Slurm array (3 tasks)"
else
  fail "merge of the Slurm shards failed"
  sed 's/^/    /' slurm-merge.err >&2
fi
cd ..

finish

#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz (docs/testing.md, "Fuzzing") and reports, per target,
# executions, coverage and findings. Builds the `fuzz` preset first (clang, ASan + UBSan).
#
#   tools/fuzz.sh [--time SECONDS] [--jobs N] [--seed N] [TARGET...]
#       --time   seconds per target (default 600: ten minutes of one core)
#       --jobs   targets run at once (default 1; each uses one core)
#       --seed   libFuzzer's random seed (default 0: a new one each run; CI's smoke runs use 1)
#       TARGET   scene_json service_config pcd capture detected_objects refined_objects
#                support_graph point_cloud messages lms2xx tof (default: all)
#
# Each target starts from its regression inputs (tests/data/fuzz/TARGET), the seeds
# pilesafe-fuzz-seeds writes, and what earlier runs found (build/fuzz/corpus/TARGET, kept).
# A finding (crash, sanitizer report, leak, timeout over 10 s, allocation over 512 MB) is
# written to build/fuzz/findings/TARGET/; copy it to tests/data/fuzz/TARGET/ once fixed, where
# ctest's fuzz.TARGET replays it. Exit status 1 when anything was found.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all=(scene_json service_config pcd capture detected_objects refined_objects support_graph point_cloud messages
  lms2xx tof)
seconds=600 jobs=1 seed=0 targets=()
while (($#)); do
  case "$1" in
    --time) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    -h | --help) sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
((${#targets[@]})) || targets=("${all[@]}")
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target $t (one of: ${all[*]})" >&2; exit 2; }
done

cd "$here"
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz
bin=build/fuzz/tests/fuzz
work=build/fuzz
rm -rf "$bin/seeds"
"$bin/pilesafe-fuzz-seeds" "$bin/seeds" tests/data

# JSON dictionaries: the field names of the scene and config schemas, both spellings of the
# Protobuf JSON mapping, and JSON's own tokens.
dictionary() {
  sed -nE 's/^ *(repeated |optional )?[A-Za-z0-9_.]+ ([a-z_0-9]+) = [0-9]+.*/\2/p' "$@" | sort -u |
    while read -r field; do
      printf '"\\"%s\\""\n' "$field"
      camel="$(sed -E 's/_([a-z])/\U\1/g' <<< "$field")"
      [[ "$camel" == "$field" ]] || printf '"\\"%s\\""\n' "$camel"
    done
  printf '%s\n' '"{"' '"}"' '"["' '"]"' '":"' '","' '"true"' '"false"' '"null"' '"1e308"' '"-0"' '"NaN"' '"\\u0000"'
}
mkdir -p "$work/dict"
dictionary idl/proto/scene.proto > "$work/dict/scene_json.dict"
dictionary idl/proto/config.proto > "$work/dict/service_config.dict"

run() {
  local t="$1" corpus=() dirs
  rm -rf "$work/findings/$t"
  mkdir -p "$work/corpus/$t" "$work/findings/$t"
  mapfile -t dirs < "$bin/$t.corpus"
  for d in "${dirs[@]}"; do [[ -d "$d" ]] && corpus+=("$d"); done
  local dict=()
  [[ -f "$work/dict/$t.dict" ]] && dict=(-dict="$work/dict/$t.dict")
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0" UBSAN_OPTIONS="print_stacktrace=1" \
    "$bin/${t}_fuzz" -seed="$seed" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 \
    -print_final_stats=1 -artifact_prefix="$work/findings/$t/" "${dict[@]}" \
    "$work/corpus/$t" "${corpus[@]}" > "$work/$t.log" 2>&1 || true
}

running=0
for t in "${targets[@]}"; do
  echo "[fuzz] $t: ${seconds} s" >&2
  run "$t" &
  if ((++running >= jobs)); then
    wait -n
    ((running--))
  fi
done
wait

status=0
printf '| target | seconds | executions | exec/s | edges | features | corpus | findings |\n'
printf '| --- | --- | --- | --- | --- | --- | --- | --- |\n'
for t in "${targets[@]}"; do
  log="$work/$t.log"
  execs="$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n 1)"
  rate="$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n 1)"
  cov="$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -n 1 || true)"
  read -r _ edges _ features _ units <<< "${cov:-- - - - - -}"
  findings="$(find "$work/findings/$t" -type f | wc -l)"
  ((findings == 0)) || status=1
  printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$t" "$seconds" "${execs:--}" "${rate:--}" "$edges" \
    "$features" "$units" "$findings"
done
if ((status)); then
  echo "[fuzz] findings (reproduce: build/fuzz/tests/fuzz/TARGET_fuzz FILE):" >&2
  find "$work/findings" -type f >&2
fi
exit "$status"

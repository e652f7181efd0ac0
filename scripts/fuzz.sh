#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, docs/fuzzing.md) with Debian's
# clang in build-fuzz and runs each for a bounded time over its corpus.
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]
#     SECONDS  per target, default 60
#     TARGET   scenario_loader desk_layout calibration task_script session_meta
#              simon_message robot_reply calibration_yaml
#              (default: all)
#   HEED_FUZZ_MERGE=1 bash scripts/fuzz.sh ...  afterwards merges what the run
#     found into the committed corpus (tests/fuzz/corpus/<target>/, -merge=1),
#     only the inputs that reach code the corpus does not.
# New inputs go to build-fuzz/found/<target>/, crashes and hangs to
# build-fuzz/artifacts/<target>/; the committed corpus is only read. Not part
# of CI's test run. CPU-heavy: runs under nice.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
seconds="${1:-60}"
shift || true
all_targets=(scenario_loader desk_layout calibration task_script session_meta)
# What comes over the network: simon-sim's message handler, RobotLink's
# reply reader (one WebSocket message per input).
all_targets+=(simon_message robot_reply)
# calibration_yaml: the calibration reader on YAML/JSON with nesting
# (tests/fuzz/calibration_yaml_fuzzer.cc; an input may repeat a unit up to
# 128 KiB, so -max_len stays small and the files deep).
all_targets+=(calibration_yaml)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")

if ! command -v clang++ >/dev/null 2>&1 || \
   ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz: installing clang (libFuzzer comes with it)"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends clang
fi

build=build-fuzz
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DHEED_FUZZ=ON -DHEED_BUILD_TESTS=OFF
nice -n 10 cmake --build "$build" -j "${HEED_FUZZ_JOBS:-2}" --target "${targets[@]/%/_fuzzer}"

# The readers that take a path write their input to a scratch file: on a
# RAM disk when there is one.
if [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
# Leaks fail a run too; halt at UBSan's first finding.
export ASAN_OPTIONS="detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"

summary="$build/fuzz-summary.txt"
: > "$summary"
status=0
for t in "${targets[@]}"; do
  corpus="$root/tests/fuzz/corpus/$t"
  found="$build/found/$t"
  artifacts="$build/artifacts/$t"
  log="$build/logs/$t.log"
  mkdir -p "$found" "$artifacts" "$(dirname "$log")"
  dict=()
  [ -f "$root/tests/fuzz/$t.dict" ] && dict=(-dict="$root/tests/fuzz/$t.dict")
  echo "fuzz: $t for ${seconds} s (log: $log)"
  # -timeout: an input taking over 10 s is a hang; -rss_limit_mb: a reader
  # that allocates without bound is a finding too.
  set +e
  # HEED_FUZZ_RUNS=N: stop after N executions (or SECONDS, whichever first).
  runs=()
  [ -n "${HEED_FUZZ_RUNS:-}" ] && runs=(-runs="$HEED_FUZZ_RUNS")
  started=$SECONDS
  nice -n 10 "$build/tests/fuzz/${t}_fuzzer" "${dict[@]}" "${runs[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    "$found" "$corpus" > "$log" 2>&1
  rc=$?
  set -e
  # The time the run took: SECONDS, or less when HEED_FUZZ_RUNS or a
  # finding ended it.
  elapsed=$((SECONDS - started))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*' || true)
  if [ $rc -eq 0 ]; then result=ok; else result="FINDING (exit $rc, see $artifacts)"; status=1; fi
  line="$t: ${execs:-?} executions in ${elapsed} s (${rate:-?}/s), ${last:-no coverage line}, $result"
  echo "fuzz: $line"
  echo "$line" >> "$summary"
  if [ "${HEED_FUZZ_MERGE:-0}" = 1 ] && [ $rc -eq 0 ]; then
    # Adds to the committed corpus only the finds that reach a new edge
    # (-use_counters=0: edges, not hit counts, keeps it to a few hundred
    # small files); the named seeds and crash inputs already there stay.
    nice -n 10 "$build/tests/fuzz/${t}_fuzzer" -merge=1 -use_counters=0 -max_len=65536 "$corpus" "$found" \
      > "$build/logs/$t.merge.log" 2>&1
    echo "fuzz: $t corpus now $(ls "$corpus" | wc -l) files"
  fi
done
echo "fuzz: summary in $summary"
cat "$summary"
exit $status

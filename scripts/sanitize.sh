#!/usr/bin/env bash
# Builds Heed under a sanitizer and runs its tests (docs/fuzzing.md).
#   bash scripts/sanitize.sh [address|thread] [extra ctest args...]
# address (default): AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer)
#   in build-asan, the whole test suite.
# thread: ThreadSanitizer in build-tsan, the tests of the threaded stages only
#   (worker threads, perception, the evaluator, session recording and replay,
#   live recognition, the robot link; their binaries only).
# Both are CPU-heavy: they run under nice so other builds on the machine go first.
# HEED_SANITIZE_TARGETS="a_test b_test" builds only those targets (ctest then
# runs what was built; pass -R to pick). Not part of CI's test run.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
mode="${1:-address}"
shift || true
jobs="${HEED_SANITIZE_JOBS:-2}"
supp="$root/tests/sanitizers"

case "$mode" in
  address|asan)
    build=build-asan
    sanitize=ON
    # halt_on_error: UBSan's first finding fails the test (the build also uses
    # -fno-sanitize-recover=undefined). detect_leaks: LeakSanitizer at exit,
    # with the suppressions of leaks that are not ours (lsan.supp says why).
    # No strict_string_checks: it wants every string argument NUL-terminated,
    # which C does not ask of strndup's; libxkbcommon-x11 (the Xvfb window
    # test) passes it X atom names that are not, a report in Debian's code.
    export ASAN_OPTIONS="detect_leaks=1:detect_stack_use_after_return=0:check_initialization_order=1:${ASAN_OPTIONS:-}"
    # OpenCV's gPhoto2 backend, the last one tried for a video file no other
    # backend opens (VideoFileSource's undecodable-file test), has libgphoto2
    # list USB cameras: its camera drivers leak libusb device lists and are
    # unloaded before exit, so LeakSanitizer cannot name them for a
    # suppression. Heed reads and writes video through FFmpeg; gPhoto2 stays out.
    export OPENCV_VIDEOIO_PRIORITY_GPHOTO2=0
    export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp:${UBSAN_OPTIONS:-}"
    ctest_filter=()
    ;;
  thread|tsan)
    build=build-tsan
    sanitize=thread
    export TSAN_OPTIONS="suppressions=$supp/tsan.supp:halt_on_error=1:second_deadlock_stack=1:${TSAN_OPTIONS:-}"
    # The threaded stages: worker threads, the pipeline's stage and camera
    # threads (perception on the shared examples, session recording and
    # replay), the evaluator's workers (eval_shared_examples runs heed eval
    # --jobs 2), live recognition, and the robot link's server thread. Only
    # their test binaries are built unless HEED_SANITIZE_TARGETS says
    # otherwise.
    : "${HEED_SANITIZE_TARGETS:=worker_thread_test perception_scenario_test perception_windowed_test evaluator_test session_test session_replay_test live_recognition_test heed_robot_test heed_robot_end_to_end_test heed}"
    ctest_filter=(-R 'WorkerThread|Perception|Evaluator|Session|LiveReconciler|RecognizeAgain|RecordedReplay|Robot|Simon|eval_shared_examples')
    ;;
  *)
    echo "sanitize.sh: unknown mode '$mode' (address or thread)" >&2
    exit 2
    ;;
esac

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEED_SANITIZE="$sanitize"
targets=()
for t in ${HEED_SANITIZE_TARGETS:-}; do targets+=(--target "$t"); done
nice -n 10 cmake --build "$build" -j "$jobs" "${targets[@]}"
# The rendering tests need no display: EGL on Mesa's surfaceless platform.
nice -n 10 ctest --test-dir "$build" --output-on-failure -j "$jobs" "${ctest_filter[@]}" "$@"

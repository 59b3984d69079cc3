#!/usr/bin/env bash
# Runs the glTF loader's libFuzzer target for a while (CI: a minute) on a corpus seeded from the
# tests' glTF files, and fails if it finds an input that crashes, trips a sanitizer, throws
# anything but eng::Error, or runs past the timeout.
#
#   bash tests/fuzz/run.sh [BUILD_DIR] [SECONDS]     defaults: build/sanitize 60
#
# Seeds: every .gltf/.glb the scene tests wrote into BUILD_DIR/test-output (run them first: the
# sanitize job does), the truth kit and tests/fuzz/regressions/. The .bin and .png files beside
# them go into one assets folder where the inputs' URIs resolve (GLTF_FUZZ_ASSETS). A crash is
# saved under BUILD_DIR/fuzz/crashes/: fix it, then add the file to tests/fuzz/regressions/,
# where scene_tests replays every file (GltfFuzzRegressions).
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$src/build/sanitize}"
seconds="${2:-60}"
fuzzer="$build/tests/fuzz/gltf_fuzzer"
[ -x "$fuzzer" ] || { echo "fuzz: $fuzzer is missing: cmake --preset sanitize && cmake --build --preset sanitize --target gltf_fuzzer" >&2; exit 1; }

work="$build/fuzz"
rm -rf "$work/seeds" "$work/assets"
mkdir -p "$work/seeds" "$work/assets" "$work/corpus" "$work/crashes"
n=0
while IFS= read -r -d '' f; do
    case "$f" in
        *.gltf|*.glb) cp "$f" "$work/seeds/$n.${f##*.}"; n=$((n + 1)) ;;
        *) cp -n "$f" "$work/assets/" ;;
    esac
done < <(find "$build/test-output" "$src/tests/truth" "$src/tests/fuzz/regressions" -type f \
             \( -name '*.gltf' -o -name '*.glb' -o -name '*.bin' -o -name '*.png' \) -size -4M -print0 2>/dev/null)
echo "fuzz: $n seeds, $(ls "$work/assets" | wc -l) asset files, ${seconds} s"
[ "$n" -ge 20 ] || { echo "fuzz: too few seeds ($n): run the scene tests of $build first" >&2; exit 1; }

# Leak checks stay on; the libraries are not Vulkan here, so nothing is suppressed.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export GLTF_FUZZ_ASSETS="$work/assets"
status=0
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=262144 \
    -print_final_stats=1 -artifact_prefix="$work/crashes/" "$work/corpus" "$work/seeds" \
    > "$work/fuzz.log" 2>&1 || status=$?
# The log without its progress lines and libFuzzer's recommended dictionary.
grep -v -E "^#[0-9]+.*(NEW|REDUCE|pulse|RELOAD)" "$work/fuzz.log" |
    sed '/Recommended dictionary/,/End of recommended dictionary/d' | tail -40
if [ "$status" -ne 0 ]; then
    echo "fuzz: gltf_fuzzer found a failing input (exit $status); log $work/fuzz.log" >&2
    ls -l "$work/crashes/" >&2
    exit 1
fi
echo "fuzz: no failure in ${seconds} s"

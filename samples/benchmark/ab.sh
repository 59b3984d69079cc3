#!/usr/bin/env bash
# A/B benchmark: builds BASE_REF in a scratch folder and this working tree as it is, then runs
# lpv_scenes headless with the same arguments, alternating base and head, and prints the median
# GPU time of every render-graph node for each side and their ratio (head / base).
#
#   samples/benchmark/ab.sh BASE_REF [--rounds N] [--frames N] [-- lpv_scenes arguments]
#   samples/benchmark/ab.sh --shaders DIR [--rounds N] [--frames N] [-- lpv_scenes arguments]
#
# With --shaders, both sides are this working tree's build: base with its built-in shaders, head
# with ENGINE_SHADER_PATH=DIR (SPIR-V files laid out as build/ci/shaders, e.g.
# DIR/lpv/propagate_gather.f16.comp.spv; the rest fall back to the built-in ones). That is how
# the README's experiments ("What limits it") time a change to one shader before building it in.
#
# Why alternate: this VM's speed drifts by 30-60 % between blocks of frames, so a number measured
# in one block and compared with one measured minutes later says little. Every round runs base
# then head (order swapped every other round) with the same frames, and the medians are taken
# over all rounds. Defaults: 4 rounds of 8 frames (the first 2 frames of each run are warm-up and
# dropped), the atrium at 1024x600. Scratch builds go to build/ab/ (AB_SCRATCH overrides it).
set -euo pipefail

if [ $# -lt 1 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
    sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'
    exit 0
fi
shader_dir=""
if [ "$1" = "--shaders" ]; then
    if [ $# -lt 2 ] || [ ! -d "$2" ]; then
        echo "ab.sh: --shaders needs a folder of SPIR-V files (got '${2:-}')" >&2
        exit 2
    fi
    shader_dir=$(cd "$2" && pwd)
    base_ref=HEAD
    shift 2
else
    base_ref=$1
    shift
fi
rounds=4
frames=8
while [ $# -gt 0 ]; do
    case "$1" in
        --rounds) rounds=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --) shift; break ;;
        *) echo "ab.sh: unknown option '$1' (lpv_scenes arguments go after --)" >&2; exit 2 ;;
    esac
done
args=(--width 1024 --height 600 "$@")
if [ "$frames" -le 2 ]; then echo "ab.sh: --frames must be above the 2 warm-up frames" >&2; exit 2; fi

root=$(git rev-parse --show-toplevel)
cd "$root"
scratch=${AB_SCRATCH:-$root/build/ab}
base_sha=$(git rev-parse --verify "$base_ref^{commit}") || {
    echo "ab.sh: '$base_ref' is not a commit of this repository" >&2
    exit 2
}
mkdir -p "$scratch"
head_bin=$root/build/ci/samples/scenes/lpv_scenes
head_env=()

if [ -n "$shader_dir" ]; then
    echo "ab: building this working tree; head reads its shaders from $shader_dir" >&2
    cmake --preset ci > /dev/null
    cmake --build --preset ci --target lpv_scenes > /dev/null
    base_bin=$head_bin
    head_env=(ENGINE_SHADER_PATH="$shader_dir")
else
    # Base: an exported tree of the commit (not a worktree: nothing to clean up in .git),
    # built once per commit.
    base_src=$scratch/src-$base_sha
    base_build=$scratch/build-$base_sha
    if [ ! -d "$base_src" ]; then
        mkdir -p "$base_src.tmp"
        git archive "$base_sha" | tar -x -C "$base_src.tmp"
        mv "$base_src.tmp" "$base_src"
    fi
    echo "ab: building base ${base_sha:0:12} in $base_build" >&2
    cmake -S "$base_src" -B "$base_build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DENGINE_BUILD_TESTS=OFF > /dev/null
    cmake --build "$base_build" --target lpv_scenes > /dev/null
    echo "ab: building head (this working tree)" >&2
    cmake --preset ci > /dev/null
    cmake --build --preset ci --target lpv_scenes > /dev/null
    base_bin=$base_build/samples/scenes/lpv_scenes
fi

log=$scratch/ab-$(date +%Y%m%d-%H%M%S).log
run() {  # side binary [VAR=value ...]
    # Both sides build the GI every frame (a binary that can reuse its volumes is told not to,
    # unless the arguments after -- say otherwise): the A/B times the work, not its absence.
    local extra=()
    if "$2" --help 2>&1 | grep -q -- '--reuse'; then extra=(--reuse off); fi
    env "${@:3}" "$2" --headless --frames "$frames" --layers none "${extra[@]}" "${args[@]}" 2>&1 |
        awk -v side="$1" -v warm=2 '
            /^frame [0-9]+\/[0-9]+:/ {
                split($2, f, "/"); if (f[1] + 0 <= warm) next
                n = split($0, parts, " \\| ")
                sub(/ ms GPU.*/, "", parts[1]); sub(/^frame [0-9]+\/[0-9]+: /, "", parts[1])
                print side "\tframe\t" parts[1]
                for (i = 2; i <= n; i++) {
                    p = parts[i]; sub(/ \(wall.*/, "", p)
                    m = split(p, kv, " "); print side "\t" kv[1] "\t" kv[m]
                }
            }'
}
for ((r = 0; r < rounds; r++)); do
    echo "ab: round $((r + 1))/$rounds" >&2
    if ((r % 2 == 0)); then
        run base "$base_bin"; run head "$head_bin" "${head_env[@]}"
    else
        run head "$head_bin" "${head_env[@]}"; run base "$base_bin"
    fi
done > "$log"

head_name="$(git rev-parse --short HEAD)$(git diff --quiet || echo '+changes')"
if [ -n "$shader_dir" ]; then
    echo "A/B: base $head_name (built-in shaders) vs head ENGINE_SHADER_PATH=$shader_dir, lpv_scenes ${args[*]}"
else
    echo "A/B: base ${base_sha:0:12} ($base_ref) vs head $head_name, lpv_scenes ${args[*]}"
fi
echo "$rounds rounds x $((frames - 2)) measured frames per side, alternating; median GPU ms per node"
awk -F '\t' '
    { v[$1 "|" $2] = v[$1 "|" $2] " " $3; if (!($2 in seen)) { seen[$2] = 1; order[++k] = $2 } }
    function median(list,   a, n, i, j, t) {
        n = split(list, a, " ")
        for (i = 2; i <= n; i++) { t = a[i]; j = i - 1; while (j > 0 && a[j] + 0 > t + 0) { a[j + 1] = a[j]; j-- } a[j + 1] = t }
        if (n == 0) return ""
        return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
    }
    END {
        printf "%-34s %10s %10s %8s\n", "node", "base", "head", "ratio"
        for (i = 1; i <= k; i++) {
            name = order[i]; b = median(v["base|" name]); h = median(v["head|" name])
            if (b == "" || h == "") { printf "%-34s %10s %10s %8s\n", name, (b == "" ? "-" : sprintf("%.2f", b)), (h == "" ? "-" : sprintf("%.2f", h)), "-"; continue }
            printf "%-34s %10.2f %10.2f %8.3f\n", name, b, h, (b > 0 ? h / b : 0)
        }
    }' "$log"
echo "raw samples: $log"

#!/usr/bin/env bash
# Cairn benchmarks: whole-process timing of `cairn optimize` on the shared benchmark graphs and on
# synthetic spheres, the incremental replay and the Google Benchmark micro-benchmarks; then
# bench/make_report.py writes BUILD_DIR/bench-results/results.md and docs/benchmarks.md.
#
#   bench/run_benchmarks.sh BUILD_DIR [--repeats N] [--quick] [--no-report]
#
#   --repeats N   runs per file (default 5; the 100k-pose sphere gets min(N, 3)); median/min/max
#   --quick       1 repeat, no 100k sphere, small incremental replays, short micro-benchmarks
#   --no-report   leave docs/benchmarks.md alone (results still go to BUILD_DIR/bench-results)
#
# Shared data: $CAIRN_SHARED_DATASETS, else <repo>/../shared/datasets; the file benchmarks are
# skipped with a message when absent (the synthetic ones still run). Peak memory is the maximum
# resident set size of the whole process from /usr/bin/time (GNU time), when installed.
# Progress goes to stderr.
set -euo pipefail

usage() {
  echo "usage: bench/run_benchmarks.sh BUILD_DIR [--repeats N] [--quick] [--no-report]" >&2
  exit 2
}

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[[ $# -ge 1 ]] || usage
build="$(cd "$1" && pwd)" || usage
shift
repeats=5
quick=0
report=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeats) [[ $# -ge 2 ]] || usage; repeats="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --no-report) report=0; shift ;;
    *) usage ;;
  esac
done
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || usage
if (( quick )); then repeats=1; fi

cairn="$build/services/cairn"
replay="$build/bench/cairn_incremental_replay_bench"
micro="$build/bench/cairn_optimizer_micro_bench"
for exe in "$cairn" "$replay" "$micro"; do
  [[ -x "$exe" ]] || { echo "run_benchmarks: $exe not built (cmake --build $build)" >&2; exit 1; }
done

datasets="${CAIRN_SHARED_DATASETS:-$here/../shared/datasets}"
posegraph="$datasets/posegraph"
have_data=1
if [[ ! -d "$posegraph" ]]; then
  echo "run_benchmarks: $posegraph not found: skipping the shared benchmark files" >&2
  have_data=0
fi

gnu_time=""
if [[ -x /usr/bin/time ]] && /usr/bin/time -f %M -o /dev/null true 2>/dev/null; then
  gnu_time=/usr/bin/time
else
  echo "run_benchmarks: GNU time (/usr/bin/time) not found: peak memory is not recorded" >&2
fi

out="$build/bench-results"
rm -rf "$out"
mkdir -p "$out/raw" "$out/synthetic" "$out/logs"
runs="$out/runs.csv"
echo "suite,name,file,objective,repeat,wall_seconds,peak_rss_kb,exit_code,json" >"$runs"
echo "$repeats" >"$out/repeats.txt"
echo "bench/run_benchmarks.sh $(basename "$build") --repeats $repeats$( ((quick)) && echo ' --quick')" \
  >"$out/command.txt"

date '+%Y-%m-%d %H:%M %Z' >"$out/started.txt"
load_start="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"

# Wall times come from bash 5's EPOCHREALTIME (microseconds, read without a fork): `date +%s%N`
# in command substitutions before and after a run added ~9 ms to every wall time (measured on
# intel: 39 ms with them, 30 ms without).

# run_optimize SUITE NAME FILE OBJECTIVE REPEATS: time `cairn optimize` REPEATS times.
run_optimize() {
  local suite="$1" name="$2" file="$3" objective="$4" n="$5"
  local extra=()
  [[ "$objective" == default ]] || extra=(--objective "$objective")
  # Peak memory from one more run under GNU time (also a warm-up), the wall times from bare runs:
  # the wrapper's own fork and exec added ~4 ms, a tenth of a small 2D file's whole process.
  local rss=""
  if [[ -n "$gnu_time" ]]; then
    local tfile="$out/raw/${suite}__${name}__${objective}.time"
    "$gnu_time" -f %M -o "$tfile" "$cairn" optimize "$file" -q "${extra[@]}" >/dev/null 2>&1 || true
    [[ -s "$tfile" ]] && rss="$(tail -n 1 "$tfile")"
  fi
  local r
  for ((r = 1; r <= n; r++)); do
    local tag="${suite}__${name}__${objective}__r${r}"
    local json="$out/raw/$tag.json" log="$out/logs/$tag.log"
    local start end rc=0
    start="${EPOCHREALTIME/./}"
    "$cairn" optimize "$file" -q --stats-json "$json" "${extra[@]}" >"$log" 2>&1 || rc=$?
    end="${EPOCHREALTIME/./}"
    local wall
    wall="$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.4f", (b - a) / 1e6 }')"
    echo "$suite,$name,$file,$objective,$r,$wall,$rss,$rc,$json" >>"$runs"
    if ((rc != 0)); then
      echo "  $suite $name ($objective) run $r: FAILED (exit $rc), see $log" >&2
    else
      echo "  $suite $name ($objective) run $r/$n: ${wall} s, ${rss:-?} kB" >&2
    fi
  done
}

table_names=(3d/sphere2500 3d/torus3D 3d/parking-garage 3d/cubicle 2d/input_M3500_g2o 2d/intel)
sesync_names=(3d/sphere2500 3d/torus3D 3d/parking-garage 3d/cubicle 2d/intel 2d/CSAIL 2d/manhattan)

if ((have_data)); then
  echo "== shared benchmark files, default settings (median of $repeats)" >&2
  for file in "$posegraph"/3d/*.g2o "$posegraph"/2d/*.g2o; do
    [[ -f "$file" ]] || continue
    name="$(basename "$(dirname "$file")")/$(basename "$file" .g2o)"
    run_optimize files "${name//\//_}" "$file" default "$repeats"
  done
  echo "== the six comparison files with --objective g2o (g2o's chi2)" >&2
  for name in "${table_names[@]}"; do
    file="$posegraph/$name.g2o"
    [[ -f "$file" ]] && run_optimize files "${name//\//_}" "$file" g2o "$repeats"
  done
  echo "== --objective se-sync (SE-Sync's F, compare with its certified f*)" >&2
  for name in "${sesync_names[@]}"; do
    file="$posegraph/$name.g2o"
    [[ -f "$file" ]] && run_optimize files "${name//\//_}" "$file" se-sync "$repeats"
  done
  # Ceres' full report (per-stage times) for the discussion.
  for name in 3d/torus3D 3d/cubicle 3d/sphere2500; do
    file="$posegraph/$name.g2o"
    [[ -f "$file" ]] && "$cairn" optimize "$file" -q -v >"$out/ceres_report_${name//\//_}.txt" 2>&1 || true
  done
fi

echo "== synthetic graphs (cairn graph-sim, default noise, seed 1)" >&2
synthetic=("sphere 1000" "sphere 10000" "sphere 100000" "grid 10000" "manhattan 10000")
for spec in "${synthetic[@]}"; do
  read -r kind poses <<<"$spec"
  n="$repeats"
  if ((poses >= 100000)); then
    ((quick)) && continue
    ((n > 3)) && n=3
  fi
  file="$out/synthetic/${kind}_${poses}.g2o"
  "$cairn" graph-sim --kind "$kind" --poses "$poses" -o "$file" >/dev/null 2>"$out/logs/graph-sim_${kind}_${poses}.log"
  run_optimize synthetic "${kind}_${poses}" "$file" default "$n"
done

echo "== incremental replay" >&2
replays=()
if ((quick)); then
  replays+=("synthetic_sphere_1000_every100|--synthetic 1000 --full-every 100")
  replays+=("synthetic_sphere_500_onloop|--synthetic 500 --full-on-loop")
else
  if ((have_data)); then
    replays+=("sphere2500_every100|$posegraph/3d/sphere2500.g2o --full-every 100")
    replays+=("torus3D_every100|$posegraph/3d/torus3D.g2o --full-every 100")
    replays+=("intel_every100|$posegraph/2d/intel.g2o --full-every 100")
    replays+=("intel_onloop|$posegraph/2d/intel.g2o --full-on-loop")
  fi
  replays+=("synthetic_sphere_5000_every100|--synthetic 5000 --full-every 100")
  replays+=("synthetic_sphere_1000_onloop|--synthetic 1000 --full-on-loop")
fi
for spec in "${replays[@]}"; do
  label="${spec%%|*}"
  read -r -a replay_args <<<"${spec#*|}"
  echo "  $label" >&2
  rc=0
  if [[ -n "$gnu_time" ]]; then
    "$gnu_time" -f %M -o "$out/raw/incremental_$label.time" "$replay" "${replay_args[@]}" \
      --csv "$out/raw/incremental_$label.csv" >"$out/incremental_$label.md" 2>"$out/logs/incremental_$label.log" || rc=$?
  else
    "$replay" "${replay_args[@]}" --csv "$out/raw/incremental_$label.csv" \
      >"$out/incremental_$label.md" 2>"$out/logs/incremental_$label.log" || rc=$?
  fi
  ((rc == 0)) || echo "  $label: FAILED (exit $rc), see $out/logs/incremental_$label.log" >&2
done

echo "== micro-benchmarks (Google Benchmark)" >&2
micro_args=(--benchmark_out="$out/raw/micro.json" --benchmark_out_format=json)
((quick)) && micro_args+=(--benchmark_min_time=0.05)
CAIRN_SHARED_DATASETS="$datasets" "$micro" "${micro_args[@]}" >"$out/logs/micro.txt" 2>&1 ||
  echo "  micro-benchmarks FAILED, see $out/logs/micro.txt" >&2

echo "== frontend frame rates (Google Benchmark)" >&2
frontend_bench="$build/bench/cairn_frontend_bench"
if [[ -x "$frontend_bench" ]]; then
  "$frontend_bench" --benchmark_out="$out/raw/frontend.json" --benchmark_out_format=json \
    >"$out/logs/frontend.txt" 2>&1 || echo "  frontend benchmarks FAILED, see $out/logs/frontend.txt" >&2
fi

echo "== visual odometry: fr1/xyz and fr1/rpy against OpenCV, synthetic drift and recall" >&2
odometry_bench="$build/bench/cairn_odometry_bench"
cairn_heap_tunables="glibc.malloc.hugetlb=1:glibc.malloc.trim_threshold=1073741824:glibc.malloc.mmap_threshold=33554432"
if [[ -x "$odometry_bench" ]]; then
  odometry_frames=300
  ((quick)) && odometry_frames=60
  # The heap settings the cairn programs make for themselves (docs/process_tuning.md), here
  # through glibc's tunables, for every method measured (Cairn's and OpenCV's alike).
  GLIBC_TUNABLES="$cairn_heap_tunables" \
  "$odometry_bench" "$datasets/rgbd/tum_fr1_xyz_first37" "$datasets/rgbd/tum_fr1_rpy_first200" --repeats "$repeats" --synthetic "$odometry_frames" \
    >"$out/raw/odometry.jsonl" 2>"$out/logs/odometry.txt" ||
    echo "  odometry benchmark FAILED, see $out/logs/odometry.txt" >&2
fi

echo "== registration accuracy by baseline on the real frames (cairn_registration_bench)" >&2
registration_bench="$build/bench/cairn_registration_bench"
if [[ -x "$registration_bench" ]]; then
  : >"$out/raw/registration.jsonl"
  for mode in sift orb; do
    "$registration_bench" "$datasets/rgbd/tum_fr1_xyz_first37" "$datasets/rgbd/tum_fr1_rpy_first200" --mode "$mode" \
      >>"$out/raw/registration.jsonl" 2>>"$out/logs/registration.txt" ||
      echo "  registration benchmark ($mode) FAILED, see $out/logs/registration.txt" >&2
  done
fi

echo "== loop closure: faces, bag of words and both on synthetic loops and the real frames" >&2
cairn="$build/services/cairn"
face_bench="$build/bench/cairn_face_bench"
if [[ -x "$cairn" ]]; then
  loops="$out/loops"
  mkdir -p "$loops"
  # The bag-of-words vocabularies come from sequences other than the evaluated ones: a second
  # synthetic room (another seed, denser) for the synthetic loops, the other real sequence for
  # each real one.
  printf '{"generator": {"seed": 7, "boxes": 120, "slabs": 20, "debris": 1500}, "texture_contrast": 0.3}\n' >"$loops/train.json"
  printf '{"generator": {"seed": 1}, "texture_contrast": 0.3}\n' >"$loops/room.json"
  loop_frames=450
  ((quick)) && loop_frames=200
  {
    "$cairn" synth --out "$loops/train" --scene "$loops/train.json" --trajectory loop --frames 150 -q &&
      "$cairn" loops vocabulary --tum "$loops/train" -o "$loops/vocabulary_synthetic.yml" &&
      "$cairn" synth --out "$loops/default_loop" --trajectory loop --frames "$loop_frames" --loop-overlap 0.5 -q &&
      "$cairn" synth --out "$loops/room_loop" --scene "$loops/room.json" --trajectory loop --frames "$loop_frames" --loop-overlap 0.5 -q &&
      "$cairn" synth --out "$loops/aliasing_loop" --scene "$here/datasets/synthetic/aliasing.json" --trajectory loop --frames "$loop_frames" --loop-overlap 0.5 -q
  } >>"$out/logs/loops.txt" 2>&1 || echo "  loop-closure sequences FAILED, see $out/logs/loops.txt" >&2
  : >"$out/raw/loops.jsonl"
  for name in default_loop room_loop aliasing_loop; do
    "$cairn" loops eval --tum "$loops/$name" --method faces,bow,both \
      --vocabulary "$loops/vocabulary_synthetic.yml" --json "$loops/$name.json" -q \
      >>"$out/logs/loops.txt" 2>&1 && python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d["sequence"]=sys.argv[2]; print(json.dumps(d))' "$loops/$name.json" "$name" >>"$out/raw/loops.jsonl" ||
      echo "  loops eval ($name) FAILED, see $out/logs/loops.txt" >&2
  done
  if [[ -d "$datasets/rgbd" ]]; then
    for pair in "tum_fr1_xyz_first37 tum_fr1_rpy_first200" "tum_fr1_rpy_first200 tum_fr1_xyz_first37"; do
      read -r evaluated trained <<<"$pair"
      "$cairn" loops vocabulary --tum "$datasets/rgbd/$trained" -o "$loops/vocabulary_$trained.yml" >>"$out/logs/loops.txt" 2>&1 &&
        "$cairn" loops eval --tum "$datasets/rgbd/$evaluated" --method faces,bow,both \
          --vocabulary "$loops/vocabulary_$trained.yml" --json "$loops/$evaluated.json" -q >>"$out/logs/loops.txt" 2>&1 &&
        python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d["sequence"]=sys.argv[2]; print(json.dumps(d))' "$loops/$evaluated.json" "$evaluated" >>"$out/raw/loops.jsonl" ||
        echo "  loops eval ($evaluated) FAILED, see $out/logs/loops.txt" >&2
    done
  fi
  retrieval_bench="$build/bench/cairn_place_retrieval_bench"
  if [[ -x "$retrieval_bench" ]]; then
    "$retrieval_bench" --benchmark_out="$out/raw/retrieval.json" --benchmark_out_format=json \
      >>"$out/logs/loops.txt" 2>&1 || echo "  retrieval benchmark FAILED, see $out/logs/loops.txt" >&2
  fi
  if [[ -x "$face_bench" ]]; then
    # Faces a frame and their purity; the seed's two-visit experiment on the loops (frame 0 and
    # the frame one lap later, which passes the start again).
    : >"$out/raw/faces.jsonl"
    lap=$((loop_frames * 2 / 3))
    for sequence in "$loops/default_loop" "$loops/room_loop"; do
      "$face_bench" "$sequence" --every 10 --visits "0,$lap" >>"$out/raw/faces.jsonl" 2>>"$out/logs/loops.txt" ||
        echo "  face benchmark ($sequence) FAILED, see $out/logs/loops.txt" >&2
    done
    if [[ -d "$datasets/rgbd" ]]; then
      for s in tum_fr1_xyz_first37 tum_fr1_rpy_first200; do
        for space in rgb chroma; do
          "$face_bench" "$datasets/rgbd/$s" --every 5 --colour-space "$space" >>"$out/raw/faces.jsonl" 2>>"$out/logs/loops.txt" ||
            echo "  face benchmark ($s) FAILED, see $out/logs/loops.txt" >&2
        done
      done
    fi
  fi
fi

echo "$load_start at the start, $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?') at the end" >"$out/loadavg.txt"

report_args=(--results "$out")
((report)) && report_args+=(--output "$here/docs/benchmarks.md")
python3 "$here/bench/make_report.py" "${report_args[@]}"
echo "results: $out/results.md$( ((report)) && echo " and docs/benchmarks.md")" >&2

#!/usr/bin/env bash
# The self-gravity checks quoted in the README beside the committed products (not products
# themselves): the paper-box onset survey, the rho = 450 wakes with seed 2 and with other
# v_c/v_B. Every run is `ringsim selfgravity` with the laptop config's settings (tau 1.4 or
# as given, r rho = 450 kg m^-2, 10 x 4 lambda_cr, relax 5, 100 frames per orbit, one
# thread), then `ringsim onset`; the wake runs take a snapshot every orbit and are analysed
# by workflow/scripts/wake_history.py. Runs resume from their checkpoints when restarted.
#
#   bash scripts/selfgravity-checks.sh [--print] [onset] [wakes] [boxes] [energy]
#
#   onset   rho = 225: tau 1.0, 1.1 (seeds 1, 2), 1.2, 1.6 at v_c/v_B = 1; tau 1.2, 1.4 at
#           v_c/v_B = 2; tau 1.4 at v_c/v_B = 5 (50 orbits; 2-3 min each on a 2026 core)
#   wakes   rho = 450: seed 2 (50 orbits), v_c/v_B = 0.5, 2, 4 (40 orbits; 10-18 min each);
#           v_c/v_B = 0.5 and 4 with the vertical gravity only (20 orbits, 4 min each)
#   boxes   rho = 450 in other boxes than the paper's 10 x 4 lambda_cr (40 orbits, seed 1,
#           snapshots): 5 x 8 (same N, azimuthally twice as long, so twice as many wake
#           pitches allowed) and 5 x 4 (half the paper's box: the radial size alone)
#   energy  the energy budget's shares (gravity, shear) at rho = 225 and 450 with full gravity
#           and at 450 with the vertical gravity only (15 orbits, seed 1; 2-6 min each)
#   --print only print the commands
#
# Output: results/checks/ (runs, onset analyses, wake histories as CSV and PNG).
set -euo pipefail
cd "$(dirname "$0")/.."
PRINT=0
WHICH=()
for arg in "$@"; do
  case "$arg" in
    --print) PRINT=1 ;;
    onset | wakes | boxes | energy) WHICH+=("$arg") ;;
    -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "unknown argument: $arg (see --help)" >&2; exit 2 ;;
  esac
done
[ ${#WHICH[@]} -gt 0 ] || WHICH=(onset wakes boxes energy)
PY=${PYTHON:-.venv/bin/python}
OUT=results/checks
COMMON="--r-rho 450 --relax 5 --frames-per-orbit 100 --threads 1 --law bridges"

run() {  # run RHO TAU VC SEED ORBITS SNAPSHOTS NAME [GRAVITY [LX LY]] (box in lambda_cr)
  local rho=$1 tau=$2 vc=$3 seed=$4 orbits=$5 snaps=$6 name=$7 gravity=${8:-full}
  local lx=${9:-10} ly=${10:-4}
  local file="$OUT/$name.nc"
  local cmd="$PY -m ringsim selfgravity --rho $rho --tau $tau --vc-ratio $vc --seed $seed --orbits $orbits --gravity $gravity --lx-lambda $lx --ly-lambda $ly $COMMON"
  [ "$snaps" = 0 ] || cmd="$cmd --snapshots $snaps"
  cmd="$cmd --progress 120 --out $file"
  if [ "$PRINT" = 1 ]; then
    echo "$cmd"
    return
  fi
  mkdir -p "$OUT"
  [ -e "$file" ] || NUMBA_NUM_THREADS=1 $cmd
  "$PY" -m ringsim onset "$file" --out "$OUT/${name}_onset.nc"
  if [ "$snaps" != 0 ]; then
    "$PY" workflow/scripts/wake_history.py --config "scripts/selfgravity-checks.sh" \
      --label "$name (a check, not a product)" --paper-quality \
      --csv "$OUT/${name}_wakes.csv" --out "$OUT/${name}_wakes.png" "$file"
  fi
}

for group in "${WHICH[@]}"; do
  if [ "$group" = onset ]; then
    for spec in "1.0 1.0 1" "1.1 1.0 1" "1.1 1.0 2" "1.2 1.0 1" "1.6 1.0 1" \
                "1.2 2.0 1" "1.4 2.0 1" "1.4 5.0 1"; do
      set -- $spec
      run 225 "$1" "$2" "$3" 50 0 "onset_rho225_tau$1_vc$2_seed$3"
    done
  elif [ "$group" = energy ]; then
    for spec in "225 full" "450 full" "450 vertical"; do
      set -- $spec
      run "$1" 1.4 1.0 1 15 0 "energy_rho$1_$2_seed1" "$2"
    done
  elif [ "$group" = boxes ]; then
    for box in "5 8" "5 4"; do
      set -- $box
      run 450 1.4 1.0 1 40 1 "wakes_rho450_box$1x$2_seed1" full "$1" "$2"
    done
  else
    run 450 1.4 1.0 2 50 1 "wakes_rho450_vc1.0_seed2"
    for vc in 0.5 2.0 4.0; do
      run 450 1.4 "$vc" 1 40 1 "wakes_rho450_vc${vc}_seed1"
    done
    # the same layer with the vertical gravity only (no wakes): how v_c sets Q_T there
    for vc in 0.5 4.0; do
      run 450 1.4 "$vc" 1 20 0 "vertical_rho450_vc${vc}_seed1" vertical
    done
  fi
done

#!/usr/bin/env bash
# Makes the states of the DEM comparison's windows in DIR (tests/dem/peers/README.md): the
# initial state of each case (early), and from a LAMMPS settling run of it, a settling bed (mid)
# and a settled one (late), with the inputs and model files beside them, as
# tests/dem/peer_compare.sh DIR ... expects.
#
#   tests/dem/peers/make_windows.sh DIR [cases="M B"] [procs=2]
#
# Case M: 80,000 settling steps, mid = step 30,000, late = the last. Case B: 20,000 steps,
# mid = step 10,000, late = the last (LAMMPS's `neighbor multi`). SETTLE_M, MID_M, SETTLE_B,
# MID_B in the environment change these (for a quick check). Needs lmp (apt-get install lammps;
# mpirun for procs > 1) and Python 3; about 10 minutes for M and 15 for B on two cores.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=${1:?usage: make_windows.sh DIR [cases] [procs]}
cases=${2:-M B}
procs=${3:-2}
settle_M=${SETTLE_M:-80000}; mid_M=${MID_M:-30000}
settle_B=${SETTLE_B:-20000}; mid_B=${MID_B:-10000}
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
mkdir -p "$dir"
cd "$dir"
cp "$here/in.lammps" "$here/in.liggghts" .
"$py" "$here/make_states.py" models --out .

lmp_run() {  # lmp_run LOG ARGS...: LAMMPS on $procs processes
  local log=$1; shift
  if [ "$procs" -gt 1 ]; then
    local root=()
    [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
    mpirun "${root[@]}" -np "$procs" lmp -in in.lammps -log "$log" -screen none "$@"
  else
    lmp -in in.lammps -log "$log" -screen none "$@"
  fi
}

for c in $cases; do
  case $c in
    M) steps=$settle_M; mid=$mid_M; skin=0.005; style=bin ;;
    B) steps=$settle_B; mid=$mid_B; skin=0.001; style=multi ;;
    *) echo "make_windows.sh: unknown case '$c' (M or B)" >&2; exit 2 ;;
  esac
  [ -f "data.$c" ] || "$py" "$here/make_states.py" initial "$c" --out .
  echo "case $c: settling $steps steps (LAMMPS, $procs processes)"
  rm -f "settle_$c.dump"
  lmp_run "settle_$c.log" -var data "data.$c" -var steps "$steps" -var skin "$skin" \
    -var nstyle "$style" -var dump "settle_$c.dump" -var dumpevery "$mid" -var thermo 5000
  "$py" "$here/make_states.py" from-dump "settle_$c.dump" "data.${c}_mid" --step "$mid"
  "$py" "$here/make_states.py" from-dump "settle_$c.dump" "data.${c}_late"
done

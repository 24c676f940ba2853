#!/usr/bin/env bash
# Side-by-side throughput of mgcd's DEM and the peers (LAMMPS, LIGGGHTS from Debian) on the same
# states and model (tests/dem/peers: linear springs k_n = k_t = 1e7 N/m, restitution 0.3,
# mu = 0.5, dt = 1e-5 s), interleaved run by run so that all see the same machine load: the
# rows of docs/performance.md "DEM against LIGGGHTS and LAMMPS".
#
#   tests/dem/peer_compare.sh DIR BENCH [case=M|B] [windows="early mid late"] [reps=1]
#
# DIR: the folder tests/dem/peers/make_windows.sh filled (data.<case>, data.<case>_mid,
# data.<case>_late, the inputs and model files). BENCH: the mgcd_dem_throughput executable.
# Prints CSV: window,code,variant,procs,N,steps,loop_s,Mps_per_s, where particle-steps/s =
# N * steps / loop time (the peers' "Loop time"). LIGGGHTS takes ~2.5 min per B window.
set -euo pipefail
peers=$(cd "$1" && pwd); bench=$(readlink -f "$2"); case=${3:-M}; windows=${4:-early mid late}
reps=${5:-1}
if [ "$case" = M ]; then steps=5000; skin=0.005; else steps=2000; skin=0.001; fi
mpi="mpirun --allow-run-as-root"
cd "$peers"; mkdir -p logs
echo "window,code,variant,procs,N,steps,loop_s,Mps_per_s"
loop() {  # loop <log>: "seconds atoms" from the LAMMPS/LIGGGHTS log
  grep -h "^Loop time" "$1" | tail -1 | sed -E 's/^Loop time of ([^ ]+) on .* with ([0-9]+) atoms.*/\1 \2/'
}
for w in $windows; do
  data=data.$case; [ "$w" != early ] && data=data.${case}_$w
  for r in $(seq 1 "$reps"); do
    for np in 1 2; do
      out=$("$bench" --data "$data" --skin $skin --windows $w:0:$steps --threads $np 2>/dev/null | tail -1)
      IFS=, read -r _ _ n _ sec _ mps _ <<< "$out"
      echo "$w,mgcd,threads,$np,$n,$steps,$sec,$mps"
      run() {  # run <code> <variant> <exe> <in> args...
        local code=$1 variant=$2 exe=$3 in=$4; shift 4
        local log=logs/cmp_${w}_${code}_${variant}_np$np.log
        if [ $np -eq 1 ]; then $exe -in $in -log $log -screen none "$@" > /dev/null
        else $mpi -np $np $exe -in $in -log $log -screen none "$@" > /dev/null; fi
        read -r s atoms <<< "$(loop $log)"
        echo "$w,$code,$variant,$np,$atoms,$steps,$s,$(awk -v n=$atoms -v s=$s -v t=$steps 'BEGIN{printf "%.3f", n*t/s/1e6}')"
      }
      if [ "$case" = M ]; then
        run lammps gran-hooke-history lmp in.lammps -var data $data -var steps $steps -var skin $skin -var model hooke
        run liggghts bin liggghts in.liggghts -var data $data -var steps $steps -var skin $skin -var mat mat_M.liggghts
      else
        run lammps multi lmp in.lammps -var data $data -var steps $steps -var skin $skin -var nstyle multi
        run liggghts bin liggghts in.liggghts -var data $data -var steps $steps -var skin $skin -var mat mat_B.liggghts
      fi
    done
  done
done

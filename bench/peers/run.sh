#!/usr/bin/env bash
# Side by side with the peers (issue 6, item 2): PySPH 1.0b2's 2D taylor_bar and a LAMMPS
# MACHDYN (smd/tlsph) 3D Taylor bar against hugoniot's matched scenarios, on 1 and 2 cores,
# in the same invocation as `hugoniot bench`. See README.md here.
#
#   bench/peers/run.sh [--quick] [--out FILE] [--venv DIR] [--steps-2d N] [--steps-3d N]
#                      [--cores "1 2"] [--no-bench] [--repeat N]
#
#   --quick       run `hugoniot bench --case plate-2d` instead of all three bench cases
#   --no-bench    skip `hugoniot bench` altogether
#   --out FILE    JSON results (default bench/peers/results.json; not committed)
#   --venv DIR    virtual environment for the peers (default bench/peers/.venv)
#   --steps-2d N  steps of 1e-9 s in the 2D bar, both codes (default 10000: 10 us)
#   --steps-3d N  steps of 1e-8 s in the 3D bar, both codes (default 500: 5 us)
#   --cores LIST  core counts (default "1 2")
#   --repeat N    run every timed run N times, ours and the peers' alike, interleaved, and
#                 report the fastest of each (default 1); `hugoniot bench --repeat N` too
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$here/results.json"
venv="$here/.venv"
quick=0
bench=1
steps2d=10000
steps3d=500
cores="1 2"
repeat=1
while [[ $# -gt 0 ]]; do
    case "$1" in
        --quick) quick=1 ;;
        --no-bench) bench=0 ;;
        --out) out="$2"; shift ;;
        --venv) venv="$2"; shift ;;
        --steps-2d) steps2d="$2"; shift ;;
        --steps-3d) steps3d="$2"; shift ;;
        --cores) cores="$2"; shift ;;
        --repeat) repeat="$2"; shift ;;
        -h|--help) sed -n 2,19p "$0"; exit 0 ;;
        *) echo "run.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
    shift
done
[[ "$repeat" =~ ^[1-9][0-9]*$ ]] || { echo "run.sh: --repeat takes a whole number of at least 1, got '$repeat'" >&2; exit 2; }
# The runs of repetition k > 1 carry the suffix _rk (report.py reads them all).
suffix() { if [[ $1 -eq 1 ]]; then echo ""; else echo "_r$1"; fi; }

step=""
trap 'rc=$?; if [[ $rc -ne 0 ]]; then echo "run.sh: FAILED during: ${step:-setup} (exit $rc); see the log named above, if any" >&2; fi' EXIT
say() { echo "== $*" >&2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/hugoniot-peers.XXXXXX")"
say "work directory $work (logs of every run are kept there)"
status="$work/status.txt"   # one line per peer run that could not be measured
: > "$status"

# --- our side -----------------------------------------------------------------------------
step="cargo build --release"
say "$step"
(cd "$root" && cargo build --release --quiet)
hug="$root/target/release/hugoniot"

# --- the peers: PySPH 1.0b2 (sdist, built here) and the LAMMPS wheel with MPICH ------------
step="creating the virtual environment $venv"
if [[ ! -x "$venv/bin/python" ]]; then
    say "$step"
    python3 -m venv "$venv"
fi
py="$venv/bin/python"
pip=("$py" -m pip install --quiet --disable-pip-version-check)
step="pip install of PySPH's build requirements"
say "$step"
# numpy < 2 and Cython 3: PySPH 1.0b2's generated C fails to compile with Cython 0.29
# (PyArrayObject has no member 'data'); cyarray provides the carray .pxd files it cimports.
"${pip[@]}" 'numpy<2' 'cython>=3,<3.2' mako 'compyle>=0.8' setuptools wheel cyarray pytools beaker
step="pip install pysph==1.0b2 (sdist: builds its Cython extensions, about 2-4 minutes the first time)"
say "$step"
if ! "$py" -c 'import pysph, sys; sys.exit(pysph.__version__ != "1.0b2")' 2>/dev/null; then
    "${pip[@]}" --no-build-isolation pysph==1.0b2 > "$work/pysph_install.log" 2>&1 \
        || { tail -30 "$work/pysph_install.log" >&2; exit 1; }
fi
step="pip install lammps==2025.7.22.4.0 mpich"
say "$step"
# The wheel's liblammps links libmpi.so.12 (MPICH ABI); the `mpich` wheel provides it and
# mpirun, and the wheel's `lmp` wrapper puts it on LD_LIBRARY_PATH.
"${pip[@]}" lammps==2025.7.22.4.0 mpich
lmp="$venv/bin/lmp"
mpirun="$venv/bin/mpirun"

# --- hugoniot bench ---------------------------------------------------------------------------
bench_json="$work/bench.json"
if [[ $bench -eq 1 ]]; then
    if [[ $quick -eq 1 ]]; then
        step="hugoniot bench --case plate-2d"
        say "$step"
        "$hug" bench --case plate-2d --repeat "$repeat" --json "$bench_json" | tee "$work/bench.txt"
    else
        step="hugoniot bench (all three cases; impact-3d takes several minutes)"
        say "$step"
        "$hug" bench --repeat "$repeat" --json "$bench_json" | tee "$work/bench.txt"
    fi
fi

# The clock every core gets just before a timed run (`hugoniot bench --clock-only`: a chain
# of dependent additions, one a cycle), one line per run in clock.txt: TAG GHz... A shared
# machine that slows one code's run shows it here; report.py prints the range.
probe() {
    echo "$1 $("$hug" bench --clock-only | sed -n 's/^clock probe: \([0-9. ]*\) GHz.*/\1/p')" >> "$work/clock.txt"
}

# Our matched bar: run_ours 2d|3d END_TIME REPETITION, on each core count.
run_ours() {
    local dim=$1 tf=$2 sfx
    sfx="$(suffix "$3")"
    sed "s/^end = .*/end = $tf/; s/^output_every = .*/output_every = $tf/" "$here/taylor_bar_$dim.toml" > "$work/taylor_bar_$dim.toml"
    for n in $cores; do
        step="hugoniot run taylor_bar_$dim.toml --threads $n (run $3 of $repeat)"
        say "$step"
        probe "hugoniot_${dim}_$n"
        "$hug" run "$work/taylor_bar_$dim.toml" --output "$work/ours_${dim}_$n$sfx" --quiet --threads "$n" --force
    done
}

# --- (a) 2D: PySPH taylor_bar vs bench/peers/taylor_bar_2d.toml -------------------------------
dt2d=1e-9
tf2d="$("$py" -c "print(repr($steps2d * $dt2d))")"
step="preparing PySPH's taylor_bar with S = 1.8"
example="$("$py" -c 'import pysph.examples.solid_mech.taylor_bar as m; print(m.__file__)')"
mkdir -p "$work/pysph"
# The shipped example sets the Mie-Gruneisen slope S = 1800 (1.8 is meant): fix it in a copy.
sed 's/^S = 1800\.0$/S = 1.8/' "$example" > "$work/pysph/taylor_bar_s18.py"
grep -q '^S = 1\.8$' "$work/pysph/taylor_bar_s18.py" || { echo "could not patch S in $example" >&2; exit 1; }
cd "$work/pysph"
step="PySPH code generation and compilation (warm-up runs, not timed)"
say "$step"
"$py" taylor_bar_s18.py --tf 1e-8 --timestep $dt2d --disable-output -d warm_serial > warm_serial.log 2>&1
OMP_NUM_THREADS=2 "$py" taylor_bar_s18.py --openmp --tf 1e-8 --timestep $dt2d --disable-output -d warm_omp > warm_omp.log 2>&1 \
    || echo "pysph 2: the OpenMP warm-up failed (warm_omp.log)" >> "$status"
for k in $(seq 1 "$repeat"); do
    sfx="$(suffix "$k")"
    cd "$work/pysph"
    for n in $cores; do
        step="PySPH taylor_bar, $n core(s), $steps2d steps (run $k of $repeat)"
        say "$step"
        probe "pysph_$n"
        if [[ $n -eq 1 ]]; then
            "$py" taylor_bar_s18.py --tf "$tf2d" --timestep $dt2d --disable-output -d "run_1$sfx" > "pysph_1$sfx.log" 2>&1
        else
            # PySPH parallelises its generated loops with OpenMP (--openmp).
            OMP_NUM_THREADS=$n "$py" taylor_bar_s18.py --openmp --tf "$tf2d" --timestep $dt2d --disable-output -d "run_$n$sfx" > "pysph_$n$sfx.log" 2>&1 \
                || echo "pysph $n: the run failed (see $work/pysph/pysph_$n$sfx.log)" >> "$status"
        fi
    done
    cd "$root"
    run_ours 2d "$tf2d" "$k"
done

# --- (b) 3D: LAMMPS smd/tlsph vs bench/peers/taylor_bar_3d.toml -------------------------------
dt3d=1e-8
tf3d="$("$py" -c "print(repr($steps3d * $dt3d))")"
mkdir -p "$work/lammps"
for k in $(seq 1 "$repeat"); do
    sfx="$(suffix "$k")"
    cd "$work/lammps"
    for n in $cores; do
        step="LAMMPS smd/tlsph Taylor bar, $n core(s), $steps3d steps (run $k of $repeat)"
        say "$step"
        probe "lammps_$n"
        if [[ $n -eq 1 ]]; then
            "$lmp" -in "$here/taylor_bar_3d.lmp" -var nsteps "$steps3d" -var dt $dt3d -log "log_1$sfx.lammps" -screen none
        else
            # No /omp variants of the smd styles: more cores means MPI ranks.
            "$mpirun" -np "$n" "$lmp" -in "$here/taylor_bar_3d.lmp" -var nsteps "$steps3d" -var dt $dt3d -log "log_$n$sfx.lammps" -screen none \
                || echo "lammps $n: mpirun -np $n failed (see $work/lammps/log_$n$sfx.lammps)" >> "$status"
        fi
    done
    cd "$root"
    run_ours 3d "$tf3d" "$k"
done

# --- the table ------------------------------------------------------------------------------
step="report"
"$py" "$here/report.py" --work "$work" --out "$out" --cores "$cores" --repeat "$repeat" \
    --steps-2d "$steps2d" --dt-2d $dt2d --bench-json "$bench_json"
step=""

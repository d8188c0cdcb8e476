#!/usr/bin/env bash
# A one-node SLURM on localhost, and the workflow run through it.
#
#   sudo bash scripts/slurm-local.sh [CONFIG [TARGET ...]]
#       (default: config/slurm-test.yaml results/figures/table1.csv)
#
# 1. installs what is missing: Debian's slurm-wlm, slurmdbd, munge, mariadb-server
#    (apt-get) and the project's [cluster] extra (snakemake-executor-plugin-slurm) into
#    .venv (created by scripts/setup.sh if absent);
# 2. starts, as root and all in a scratch folder (RINGSIM_SLURM_SCRATCH, default a new
#    /tmp/ringsim-slurm.XXXXXX): munged (unless one runs), MariaDB (127.0.0.1, own port), slurmdbd
#    (accounting: the executor reads job states through sacct), slurmctld and slurmd with
#    configs written to /etc/slurm (srun inside a job reads only /etc/slurm/slurm.conf);
#    adds the cluster, an account and root to it (sacctmgr);
#    for config/slurm-test.yaml, times its heat run here and sizes it to last about
#    RINGSIM_SLURM_HEAT_S seconds (default 140; it must outlast the 1-minute limit);
# 3. runs CONFIG's TARGETs through `--profile workflow/profiles/slurm` (--executor slurm)
#    and, at the same time, through the local executor in another folder;
# 4. checks that the tables of the two runs are equal (the same seeds give bit-identical
#    runs; provenance comment lines may differ) and, for config/slurm-test.yaml, that the
#    heat run reached its 1-minute limit (sacct state TIMEOUT: SIGTERM, checkpoint), and
#    that its retry (10 min) resumed from the checkpoint and finished;
# 5. stops everything it started, by pid, and removes the files it wrote to /etc/slurm
#    (trap on exit); the scratch folder stays when RINGSIM_SLURM_KEEP=1, or on failure.
# Exit status 0 only if every check passed. Ports: 16817-16819 (SLURM), 13306 (MariaDB).
set -euo pipefail
# the SLURM daemons, munged, mariadbd and runuser live in the sbin folders, which a
# non-login shell (or a CI runner) may leave out of PATH
export PATH="$PATH:/usr/local/sbin:/usr/sbin:/sbin"
cd "$(dirname "$0")/.."
REPO=$(pwd)
CONFIG=${1:-config/slurm-test.yaml}
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(results/figures/table1.csv)
START=$(date +%s)

say() { echo "[slurm-local $(($(date +%s) - START))s] $*"; }
die() { echo "[slurm-local] ERROR: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "must run as root (it installs packages and starts the daemons)"
MARK="# written by ringsim scripts/slurm-local.sh"
for f in slurm.conf slurmdbd.conf; do
  if [ -e "/etc/slurm/$f" ] && ! head -1 "/etc/slurm/$f" | grep -qF "$MARK"; then
    die "/etc/slurm/$f exists and was not written by this script: not touching a real SLURM"
  fi
done

# ------------------------------------------------------------------ packages
PACKAGES=(slurm-wlm slurmdbd munge mariadb-server)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]} (apt-get)"
  apt-get update -qq
  # the packages' scripts start no daemon (this script starts its own)
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d && chmod 755 /usr/sbin/policy-rc.d
    POLICY_WRITTEN=1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" > /dev/null
  [ "${POLICY_WRITTEN:-0}" = 1 ] && rm -f /usr/sbin/policy-rc.d
fi
[ -x .venv/bin/python ] || bash scripts/setup.sh
PY=$REPO/.venv/bin/python
if ! "$PY" -c "import snakemake_executor_plugin_slurm" 2>/dev/null; then
  say "installing the [cluster] extra into .venv"
  "$PY" -m pip install --quiet -e ".[cluster]"
fi
SNAKEMAKE=("$PY" -m snakemake)

# ------------------------------------------------------------------ scratch, clean-up
SCRATCH=${RINGSIM_SLURM_SCRATCH:-$(mktemp -d /tmp/ringsim-slurm.XXXXXX)}
mkdir -p "$SCRATCH"/{munge,mysql,slurm/state,slurm/spool,log,slurm-run,local-run}
chmod 755 "$SCRATCH"
PIDS=()          # daemons started here, stopped in reverse order
ETC_WRITTEN=()   # files written to /etc/slurm
OK=0

cleanup() {
  local rc=$?
  set +e
  if [[ " ${ETC_WRITTEN[*]} " == *" /etc/slurm/slurm.conf "* ]]; then
    scancel --full $(squeue -h -o %i 2>/dev/null) 2>/dev/null  # jobs of this cluster only
  fi
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    kill "${PIDS[i]}" 2>/dev/null
  done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$pid" 2>/dev/null
  done
  for f in "${ETC_WRITTEN[@]}"; do rm -f "$f"; done
  if [ "$OK" = 1 ] && [ "${RINGSIM_SLURM_KEEP:-0}" != 1 ] && [ -z "${RINGSIM_SLURM_SCRATCH:-}" ]; then
    rm -rf "$SCRATCH"
  else
    echo "[slurm-local] scratch folder kept: $SCRATCH (daemon logs in $SCRATCH/log)" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local t=$1 what=$2
  shift 2
  for _ in $(seq $((t * 2))); do
    "$@" > /dev/null 2>&1 && return 0
    sleep 0.5
  done
  die "$what did not come up in ${t}s (logs: $SCRATCH/log)"
}

HOST=$(hostname -s)
NCPU=$(nproc)
MEM_MB=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024))
CLUSTER=ringsimlocal
ACCOUNT=ringsim
PARTITION=ringsim
DBPASS=$(head -c 12 /dev/urandom | od -An -tx1 | tr -d ' \n')

# ------------------------------------------------------------------ munge
# SLURM's clients reach munged through its default socket (/run/munge): a munged that
# already answers there is used as it is, otherwise one is started (and stopped later)
if munge -n 2>/dev/null | unmunge > /dev/null 2>&1; then
  say "using the munged already running"
else
  [ -s /etc/munge/munge.key ] || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  chmod 755 /run/munge
  chown munge:munge "$SCRATCH/munge"
  rm -f /run/munge/munged.pid
  runuser -u munge -- /usr/sbin/munged --log-file="$SCRATCH/munge/munged.log"
  wait_for 10 munged test -s /run/munge/munged.pid
  PIDS+=("$(cat /run/munge/munged.pid)")
  munge -n | unmunge > /dev/null || die "munge credential test failed"
  say "munged up (pid ${PIDS[-1]})"
fi

# ------------------------------------------------------------------ MariaDB
DB=$SCRATCH/mysql
mariadb-install-db --user=root --datadir="$DB/data" --skip-test-db \
  --auth-root-authentication-method=socket > "$SCRATCH/log/mariadb-install.log" 2>&1 \
  || die "mariadb-install-db failed (see $SCRATCH/log/mariadb-install.log)"
mariadbd --no-defaults --user=root --datadir="$DB/data" --socket="$DB/mysqld.sock" \
  --port=13306 --bind-address=127.0.0.1 --pid-file="$DB/mysqld.pid" \
  --log-error="$SCRATCH/log/mariadb.log" --innodb-buffer-pool-size=64M \
  --skip-name-resolve > "$SCRATCH/log/mariadb.out" 2>&1 &
PIDS+=($!)
wait_for 60 MariaDB mariadb-admin --no-defaults --socket="$DB/mysqld.sock" -u root ping
mariadb --no-defaults --socket="$DB/mysqld.sock" -u root <<SQL
CREATE DATABASE slurm_acct_db;
CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$DBPASS';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
SQL
say "MariaDB up (pid ${PIDS[-1]})"

# ------------------------------------------------------------------ SLURM configs
mkdir -p /etc/slurm
cat > /etc/slurm/slurmdbd.conf <<EOF
$MARK (removed when it stops)
AuthType=auth/munge
DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort=16819
SlurmUser=root
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=13306
StorageUser=slurm
StoragePass=$DBPASS
StorageLoc=slurm_acct_db
LogFile=$SCRATCH/log/slurmdbd.log
PidFile=$SCRATCH/slurm/slurmdbd.pid
EOF
chmod 600 /etc/slurm/slurmdbd.conf
ETC_WRITTEN+=(/etc/slurm/slurmdbd.conf)
cat > /etc/slurm/slurm.conf <<EOF
$MARK (removed when it stops)
ClusterName=$CLUSTER
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$SCRATCH/slurm/state
SlurmdSpoolDir=$SCRATCH/slurm/spool
SlurmctldPidFile=$SCRATCH/slurm/slurmctld.pid
SlurmdPidFile=$SCRATCH/slurm/slurmd.pid
SlurmctldLogFile=$SCRATCH/log/slurmctld.log
SlurmdLogFile=$SCRATCH/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=16819
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=10
JobCompType=jobcomp/none
ReturnToService=2
# the time limit: SIGTERM to every process of the job, SIGKILL KillWait seconds later
KillWait=30
OverTimeLimit=0
MinJobAge=600
SchedulerParameters=sched_interval=2
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$NCPU RealMemory=$MEM_MB State=UNKNOWN
PartitionName=$PARTITION Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
ETC_WRITTEN+=(/etc/slurm/slurm.conf)

# ------------------------------------------------------------------ SLURM daemons
slurmdbd -D > "$SCRATCH/log/slurmdbd.out" 2>&1 &
PIDS+=($!)
wait_for 60 slurmdbd sacctmgr -n list cluster
sacctmgr -i add cluster "$CLUSTER" > /dev/null
sacctmgr -i add account "$ACCOUNT" cluster="$CLUSTER" > /dev/null
sacctmgr -i add user root account="$ACCOUNT" cluster="$CLUSTER" > /dev/null
say "slurmdbd up (pid ${PIDS[-1]}); cluster $CLUSTER, account $ACCOUNT"
slurmctld -D -i > "$SCRATCH/log/slurmctld.out" 2>&1 &
PIDS+=($!)
wait_for 60 slurmctld scontrol ping
slurmd -D > "$SCRATCH/log/slurmd.out" 2>&1 &
PIDS+=($!)
wait_for 60 "slurmd (node idle)" bash -c "sinfo -h -N -o %T | grep -qx idle"
say "slurmctld and slurmd up; $(sinfo -h -o '%P %D nodes, %c CPUs, %T')"
wait_for 60 "sacct" sacct -n -X

# ------------------------------------------------------------------ the two runs
export RINGSIM_SLURM_ACCOUNT=$ACCOUNT RINGSIM_SLURM_PARTITION=$PARTITION NUMBA_NUM_THREADS=1
SLURM_RUN=$SCRATCH/slurm-run
LOCAL_RUN=$SCRATCH/local-run
RUN_CONFIG=$REPO/$CONFIG
if [ "$(basename "$CONFIG")" = slurm-test.yaml ]; then
  # The SIGTERM test needs a heat run that outlasts its 1-minute limit (slurmctld stops it
  # 60-90 s after it starts) on any machine, but no longer than that: a fixed orbit count
  # is too short on a fast machine (it finishes, or is stopped while writing its result)
  # and needlessly long on a slow one. So time this machine: the same heat run for 1 and
  # for CALIB orbits (the difference is the run without the start-up), and give both runs
  # the orbit count that lasts HEAT_S seconds here, in a copy of the config.
  HEAT_S=${RINGSIM_SLURM_HEAT_S:-140}
  CALIB=400
  heat_wall() {  # heat_wall ORBITS: wall seconds of the test's heat run for ORBITS orbits
    local t0 t1
    t0=$(date +%s.%N)
    "$PY" -m ringsim heat --omegaz 3.6 --tau 1.0 --n 300 --vc-ratio 1.0 --seed 1 --relax 2 \
      --orbits "$1" --vc-amplitude 0.2 --block-orbits 1 --out "$SCRATCH/calibrate.nc" \
      > "$SCRATCH/log/calibrate.log" 2>&1 || die "the calibration heat run failed ($SCRATCH/log/calibrate.log)"
    t1=$(date +%s.%N)
    rm -f "$SCRATCH/calibrate.nc"
    echo "$t0 $t1" | awk '{print $2 - $1}'
  }
  heat_wall 1 > /dev/null   # loads (or compiles) the kernels first
  w1=$(heat_wall 1) && wn=$(heat_wall "$CALIB") \
    || die "the calibration heat run failed ($SCRATCH/log/calibrate.log)"
  ORBITS=$(awk -v a="$w1" -v b="$wn" -v c="$CALIB" -v t="$HEAT_S" \
    'BEGIN { r = (b - a) / (c - 1); if (r <= 0) r = b / c; n = int(t / r / 100 + 1) * 100; print (n < 1000 ? 1000 : n) }')
  RUN_CONFIG=$SCRATCH/slurm-test.yaml
  sed -E "s/(heat: \{relax: 2, orbits: )[0-9]+/\1$ORBITS/" "$REPO/$CONFIG" > "$RUN_CONFIG"
  grep -q "orbits: $ORBITS," "$RUN_CONFIG" || die "could not set the heat run's orbits in $RUN_CONFIG"
  say "heat run: $ORBITS orbits (about ${HEAT_S} s here: $CALIB orbits took ${wn} s, 1 orbit ${w1} s)"
fi
common=(--snakefile "$REPO/Snakefile" --configfile "$RUN_CONFIG")
say "local run of $CONFIG (background, --cores 1) in $LOCAL_RUN"
"${SNAKEMAKE[@]}" "${common[@]}" --directory "$LOCAL_RUN" --cores 1 "${TARGETS[@]}" \
  > "$SCRATCH/log/local-run.log" 2>&1 &
LOCAL_PID=$!
PIDS+=("$LOCAL_PID")
say "SLURM run of $CONFIG (--profile workflow/profiles/slurm) in $SLURM_RUN"
t0=$(date +%s)
set +e
"${SNAKEMAKE[@]}" "${common[@]}" --directory "$SLURM_RUN" \
  --profile "$REPO/workflow/profiles/slurm" --jobs 4 --latency-wait 10 \
  --retries 3 --slurm-init-seconds-before-status-checks 5 --slurm-logdir "$SLURM_RUN/slurm_logs" \
  "${TARGETS[@]}" > "$SCRATCH/log/slurm-run.log" 2>&1
rc=$?
set -e
SLURM_S=$(($(date +%s) - t0))
if [ $rc -ne 0 ]; then
  tail -40 "$SCRATCH/log/slurm-run.log" >&2
  die "the SLURM run failed (exit $rc); log $SCRATCH/log/slurm-run.log"
fi
say "SLURM run finished in ${SLURM_S}s"
wait "$LOCAL_PID" || { tail -30 "$SCRATCH/log/local-run.log" >&2; die "the local run failed"; }
say "local run finished"
sacct -X -n -P -o JobID,JobName,State,Elapsed,Timelimit,ExitCode > "$SCRATCH/log/sacct.txt"
sed 's/^/  sacct: /' "$SCRATCH/log/sacct.txt"

# ------------------------------------------------------------------ checks
"$PY" - "$SLURM_RUN" "$LOCAL_RUN" "$SCRATCH/log/sacct.txt" "$RUN_CONFIG" <<'PYCHECK'
import sys
from pathlib import Path

slurm, local, sacct, config = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3], sys.argv[4]
tables = sorted(p.relative_to(local) for p in (local / "results" / "figures").glob("*")
                if p.suffix in (".csv", ".md", ".tex"))
if not tables:
    sys.exit("no tables in the local run")


def content(path):
    """The table without its provenance lines (comments naming config, commit, host)."""
    keep = []
    for line in path.read_text().splitlines():
        s = line.strip()
        if s.startswith(("#", "%", "<!--")) or s.lower().startswith(("provenance", "*provenance")):
            continue
        keep.append(line)
    return keep


bad = []
for rel in tables:
    a, b = content(local / rel), content(slurm / rel)
    print(f"  {rel}: {len(a)} lines, {'equal' if a == b else 'DIFFERENT'}")
    if a != b:
        bad.append(str(rel))
if bad:
    sys.exit(f"tables of the SLURM run differ from the local run's: {bad}")
print(f"  {len(tables)} tables equal (SLURM run = local run)")

if Path(config).name == "slurm-test.yaml":
    import re

    rows = {r[0]: r for r in (ln.split("|") for ln in Path(sacct).read_text().splitlines() if ln)}
    submitted = (slurm.parent / "log" / "slurm-run.log").read_text()
    ids = re.findall(r"submitted with SLURM jobid (\d+) \(log: \S*rule_heat_simulate", submitted)
    states = [rows[i][2] if i in rows else "?" for i in ids]
    print(f"  heat_simulate jobs: {states}")
    if not any(s.startswith("TIMEOUT") for s in states):
        sys.exit("the heat run did not reach its time limit (no TIMEOUT in sacct): the "
                 "SIGTERM test did not happen (the machine is faster than expected?)")
    if not states or states[-1] != "COMPLETED":
        sys.exit(f"the heat run's last attempt did not complete: {states}")
    logs = list((slurm / "logs" / "transport" / "heat").glob("*.log"))
    text = "".join(p.read_text() for p in logs)
    if "resumed from" not in text:
        sys.exit(f"the retried heat run did not resume from its checkpoint ({logs})")
    line = next(ln for ln in text.splitlines() if "resumed from" in ln)
    print(f"  retry: {line.strip()}")
    left = list(slurm.glob("results/transport/**/*.ckpt.npz"))
    if left:
        sys.exit(f"checkpoints left behind after the run finished: {left}")
PYCHECK
OK=1
say "all checks passed (SLURM run ${SLURM_S}s)"

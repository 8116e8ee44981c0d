# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Cases as one Slurm job array: a sweep, calibration or stability suite on a cluster.

Each case is one task of an ``sbatch --array`` job: the task runs the case's job
(``python -m hopperfoam.pipeline <case>.job.json``, the same process the local
runner starts) with ``--cpus-per-task`` = the case's MPI ranks, on case folders in
a directory every node sees (the work folder must be on a shared file system, and
this checkout, its .venv and the corrected OpenFOAM build at the same paths on
every node).  The task writes the case's log beside the folder, as locally, and
its exit code to ``<case>.exit``; the driver either returns the job id at once
(``wait=False``: gather later with ``hopperfoam report`` or ``sweep --resume``) or
polls ``squeue`` and prints the same status lines as the local runner.  The case
folders and results are the same either way.

The array's files go to ``<work>/slurm/``: the list of jobs (one job file a line),
the batch script, and Slurm's own output of each task (``<jobid>_<task>.out``).
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from .layout import EXIT_SUFFIX, JOB_SUFFIX, LOG_SUFFIX, SLURM_DIR


class SlurmError(RuntimeError):
    """sbatch or squeue refused or are missing."""


@dataclass(frozen=True)
class Slurm:
    """How the array is submitted (sbatch's options) and watched."""

    partition: str = ""
    """sbatch --partition (empty: the cluster's default)."""
    time_limit: str = ""
    """sbatch --time per task, e.g. 02:00:00 (empty: the partition's)."""
    account: str = ""
    """sbatch --account (empty: the user's default)."""
    max_running: int = 0
    """Tasks of the array at once (--array=0-N%max_running; 0: no limit)."""
    wait: bool = True
    """Poll until every task has ended (else return the job id at once)."""
    poll_s: float = 10.0
    """Seconds between two looks at squeue."""
    extra: tuple[str, ...] = ()
    """Further sbatch options, passed as they are (e.g. --qos=short)."""


def require(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise SlurmError(f"{name} not found: --scheduler slurm needs Slurm's client commands "
                         "(sbatch, squeue) on PATH, on a machine that can submit jobs")
    return path


def script(jobs_file: Path, n_tasks: int, cpus_per_task: int, options: Slurm,
           out_dir: Path, cwd: Path, python: str = sys.executable) -> str:
    """The batch script of the array: task i runs line i+1 of ``jobs_file``."""
    head = [f"#SBATCH --job-name=hopperfoam-{out_dir.parent.name}",
            f"#SBATCH --array=0-{n_tasks - 1}"
            + (f"%{options.max_running}" if options.max_running else ""),
            "#SBATCH --ntasks=1",
            f"#SBATCH --cpus-per-task={cpus_per_task}",
            f"#SBATCH --output={out_dir}/%A_%a.out",
            f"#SBATCH --chdir={cwd}"]
    head += [f"#SBATCH --{k}={v}" for k, v in (("partition", options.partition),
                                               ("time", options.time_limit),
                                               ("account", options.account)) if v]
    head += [f"#SBATCH {x}" for x in options.extra]
    return "\n".join([
        "#!/bin/bash",
        "# hopperfoam: one case a task (written by hopperfoam.slurm)",
        *head,
        f'job=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" {shlex.quote(str(jobs_file))})',
        f'case="${{job%{JOB_SUFFIX}}}"',
        # mpirun inside the task: the task's CPUs are its slots (one Slurm task, N CPUs)
        "export OMPI_MCA_rmaps_base_oversubscribe=1",
        f'echo "{python} -m hopperfoam.pipeline $job (Slurm job $SLURM_ARRAY_JOB_ID, task '
        f'$SLURM_ARRAY_TASK_ID, $SLURM_CPUS_PER_TASK CPUs on $(hostname))" > "$case{LOG_SUFFIX}"',
        f'{shlex.quote(python)} -m hopperfoam.pipeline "$job" >> "$case{LOG_SUFFIX}" 2>&1',
        "rc=$?",
        f'echo $rc > "$case{EXIT_SUFFIX}"',
        "exit $rc",
        ""])


def submit(job_files: Sequence[Path], cpus_per_task: int, work: Path, options: Slurm) -> str:
    """Write the array's job list and script under ``<work>/slurm/`` and submit it;
    returns Slurm's job id."""
    sbatch = require("sbatch")
    out_dir = Path(work).resolve() / SLURM_DIR
    out_dir.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    jobs_file = out_dir / f"jobs-{stamp}.txt"
    jobs_file.write_text("".join(f"{Path(j).resolve()}\n" for j in job_files))
    batch = out_dir / f"array-{stamp}.sh"
    batch.write_text(script(jobs_file, len(job_files), cpus_per_task, options, out_dir,
                            Path.cwd()))
    for j in job_files:  # an exit code of an earlier submission is not this one's
        exit_path(j).unlink(missing_ok=True)
    done = subprocess.run([sbatch, "--parsable", str(batch)], capture_output=True, text=True)
    if done.returncode != 0:
        raise SlurmError(f"sbatch refused the array {batch}: "
                         f"{(done.stderr or done.stdout).strip()}")
    return done.stdout.strip().split(";")[0]


def pending(job_id: str) -> dict[int, str]:
    """The array's tasks squeue still lists, by task index, with their state
    (PENDING, RUNNING, ...); an ended task is not listed."""
    squeue = require("squeue")
    done = subprocess.run([squeue, "-h", "-r", "-j", job_id, "-o", "%K %T"],
                          capture_output=True, text=True)
    if done.returncode != 0:
        if "Invalid job id" in done.stderr:  # the whole job has ended and been purged
            return {}
        raise SlurmError(f"squeue -j {job_id}: {done.stderr.strip()}")
    tasks = {}
    for line in done.stdout.splitlines():
        index, _, state = line.strip().partition(" ")
        if index.isdigit():
            tasks[int(index)] = state
    return tasks


def exit_path(job_file: Path) -> Path:
    """Where the task of ``job_file`` writes its case's exit code (<case>.exit)."""
    return Path(str(job_file).removesuffix(JOB_SUFFIX) + EXIT_SUFFIX)


def exit_code(job_file: Path) -> int | None:
    """The exit code a task wrote for its case (None: the task did not end by itself:
    cancelled, out of time, the node lost)."""
    try:
        return int(exit_path(job_file).read_text().strip())
    except (FileNotFoundError, ValueError):
        return None


def environment_note() -> str:
    """Which Slurm the commands talk to (SLURM_CONF, if set)."""
    conf = os.environ.get("SLURM_CONF")
    return f" (SLURM_CONF={conf})" if conf else ""

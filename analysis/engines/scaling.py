"""Cost and scale, measured: what a run costs in each engine as the chain grows.

``uniform_chain(n)`` is the paper's uniform steel chain (inputs/scenes/uniform_steel_solitary
.yaml) with n beads and a short run; ``measure_reference`` and ``measure_lammps`` run any
scene and return a ``Cost``: time per step of the integration loop (the reference's compiled
loop; LAMMPS' own 'Loop time' and its timing breakdown), the set-up time around it, the peak
memory of the process(es), and for LAMMPS the bytes of its dumps. benchmarks/scale.py prints
the figures and writes them as CSV; analysis.engines.cost uses them to refuse runs that could
not finish or fit.

Peak memory is the resident set size: the reference runs in a Python process of its own
(ReferenceWorker: one for a series of runs) that resets its peak before each run and reports
it after (the interpreter and numba included, and its RSS before the run, to subtract);
LAMMPS' process tree (mpiexec, the wheel's Python launcher and every rank) is followed every
few milliseconds while it runs and each process's own peak (VmHWM) is summed, so the last few
milliseconds of a process may be missed.
Timings on a shared machine are noisy: repeat and take the smallest.
"""

import json
import pickle
import re
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import psutil

from analysis import paths
from analysis.errors import EngineError, InputError
from analysis.setup import scenes
from analysis.setup.scenes import Run, Scene

BASE_SCENE = paths.scene_file("uniform_steel_solitary")
POLL_S = 0.005  # how often LAMMPS' process tree is sampled for its memory


def uniform_chain(n_beads: int, steps: int, output_every: int | None = None,
                  base=BASE_SCENE) -> Scene:
    """The base scene (one section) with n_beads beads, run for steps steps of its timestep,
    sampled every output_every steps (None: only at the first and the last step). Sensors
    beyond the chain are dropped."""
    scene = scenes.load(base)
    if len(scene.chain) != 1:
        raise InputError(base, "chain", f"{len(scene.chain)} sections; a uniform chain is "
                         "built from a scene of one", "use a scene with one chain section")
    every = steps if output_every is None else output_every
    if steps < 1 or every < 1 or steps % every:
        raise InputError(base, "run", f"{steps} steps are not a positive multiple of "
                         f"output_every ({every})", "give steps = a multiple of output_every")
    dt = scene.run.timestep
    run = Run(duration=steps * dt, timestep=dt, output_interval=every * dt)
    sensors = {name: bead for name, bead in scene.sensors.items() if bead <= n_beads}
    return replace(scene, name=f"{scene.name}_{n_beads}", chain=(replace(scene.chain[0],
                   count=n_beads),), sensors=sensors or {"top": 1}, run=run)


@dataclass(frozen=True)
class Cost:
    """One measured run. Times in s, memory in bytes."""

    engine: str          # "reference" or "lammps"
    ranks: int           # MPI ranks (1 for the reference)
    scene: str
    n_bodies: int
    steps: int
    outputs: int         # samples kept (reference) or dump frames written (LAMMPS), step 0 included
    dumps: bool          # LAMMPS wrote its dumps; the reference kept samples between the
                         # first and the last step (it keeps them in memory, writes no file)
    loop_s: float        # the integration loop: compiled loop (reference), Loop time (LAMMPS)
    setup_s: float       # around the loop: build the model, allocate (reference); start, read,
                         # neighbour lists, step-0 dumps, finish (LAMMPS, its wall time - loop)
    render_s: float      # LAMMPS: building the model and writing the input and data files
    output_s: float      # LAMMPS' timing breakdown of the loop: Output (the dumps), Pair
    pair_s: float        # (the contacts), Modify (the fixes: integration, effects, the wall's
    modify_s: float      # running maximum), Comm (between ranks); 0 for the reference
    comm_s: float
    peak_rss: float      # peak resident memory of the run's process(es)
    base_rss: float      # reference: RSS of its process before the run (interpreter, numba)
    lammps_bytes: float  # LAMMPS' own 'Per MPI rank memory allocation' (max) times ranks
    dump_bytes: int      # LAMMPS: bytes of the per-atom and per-contact dumps
    parse_s: float = 0.0  # LAMMPS: reading the dumps into a Trajectory (0 if not parsed)
    extras: str = ""      # LAMMPS: its own extras in the run (render.EXTRAS), joined by '+'

    @property
    def s_per_step(self) -> float:
        return self.loop_s / self.steps

    def row(self) -> dict:
        """A flat record for a CSV file, with the derived per-step figures."""
        return {**asdict(self), "s_per_step": self.s_per_step,
                "s_per_body_step": self.s_per_step / self.n_bodies}


# ---- reference: in a process of its own, so its peak memory is its own

def _peak_reset() -> bool:
    """Reset this process's peak resident size to its present one (Linux 4.0+:
    /proc/self/clear_refs); False where the kernel does not let it."""
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
        return True
    except OSError:
        return False


def _reference_worker() -> None:
    """Answer (scene, integrator, compiled_ok) requests pickled on stdin one after another,
    each with a JSON Cost line on stdout. Before each run the process resets its peak resident
    size, so the peak is that run's (the interpreter and numba included); where it cannot, it
    answers one request and exits ("last" in its answer says so), and ReferenceWorker
    starts a fresh process for the next. A process that had to compile the kernel (an empty
    numba cache) holds the compiler's memory: unless compiled_ok, it answers
    {"compiled": true} and exits, and the next process loads the kernel from the cache."""
    from analysis.engines import reference
    from analysis.model import chain
    while True:
        try:
            scene, integrator, compiled_ok = pickle.load(sys.stdin.buffer)
        except EOFError:
            return
        # numba's cache, loaded once per process (the scene's version: undamped or damped),
        # not in the run's set-up
        reference.load_kernel(scene.dissipation is not None)
        if reference.compiled_here() and not compiled_ok:
            print(json.dumps({"compiled": True, "last": True}), flush=True)
            return
        reset = _peak_reset()
        base = psutil.Process().memory_info().rss
        start = time.perf_counter()
        model = chain.build(scene)
        traj = reference.simulate(model, integrator=integrator)
        total = time.perf_counter() - start
        if reset:
            peak = _high_water(psutil.Process())
        else:
            # ru_maxrss (KiB on Linux), the kernel's high-water mark, updated lazily: it can
            # lag the resident size of the moment by a few pages, so the peak is at least that
            import resource
            peak = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                       psutil.Process().memory_info().rss)
        print(json.dumps({"n_bodies": model.n_bodies, "steps": traj.steps,
                          "outputs": int(traj.time_s.size), "loop_s": traj.wall_clock_s,
                          "setup_s": total - traj.wall_clock_s, "peak_rss": peak,
                          "base_rss": base, "last": not reset}), flush=True)
        del model, traj
        if not reset:
            return


class ReferenceWorker:
    """Reference measurements in one Python process of their own (started on first use,
    again if it ended; close() or a with block ends it): a fresh process per measurement
    spent ~1.5 s importing and loading numba's cache before a run of a fraction of that."""

    CODE = "from analysis.engines.scaling import _reference_worker; _reference_worker()"

    def __init__(self):
        self._proc: subprocess.Popen | None = None
        self._errors = None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        if self._proc is not None:
            self._proc.stdin.close()
            self._proc.wait()
            self._errors.close()
            self._proc = None

    def measure(self, scene: Scene, integrator: str = "verlet") -> Cost:
        """Run the scene in the reference integrator in the worker process (in a second one
        if the first had to compile the kernel; a second compiling too, where numba's cache
        cannot be written, measures with the compiler's memory in its peak)."""
        got = self._request(scene, integrator, compiled_ok=False)
        if got.pop("compiled", False):
            got = self._request(scene, integrator, compiled_ok=True)
        return Cost(engine="reference", ranks=1, scene=scene.name, dumps=got["outputs"] > 2,
                    render_s=0.0, output_s=0.0, pair_s=0.0, modify_s=0.0, comm_s=0.0,
                    lammps_bytes=0.0, dump_bytes=0, **got)

    def _request(self, scene: Scene, integrator: str, compiled_ok: bool) -> dict:
        """The worker's answer (started if none runs): a measurement, or {"compiled": true}."""
        if self._proc is None:
            self._errors = tempfile.TemporaryFile()
            self._proc = subprocess.Popen([sys.executable, "-c", self.CODE], cwd=paths.REPO,
                                          stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                          stderr=self._errors)
        try:
            pickle.dump((scene, integrator, compiled_ok), self._proc.stdin)
            self._proc.stdin.flush()
        except BrokenPipeError:
            pass  # it ended: its error text follows
        line = self._proc.stdout.readline()
        if not line:
            self._proc.wait()
            self._errors.seek(0)
            text = self._errors.read().decode(errors="replace").strip().splitlines()
            self.close()
            raise EngineError(f"reference measurement of {scene.name} failed: "
                              f"{(text or ['(no error text)'])[-1]}")
        got = json.loads(line)
        if got.pop("last"):  # it ends after this answer
            self.close()
        return got


def measure_reference(scene: Scene, integrator: str = "verlet") -> Cost:
    """Run the scene in the reference integrator in a fresh Python process of its own."""
    with ReferenceWorker() as worker:
        return worker.measure(scene, integrator)


# ---- LAMMPS

class _PeakTree(threading.Thread):
    """Follows this process's children (recursively) until stopped: the peak memory of the
    tree is the sum of each process's own peak (its VmHWM, read last just before it ended).

    Each process's high-water mark, not the summed RSS of the moment: a child sampled
    between fork and exec still shows its parent's (our) pages. Only the children started
    after the watch was made, and theirs: a process started before (a test session's
    pipeline run beside the tests) is not the run's."""

    def __init__(self):
        super().__init__(daemon=True)
        self.peaks: dict[int, int] = {}
        self._done = threading.Event()
        self._before = {child.pid for child in psutil.Process().children()}

    def run(self) -> None:
        me = psutil.Process()
        while not self._done.is_set():
            for child in me.children():
                if child.pid in self._before:
                    continue
                try:
                    tree = [child, *child.children(recursive=True)]
                except psutil.NoSuchProcess:
                    continue
                for process in tree:
                    high = _high_water(process)
                    if high is not None:
                        self.peaks[process.pid] = high
            self._done.wait(POLL_S)

    def stop(self) -> int:
        self._done.set()
        self.join()
        return sum(self.peaks.values())


def _high_water(process: psutil.Process) -> int | None:
    """Peak resident memory of a process so far (bytes; Linux VmHWM), None once it ended."""
    try:
        with open(f"/proc/{process.pid}/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024  # kB
    except OSError:
        return None
    return None


def log_timings(log_text: str) -> dict[str, float]:
    """LAMMPS' timing breakdown of the loop (s, average over ranks): Pair, Neigh, Comm,
    Output, Modify, Other."""
    found = {}
    for name, rest in re.findall(r"^(Pair|Neigh|Comm|Output|Modify|Other)\s*\|(.*)$", log_text,
                                 re.MULTILINE):
        cells = [c.strip() for c in rest.split("|")]
        found[name] = float(cells[1])  # the 'avg time' column (the only one 'Other' fills)
    return found


def log_memory(log_text: str) -> float:
    """LAMMPS' own 'Per MPI rank memory allocation' (largest rank, bytes)."""
    found = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| \S+ \| (\S+) "
                      r"Mbytes", log_text)
    return float(found.group(1)) * 2**20 if found else 0.0


def measure_lammps(scene: Scene, workdir, ranks: int = 1, dumps: bool = True,
                   parse: bool = False, extras=None) -> Cost:
    """Render and run the scene in LAMMPS in workdir on ranks MPI ranks (dumps=False: no
    dumps, a timing run only), with LAMMPS' own extras (render.EXTRAS, all if None; fewer:
    a timing run only); parse=True also reads the dumps into a Trajectory and times it."""
    from analysis.engines.lammps import dumps as reader
    from analysis.engines.lammps import installation, render, run
    from analysis.model import chain
    workdir = Path(workdir)
    syntax = installation.current().syntax  # its lmp -h (once per process) is not timed
    extras = render.EXTRAS if extras is None else tuple(extras)
    start = time.perf_counter()
    model = chain.build(scene)
    render.render(model, workdir, dumps=dumps, syntax=syntax, extras=extras)
    render_s = time.perf_counter() - start
    watch = _PeakTree()
    watch.start()
    start = time.perf_counter()
    try:
        run.run(workdir, ranks=ranks)
    finally:
        wall = time.perf_counter() - start
        peak = watch.stop()
    log = (workdir / paths.LAMMPS_LOG).read_text()
    loop = reader.loop_time(workdir / paths.LAMMPS_LOG)
    dump_files = [workdir / paths.ATOMS_DUMP, workdir / paths.CONTACTS_DUMP] if dumps else []
    parse_s = 0.0
    if parse and dumps:
        start = time.perf_counter()
        reader.parse(model, workdir)
        parse_s = time.perf_counter() - start
    run_, timing = scene.run, log_timings(log)
    return Cost(engine="lammps", ranks=ranks, scene=scene.name, n_bodies=model.n_bodies,
                steps=run_.steps, outputs=run_.steps // run_.steps_per_output + 1 if dumps else 0,
                dumps=dumps, loop_s=loop, setup_s=wall - loop, render_s=render_s,
                output_s=timing.get("Output", 0.0), pair_s=timing.get("Pair", 0.0),
                modify_s=timing.get("Modify", 0.0), comm_s=timing.get("Comm", 0.0),
                peak_rss=float(peak),
                base_rss=0.0, lammps_bytes=log_memory(log) * ranks,
                dump_bytes=sum(p.stat().st_size for p in dump_files), parse_s=parse_s,
                extras="+".join(extras))

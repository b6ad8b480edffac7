"""Command line: ``granular-containers run SCENE --out DIR`` (both engines, compared and
plotted), ``simulate SCENE --engine reference|lammps --out DIR``, ``plot DIR``, ``calibrate``
(the installed command; ``python -m analysis`` is the same from a source checkout).

The pipeline's steps, one per Snakemake rule, each a function of analysis.pipeline.steps,
are ``step NAME ...``; each also answers to its own name at the top level (``python -m
analysis reference-run ...``, as the rule files call them), hidden from the top-level help.
argparse cannot hide a sub-command (help=SUPPRESS prints "==SUPPRESS==" in its place and
lists it in an unknown command's error), so main() routes those names to ``step`` itself.
User mistakes (a bad scene, a bad option) exit with status 2 and one line naming the file,
the key and the fix; an engine failure exits with status 1 and the engine's own error text.
"""

import argparse
import json
import math
import os
import signal
import sys
import textwrap

from analysis import paths, runner
from analysis.engines import ENGINES, INTEGRATORS
from analysis.errors import EngineError, InputError, RunError
from analysis.pipeline import steps
from analysis.report import SECTIONS

DESCRIPTION = ("Granular containers (Daraio et al., PRL 96, 058002, 2006): simulate a scene in "
               "LAMMPS and the reference integrator, compare them and plot it; the pipeline's "
               "steps are under 'step'. Exit status: 0 done, 1 an engine failed, 2 a mistake "
               "in the input (one line: file, key, fix), 3 a run went wrong physically, 130 "
               "interrupted.")
STEP_HELP = "the pipeline's steps, one per Snakemake rule, and single steps to run by hand"
KEEP_DUMPS = ("LAMMPS: keep its dump files in run/ (by default they are deleted once read "
              "into trajectory.h5md, which holds every number they do)")


def _run_options(args) -> dict:
    return {"timestep": args.timestep, "duration": args.duration}


def _timestep(text: str) -> float | str:
    """--timestep of simulate: a time in s, or 'auto'."""
    if text == runner.AUTO:
        return text
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is neither a time in s nor 'auto'") from None


def _use_lmp(args) -> None:
    """The LAMMPS command --lmp (and, for a pipeline step, --lmp-config) chose, for this
    process (analysis.engines.lammps.installation.use)."""
    from analysis.engines.lammps import installation
    installation.use(args.lmp, getattr(args, "lmp_config", None))


def _simulate(args):
    print(json.dumps(steps.simulate(args.scene, args.engine, args.out, max_hours=args.max_hours,
                                    integrator=args.integrator, tolerance=args.tolerance,
                                    signals_only=args.signals_only, keep_dumps=args.keep_dumps,
                                    max_output_gb=args.max_output_gb,
                                    accept_inaccurate=args.accept_inaccurate,
                                    **_run_options(args))))


def _run_both(args):
    from analysis.measure.compare import describe_both
    summary = steps.run(args.scene, args.out, args.timestep, args.duration, args.max_hours,
                        args.tolerance, args.max_output_gb, args.accept_inaccurate)
    print("\n".join([*describe_both(summary), f"wrote {args.out}: {paths.SUMMARY}, "
                      f"{paths.COMPARISON}, reference/, lammps/, {paths.FIGURES}/"]))


def _plot(args):
    for path in steps.plot(args.folder, args.scene):
        print(path)


def _reference_run(args):
    print(json.dumps(steps.reference_run(args.scene, args.out, twin_out=args.twin_out)))


def _lammps_run(args):
    print(json.dumps(steps.lammps_run(args.scene, args.out, args.results, args.keep_dumps)))


def _integrate(args):
    steps.integrate(args.scene, args.out, perturb=args.perturb, integrator=args.integrator,
                    **_run_options(args))


def _render(args):
    steps.render(args.scene, args.out, **_run_options(args))


def _run_lammps(args):
    steps.run_lammps(args.workdir)


def _parse(args):
    steps.parse(args.scene, args.workdir, args.out, **_run_options(args))


def _signals(args):
    print(json.dumps(steps.signals(args.scene, args.trajectory, args.out, **_run_options(args))))


def _compare(args):
    result = steps.compare(args.lammps, args.reference, args.perturbed, args.out, args.scene)
    print(json.dumps({k: result[k] for k in ("scene", "wall_peak_N", "wall_peak_agrees")}))


def _scene_outputs(args):
    result = steps.scene_outputs(args.scene, args.results)
    print(json.dumps({k: result[k] for k in ("scene", "wall_peak_N", "wall_peak_agrees")}))


def _scene_figures(args):
    steps.scene_figures(args.scene, args.results, args.out_dir, args.comparison)


def _summary_figures(args):
    steps.summary_figures(args.figure, args.results, args.out_dir, args.scenes_dir, args.scenes)


def _ensembles(args):
    steps.ensembles(args.results, args.scenes, args.config, args.out_dir)


def _claims_timestep(args):
    steps.claims_timestep(args.scenes, args.out)


def _disagreements(args):
    print(json.dumps(steps.disagreements(args.config, args.results, args.studies)))


def _design_job(args):
    steps.design_job(args.config, args.loading, args.job, args.out, args.threads)


def _design_rank(args):
    steps.design_rank(args.config, args.parts, args.out_dir)


def _design_ensemble(args):
    steps.design_ensemble(args.scene, args.config, args.loading, args.out)


def _design(args):
    steps.design(args.config, args.results, args.out_dir)


def _report(args):
    steps.report(args.results, args.scenes, args.figures, args.out, args.scenes_dir, args.pages)


def _accuracy_scene(args):
    steps.accuracy_scene(args.scene, args.config, args.out_csv, args.out_json)


def _accuracy(args):
    print(json.dumps(steps.accuracy(args.scenes, args.config, args.results, args.costs,
                                    args.out_dir)))


def _calibrate(args):
    if not (math.isfinite(args.target_wall_peak) and args.target_wall_peak > 0):
        raise InputError(args.scene, "--target-wall-peak", f"{args.target_wall_peak!r} is not a "
                         "positive finite force", "give the target wall peak in N, e.g. 20")
    height, peak = steps.calibrate(args.scene, args.target_wall_peak)
    print(f"drop_height: {height:.6g}  # m; wall_peak_N = {peak:.4f} (target "
          f"{args.target_wall_peak:g} N, reference engine)")


def _calibrate_dissipation(args):
    if args.target_ratio is not None and not (math.isfinite(args.target_ratio)
                                              and args.target_ratio > 1):
        raise InputError(args.scenes_dir, "--target-ratio", f"{args.target_ratio!r} is not a "
                         "finite ratio above 1", "give the wall-force reduction, e.g. 5")
    eta, ratio, target, table = steps.calibrate_dissipation(args.target_ratio, args.scenes_dir)
    print(f"coefficient: {eta:.4g}  # 1/(m s), dissipation.coefficient of the damped scenes; "
          f"wall peak ratio {ratio:.4f} (target {target:g}, reference engine)")
    print("# restitution of two free spheres of the bead size with this coefficient:")
    for row in table:
        print(f"#   {row['pair']:<18} at {row['speed_m_s']:.2f} m/s: {row['restitution']:.4f}")


class _Parser(argparse.ArgumentParser):
    """argparse with the project's one-line errors (argparse prints usage and a second line)."""

    steps: tuple[str, ...] = ()  # the top level's: the names of the steps (under STEP)

    def error(self, message):
        self.exit(2, f"error: {self.prog}: {message}; fix: see {self.prog} --help\n")


class _Help(argparse.HelpFormatter):
    """Each option's help ends with its default, where it has one (argparse's
    ArgumentDefaultsHelpFormatter also writes 'default: None' for required options, for flags
    and where the help already says what the default is)."""

    def _split_lines(self, text, width):  # paths and option names are not broken at hyphens
        return textwrap.wrap(self._whitespace_matcher.sub(" ", text).strip(), width,
                             break_on_hyphens=False, break_long_words=False)

    def _fill_text(self, text, width, indent):
        return "\n".join(indent + line for line in self._split_lines(text, width - len(indent)))

    def _get_help_string(self, action):
        text = action.help or ""
        shown = (action.option_strings and not action.required and "default" not in text
                 and action.default is not None and action.default is not argparse.SUPPRESS
                 and not isinstance(action.default, bool))
        return f"{text} (default: %(default)s)" if shown else text


class _Version(argparse.Action):
    """--version: the package's version, looked up only when asked for."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        from analysis import provenance
        print(provenance.DISTRIBUTION, provenance.package_version() or
              "(version unknown: not installed, and no pyproject.toml beside the code)")
        parser.exit()


PROG = "granular-containers"  # the installed command (pyproject.toml's [project.scripts])
STEP = "step"  # the sub-command holding the pipeline's steps
EPILOG = (f"Inputs (materials, schemas, scenes, studies) are read from {paths.INPUTS}; set "
          f"{paths.INPUTS_VARIABLE}=DIR to read them from DIR instead (a folder laid out "
          "the same way). Scene files given by path are read from that path.")
SCENE_HELP = f"scene file (YAML), e.g. {paths.scene_file('double_container_solitary')}"
RESULTS_HELP = "results root, laid out as the pipeline writes it"


def parser(prog: str = PROG) -> argparse.ArgumentParser:
    p = _Parser(prog=prog, description=DESCRIPTION, epilog=EPILOG, formatter_class=_Help)
    p.add_argument("--version", action=_Version, help="print the package's version and exit")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser,
                           title="commands", metavar="COMMAND")

    def command(name, func, help, scene=True, run_options=False, auto=False, where=None):
        """A sub-command: a step (under step) unless where is the top level's."""
        c = (where or steps_sub).add_parser(name, help=help, formatter_class=_Help,
                                            description=help[0].upper() + help[1:] + ".")
        if scene:
            c.add_argument("scene", metavar="SCENE.yaml", help=SCENE_HELP)
        if run_options and auto:
            c.add_argument("--timestep", type=_timestep, metavar="S",
                           help="override the scene's run.timestep, in s, or 'auto': the "
                                "largest timestep the accuracy study's error model predicts "
                                "to meet --tolerance (default: the scene's)")
        elif run_options:
            c.add_argument("--timestep", type=float, metavar="S",
                           help="override the scene's run.timestep, in s (default: the scene's)")
        if run_options:
            c.add_argument("--duration", type=float, metavar="S",
                           help="override the scene's run.duration, in s (default: the scene's)")
        c.set_defaults(func=func)
        return c

    def lammps_command(c, config=True):
        """--lmp (and, for a pipeline step, --lmp-config): the LAMMPS command to run."""
        c.add_argument("--lmp", metavar="CMD",
                       help="the LAMMPS to run: a command line, split as a shell would, which "
                            "may start with its MPI launcher (e.g. 'mpirun -np 4 lmp'); it "
                            f"takes precedence over {paths.LMP_VARIABLE} and the pipeline "
                            "configuration's lammps.command (default: those, else the lammps "
                            "wheel's lmp)")
        if config:
            c.add_argument("--lmp-config", metavar="CMD",
                           help="the pipeline configuration's lammps.command (the rule files "
                                f"pass it): used when neither --lmp nor {paths.LMP_VARIABLE} "
                                "is given (default: none)")

    def integrator(c, help):
        c.add_argument("--integrator", choices=INTEGRATORS, default="verlet",
                       help=f"time integrator: verlet (velocity Verlet, as LAMMPS' fix nve), "
                            f"yoshida4 (fourth-order triple jump), adaptive (DOP853 with contact "
                            f"events){help}")

    def scene_names(c, help="scene names (file stems)"):
        c.add_argument("--scenes", nargs="+", required=True, metavar="NAME", help=help)

    def tolerance(c):
        c.add_argument("--tolerance", type=float, metavar="REL",
                       help="with --timestep auto: the wall peak's relative error to meet "
                            f"(default: {runner.TOLERANCE:g})")

    def max_hours(c, help="refuse a run estimated to take longer, in hours"):
        c.add_argument("--max-hours", type=float, default=runner.MAX_HOURS, metavar="H",
                       help=help)
        c.add_argument("--max-output-gb", type=float, default=runner.MAX_OUTPUT_GB,
                       metavar="GB", help="refuse a run estimated to write more, in GB "
                       "(signals, trajectory and LAMMPS' dumps)")
        c.add_argument("--accept-inaccurate", action="store_true",
                       help="run a timestep beyond the accurate range (a convergence study), "
                            "with its predicted error among the summary's warnings; an "
                            "unstable one is still refused")

    # the commands a user runs, in the order of their help
    both = command("run", _run_both, "run one scene in both engines (reference and LAMMPS), "
                   "compare them, draw its figures, write one summary", run_options=True,
                   auto=True, where=sub)
    both.add_argument("--out", required=True, metavar="DIR",
                      help="output folder: summary.json, comparison.json, reference/ and "
                           "lammps/ (each as simulate writes it), figures/ (replaced only once "
                           "all of it is written)")
    tolerance(both)
    max_hours(both, "refuse the runs if either engine's is estimated to take longer, in hours")
    lammps_command(both, config=False)
    sim = command("simulate", _simulate, "run one scene in one engine, write signals and summary",
                  run_options=True, auto=True, where=sub)
    sim.add_argument("--engine", choices=ENGINES, default="reference",
                     help="reference: the numba integrator; lammps: LAMMPS' lmp")
    integrator(sim, "; LAMMPS: verlet only")
    sim.add_argument("--out", required=True, metavar="DIR",
                     help="output folder: signals.csv, summary.json, trajectory.h5md (replaced "
                          "only once the run is complete)")
    tolerance(sim)
    sim.add_argument("--signals-only", action="store_true",
                     help="reference: keep the signals and summary, not the trajectory (memory "
                          "follows the output, not the chain's length)")
    sim.add_argument("--keep-dumps", action="store_true", help=KEEP_DUMPS)
    max_hours(sim)
    lammps_command(sim, config=False)
    plot = command("plot", _plot, "draw the force stack and space-time map of a folder "
                   "simulate or run wrote, into its figures/", scene=False, where=sub)
    plot.add_argument("folder", metavar="DIR",
                      help="a folder written by simulate --out (one engine) or run --out (both)")
    plot.add_argument("--scene", metavar="FILE",
                      help="the scene file (default: the one the folder's summary.json names "
                           "in its provenance)")
    cal = command("calibrate", _calibrate, "find the drop height giving a target wall peak",
                  where=sub)
    cal.add_argument("--target-wall-peak", type=float, required=True, metavar="N",
                     help="the wall force peak to reach, in N (the uniform steel chain's: 20)")
    cald = command("calibrate-dissipation", _calibrate_dissipation,
                   "find the damping coefficient giving a target wall-force reduction by the "
                   "single container (damped scenes), and the restitution it implies",
                   scene=False, where=sub)
    cald.add_argument("--target-ratio", type=float, metavar="X",
                      help="uniform steel chain's wall peak over the single container's "
                           "(default: the paper's experimental ~5x)")
    cald.add_argument("--scenes-dir", default=str(paths.SCENES), metavar="DIR",
                      help="folder of the damped scenes uniform_steel_solitary_damped.yaml and "
                           "single_container_solitary_damped.yaml")

    step = sub.add_parser(STEP, help=STEP_HELP, formatter_class=_Help,
                          description=f"{STEP_HELP[0].upper()}{STEP_HELP[1:]}. Each also answers "
                                      f"to its own name: {prog} NAME ... (as the rule files "
                                      "call them).")
    steps_sub = step.add_subparsers(dest="step", required=True, parser_class=_Parser,
                                    title="steps", metavar="NAME")

    ref = command("reference-run", _reference_run, "the pipeline's reference run: trajectory, "
                  "signals and summary in one folder")
    ref.add_argument("--out", required=True, metavar="DIR",
                     help="run folder: trajectory.h5md, summary.json")
    ref.add_argument("--twin-out", metavar="DIR",
                     help="also write the twin run, with the striker's speed perturbed (the "
                          "predictability check), into this run folder (default: no twin)")
    lmp = command("lammps-run", _lammps_run, "the pipeline's LAMMPS run: render, run lmp, "
                  "parse, signals, in one folder")
    lmp.add_argument("--out", required=True, metavar="DIR",
                     help="run folder: run/ (LAMMPS input, data, log; dumps with --keep-dumps), "
                          "trajectory.h5md, summary.json")
    lmp.add_argument("--results", metavar="DIR",
                     help="also write the scene's comparison and figures, from its reference "
                          "runs under this results root (default: not written)")
    lmp.add_argument("--keep-dumps", action="store_true", help=KEEP_DUMPS)
    lammps_command(lmp)
    integ = command("integrate", _integrate, "reference integrator: scene -> trajectory.h5md",
                    run_options=True)
    integ.add_argument("--out", required=True, metavar="FILE", help="trajectory file (H5MD, .h5md)")
    integrator(integ, "")
    integ.add_argument("--perturb", type=float, default=0.0, metavar="REL",
                       help="scale the striker's speed by 1 + REL, the predictability check")
    ren = command("render", _render, "write the LAMMPS input and data files, in the syntax of "
                  "the LAMMPS --lmp chooses", run_options=True)
    ren.add_argument("--out", required=True, metavar="DIR",
                     help="LAMMPS work folder: in.lammps, chain.data")
    lammps_command(ren)
    rl = command("run-lammps", _run_lammps, "run lmp in a rendered work folder", scene=False)
    rl.add_argument("workdir", metavar="DIR", help="LAMMPS work folder written by render")
    lammps_command(rl)
    parse = command("parse", _parse, "LAMMPS dumps -> trajectory.h5md", run_options=True)
    parse.add_argument("workdir", metavar="DIR", help="LAMMPS work folder after run-lammps")
    parse.add_argument("--out", required=True, metavar="FILE", help="trajectory file (H5MD, .h5md)")
    sig = command("signals", _signals, "trajectory.h5md -> signals.csv and summary.json",
                  run_options=True)
    sig.add_argument("trajectory", metavar="FILE",
                     help="trajectory file (H5MD, .h5md) written by integrate or parse")
    sig.add_argument("--out", required=True, metavar="DIR",
                     help="output folder: signals.csv, summary.json")
    cmp = command("compare", _compare, "LAMMPS against reference signals", scene=False)
    cmp.add_argument("--lammps", required=True, metavar="DIR",
                     help="LAMMPS run folder (summary.json; signals.csv or trajectory.h5md)")
    cmp.add_argument("--reference", required=True, metavar="DIR",
                     help="reference run folder (summary.json; signals.csv or trajectory.h5md)")
    cmp.add_argument("--perturbed", required=True, metavar="DIR",
                     help="run folder of the reference run with a perturbed striker")
    cmp.add_argument("--out", required=True, metavar="FILE", help="comparison file (.json)")
    cmp.add_argument("--scene", metavar="FILE", help="the scene file: needed for run folders "
                     "without signals.csv (the pipeline's), whose signals come from "
                     "trajectory.h5md (default: none)")
    outs = command("scene-outputs", _scene_outputs, "a scene's comparison and figures, from its "
                   "three run folders")
    outs.add_argument("--results", default="results", metavar="DIR", help=RESULTS_HELP)
    fig = command("scene-figures", _scene_figures, "force stack and space-time map of a scene")
    fig.add_argument("--results", default="results", metavar="DIR", help=RESULTS_HELP)
    fig.add_argument("--out-dir", required=True, metavar="DIR",
                     help="folder for the figures (PNG and PDF)")
    fig.add_argument("--comparison", metavar="FILE",
                     help="comparison.json: marks a chaotic scene's predictability horizon "
                          "(default: no mark)")
    summ = command("summary-figures", _summary_figures, "one figure across scenes", scene=False)
    summ.add_argument("figure", metavar="FIGURE",
                      help="a key of analysis.paper.figures.SUMMARY_FIGURES")
    summ.add_argument("--results", default="results", metavar="DIR", help=RESULTS_HELP)
    summ.add_argument("--out-dir", required=True, metavar="DIR",
                      help="folder for the figure (PNG and PDF)")
    summ.add_argument("--scenes-dir", default=str(paths.SCENES), metavar="DIR",
                      help="folder of the scene files")
    summ.add_argument("--scenes", nargs="+", metavar="NAME",
                      help="scene names (default: the scenes of --scenes-dir whose figures key "
                           "lists the figure)")
    rep = command("report", _report, "claims table and cross-code report", scene=False)
    rep.add_argument("--results", default="results", metavar="DIR", help=RESULTS_HELP)
    scene_names(rep)
    rep.add_argument("--figures", nargs="*", default=[], metavar="FILE",
                     help="figure files the report links to (default: none)")
    rep.add_argument("--out", required=True, metavar="FILE",
                     help="report (Markdown); claims.json and report.rst are written beside it")
    rep.add_argument("--pages", nargs="*", default=[], choices=[n for n, c in SECTIONS.items() if c],
                     metavar="SECTION", help="sections to write as pages of the HTML report, "
                     "into report/ beside --out (default: none)")
    rep.add_argument("--scenes-dir", default=str(paths.SCENES), metavar="DIR",
                     help="folder of the scene files")
    ens = command("ensembles", _ensembles, "the chaotic scenes as ensembles of perturbed "
                  "realisations in both engines, and the claims that use them decided on the "
                  "ensembles", scene=False)
    ens.add_argument("--results", default="results", metavar="DIR", help=RESULTS_HELP)
    scene_names(ens, "scene names (file stems): those whose reference and perturbed twin part before "
                "the run's end (analysis.measure.compare.predictability) are run")
    ens.add_argument("--config", default=str(paths.ENSEMBLE_STUDY), metavar="FILE",
                     help="the ensembles' configuration (YAML)")
    ens.add_argument("--out-dir", required=True, metavar="DIR",
                     help="folder for ensembles.json and the bands figure")
    lammps_command(ens)
    ct = command("claims-timestep", _claims_timestep, "every claim at its scenes' timesteps and "
                 "at half of them (reference): how much each owes to the timestep", scene=False)
    scene_names(ct)
    ct.add_argument("--out", required=True, metavar="FILE", help="the checks (.json)")

    dis = command("disagreements", _disagreements, "each claim that disagrees with the paper, "
                  "examined: runs testing its candidate explanations, a figure, a conclusion",
                  scene=False)
    dis.add_argument("--config", default=str(paths.DISAGREEMENTS_STUDY), metavar="FILE",
                     help="the disagreement studies (YAML)")
    dis.add_argument("--results", default="results", metavar="DIR",
                     help="results root: writes DIR/disagreements/<study>.json, .png, .pdf")
    dis.add_argument("--studies", nargs="+", metavar="NAME",
                     help="only these studies (top-level keys of --config; default: all)")

    def design_config(c):
        c.add_argument("--config", default=str(paths.DESIGN_STUDY), metavar="FILE",
                       help="the design study (YAML)")

    des = command("design-job", _design_job, "one job of the design search: an exhaustive "
                  "batch of arrangements (000, 001, ...) or an annealing start (anneal_0, ...) "
                  "of a loading, simulated by the batched reference kernel", scene=False)
    design_config(des)
    des.add_argument("--loading", required=True, help="a loading of the study (e.g. solitary)")
    des.add_argument("--job", required=True, help="the job's name (e.g. 000 or anneal_0)")
    des.add_argument("--out", required=True, metavar="FILE", help="the job's JSON")
    des.add_argument("--threads", type=int, metavar="N",
                     help="cores for the batched kernel (default: numba's, all of them)")
    des = command("design-rank", _design_rank, "the design search's jobs merged into one "
                  "ranking per loading; the best and the yardsticks written as scene files at "
                  "the recommended timestep", scene=False)
    design_config(des)
    des.add_argument("--parts", nargs="+", required=True, metavar="FILE", help="every job's JSON")
    des.add_argument("--out-dir", default=str(paths.design_dir("results")), metavar="DIR",
                     help="writes DIR/search.json and DIR/scenes/<name>.yaml")
    des = command("design-ensemble", _design_ensemble, "a written design scene's realisations "
                  "under an ensemble loading, in both engines")
    design_config(des)
    des.add_argument("--loading", required=True, help="the loading (one with an ensemble)")
    des.add_argument("--out", required=True, metavar="FILE", help="the realisations' JSON")
    lammps_command(des)
    des = command("design", _design, "the design study's verdict: the written scenes' runs "
                  "in both engines ranked against the yardsticks (ranking.csv, design.json, "
                  "the space-time figure)", scene=False)
    design_config(des)
    des.add_argument("--results", default="results", metavar="DIR",
                     help="results root holding the written scenes' runs")
    des.add_argument("--out-dir", default=str(paths.design_dir("results")), metavar="DIR",
                     help="the design folder (search.json, scenes/, ensembles/ in it)")

    acc = command("accuracy-scene", _accuracy_scene,
                  "accuracy study of one scene: its runs against the converged answer")
    acc.add_argument("--config", default=str(paths.ACCURACY_STUDY), metavar="FILE",
                     help="accuracy study (YAML)")
    acc.add_argument("--out-csv", required=True, metavar="FILE",
                     help="the scene's runs, one row each (CSV)")
    acc.add_argument("--out-json", required=True, metavar="FILE",
                     help="the scene's converged answer (JSON)")
    lammps_command(acc)
    accs = command("accuracy", _accuracy, "accuracy study across scenes: table, error model, "
                   "figures", scene=False)
    scene_names(accs)
    accs.add_argument("--config", default=str(paths.ACCURACY_STUDY), metavar="FILE",
                      help="accuracy study (YAML)")
    accs.add_argument("--results", default="results", metavar="DIR", help=RESULTS_HELP)
    accs.add_argument("--costs", required=True, metavar="FILE",
                      help="cost against chain length (CSV of benchmarks/scale.py --out)")
    accs.add_argument("--out-dir", required=True, metavar="DIR",
                      help="folder for the table, error model and figures")

    p.steps = tuple(steps_sub.choices)
    return p


def _record_modules(command: str) -> None:
    """With ANALYSIS_RECORD_MODULES set, write the project modules this process imported
    (the pipeline tests compare them with each rule's code inputs)."""
    folder = os.environ.get(paths.RECORD_MODULES)
    if folder:
        os.makedirs(folder, exist_ok=True)
        loaded = sorted(m for m in sys.modules if m == "analysis" or m.startswith("analysis."))
        with open(os.path.join(folder, f"{command}-{os.getpid()}.json"), "w") as fh:
            json.dump({"step": command.replace("-", "_"), "modules": loaded}, fh)


def _terminate(signum, frame):
    raise KeyboardInterrupt  # so SIGTERM, like Ctrl-C, unwinds: staged outputs removed, lmp ended


def main(argv=None, prog: str = PROG) -> int:
    """Exit status: 0 done, 1 an engine failed, 2 a user mistake, 3 a run went wrong
    physically (its result is not trustworthy), 130 interrupted."""
    top = parser(prog)
    argv = list(sys.argv[1:] if argv is None else map(str, argv))
    if argv and argv[0] in top.steps:  # a step by its own name, as the rule files call it
        argv.insert(0, STEP)
    args = top.parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        paths.check_inputs()
        if hasattr(args, "lmp"):  # every command that runs LAMMPS takes --lmp (lammps_command)
            _use_lmp(args)
        args.func(args)
        return 0
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except EngineError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except RunError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("error: interrupted; nothing was written", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)
        _record_modules(getattr(args, "step", None) or args.command)

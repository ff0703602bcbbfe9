"""kneesim from Python: load and change models, run the studies, get numpy tables.

The studies are the C++ library's (KneeSim::scenarios); the keyword arguments
of the run functions are the programs' options (``kneesim-laxity --steps 5``
is ``run_laxity(steps=5)``). Each run writes what the program writes (.sto
tables, summary.json, summary.md; no plots) into ``out`` (a temporary folder,
removed afterwards, if ``out`` is None) and returns a :class:`Result` with
those tables as :class:`Table` objects and the summary as a dict.

Errors: :class:`InputError` (a ValueError) for bad input, with the C++
message naming the file, field and what was expected; :class:`SimulationError`
(a RuntimeError; ``.time`` in s) for a CMC run that failed, raised after its
results are written (``.result`` holds them) unless ``check=False``.
"""

import json
import numbers
import os
import tempfile

from ._kneesim import (  # noqa: F401  (re-exported)
    InputError,
    KneeModel,
    ModelSpec,
    SimulationError,
    build_model,
    default_gait_study_file,
    default_knee_flexion_study_file,
    default_laxity_study_file,
    default_loading_study_file,
    default_model_directory,
    version,
)
from . import _kneesim
from .table import Table, read_sto

__all__ = [
    "InputError", "SimulationError", "ModelSpec", "KneeModel", "Table", "Result",
    "load_model", "build_model", "read_sto", "version", "default_model_directory",
    "default_laxity_study_file", "default_knee_flexion_study_file", "default_loading_study_file",
    "default_gait_study_file", "run_laxity", "run_knee_flexion", "run_loading", "run_gait",
]

__version__ = version()


class Result:
    """What a run wrote, read back: ``tables`` (file stem -> Table, e.g.
    ``"laxity_ap"``, ``"states"``; a sub-folder's tables as ``"elastic/states"``),
    ``summary`` (summary.json as a dict; {} if none), ``info`` (what the run
    returned: wall time, outcome, warnings ...) and ``out`` (the folder, None
    if it was temporary)."""

    def __init__(self, folder, info, keep):
        self.info = info
        self.out = folder if keep else None
        self.tables = {}
        self.summaries = {}
        for root, _, files in os.walk(folder):
            rel = os.path.relpath(root, folder)
            prefix = "" if rel == "." else rel.replace(os.sep, "/") + "/"
            for f in sorted(files):
                if f.endswith(".sto"):
                    self.tables[prefix + f[: -len(".sto")]] = read_sto(os.path.join(root, f))
                elif f == "summary.json":
                    with open(os.path.join(root, f)) as fh:
                        self.summaries[prefix.rstrip("/")] = json.load(fh)
        self.summary = self.summaries.get("", {})

    @property
    def outcome(self):
        """{"interrupted", "failed", "failure_time_s", "failure_cause"} of the run."""
        return self.info.get("outcome", {})

    def table(self, name):
        try:
            return self.tables[name]
        except KeyError:
            raise KeyError(f"no table '{name}' (tables: {', '.join(sorted(self.tables))})") from None

    def __repr__(self):
        return f"<kneesim.Result tables={sorted(self.tables)}>"


def _run(binding, out, check, *args, progress=None):
    if progress is not None and not callable(progress):
        raise InputError(f"python: progress: expected a callable, got {type(progress).__name__}")
    keep = out is not None
    if keep:
        out = os.fsdecode(out)  # str, pathlib and bytes paths alike
        os.makedirs(out, exist_ok=True)
        info = binding(str(out), *args, progress=progress)
        result = Result(str(out), info, True)
    else:
        with tempfile.TemporaryDirectory(prefix="kneesim-") as tmp:
            info = binding(tmp, *args, progress=progress)
            result = Result(tmp, info, False)
    outcomes = [info["outcome"]] if "outcome" in info else [c["outcome"] for c in info.get("conditions", [])]
    failed = [o for o in outcomes if o["failed"]]
    if check and failed:
        o = failed[0]
        t = o["failure_time_s"]
        err = SimulationError(o["failure_cause"] + " (the results up to then are in the exception's .result)")
        err.time = float("nan") if t is None else t
        err.result = result
        raise err
    return result


def _plain(value):
    """Paths (pathlib) as str, tuples as lists, inside lists and dicts too: what the C++ side reads."""
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _names(value):
    """One name or a list of names (never the characters of a string)."""
    if value is None:
        return []
    if isinstance(value, (str, bytes)):
        return [os.fsdecode(value)]
    return list(value)


def _numbers(keyword, value):
    """One number or a list of numbers; a string is refused (not read digit by digit)."""
    if value is None:
        return []
    if isinstance(value, (str, bytes)):
        raise InputError(f"python: {keyword}: expected a number or a list of numbers, got the string {value!r}")
    if isinstance(value, numbers.Real):
        return [float(value)]
    return [float(v) for v in value]


def _kwargs(options):
    return {k: _plain(v) for k, v in options.items() if v is not None}


def load_model(path, set=(), remove=()):
    """Read a model file (knee.toml, lower_limb*.toml and variants with a
    ``base``) into a ModelSpec: ``remove`` bundles, then apply ``set``
    overrides ("BUNDLE.FIELD=VALUE", "+=VALUE", "*=VALUE"), as the programs'
    --remove and --set do. InputError naming the file, line and field."""
    return _kneesim.load_model(os.fspath(path), list(set), list(remove))


def run_laxity(study=None, model=None, tests=None, angles=None, remove=None, set=None, steps=None,
               ap_offset_ml_mm=None, passive_max_flexion=None, tolerance=None, settle_attempts=None,
               passive_dynamic=False, out=None, progress=None):
    """The Chapter 3 laxity suite (kneesim-laxity's options): ``model`` a
    model file's path or a ModelSpec (load_model, changed with set_ligament
    and friends: the run uses that object and writes it into the results
    folder as model.toml); tests from "passive", "ap", "ie", "vv"; angles in
    deg for every load test; remove bundles, then set changes
    ("BUNDLE.FIELD=VALUE", "+=VALUE", "*=VALUE"), as every program's --remove
    and --set. Tables laxity_<test> and
    passive_flexion; a failed load curve is counted in info["failed_runs"].
    ``progress(d)`` is called before each run with d = {"done", "total",
    "what", "warning"}; an exception it raises stops the suite (raised after
    the results are written)."""
    return _run(_kneesim._run_laxity, out, False, _plain(study or ""), _plain(model), _names(tests),
                _numbers("angles", angles), _names(remove), _names(set), steps, ap_offset_ml_mm,
                passive_max_flexion, tolerance, settle_attempts, bool(passive_dynamic), progress=progress)


def run_knee_flexion(out=None, check=True, progress=None, **options):
    """The Chapter 4 knee-flexion task under CMC, with kneesim-cmc's options
    as keywords (study, model, duration, capacity, passive_path, window,
    optimizer, linear_path, activation_change_time, accuracy, min_flexion,
    max_flexion, frequency, ankle, kp, kv, ankle_kp, ankle_kv, reserve,
    targets, prescribe={"coordinate": file}, low_pass, external_load,
    load_body, load_force, load_point, load_torque, load_frame), set and
    remove (as every program's --set and --remove). ``model`` is a path or a
    ModelSpec, as in run_laxity.
    ``progress(d)`` is called after every window with d = {"time_s",
    "wall_s", "target", "value", "error"} (per tracked coordinate, rad or m);
    an exception it raises stops the run after that window."""
    return _run(_kneesim._run_knee_flexion, out, check, _kwargs(options), progress=progress)


def run_loading(out=None, check=True, progress=None, **options):
    """The Chapter 4 loading study (kneesim-loading without --sensitivity):
    study, model (a path or a ModelSpec, as in run_laxity), condition (a name
    or a list; default all), set and remove (as --set, --remove), duration. Tables "<condition>/<table>"; the comparison's
    summary is ``summary`` when baseline and contrast both ran. ``progress``
    as run_knee_flexion's, with "condition" in its dict."""
    return _run(_kneesim._run_loading, out, check, _kwargs(options), progress=progress)


def run_gait(out=None, check=True, progress=None, **options):
    """One knee of the Chapter 5 gait study (kneesim-gait's options): study,
    knee (default the study's first), model (that knee's model: a path or a
    ModelSpec, as in run_laxity), set and remove (as --set, --remove), ik, grf,
    external_loads, mapping, duration (s after heel strike), cycle_fraction. ``progress`` as
    run_knee_flexion's."""
    return _run(_kneesim._run_gait, out, check, _kwargs(options), progress=progress)

"""cylstab from Python: the tool's verbs as functions, NumPy arrays for tables.

Each function runs the verb of the same name in this process (the code of
``bin/cylstab``, linked against libcylstab), so that its options, defaults,
checks, messages, JSON keys and CSV columns are the tool's:

* a keyword argument is the option of the same name (``dt_out=0.5`` is
  ``--dt-out 0.5``; ``True`` gives a flag such as ``floquet=True``), a
  range is a tuple ``(a, b)`` or ``(a, b, step)`` (``--nu a:b:step``), a
  list of numbers is ``a,b,c`` (``y0``); ``set={"delta": 120}`` is
  ``--set delta=120``, ``params="file.ini"`` is ``--params file.ini``; an
  option left out (``None``) takes the tool's default;
* a summary (the verb's ``--json``) comes back as a dict (a list for
  ``hopf``) with the JSON's keys and values (``None`` where the JSON has
  ``null``); a table (the verb's CSV) as a NumPy structured array with the
  CSV's columns (floats; text columns as str; the integer columns
  ``valid``, ``n_unstable``, ... as int64); ``summary=True`` gives both,
  ``(table, summary)``;
* bad input raises :class:`InputError` (a ``ValueError``; the tool's exit
  code 2), a solver failure :class:`SolverError` (a ``RuntimeError``; exit
  code 1), each with the tool's one-line message; nothing is printed.

The computation runs without the GIL. Interrupted (Ctrl-C), a map or a fit
stops before its next speed, grid row or evaluation and
``KeyboardInterrupt`` is raised; another verb finishes its computation
first. docs/python.md describes every function.
"""

import ctypes
import csv
import json
import math
import numbers
import os
import shutil
import tempfile
import threading

import numpy as np

__all__ = [
    "CylstabError", "InputError", "SolverError", "run", "read_csv",
    "params", "simulate", "stability", "hopf", "equilibria", "regime",
    "orbit", "continue_branch", "curve", "map", "spectrum", "classify",
    "record", "compare", "fit",
]


class CylstabError(Exception):
    """A verb failed: .verb, .message (the tool's, after "cylstab: VERB: "),
    .exit_code (1 or 2) and .notes (the tool's notes, one per line)."""

    def __init__(self, verb, message, exit_code, notes=""):
        super().__init__(message)
        self.verb = verb
        self.message = message
        self.exit_code = exit_code
        self.notes = notes


class InputError(CylstabError, ValueError):
    """Bad input (the tool's exit code 2): an option, a value, a file."""


class SolverError(CylstabError, RuntimeError):
    """A computation failed (the tool's exit code 1), with where and why."""


# ---- the shared object ----

_here = os.path.dirname(os.path.abspath(__file__))
_lib = ctypes.CDLL(os.path.join(_here, "_cylstab.so"))
_lib.cylstab_py_run.argtypes = [
    ctypes.c_int, ctypes.POINTER(ctypes.c_char_p), ctypes.POINTER(ctypes.c_int),
    ctypes.c_char_p, ctypes.c_size_t, ctypes.c_char_p, ctypes.c_size_t,
    ctypes.POINTER(ctypes.c_void_p),
]
_lib.cylstab_py_run.restype = ctypes.c_int
_lib.cylstab_py_free.argtypes = [ctypes.c_void_p]
_lib.cylstab_py_free.restype = None

_MESSAGE_CAP = 1024
_NOTES_CAP = 2048


def _call(argv, cancel):
    """cylstab_py_run on argv (a list of str): (exit code, message, notes,
    JSON text or None). ctypes releases the GIL during the call."""
    enc = [a.encode() for a in argv]
    c_argv = (ctypes.c_char_p * (len(enc) + 1))(*enc, None)
    message = ctypes.create_string_buffer(_MESSAGE_CAP)
    notes = ctypes.create_string_buffer(_NOTES_CAP)
    out = ctypes.c_void_p()
    rc = _lib.cylstab_py_run(len(enc), c_argv, ctypes.byref(cancel), message,
                             _MESSAGE_CAP, notes, _NOTES_CAP, ctypes.byref(out))
    text = None
    if out.value is not None:
        try:
            text = ctypes.string_at(out.value).decode()
        finally:
            _lib.cylstab_py_free(out)
    return (rc, message.value.decode(errors="replace"),
            notes.value.decode(errors="replace"), text)


def run(verb, *args):
    """Run `cylstab VERB ARGS...` in this process: the parsed JSON of a
    verb given --json (None without it), or InputError / SolverError.

    The functions below are this with their arguments turned into options;
    run() takes the tool's own words, e.g. run("regime", "--nu", "2.28",
    "--json")."""
    argv = [verb] + [str(a) for a in args]
    cancel = ctypes.c_int(0)
    if threading.current_thread() is not threading.main_thread():
        rc, message, notes, text = _call(argv, cancel)
    else:
        # on the main thread the call runs on a worker, so that Ctrl-C
        # (KeyboardInterrupt, raised here) can set the flag that stops a
        # map or a fit, and the call ends before the exception goes on
        # (an Event, not Thread.join: Python 3.11's join marks a thread
        # still running as stopped when Ctrl-C interrupts it)
        box = []
        done = threading.Event()

        def work():
            try:
                box.append(_call(argv, cancel))
            finally:
                done.set()

        threading.Thread(target=work, name="cylstab " + verb,
                         daemon=True).start()
        try:
            while not done.wait(0.1):
                pass
        except KeyboardInterrupt:
            cancel.value = 1
            while not done.wait(0.1):
                pass
            rc, message, notes, _ = box[0]
            if rc == 0:
                raise
            raise KeyboardInterrupt("%s: %s" % (verb, message)) from None
        rc, message, notes, text = box[0]
    if rc == 2:
        raise InputError(verb, message, rc, notes)
    if rc != 0:
        raise SolverError(verb, message, rc, notes)
    return json.loads(text) if text is not None else None


# ---- arguments into options ----

def _number(x):
    """A number as the tool reads it back to the same double."""
    if isinstance(x, bool):
        raise TypeError("expected a number, got %r" % (x,))
    if isinstance(x, numbers.Integral):
        return str(int(x))
    if isinstance(x, numbers.Real):
        v = float(x)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    return str(x)


def _value(x, sep=":"):
    """An option's value: str as it is, a number, a tuple or list joined by
    sep (':' for a range, ',' for a list)."""
    if isinstance(x, (str, os.PathLike)):
        return os.fspath(x)
    if isinstance(x, (tuple, list, np.ndarray)):
        return sep.join(_number(v) for v in x)
    return _number(x)


# options whose value is a comma-separated list
_LISTS = {"y0", "columns", "axes", "bias", "noise"}


def _options(**kw):
    """Keyword arguments into options, in order; None is left out, True is
    a flag, False left out."""
    argv = []
    for name, x in kw.items():
        if x is None or x is False:
            continue
        opt = "--" + name.rstrip("_").replace("_", "-")
        if x is True:
            argv.append(opt)
        elif name == "set":
            items = x.items() if hasattr(x, "items") else x
            for item in items:
                if isinstance(item, str):
                    argv += ["--set", item]
                else:
                    k, v = item
                    argv += ["--set", "%s=%s" % (k, _value(v, ","))]
        else:
            argv += [opt, _value(x, "," if name in _LISTS else ":")]
    return argv




# ---- tables ----

# CSV columns of integers (the others are floats where every cell is a
# number, text otherwise)
_INT_COLUMNS = {"valid", "n_unstable", "routh_sign_changes", "routh_on_axis",
                "stable", "located", "newton_iters"}


def _column(name, cells):
    if name in _INT_COLUMNS:
        try:
            return np.array([int(c) for c in cells], dtype=np.int64)
        except ValueError:
            pass
    try:
        return np.array([float(c) for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=str)


def read_csv(path):
    """A CSV file the tool wrote (a header line, then rows) as a NumPy
    structured array with its columns."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return np.zeros(0, dtype=[])
    header, body = rows[0], rows[1:]
    cols = list(zip(*body)) if body else [()] * len(header)
    arrays = [_column(n, list(c)) for n, c in zip(header, cols)]
    dtype = [(n, a.dtype if a.size else np.float64)
             for n, a in zip(header, arrays)]
    table = np.empty(len(body), dtype=dtype)
    for n, a in zip(header, arrays):
        table[n] = a
    return table


def _table(verb, argv, out, summary, lead=()):
    """A verb that writes a CSV (--out): the table (and the JSON summary)."""
    tmp = None
    if out is None:
        tmp = tempfile.mkdtemp(prefix="cylstab-")
        path = os.path.join(tmp, verb + ".csv")
    else:
        path = os.fspath(out)
    try:
        js = run(verb, *lead, *argv, "--out", path, "--json")
        table = read_csv(path)
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    if js is not None and out is None:
        js.pop("file", None)
    return (table, js) if summary else table


# ---- the verbs ----

def params(set=None, params=None, nu=None, velocity=None):
    """`cylstab params --json`: every parameter, the derived groups and, with
    nu or velocity, the speed figures."""
    return run("params", *_options(params=params, set=set, nu=nu,
                                   velocity=velocity), "--json")


def simulate(nu=None, t_end=None, dt_out=None, y0=None, *, velocity=None,
             set=None, params=None, out=None, summary=False, **options):
    """`cylstab simulate`: the trajectory (columns tau, theta, dtheta, gamma,
    dgamma, beta, dbeta, t_s, wx, wy, wz). dt_out defaults to 0.1 (the
    tool's), y0 to the default start.

    With format="gy521" (and its options: samples, dt_s, bias, noise,
    seed, ...) a synthetic gyroscope record is written to out (required)
    and the JSON summary returned."""
    argv = _options(params=params, set=set, nu=nu, velocity=velocity,
                    t_end=t_end, dt_out=dt_out, y0=y0, **options)
    if options.get("format") == "gy521":
        if out is not None:
            argv += ["--out", os.fspath(out)]
        return run("simulate", *argv, "--json")
    return _table("simulate", argv, out, summary)


def stability(nu=None, *, velocity=None, hopf_range=None, set=None,
              params=None):
    """`cylstab stability --json`: the equilibrium, its modes, Routh-Hurwitz,
    the Hopf points of --hopf-range and the verdict."""
    return run("stability", *_options(params=params, set=set, nu=nu,
                                      velocity=velocity,
                                      hopf_range=hopf_range), "--json")


def hopf(nu=None, par=None, range=None, *, velocity=None, set=None,
         params=None):
    """`cylstab hopf --json`: a list of Hopf points. nu (or velocity) is the
    range (a, b[, step]), or with par=KEY and range=(a, b[, step]) the one
    speed at which KEY is scanned."""
    return run("hopf", *_options(params=params, set=set, nu=nu,
                                 velocity=velocity, par=par, range=range),
               "--json")


def equilibria(nu=None, *, velocity=None, beta_range=None, starts=None,
               set=None, params=None):
    """`cylstab equilibria --json`: every equilibrium at one speed."""
    return run("equilibria", *_options(params=params, set=set, nu=nu,
                                       velocity=velocity,
                                       beta_range=beta_range, starts=starts),
               "--json")


def regime(nu=None, *, velocity=None, sweep_from=None, sweep_step=None,
           rate_span=None, floquet=False, set=None, params=None):
    """`cylstab regime --json`: the settled motion at one speed."""
    return run("regime", *_options(params=params, set=set, nu=nu,
                                   velocity=velocity, sweep_from=sweep_from,
                                   sweep_step=sweep_step, rate_span=rate_span,
                                   floquet=floquet), "--json")


def orbit(nu=None, start=None, *, velocity=None, all=False, branch_nu0=None,
          y0=None, set=None, params=None):
    """`cylstab orbit --json`: the periodic orbit at one speed and its
    Floquet multipliers; start is --from (sim, hopf or branch)."""
    return run("orbit", *_options(params=params, set=set, nu=nu,
                                  velocity=velocity, **{"from": start},
                                  all=all, branch_nu0=branch_nu0, y0=y0),
               "--json")


def continue_branch(start=None, nu0=None, nu=None, *, velocity0=None,
                    velocity=None, par=None, range=None, par0=None, y0=None,
                    direction=None, set=None, params=None, out=None,
                    summary=False):
    """`cylstab continue`: a branch of periodic orbits (the CSV's rows); start
    is --from (sim or hopf). In nu: nu0 (the start) and nu=(a, b); in a
    parameter: par=KEY, range=(a, b), nu the speed, par0 the start."""
    argv = _options(params=params, set=set, par=par, range=range, par0=par0,
                    **{"from": start}, nu0=nu0, velocity0=velocity0, nu=nu,
                    velocity=velocity, y0=y0, direction=direction)
    return _table("continue", argv, out, summary)


def curve(kind, nu0=None, par=None, range=None, *, nu_range=None, start=None,
          branch_nu0=None, set=None, params=None, out=None, summary=False):
    """`cylstab curve KIND`: a curve of Hopf, NS, fold (lpc) or flip (pd)
    points in (nu, par); start is --from (sim or hopf)."""
    argv = _options(params=params, set=set, nu0=nu0, par=par, range=range,
                    nu_range=nu_range, **{"from": start},
                    branch_nu0=branch_nu0)
    return _table("curve", argv, out, summary, lead=(kind,))


def _pars(par):
    """map's --par: "KEY=A:B:STEP", {KEY: (a, b, step)}, or a list of
    either."""
    if par is None:
        return []
    if isinstance(par, str):
        par = [par]
    elif hasattr(par, "items"):
        par = ["%s=%s" % (k, _value(v)) for k, v in par.items()]
    argv = []
    for p in par:
        argv += ["--par", p if isinstance(p, str) else
                 "%s=%s" % (p[0], _value(p[1]))]
    return argv


def map(nu=None, sweep=None, threads=None, par=None, *, velocity=None,
        brute_force=None, floquet=False, resume=False, set=None, params=None,
        out=None, summary=False):
    """`cylstab map`: the regime of the settled motion over nu=(a, b, step)
    (the CSV's rows). sweep: up (default), down, both or cold; threads as
    --threads (the table is the same for any number); par: a grid over one
    or two more parameters; resume continues an interrupted grid run
    written to out."""
    argv = _options(params=params, set=set, nu=nu, velocity=velocity,
                    sweep=sweep, threads=threads, brute_force=brute_force,
                    floquet=floquet, resume=resume) + _pars(par)
    return _table("map", argv, out, summary)


def spectrum(nu=None, *, velocity=None, set=None, params=None, out=None,
             summary=False):
    """`cylstab spectrum`: eigenvalues by mode and the Routh-Hurwitz count
    over nu=(a, b, step)."""
    argv = _options(params=params, set=set, nu=nu, velocity=velocity)
    return _table("spectrum", argv, out, summary)


def classify(path, *, time=None, set=None, params=None):
    """`cylstab classify --json`: the regime of a recorded series (CSV)."""
    return run("classify", *_options(params=params, set=set, **{"in": path},
                                     time=time), "--json")


def record(path=None, nu=None, *, velocity=None, calibrate=None, set=None,
           params=None, **options):
    """`cylstab record --json`: a gyroscope record's regime, rate amplitudes
    and frequencies (or, with calibrate=SWING, the gyroscope's scale);
    options as the tool's (columns, time_unit, gyro_units, gyro_scale,
    accel_scale, axes, still, calib_periods)."""
    lead = (os.fspath(path),) if path is not None else ()
    return run("record", *lead, *_options(params=params, set=set, nu=nu,
                                          velocity=velocity,
                                          calibrate=calibrate, **options),
               "--json")


def compare(record, nu=None, *, velocity=None, set=None, params=None,
            **options):
    """`cylstab compare --json`: a gyroscope record beside the model."""
    return run("compare", *_options(params=params, set=set, record=record,
                                    nu=nu, velocity=velocity, **options),
               "--json")


def fit(target, *, out=None, seed=None, max_evals=None, threads=None,
        global_=None, quick=False, no_profiles=False, sample=None, set=None,
        params=None):
    """`cylstab fit --json`: unmeasured parameters fitted to a target file;
    out writes the best set as an INI file; global_ is --global."""
    return run("fit", *_options(params=params, set=set, target=target,
                                out=out, seed=seed, max_evals=max_evals,
                                threads=threads, global_=global_, quick=quick,
                                no_profiles=no_profiles, sample=sample),
               "--json")

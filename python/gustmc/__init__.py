"""gustmc: atmospheric-turbulence (gust) histories for loads and flight-simulation studies.

Dryden and von Karman turbulence of MIL-F-8785C / MIL-HDBK-1797, by Beal's sum of sinusoids (von
Karman, Beal 1993 Eqs. 7-18) or forming filters (Dryden, Eqs. 19-46), from the same C++ engine as
the ``gustmc`` command line: the same configuration keys, defaults, units and error messages
(``gustmc run --list-keys``, docs/options.md), and the same bits.

Units: ft, ft/s, rad/ft, rad/s, s (u, v, w in ft/s; p, q, r in rad/s), as the key names say.

    >>> import gustmc
    >>> plan = gustmc.Plan(model="von-karman", altitude_ft=5000, probability=1e-3,
    ...                    dx_ft=4, length_ft=1e5, components="uvw")
    >>> h = plan.generate(seed=7, realizations=range(0, 64))   # {"u": array[64, 25000], ...}
    >>> h["w"].shape, h["w"].dtype
    ((64, 25000), dtype('float32'))

Errors: a bad key or value raises ValueError naming the key and its allowed range (the
exception's ``key`` attribute holds the key); file and HDF5 failures raise OSError, an unavailable
backend RuntimeError. Ctrl-C (KeyboardInterrupt) stops a long call.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _gustmc

__all__ = [
    "Plan", "Stepper", "run", "analyze", "mil_spec", "spectrum", "segments",
    "config_keys", "default_config", "__version__",
]
__version__: str = _gustmc.__version__

ConfigSource = Union[None, str, "os.PathLike[str]", Mapping[str, Any]]
Realizations = Union[None, int, range, Tuple[int, int]]

# Sections searched for a short key name ("altitude_ft" -> "turbulence.altitude_ft"), in this
# order: a name in several sections (model, dt_s, path) means the first; write the dotted key or
# section__name ("loads__model") for the others.
_SECTIONS = ("turbulence", "run", "generator", "output", "analysis", "loads", "discrete_gust")
_KEYS = [k[0] for k in _gustmc.config_keys()]
_LEAF: Dict[str, str] = {}
for _section in _SECTIONS:
    for _name in _KEYS:
        _sec, _leaf = _name.split(".", 1)
        if _sec == _section:
            _LEAF.setdefault(_leaf, _name)
_COMPONENT_LIST_KEYS = {"run.components", "loads.inputs"}


def config_keys() -> List[Tuple[str, str, str, str]]:
    """Every configuration key as (name, kind, default as TOML text, help with unit and range)."""
    return list(_gustmc.config_keys())


def default_config() -> str:
    """The built-in default configuration as TOML (``gustmc run --print-default``)."""
    return _gustmc.default_config_toml()


def _full_key(name: str) -> str:
    if "." in name:
        return name
    if "__" in name:
        section, leaf = name.split("__", 1)
        return section + "." + leaf
    return _LEAF.get(name, name)  # unknown: the engine names the nearest key


def _flatten(table: Mapping[str, Any], prefix: str = "") -> List[Tuple[str, Any]]:
    items: List[Tuple[str, Any]] = []
    for k, v in table.items():
        key = prefix + str(k)
        if isinstance(v, Mapping):
            items.extend(_flatten(v, key + "."))
        else:
            items.append((key, v))
    return items


def _value(key: str, v: Any) -> Any:
    if key in _COMPONENT_LIST_KEYS and isinstance(v, str) and "," not in v and v.strip() and \
            all(c in "uvwpqr" for c in v.strip()):
        return list(v.strip())  # components="uvwpqr"
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, (os.PathLike,)):
        return os.fspath(v)
    return v


def _items(settings: Mapping[str, Any], prefix_items: Iterable[Tuple[str, Any]] = ()) -> List[Tuple[str, Any]]:
    out = []
    for k, v in list(prefix_items) + list(settings.items()):
        key = _full_key(k) if "." not in k else k
        out.append((key, _value(key, v)))
    return out


def _source(config: ConfigSource) -> Tuple[str, str, str, List[Tuple[str, Any]]]:
    """(toml_file, toml_text, source name, items) for the engine."""
    if config is None:
        return "", "", "", []
    if isinstance(config, Mapping):
        return "", "", "", _items({}, ((k if "." in k else _full_key(k), v) for k, v in _flatten(config)))
    if isinstance(config, os.PathLike):
        return os.fspath(config), "", "", []
    if isinstance(config, str):
        # TOML text has a '=' (or a table header); anything else is a file name.
        if "\n" in config or "=" in config or "[" in config:
            return "", config, "<string>", []
        return config, "", "", []
    raise TypeError("config: expected a TOML file path, TOML text or a dict, got " + type(config).__name__)


def _range(realizations: Realizations, first: int, count: int) -> Tuple[int, int]:
    if realizations is None:
        return first, count
    if isinstance(realizations, range):
        if realizations.step != 1:
            raise ValueError("realizations: a range with step 1, got step %d" % realizations.step)
        return realizations.start, len(realizations)
    if isinstance(realizations, tuple):
        a, b = realizations
        return int(a), int(b) - int(a)
    return 0, int(realizations)


def _with_rates(result: Dict[str, Any]) -> Dict[str, Any]:
    """Adds each exceedance curve per s and per hour beside its per-ft form (N per s = N per ft V)."""
    v = result["airspeed_fps"]
    for ch in result["channels"].values():
        for k in list(ch):
            if k.startswith("rate_") and k.endswith("_per_ft"):
                base = k[: -len("_per_ft")]
                ch[base + "_per_s"] = ch[k] * v
                ch[base + "_per_hour"] = ch[k] * v * 3600.0
    return result


class Plan:
    """A generator plan, built once from a configuration and executed many times (FINUFFT's plan).

    ``Plan(config=None, **settings)``: ``config`` is a TOML file path, TOML text or a dict (nested
    tables or dotted keys), which starts from the keys' own defaults; without it the plan starts
    from the built-in job, as ``gustmc run`` without a file does (loads.model = "example-747").
    ``settings`` are keys of ``gustmc run`` given as keyword arguments,
    applied after ``config`` as ``--set`` is: a dotted key (``**{"run.dx_ft": 4}``), a short name
    (``altitude_ft=5000``: the first of the sections turbulence, run, generator, output, analysis,
    loads, discrete_gust that has it) or ``section__name`` (``loads__model="none"``). Defaults,
    units and ranges are those of docs/options.md, for example:

    - ``model``: "von-karman" | "dryden"; ``altitude_ft`` [ft] 0 ... 80,000; ``airspeed_fps`` [ft/s];
      ``probability``: 2e-1 ... 1e-6 (MIL-F-8785C Fig. 7), or ``sigma_fps`` [ft/s];
    - ``method``: "sos-reinsch" (default), "sos-exact-simd", ..., "dryden-exact", "dryden-beal";
    - ``dx_ft`` [ft] (or ``dt_s`` [s]), ``length_ft`` [ft] (or ``duration_s`` [s]);
    - ``components``: "uvwpqr" or ["u", "w"]; ``seed`` and ``realizations`` (the defaults of
      ``generate``).

    Raises ValueError naming the key (``e.key``) and its allowed range.
    """

    def __init__(self, config: ConfigSource = None, /, **settings: Any) -> None:
        f, text, source, items = _source(config)
        self._core = _gustmc.PlanCore(f, text, source, items + _items(settings), config is None)

    @classmethod
    def from_toml(cls, toml: Union[str, "os.PathLike[str]"], /, **settings: Any) -> "Plan":
        """A plan from a TOML file (path) or TOML text, then ``settings`` as ``--set``."""
        return cls._from(_source(toml if isinstance(toml, str) else os.fspath(toml)), settings)

    @classmethod
    def _from(cls, src: Tuple[str, str, str, List[Tuple[str, Any]]], settings: Mapping[str, Any]) -> "Plan":
        self = cls.__new__(cls)
        f, text, source, items = src
        self._core = _gustmc.PlanCore(f, text, source, items + _items(settings), False)
        return self

    # ---- what the plan makes -------------------------------------------------------------
    @property
    def components(self) -> List[str]:
        """Component names in output order ("u", "v", "w" [ft/s], "p", "q", "r" [rad/s])."""
        return list(self._core.components)

    @property
    def samples(self) -> int:
        """Samples per realization: round(length_ft / dx_ft)."""
        return self._core.samples

    @property
    def dx_ft(self) -> float:
        """Sample spacing along the path [ft]; sample n is at x = n dx_ft."""
        return self._core.dx_ft

    @property
    def method(self) -> str:
        """The generator method (generator.method)."""
        return self._core.method

    @property
    def backend(self) -> str:
        """Where it runs: "cpu-avx512", "cpu-avx2", "cpu-sse2"."""
        return self._core.backend

    @property
    def seed(self) -> int:
        """run.seed: the default seed of generate()."""
        return self._core.seed

    @property
    def realizations(self) -> range:
        """run.first_realization ... + run.realizations: the default range of generate()."""
        first = self._core.first_realization
        return range(first, first + self._core.realizations)

    @property
    def parameters(self) -> Dict[str, Any]:
        """The MIL-F-8785C spec point: sigma_u/v/w_fps [ft/s], L_u/v/w_ft [ft], regime, ..."""
        return self._core.parameters

    @property
    def inputs(self) -> Dict[str, Any]:
        """Every key of the configuration with its value (given or default)."""
        return self._core.inputs

    @property
    def warnings(self) -> List[str]:
        """Resolution warnings (variance above Nyquist, Dx against L), as the CLI prints them."""
        return list(self._core.warnings())

    @property
    def attributes(self) -> Dict[str, Dict[str, Any]]:
        """The provenance ``gustmc run`` records for this plan's run (its seed and range), by HDF5
        path: "/" (version, commit, sampling, spec point, every input), "/generator" (the method's
        parameters), "/u" ... (units, sigma_target). The file adds what only the run knows
        (sigma_hat, mean_hat, chunking)."""
        r = self.realizations
        return self._core.attributes(self.seed, r.start, len(r))

    def attributes_for(self, seed: Optional[int] = None, realizations: Realizations = None) -> Dict[str, Dict[str, Any]]:
        """The attributes of the file of ``generate(seed, realizations)`` (see ``attributes``)."""
        first, count = _range(realizations, self.realizations.start, len(self.realizations))
        return self._core.attributes(self.seed if seed is None else seed, first, count)

    def target_sigma(self, component: str) -> float:
        """The standard deviation the spectrum of ``component`` specifies [ft/s or rad/s]."""
        return self._core.target_sigma(component)

    def segments(self) -> Dict[str, Dict[str, Any]]:
        """Per SoS component, its equal-power segmentation (Beal Eqs. 9-14): segment bounds and
        centroids [rad/ft], powers [unit^2], the amplitude A [unit], K terms, retained power."""
        return self._core.segments()

    # ---- execution ---------------------------------------------------------------------------
    def generate(self, seed: Optional[int] = None, realizations: Realizations = None,
                 out: Union[None, Mapping[str, np.ndarray], Sequence[np.ndarray]] = None,
                 threads: Optional[int] = None) -> Dict[str, np.ndarray]:
        """Realizations of the ensemble as float32 arrays shaped [realization, sample], one per
        component (the HDF5 layout): the same bits as ``gustmc run --realizations A:B`` writes.

        ``seed``: run.seed if None. ``realizations``: range(a, b), (a, b), n (= range(n)) or None
        (the plan's run.first_realization + range(run.realizations)). ``out``: arrays to fill in
        place (dict by component or sequence in ``components`` order; float32, shape (count,
        samples), rows contiguous); None: new arrays whose memory NumPy owns (no copy).
        ``threads``: OpenMP threads (None: run.threads). The GIL is released while the engine runs;
        KeyboardInterrupt stops it."""
        first, count = _range(realizations, self.realizations.start, len(self.realizations))
        s = self.seed if seed is None else int(seed)
        if isinstance(out, Mapping):
            missing = [c for c in self.components if c not in out]
            if missing:
                raise ValueError("out: no array for component(s) %s" % ", ".join(missing))
            out = [out[c] for c in self.components]
        arrays = self._core.generate(s, first, count, None if out is None else list(out),
                                     self._core.threads if threads is None else int(threads))
        return dict(zip(self.components, arrays))

    def stepper(self, seed: Optional[int] = None, realizations: Realizations = None) -> "Stepper":
        """A flight-loop stepper over this (Dryden) plan's realizations (see Stepper)."""
        return Stepper(self, seed=seed, realizations=realizations)

    def __repr__(self) -> str:
        return "gustmc.Plan(method=%r, components=%r, samples=%d, dx_ft=%g, backend=%r)" % (
            self.method, "".join(self.components), self.samples, self.dx_ft, self.backend)


class Stepper:
    """Sample-by-sample Dryden gusts for a flight-simulation loop, a batch of realizations advanced
    together with an airspeed that may change every step (DrydenStepper; Beal 1993, last section).

    ``Stepper(plan_or_config=None, seed=None, realizations=None, **settings)``: a Dryden-method
    Plan (or a configuration and settings as for Plan, e.g. ``model="dryden",
    method="dryden-exact"``). ``step(airspeed_fps, dt_s)`` moves every realization V dt [ft] and
    returns the new sample as a float32 array [component, realization]: always the same array,
    overwritten in place (no allocation per step; copy it to keep it). ``output["w"]`` is that
    array's row for w. At constant V dt the histories are those of ``Plan.generate`` to fp32
    rounding (the stepper runs in double precision).
    """

    def __init__(self, plan: Union[Plan, ConfigSource] = None, /, seed: Optional[int] = None,
                 realizations: Realizations = None, **settings: Any) -> None:
        if not isinstance(plan, Plan):
            plan = Plan(plan, **settings)
        elif settings:
            raise TypeError("Stepper: settings go to the Plan, not beside one")
        first, count = _range(realizations, plan.realizations.start, len(plan.realizations))
        self._core = _gustmc.StepperCore(plan._core, plan.seed if seed is None else int(seed), first, count)
        self._array: np.ndarray = self._core.array
        self.components: List[str] = list(self._core.components)
        self.output: Dict[str, np.ndarray] = {c: self._array[k] for k, c in enumerate(self.components)}

    def step(self, airspeed_fps: float, dt_s: float) -> np.ndarray:
        """Advances every realization by airspeed_fps [ft/s] x dt_s [s] and returns the new sample
        [component, realization] (the first call returns the initial sample)."""
        self._core.step(airspeed_fps, dt_s)
        return self._array

    @property
    def position_ft(self) -> float:
        """Distance flown so far [ft]."""
        return self._core.position_ft


def run(config: ConfigSource = None, /, output: Union[None, str, "os.PathLike[str]"] = None,
        force: bool = False, progress: bool = False, **settings: Any) -> Dict[str, Any]:
    """``gustmc run``: the whole job into an HDF5 file (histories, loads histories, /analysis).

    ``config`` and ``settings`` as for Plan; ``output``: output.path; ``force``: overwrite an
    existing file; ``progress``: a progress line on stderr. Returns the file's path, sizes, sigma
    per component and, with analysis.enabled, the analysis (as ``analyze`` returns it)."""
    f, text, source, items = _source(config)
    extra = dict(settings)
    if output is not None:
        extra["output.path"] = os.fspath(output)
    r = _gustmc.run(f, text, source, items + _items(extra), config is None, bool(force), bool(progress))
    if r["analysis"] is not None:
        _with_rates(r["analysis"])
    return r


def _toml_literal(v: Any) -> str:
    v = _value("", v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_literal(x) for x in v) + "]"
    raise ValueError("cannot write %r as a TOML value" % (v,))


def analyze(path: Union[str, "os.PathLike[str]"], /, output: Optional[Union[str, "os.PathLike[str]"]] = None,
            in_place: bool = False, force: bool = False, block_realizations: int = 0,
            **settings: Any) -> Dict[str, Any]:
    """``gustmc analyze PATH``: the analysis of a stored gustmc-ensemble file with the
    configuration recorded in it (analysis.* keys may be overridden, e.g. ``levels_sigma=[0, 1,
    2, 3]``). The file is never modified unless asked: ``output`` writes a copy of it with the
    new /analysis (``force`` replaces an existing one), ``in_place=True`` replaces the file's own
    /analysis through such a copy and a rename (``gustmc analyze -o OUT`` / ``--in-place``);
    neither writes nothing.

    Returns plain data and NumPy arrays: ``channels[name]`` with sigma_hat (and its 95 % interval),
    the Welch PSD (``omega_rad_per_ft``, ``psd_hat``, ``psd_target``, ``psd_expected``), the
    autocovariance, exceedance levels ``level`` [unit] with up-crossing rates N(y) ``rate_up_per_ft``,
    ``rate_up_per_s``, ``rate_up_per_hour`` beside Rice (``rate_rice_per_*``), the sampled-Gaussian
    and SoS predictions; ``loads``: the PSD method of CS-25.341(b) beside Monte Carlo per output
    (a table: one dict per output); ``table``: the CLI's printed table."""
    overrides = ["%s=%s" % (_full_key(k), _toml_literal(v)) for k, v in settings.items()]
    if output is not None and in_place:
        raise ValueError("output: give output or in_place=True, not both")
    return _with_rates(_gustmc.analyze(os.fspath(path), overrides, int(block_realizations),
                                       os.fspath(output) if output is not None else "",
                                       bool(in_place), bool(force)))


def mil_spec(**settings: Any) -> Dict[str, Any]:
    """The MIL-F-8785C / MIL-HDBK-1797 spec point of turbulence.* keys (model, spec, altitude_ft,
    airspeed_fps, wingspan_ft, probability, sigma_fps, w20_kt, ... with their metric twins):
    sigma_u/v/w_fps [ft/s], L_u/v/w_ft [ft], the altitude regime and the von Karman a/L."""
    return _gustmc.resolve("", "", "", _items(settings), True)["parameters"]


def spectrum(omega_rad_per_ft: Union[float, Sequence[float], np.ndarray], /, component: str = "w",
             **settings: Any) -> Dict[str, Any]:
    """Phi(Omega) of ``component`` at spatial frequencies ``omega_rad_per_ft`` [rad/ft]
    (MIL-F-8785C §3.7.2, Beal Eqs. 1-6, 40), one-sided, in unit^2 per rad/ft, for the spec point
    of the turbulence.* ``settings``; with its variance [unit^2] and the spec point."""
    omega = np.atleast_1d(np.asarray(omega_rad_per_ft, dtype=np.float64))
    r = _gustmc.spectrum(component, omega.ravel().tolist(), _items(settings))
    r["phi"] = r["phi"].reshape(omega.shape)
    return r


def segments(config: ConfigSource = None, /, **settings: Any) -> Dict[str, Dict[str, Any]]:
    """The equal-power segmentation (Beal Eqs. 9-14) of each component of an SoS configuration
    (generator.fraction, tail_policy, ...): ``Plan(config, **settings).segments()``."""
    return Plan(config, **settings).segments()

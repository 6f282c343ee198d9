"""Named parameter sets, one per figure panel of the paper.

Each preset lives in ``presets/<name>.toml`` (a valid configuration file, see
:mod:`rollerracer.io`) and cites its figure and caption. The parameters are those printed in
the captions and panels (see ``paper-figures.md`` of the project): b1 = b2 = 0 and k1 = k2 = 0
where a caption gives none; where a panel and its caption disagree the panel wins and the file
says so (fig4b: β = 3π/2; fig10a-c: α and β as labelled on each panel).

Initial state: every run starts from rest, v1(0) = ψ(0) = x(0) = y(0) = 0. The captions say
"t = 0, v2 = 0", but v2 is not free: the constraints give v2 = -c1 ω with
ω = -(v1 sin φ + c2 φ') / S1, S1 = c1 cos φ + c2. At t = 0 with β = 0, φ = 0 and φ' = αΩ, so
v2(0) = c1 c2 α Ω / (c1 + c2) ≠ 0 whatever v1(0) is: "v2 = 0" cannot hold. (For β ≠ 0 it
would need the moving start v1(0) = -c2 α Ω / sin β.) The text says the racer "starts from
rest", which we read as v1(0) = 0 for every preset.

The time spans ``t_end`` are not printed in the paper; the defaults cover the span of each
panel's axis (or of the motion described) and can be changed with ``--t-end``.

Beyond the paper: a preset may give a ``[physical]`` table (masses, offsets, central moments,
wheels; :class:`~rollerracer.params.PhysicalParams`) instead of ``[params]``; its reduced
parameters follow from it.  ``toy`` (a child on a Roller Racer, SI units) is such a preset: the
skidding engine needs the physical parameters.  :func:`paper_preset_names` lists the presets
of the paper's figures only.
"""

from __future__ import annotations

import dataclasses
import functools
import re
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from typing import Any

from .controls import flat_control_keys
from .errors import ConfigError
from .io import INITIAL_KEYS, PARAM_KEYS, PHYSICAL_KEYS, loads_config, validate_config
from .params import PhysicalParams, ReducedParams
from .scenario import FLOOR_OVERRIDE_KEYS, Provenance, Scenario, ScenarioView

__all__ = [
    "Preset",
    "preset",
    "preset_names",
    "paper_preset_names",
    "hinge_preset_names",
    "chain_preset_names",
    "override_keys",
    "provenance",
]


def override_keys(control: Any, physical: bool = False) -> tuple[str, ...]:
    """The flat keys accepted by :meth:`Preset.with_overrides` for a preset with ``control``.

    The vehicle's fields (ReducedParams, or PhysicalParams when ``physical``), the scalar
    fields of the control (alpha, Omega, beta for a harmonic control; Omega, a0 for a Fourier
    one), the initial-state keys, the horizon (t0, t_end) and the floor (mu, N1, N2, gravity).
    """
    scalars = flat_control_keys(control)
    return (*(PHYSICAL_KEYS if physical else PARAM_KEYS), *scalars, *INITIAL_KEYS, "t0",
            "t_end", *FLOOR_OVERRIDE_KEYS)  # fmt: skip


@dataclass(frozen=True)
class Preset(ScenarioView):
    """A named scenario with its source: metadata plus a :class:`~rollerracer.Scenario`.

    The scenario's fields read through as before: ``params`` (reduced), ``physical`` (or
    None), ``control``, ``initial`` (the ``[initial]`` table), ``state``, ``t_end``,
    ``floor``, ``units``.

    Attributes
    ----------
    name
        short name (``fig3`` ...), the file name of the preset.
    figure
        the figure panel it reproduces (``"Fig. 3"``).
    source
        citation of the figure and its caption.
    description
        one line on what the run shows.
    scenario
        the problem itself (vehicle, control, state, horizon, floor, units,
        provenance).
    """

    name: str
    figure: str
    source: str
    description: str
    scenario: Scenario

    def __post_init__(self) -> None:
        if not isinstance(self.scenario, Scenario):
            raise ConfigError(f"preset {self.name!r}: scenario must be a Scenario, got "
                              f"{self.scenario!r}")  # fmt: skip

    @property
    def simulation_params(self) -> ReducedParams | PhysicalParams:
        """What to pass to ``simulate``: the physical parameters when known, else the reduced."""
        return self.scenario.vehicle

    def with_scenario(self, scenario: Scenario) -> Preset:
        """The same metadata around another scenario."""
        return dataclasses.replace(self, scenario=scenario)

    def with_overrides(self, mapping: Mapping[str, Any]) -> Preset:
        """Apply flat ``--set``-style overrides such as ``{"alpha": 1.5, "t_end": 300}``.

        Raises
        ------
        ConfigError
            an unknown key; the message lists the allowed ones
            (see :func:`override_keys`).
        InvalidParameterError
            a new value is invalid.
        """
        return self.with_scenario(self.scenario.with_overrides(mapping))

    def with_config(self, config: Mapping[str, Any], where: str = "config") -> Preset:
        """Layer a configuration (as returned by :func:`rollerracer.io.load_config`) on top
        (see :meth:`rollerracer.Scenario.with_config`)."""
        config = validate_config(config, where)
        texts = {k: config[k] for k in ("name", "figure", "source", "description") if k in config}
        scenario = self.scenario.with_config(config, where)
        if scenario.provenance.base is None and self.scenario.provenance.base is not None:
            # no longer the preset's problem: its figure and citation do not describe it
            texts = {"figure": "none (custom)", "source": f"custom ({where})",
                     "description": "a custom scenario", **texts}
            texts.setdefault("name", scenario.name if scenario.name != self.name else "custom")
        return dataclasses.replace(self, **texts, scenario=scenario)

    def as_config(self) -> dict[str, Any]:
        """This preset as a configuration dict (the layout of the preset files)."""
        config = self.scenario.as_config()
        texts = {"name": self.name, "figure": self.figure, "source": self.source,
                 "description": self.description}  # fmt: skip
        return {**texts, **{k: v for k, v in config.items() if k != "name"}}


def _natural_key(name: str) -> tuple[Any, ...]:
    return tuple(int(p) if p.isdigit() else p for p in re.split(r"(\d+)", name))


def _preset_dir() -> Any:
    return resources.files("rollerracer").joinpath("presets")


@functools.cache
def preset_names() -> tuple[str, ...]:
    """Names of the shipped presets in natural order (fig3, fig4a, ..., fig10c)."""
    names = [p.name[: -len(".toml")] for p in _preset_dir().iterdir() if p.name.endswith(".toml")]
    return tuple(sorted(names, key=_natural_key))


def paper_preset_names() -> tuple[str, ...]:
    """The presets of the paper's figure panels (fig3 ... fig10c), without ``toy`` & co."""
    return tuple(name for name in preset_names() if name.startswith("fig"))


@functools.cache
def hinge_preset_names() -> tuple[str, ...]:
    """Names of the presets beyond the paper whose hinge is driven by a torque or a servo
    (``presets/hinge/*.toml``, see docs/hinge.md); :func:`preset` loads them too."""
    folder = _preset_dir().joinpath("hinge")
    names = [p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml")]
    return tuple(sorted(names, key=_natural_key))


@functools.cache
def chain_preset_names() -> tuple[str, ...]:
    """Names of the presets whose vehicle is a chain of platforms (``presets/chains/*.toml``,
    issue 19, see docs/chains.md); :func:`preset` loads them too."""
    folder = _preset_dir().joinpath("chains")
    names = [p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml")]
    return tuple(sorted(names, key=_natural_key))


def _from_config(config: Mapping[str, Any], where: str) -> Preset:
    for key in ("name", "figure", "source", "description"):
        if key not in config:
            raise ConfigError(f"{where}: missing key {key!r}")
    scenario = Scenario.from_config(config, where)
    name = config["name"]
    return Preset(
        name=name,
        figure=config["figure"],
        source=config["source"],
        description=config["description"],
        scenario=dataclasses.replace(scenario, provenance=Provenance(base=name)),
    )


@functools.cache
def preset(name: str) -> Preset:
    """The preset called ``name`` (see :func:`preset_names`).

    Raises:
        ConfigError: unknown name; the message lists the available ones.
    """
    known = (*preset_names(), *hinge_preset_names(), *chain_preset_names())
    if name not in known:
        raise ConfigError(f"unknown preset {name!r}; available: {', '.join(known)}")
    folder = _preset_dir() if name in preset_names() else \
        _preset_dir().joinpath("hinge" if name in hinge_preset_names() else "chains")
    where = f"preset file {name}.toml"
    text = folder.joinpath(f"{name}.toml").read_text(encoding="utf-8")
    result = _from_config(loads_config(text, where), where)
    if result.name != name:
        raise ConfigError(f"{where}: its name is {result.name!r}, expected {name!r}")
    return result


def provenance(problem: Preset | Scenario) -> str:
    """Where a problem comes from, in one line, for file metadata and figure titles.

    ``"preset fig3"`` for a shipped preset unchanged in every value; ``"custom, from fig3 with
    alpha=0.5, k1=0.1"`` listing every value that differs from it (vehicle, control, initial
    state, horizon, floor); ``"custom"`` (with the file it was read from, if any) for a
    scenario not derived from a preset. See :class:`rollerracer.scenario.Provenance`.
    """
    scenario = problem.scenario if isinstance(problem, Preset) else problem
    return scenario.provenance.label()

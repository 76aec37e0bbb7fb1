"""Inputs of the load analysis: the ``[load]`` table of a design file (mm, N, MPa inside).

The keys, their units, defaults, static ranges and docs are the ``scope = "load"`` entries of
the field spec (``params/fields.toml``; :func:`strainwave.params.spec.fields` with
``"load"``): :func:`load_params_from_dict` walks the table against them, the classes below
take their defaults from them and check every value with :func:`spec.check_field`, so a bad
value is an :class:`~strainwave.errors.InputError` naming its TOML key with the standard
message (``load.flexspline.youngs_modulus_GPa: got 5000 GPa; valid range is [1, 1200] GPa;
steel is about 206``).  The checks that relate several values are written here.  Values that
depend on the design (rim thickness, face width per section, CS outer radius, rated torque) are
``None`` here and resolved against a :class:`~strainwave.results.DesignResult` by
:func:`resolve`.

Steel defaults (in the spec, stated in docs/load.md):

* flexspline: a quenched and tempered Ni-Cr-Mo steel of the AISI 4340 / 40CrNiMoA class,
  E = 206 GPa, nu = 0.3, yield 930 MPa, tensile 1080 MPa, fatigue (fully reversed) 480 MPa;
* circular spline: a medium-carbon steel of the AISI 1045 / C45 class, E = 206 GPa, nu = 0.3,
  yield 530 MPa, tensile 780 MPa, fatigue 330 MPa.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError
from ..params import spec
from ..params._checks import _d

__all__ = [
    "Material",
    "LoadParams",
    "ResolvedLoad",
    "FLEXSPLINE_STEEL",
    "CIRCULAR_SPLINE_STEEL",
    "check_load_table",
    "load_params_from_dict",
    "resolve",
]


def _check_owner(obj: object, owner: str) -> None:
    """Type, finiteness, static range and choices of every load field held by ``obj``."""
    for f in spec.fields("load"):
        if f.owner != owner:
            continue
        value = spec.check_field(f, getattr(obj, f.attr))
        if f.kind == "enum" and value is not None:
            object.__setattr__(obj, f.attr, value.value)


@dataclass(frozen=True)
class Material:
    """An isotropic elastic material with its strengths (MPa = N/mm^2).

    ``key`` is the TOML table the values came from (``load.flexspline`` or
    ``load.circular_spline``), whose field spec entries check them.  The defaults are the
    flexspline's; :data:`CIRCULAR_SPLINE_STEEL` holds the circular spline's.
    """

    youngs_modulus: float = _d("load.flexspline.youngs_modulus_GPa")
    poissons_ratio: float = _d("load.flexspline.poissons_ratio")
    yield_strength: float = _d("load.flexspline.yield_strength_MPa")
    tensile_strength: float = _d("load.flexspline.tensile_strength_MPa")
    fatigue_strength: float = _d("load.flexspline.fatigue_strength_MPa")
    key: str = "load.flexspline"

    def __post_init__(self) -> None:
        if self.key not in ("load.flexspline", "load.circular_spline"):
            raise ValueError(f"Material.key must name a [load] material table, got {self.key!r}")
        _check_owner(self, self.key)
        for name in ("yield", "fatigue"):
            v = getattr(self, f"{name}_strength")
            if v > self.tensile_strength:
                raise InputError(
                    spec.field(f"{self.key}.{name}_strength_MPa"),
                    f"got {spec.fmt(v)} MPa, above the tensile strength "
                    f"{spec.fmt(self.tensile_strength)} MPa",
                )

    @classmethod
    def defaults(cls, key: str) -> Material:
        """The default material of the table ``key`` (from the field spec)."""
        names = ("youngs_modulus", "poissons_ratio", "yield_strength", "tensile_strength")
        kw = {f.attr: f.to_internal(f.default) for f in spec.fields("load") if f.owner == key}
        assert set(names) <= set(kw)
        return cls(**kw, key=key)

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)), MPa."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))


FLEXSPLINE_STEEL = Material.defaults("load.flexspline")
CIRCULAR_SPLINE_STEEL = Material.defaults("load.circular_spline")


@dataclass(frozen=True)
class LoadParams:
    """What the load analysis needs beyond the design (mm, N, N*mm, MPa, rad).

    Every attribute is a ``[load]`` key of the field spec (its doc says what it is); ``None``
    means derived from the design by :func:`resolve`.

    Attributes
    ----------
    torques : tuple of float, N*mm
        Output torques to rate (the CS fixed, the WG blocked); > 0.
    rated_torque : float or None, N*mm
        The torque of the stiffness curve's end, the FS stresses and the lost motion at
        +-4 %; None: the largest of ``torques``.
    flexspline, circular_spline : Material
    rim_thickness : float or None, mm
        FS rim below the tooth root; None: 2 (rf1 - r_m), the rim the neutral radius implies.
    wall_thickness : float or None, mm
        FS cup wall between the diaphragm and the teeth; None: the rim thickness.
    diaphragm_thickness : float or None, mm; None: the wall thickness.
    hub_radius : float or None, mm
        Outer radius of the rigid output hub inside the diaphragm; None: 0.4 r_m.
    root_fillet_radius : float or None, mm
        FS tooth-root fillet for the stress-correction factor; None: 0.3 m.
    cs_outer_radius : float or None, mm
        None: ``cup.circular_spline_outer_radius`` of the design, else 1.35 r2.
    wave_generator_radial_stiffness : float, N/mm
        Radial stiffness of the wave generator (cam and bearing) at each wave's mesh.
    face_widths : tuple of float or None, mm
        Face width each section stands for; None: the trapezoid weights of the section
        positions (b/(2(N-1)) at the two ends, b/(N-1) inside), which sum to b.
    phases : int
        Mesh positions per tooth pitch at which the load is solved (tooth 0 at the major axis
        plus phases - 1 equal shifts).
    fe_refinement : int
        FE mesh level (1 the default mesh, each step halves the element size).
    plane : str
        ``"strain"`` (face width >> tooth height) or ``"stress"`` for the teeth.
    stiffness_limits : tuple of two floats or None, N*mm
        T1, T2 of the torsional-stiffness fit; None: fitted (least squares over the curve).
    curve_points : int
        Torques of the wind-up curve from 0 to the rated torque.
    """

    torques: tuple[float, ...]
    rated_torque: float | None = _d("load.rated_torque_Nm")
    flexspline: Material = FLEXSPLINE_STEEL
    circular_spline: Material = CIRCULAR_SPLINE_STEEL
    rim_thickness: float | None = _d("load.flexspline.rim_thickness_mm")
    wall_thickness: float | None = _d("load.flexspline.wall_thickness_mm")
    diaphragm_thickness: float | None = _d("load.flexspline.diaphragm_thickness_mm")
    hub_radius: float | None = _d("load.flexspline.hub_radius_mm")
    root_fillet_radius: float | None = _d("load.flexspline.root_fillet_radius_mm")
    cs_outer_radius: float | None = _d("load.circular_spline.outer_radius_mm")
    wave_generator_radial_stiffness: float = _d("load.wave_generator.radial_stiffness_N_per_um")
    face_widths: tuple[float, ...] | None = _d("load.face_width_per_section_mm")
    phases: int = _d("load.phases")
    fe_refinement: int = _d("load.fe.refinement")
    plane: str = _d("load.fe.plane")
    stiffness_limits: tuple[float, float] | None = _d("load.stiffness_limits_Nm")
    curve_points: int = _d("load.curve_points")

    def __post_init__(self) -> None:
        if not self.torques:
            raise InputError(spec.field("load.torque_Nm"), "give at least one torque (N*m)")
        if self.face_widths is not None and not self.face_widths:
            raise InputError(
                spec.field("load.face_width_per_section_mm"), "give one width per section"
            )
        _check_owner(self, "load")
        if self.stiffness_limits is not None:
            f = spec.field("load.stiffness_limits_Nm")
            lim = self.stiffness_limits
            if len(lim) != 2:
                raise InputError(f, f"give [T1, T2], got {len(lim)} values")
            if not lim[0] < lim[1]:
                t1, t2 = (spec.fmt(x) for x in f.to_toml(tuple(lim)))
                raise InputError(f, f"got [{t1}, {t2}] N*m; need 0 < T1 < T2")

    @property
    def plane_strain(self) -> bool:
        """True for plane strain in the tooth FE model."""
        return self.plane == "strain"


@dataclass(frozen=True)
class ResolvedLoad:
    """:class:`LoadParams` with every design-dependent default filled in (mm, N*mm)."""

    params: LoadParams
    rated_torque: float
    rim_thickness: float
    wall_thickness: float
    diaphragm_thickness: float
    hub_radius: float
    root_fillet_radius: float
    cs_outer_radius: float
    face_widths: tuple[float, ...]
    notes: list[str] = field(default_factory=list)


def resolve(lp: LoadParams, result: Any) -> ResolvedLoad:
    """Fill the design-dependent defaults of ``lp`` from a DesignResult; check them."""
    g = result.geometry
    cup = result.params.cup
    n = len(result.sections)
    rim = lp.rim_thickness if lp.rim_thickness is not None else 2.0 * (g.rf1 - g.neutral_radius)
    if rim <= 0 or rim >= g.rf1:
        raise InputError(
            "load.flexspline.rim_thickness_mm",
            f"got {rim:g} mm; must be > 0 and below the root radius {g.rf1:g} mm",
        )
    wall = lp.wall_thickness if lp.wall_thickness is not None else rim
    dia = lp.diaphragm_thickness if lp.diaphragm_thickness is not None else wall
    hub = lp.hub_radius if lp.hub_radius is not None else 0.4 * g.neutral_radius
    if hub >= g.neutral_radius:
        raise InputError(
            "load.flexspline.hub_radius_mm",
            f"got {hub:g} mm; must be below the neutral radius {g.neutral_radius:g} mm",
        )
    fillet = lp.root_fillet_radius if lp.root_fillet_radius is not None else 0.3 * g.module
    rf2 = max(s.profile.root_radius for s in result.sections)
    if lp.cs_outer_radius is not None:
        ro = lp.cs_outer_radius
    elif getattr(cup, "circular_spline_outer_radius", None):
        ro = float(cup.circular_spline_outer_radius)
    else:
        ro = 1.35 * g.r2
    if ro <= rf2 + 0.5 * g.module:
        raise InputError(
            "load.circular_spline.outer_radius_mm",
            f"got {ro:g} mm; must exceed the CS root radius {rf2:.4f} mm by at least m/2",
        )
    if lp.face_widths is not None:
        if len(lp.face_widths) != n:
            raise InputError(
                "load.face_width_per_section_mm",
                f"got {len(lp.face_widths)} widths for {n} sections; give one per section",
            )
        widths = tuple(lp.face_widths)
    elif n == 1:
        widths = (cup.face_width,)
    else:
        step = cup.face_width / (n - 1)
        widths = tuple(step / 2 if k in (0, n - 1) else step for k in range(n))
    rated = lp.rated_torque if lp.rated_torque is not None else max(lp.torques)
    return ResolvedLoad(lp, rated, rim, wall, dia, hub, fillet, ro, widths)


# --- the [load] table ------------------------------------------------------------------------


def _value(f: spec.Field, v: Any) -> Any:
    """A TOML value of ``f`` type-checked and converted to internal units (range: later)."""
    if f.kind in ("int", "float"):
        spec.check_number(f, v)
        return f.to_internal(v if f.kind == "int" else float(v))
    if f.kind == "float_list":
        items = v if isinstance(v, list) else [v]
        return tuple(f.to_internal(spec.check_number(f, x)) for x in items)
    if f.kind == "enum":
        assert f.choices is not None
        if not isinstance(v, str):
            raise InputError(f, f"got {v!r}; valid options are {f.range_text()}")
        return v
    raise AssertionError(f"no reader for kind {f.kind!r}")  # pragma: no cover


def _walk(path: str, table: Any, out: dict[str, Any]) -> None:
    """Every key of ``table`` (at ``path``) against the load fields; sub-tables recursively."""
    if not isinstance(table, dict):
        raise InputError(path, f"must be a table, got {type(table).__name__}")
    own = {f.name: f for f in spec.fields("load") if f.table == path}
    subs = {
        f.table[len(path) + 1 :].split(".")[0]
        for f in spec.fields("load")
        if f.table.startswith(path + ".")
    }
    for name, v in table.items():
        if name in own:
            out[own[name].key] = _value(own[name], v)
        elif name in subs:
            _walk(f"{path}.{name}", v, out)
        else:
            valid = ", ".join(sorted(set(own) | subs))
            raise InputError(f"{path}.{name}", f"unknown key; valid keys: {valid}")


def check_load_table(table: Any) -> None:
    """Check a design file's ``[load]`` table the way ``strainwave load`` reads it (unknown keys,
    types, ranges, the stiffness limits), ``torque_Nm`` optional (``--torque`` can give it), so
    that the other commands, which accept the table and ignore it, refuse what ``strainwave
    load`` would refuse, with the same message.

    Raises
    ------
    InputError
        Naming the ``load.*`` key and its valid range.
    """
    given_torque = isinstance(table, dict) and "torque_Nm" in table
    load_params_from_dict(table, None if given_torque else [1.0])


def load_params_from_dict(
    table: dict[str, Any] | None, torques_nm: list[float] | None = None
) -> LoadParams:
    """LoadParams from the parsed ``[load]`` table (N*m, GPa, MPa, mm, um as in its keys).

    ``torques_nm`` (from ``--torque``) replaces ``load.torque_Nm`` when given.

    Example
    -------
    >>> load_params_from_dict({"torque_Nm": [20, 40]}).torques
    (20000.0, 40000.0)
    """
    given: dict[str, Any] = {}
    _walk("load", table if table is not None else {}, given)
    torque = spec.field("load.torque_Nm")
    if torques_nm is not None:
        given[torque.key] = _value(torque, list(torques_nm))
    elif torque.key not in given:
        raise InputError(torque, "is required (in [load] or as --torque T [T ...])")
    kw: dict[str, Any] = {}
    materials: dict[str, dict[str, Any]] = {"load.flexspline": {}, "load.circular_spline": {}}
    for key, v in given.items():
        f = spec.field(key)
        if f.owner == "load":
            kw[f.attr] = v
        else:
            materials[f.owner][f.attr] = v
    for owner, attr in (
        ("load.flexspline", "flexspline"),
        ("load.circular_spline", "circular_spline"),
    ):
        if materials[owner]:
            base = Material.defaults(owner)
            d = {a: getattr(base, a) for a in materials[owner]} | materials[owner]
            kw[attr] = Material(**{**base.__dict__, **d})
    return LoadParams(**kw)

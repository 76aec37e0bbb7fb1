"""Inputs of the load analysis: the ``[load]`` table of a design file (mm, N, MPa inside).

The table is read by :func:`load_params_from_dict`; every bad value is an
:class:`~strainwave.errors.InputError` naming its TOML key (``load.torque_Nm``,
``load.flexspline.youngs_modulus_GPa`` ...).  Values that depend on the design (rim thickness,
face width per section, CS outer radius, rated torque) are ``None`` here and resolved against a
:class:`~strainwave.results.DesignResult` by :func:`resolve`.

Steel defaults (stated in docs/load.md):

* flexspline: a quenched and tempered Ni-Cr-Mo steel of the AISI 4340 / 40CrNiMoA class,
  E = 206 GPa, nu = 0.3, yield 930 MPa, tensile 1080 MPa, fatigue (fully reversed) 480 MPa;
* circular spline: a medium-carbon steel of the AISI 1045 / C45 class, E = 206 GPa, nu = 0.3,
  yield 530 MPa, tensile 780 MPa, fatigue 330 MPa.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError

__all__ = [
    "Material",
    "LoadParams",
    "ResolvedLoad",
    "FLEXSPLINE_STEEL",
    "CIRCULAR_SPLINE_STEEL",
    "load_params_from_dict",
    "resolve",
]


@dataclass(frozen=True)
class Material:
    """An isotropic elastic material with its strengths (MPa = N/mm^2).

    ``key`` is the TOML table the values came from, for messages.
    """

    youngs_modulus: float = 206_000.0
    poissons_ratio: float = 0.3
    yield_strength: float = 930.0
    tensile_strength: float = 1080.0
    fatigue_strength: float = 480.0
    key: str = "load.flexspline"

    def __post_init__(self) -> None:
        k = self.key
        e = self.youngs_modulus
        if not (math.isfinite(e) and 1_000.0 <= e <= 1_200_000.0):
            raise InputError(
                f"{k}.youngs_modulus_GPa",
                f"got {e / 1e3:g} GPa; must lie in [1, 1200] GPa (steel is about 206)",
            )
        nu = self.poissons_ratio
        if not (math.isfinite(nu) and 0.0 <= nu < 0.5):
            raise InputError(
                f"{k}.poissons_ratio", f"got {nu:g}; must lie in [0, 0.5) (steel is about 0.3)"
            )
        for name, v in (
            ("yield_strength_MPa", self.yield_strength),
            ("tensile_strength_MPa", self.tensile_strength),
            ("fatigue_strength_MPa", self.fatigue_strength),
        ):
            if not (math.isfinite(v) and 0.0 < v <= 10_000.0):
                raise InputError(f"{k}.{name}", f"got {v:g} MPa; must lie in (0, 10000] MPa")
        if self.yield_strength > self.tensile_strength:
            raise InputError(
                f"{k}.yield_strength_MPa",
                f"got {self.yield_strength:g} MPa, above the tensile strength "
                f"{self.tensile_strength:g} MPa",
            )
        if self.fatigue_strength > self.tensile_strength:
            raise InputError(
                f"{k}.fatigue_strength_MPa",
                f"got {self.fatigue_strength:g} MPa, above the tensile strength "
                f"{self.tensile_strength:g} MPa",
            )

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)), MPa."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))


FLEXSPLINE_STEEL = Material()
CIRCULAR_SPLINE_STEEL = Material(206_000.0, 0.3, 530.0, 780.0, 330.0, key="load.circular_spline")


@dataclass(frozen=True)
class LoadParams:
    """What the load analysis needs beyond the design (mm, N, N*mm, MPa, rad).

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
    plane_strain : bool
        Plane strain (True, face width >> tooth height) or plane stress for the teeth.
    stiffness_limits : tuple of two floats or None, N*mm
        T1, T2 of the torsional-stiffness fit; None: fitted (least squares over the curve).
    curve_points : int
        Torques of the wind-up curve from 0 to the rated torque.
    """

    torques: tuple[float, ...] = (10_000.0,)
    rated_torque: float | None = None
    flexspline: Material = FLEXSPLINE_STEEL
    circular_spline: Material = CIRCULAR_SPLINE_STEEL
    rim_thickness: float | None = None
    wall_thickness: float | None = None
    diaphragm_thickness: float | None = None
    hub_radius: float | None = None
    root_fillet_radius: float | None = None
    cs_outer_radius: float | None = None
    wave_generator_radial_stiffness: float = 50_000.0
    face_widths: tuple[float, ...] | None = None
    phases: int = 4
    fe_refinement: int = 1
    plane_strain: bool = True
    stiffness_limits: tuple[float, float] | None = None
    curve_points: int = 16

    def __post_init__(self) -> None:
        if not self.torques:
            raise InputError("load.torque_Nm", "give at least one torque (N*m)")
        for t in self.torques:
            if not (math.isfinite(t) and t > 0.0):
                raise InputError(
                    "load.torque_Nm", f"got {t / 1e3:g} N*m; every torque must be > 0 N*m"
                )
        if self.rated_torque is not None and not (
            math.isfinite(self.rated_torque) and self.rated_torque > 0
        ):
            raise InputError(
                "load.rated_torque_Nm", f"got {self.rated_torque / 1e3:g} N*m; must be > 0"
            )
        for key, v in (
            ("load.flexspline.rim_thickness_mm", self.rim_thickness),
            ("load.flexspline.wall_thickness_mm", self.wall_thickness),
            ("load.flexspline.diaphragm_thickness_mm", self.diaphragm_thickness),
            ("load.flexspline.hub_radius_mm", self.hub_radius),
            ("load.flexspline.root_fillet_radius_mm", self.root_fillet_radius),
            ("load.circular_spline.outer_radius_mm", self.cs_outer_radius),
        ):
            if v is not None and not (math.isfinite(v) and 0.0 < v <= 10_000.0):
                raise InputError(key, f"got {v:g} mm; must lie in (0, 10000] mm")
        k = self.wave_generator_radial_stiffness
        if not (math.isfinite(k) and k > 0):
            raise InputError(
                "load.wave_generator.radial_stiffness_N_per_um", f"got {k / 1e3:g}; must be > 0"
            )
        if self.face_widths is not None:
            for w in self.face_widths:
                if not (math.isfinite(w) and w > 0):
                    raise InputError(
                        "load.face_width_per_section_mm", f"got {w:g} mm; every width must be > 0"
                    )
        if not 1 <= self.phases <= 64:
            raise InputError("load.phases", f"got {self.phases}; must lie in [1, 64]")
        if not 0 <= self.fe_refinement <= 4:
            raise InputError("load.fe.refinement", f"got {self.fe_refinement}; must lie in [0, 4]")
        if not 4 <= self.curve_points <= 400:
            raise InputError("load.curve_points", f"got {self.curve_points}; must lie in [4, 400]")
        if self.stiffness_limits is not None:
            t1, t2 = self.stiffness_limits
            if not (math.isfinite(t1) and math.isfinite(t2) and 0 < t1 < t2):
                raise InputError(
                    "load.stiffness_limits_Nm",
                    f"got [{t1 / 1e3:g}, {t2 / 1e3:g}] N*m; need 0 < T1 < T2",
                )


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

_MATERIAL_KEYS = {
    "youngs_modulus_GPa": ("youngs_modulus", 1e3),
    "poissons_ratio": ("poissons_ratio", 1.0),
    "yield_strength_MPa": ("yield_strength", 1.0),
    "tensile_strength_MPa": ("tensile_strength", 1.0),
    "fatigue_strength_MPa": ("fatigue_strength", 1.0),
}
_FS_GEOMETRY = {
    "rim_thickness_mm": "rim_thickness",
    "wall_thickness_mm": "wall_thickness",
    "diaphragm_thickness_mm": "diaphragm_thickness",
    "hub_radius_mm": "hub_radius",
    "root_fillet_radius_mm": "root_fillet_radius",
}
_TOP = {
    "torque_Nm",
    "rated_torque_Nm",
    "flexspline",
    "circular_spline",
    "wave_generator",
    "face_width_per_section_mm",
    "phases",
    "fe",
    "stiffness_limits_Nm",
    "curve_points",
}


def _number(key: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise InputError(key, f"must be a number, got {type(v).__name__} {v!r}")
    x = float(v)
    if not math.isfinite(x):
        raise InputError(key, f"must be finite, got {v!r}")
    return x


def _integer(key: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise InputError(key, f"must be an integer, got {v!r}")
    return int(v)


def _numbers(key: str, v: Any) -> tuple[float, ...]:
    items = v if isinstance(v, list) else [v]
    return tuple(_number(key, x) for x in items)


def _table(key: str, v: Any, allowed: set[str]) -> dict[str, Any]:
    if not isinstance(v, dict):
        raise InputError(key, f"must be a table, got {type(v).__name__}")
    unknown = sorted(set(v) - allowed)
    if unknown:
        raise InputError(
            f"{key}.{unknown[0]}", f"unknown key; valid keys: {', '.join(sorted(allowed))}"
        )
    return v


def _material(key: str, v: Any, base: Material, extra: set[str]) -> tuple[Material, dict]:
    t = _table(key, v, set(_MATERIAL_KEYS) | extra)
    kw: dict[str, Any] = {}
    for name, (attr, scale) in _MATERIAL_KEYS.items():
        if name in t:
            kw[attr] = _number(f"{key}.{name}", t[name]) * scale
    d = {attr: getattr(base, attr) for attr, _ in _MATERIAL_KEYS.values()}
    d.update(kw)
    return Material(**d, key=key), {k: t[k] for k in extra if k in t}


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
    t = _table("load", table if table is not None else {}, _TOP)
    kw: dict[str, Any] = {}
    if torques_nm is not None:
        kw["torques"] = tuple(_number("--torque", x) * 1e3 for x in torques_nm)
    elif "torque_Nm" in t:
        kw["torques"] = tuple(x * 1e3 for x in _numbers("load.torque_Nm", t["torque_Nm"]))
    else:
        raise InputError("load.torque_Nm", "is required (in [load] or as --torque T [T ...])")
    if "rated_torque_Nm" in t:
        kw["rated_torque"] = _number("load.rated_torque_Nm", t["rated_torque_Nm"]) * 1e3
    if "flexspline" in t:
        mat, geo = _material(
            "load.flexspline", t["flexspline"], FLEXSPLINE_STEEL, set(_FS_GEOMETRY)
        )
        kw["flexspline"] = mat
        for name, attr in _FS_GEOMETRY.items():
            if name in geo:
                kw[attr] = _number(f"load.flexspline.{name}", geo[name])
    if "circular_spline" in t:
        mat, geo = _material(
            "load.circular_spline",
            t["circular_spline"],
            CIRCULAR_SPLINE_STEEL,
            {"outer_radius_mm"},
        )
        kw["circular_spline"] = mat
        if "outer_radius_mm" in geo:
            kw["cs_outer_radius"] = _number(
                "load.circular_spline.outer_radius_mm", geo["outer_radius_mm"]
            )
    if "wave_generator" in t:
        wg = _table("load.wave_generator", t["wave_generator"], {"radial_stiffness_N_per_um"})
        if "radial_stiffness_N_per_um" in wg:
            kw["wave_generator_radial_stiffness"] = 1e3 * _number(
                "load.wave_generator.radial_stiffness_N_per_um", wg["radial_stiffness_N_per_um"]
            )
    if "face_width_per_section_mm" in t:
        kw["face_widths"] = _numbers(
            "load.face_width_per_section_mm", t["face_width_per_section_mm"]
        )
    if "phases" in t:
        kw["phases"] = _integer("load.phases", t["phases"])
    if "curve_points" in t:
        kw["curve_points"] = _integer("load.curve_points", t["curve_points"])
    if "fe" in t:
        fe = _table("load.fe", t["fe"], {"refinement", "plane"})
        if "refinement" in fe:
            kw["fe_refinement"] = _integer("load.fe.refinement", fe["refinement"])
        if "plane" in fe:
            if fe["plane"] not in ("strain", "stress"):
                raise InputError("load.fe.plane", f'got {fe["plane"]!r}; valid: "strain", "stress"')
            kw["plane_strain"] = fe["plane"] == "strain"
    if "stiffness_limits_Nm" in t:
        lim = _numbers("load.stiffness_limits_Nm", t["stiffness_limits_Nm"])
        if len(lim) != 2:
            raise InputError("load.stiffness_limits_Nm", f"give [T1, T2], got {len(lim)} values")
        kw["stiffness_limits"] = (lim[0] * 1e3, lim[1] * 1e3)
    return LoadParams(**kw)

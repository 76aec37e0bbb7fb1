"""The field spec: one declarative description of every design parameter.

Each :class:`Field` says where the parameter lives in a design file (its TOML key path, in the
unit the key's suffix names), which Python attribute of which ``...Params`` class holds it (in
mm and radians), its type, default, valid range or choices and the reason for them, a one-line
doc, and which tooth form / wave-generator shape / coning law it belongs to.  Everything that
lists parameters is generated from this table: the validation of the ``...Params`` classes, the
TOML loader (:mod:`strainwave.io.config`), ``strainwave examples --show``, the error messages
and the parameter table of ``docs/formats.md`` (:func:`markdown_table`).

>>> f = field("gear.module_mm")
>>> f.attr, f.unit, f.lo, f.hi
('module', 'mm', 0.05, 10.0)
>>> [g.key for g in fields() if g.applies_to("wave_generator.shape", "four_roller")][:1]
['wave_generator.installation_angle_deg']
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import Any

from ..enums import ConingLaw, FitMethod, Kinematics, ToothProfile, WaveGeneratorShape
from ..errors import InputError

__all__ = [
    "Field",
    "REQUIRED",
    "fields",
    "field",
    "field_of",
    "tables",
    "fmt",
    "check_field",
    "markdown_table",
]


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: Default of a parameter a design file must give.
REQUIRED: Any = _Required()


@dataclass(frozen=True)
class Field:
    """One design parameter.

    Attributes
    ----------
    key : TOML key path, e.g. ``"gear.module_mm"`` (table path + key).
    owner : the Params class attribute path that holds it (``"gear"``, ``"gear.dcta"``, ...).
    attr : the Python attribute (``"module"``), in mm / rad.
    kind : ``"int"``, ``"float"``, ``"bool"``, ``"str"``, ``"enum"``, ``"str_list"``,
        ``"pairs"`` (a sub-table of two equal-length number arrays) or ``"file"``.
    unit : unit of the TOML value: ``"mm"``, ``"deg"``, ``"um"`` or ``""``.
    default : TOML-unit default, ``None`` (optional, derived when absent) or :data:`REQUIRED`.
    lo, hi : static bounds in TOML units (None: unbounded); ``lo_open`` / ``hi_open``.
    choices : an Enum class for ``kind == "enum"``.
    reason : why the range is what it is (shown in the error).
    doc : one line for the docs, forms and ``examples --show``.
    when : ``((selector key, allowed values), ...)``: the parameter is used only when every
        selector (``gear.tooth_profile``, ``wave_generator.shape``, ``cup.coning``) has one of
        its allowed values.
    columns : for ``kind == "pairs"``, the two array names.
    """

    key: str
    owner: str
    attr: str
    kind: str
    doc: str
    unit: str = ""
    default: Any = None
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: type[Enum] | None = None
    reason: str = ""
    when: tuple[tuple[str, tuple[str, ...]], ...] | None = None
    columns: tuple[str, str] | None = None

    @property
    def table(self) -> str:
        """The TOML table path (``"gear"``, ``"gear.dcta"``, ``""`` for top-level keys)."""
        return self.key.rpartition(".")[0]

    @property
    def name(self) -> str:
        """The key inside its table."""
        return self.key.rpartition(".")[2]

    @property
    def required(self) -> bool:
        """True when a design file must give this parameter."""
        return self.default is REQUIRED

    def applies_to(self, selector: str, value: str) -> bool:
        """True if the parameter is used when ``selector`` has ``value``."""
        return self.when is not None and any(
            sel == selector and value in allowed for sel, allowed in self.when
        )

    def used_with(self, selection: dict[str, str]) -> bool:
        """True if the parameter is used for the selector values in ``selection``."""
        return self.unmet(selection) is None

    def unmet(self, selection: dict[str, str]) -> tuple[str, tuple[str, ...]] | None:
        """The first condition of ``when`` that ``selection`` does not meet, or None."""
        for sel, allowed in self.when or ():
            if sel in selection and selection[sel] not in allowed:
                return sel, allowed
        return None

    def to_internal(self, value: Any) -> Any:
        """TOML units -> mm / rad (degrees become radians, micrometres millimetres)."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            return value
        if self.unit == "deg":
            return math.radians(value)
        if self.unit == "um":
            return value * 1e-3
        return value

    def to_toml(self, value: Any) -> Any:
        """mm / rad -> the TOML unit of the key."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            return value
        if self.unit == "deg":
            return math.degrees(value)
        if self.unit == "um":
            return value * 1e3
        return value

    def range_text(self) -> str:
        """The valid range as ``[lo, hi]`` in TOML units (or the choices)."""
        if self.choices is not None:
            return ", ".join(repr(m.value) for m in self.choices)  # type: ignore[attr-defined]
        if self.lo is None and self.hi is None:
            return ""
        left = "(" if self.lo_open or self.lo is None else "["
        right = ")" if self.hi_open or self.hi is None else "]"
        lo = "-inf" if self.lo is None else fmt(self.lo)
        hi = "inf" if self.hi is None else fmt(self.hi)
        u = f" {self.unit}" if self.unit else ""
        return f"{left}{lo}, {hi}{right}{u}"


def fmt(value: Any) -> str:
    """A number the way a user would write it: ``0.0009``, not ``0.0008999999999999999``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if not math.isfinite(value):
            return repr(value)
        return f"{value:.12g}"
    if isinstance(value, int):
        return str(value)
    return repr(value)


_G, _D, _W, _C, _A = "gear", "gear.dcta", "wave_generator", "cup", "analysis"
_Cond = tuple[tuple[str, tuple[str, ...]], ...]
_INV: _Cond = (("gear.tooth_profile", ("involute",)),)
_DCTA: _Cond = (("gear.tooth_profile", ("dcta",)),)


def _shape(*names: str) -> _Cond:
    return (("wave_generator.shape", names),)


_NOT_MEASURED = _shape("cos2", "four_roller", "table", "elliptical_cam", "two_disc")


def _coning(name: str) -> _Cond:
    return (("cup.coning", (name,)), *_NOT_MEASURED)


_FIELDS: tuple[Field, ...] = (
    Field(
        "name",
        "",
        "name",
        "str",
        "design name (shown in the report and the outputs)",
        default="design",
    ),
    Field(
        "notes",
        "",
        "notes",
        "str_list",
        "notes on the inputs (inferred values, sources), shown in the report",
        default=(),
    ),
    # [gear]
    Field(
        "gear.tooth_count_flexspline",
        _G,
        "tooth_count_flexspline",
        "int",
        "z1, teeth of the flexspline (external)",
        default=REQUIRED,
        lo=20,
        hi=2000,
        reason="strain wave gears have 50-400 teeth; the limits keep the sampling sane",
    ),
    Field(
        "gear.tooth_count_circular_spline",
        _G,
        "tooth_count_circular_spline",
        "int",
        "z2, teeth of the circular spline (internal); z2 - z1 a positive multiple of wave_count",
        default=REQUIRED,
        lo=22,
        hi=2100,
        reason="z2 - z1 must be a positive multiple of the wave count",
    ),
    Field(
        "gear.module_mm",
        _G,
        "module",
        "float",
        "m, module",
        unit="mm",
        default=REQUIRED,
        lo=0.05,
        hi=10.0,
        reason="0.1-1 mm is usual for strain wave gears",
    ),
    Field(
        "gear.pressure_angle_deg",
        _G,
        "pressure_angle",
        "float",
        "alpha0, standard pressure angle of the involutes (also sets the base circles)",
        unit="deg",
        default=20.0,
        lo=10.0,
        hi=40.0,
    ),
    Field(
        "gear.profile_shift_flexspline",
        _G,
        "profile_shift_flexspline",
        "float",
        "x1, FS profile shift (standard convention s1 = m (pi/2 + 2 x1 tan alpha0))",
        default=0.0,
        lo=-2.0,
        hi=6.0,
        reason="larger shifts point the tooth",
    ),
    Field(
        "gear.addendum_coefficient",
        _G,
        "addendum_coefficient",
        "float",
        "ha*, addendum coefficient of the involute teeth",
        default=1.0,
        lo=0.3,
        hi=1.5,
        when=_INV,
    ),
    Field(
        "gear.dedendum_clearance_coefficient",
        _G,
        "dedendum_clearance_coefficient",
        "float",
        "c*, tip clearance coefficient (FS root rf1 = r1 - (ha* + c* - x1) m)",
        default=0.35,
        lo=0.0,
        hi=1.0,
    ),
    Field(
        "gear.flexspline_tip_radius_mm",
        _G,
        "flexspline_tip_radius",
        "float",
        "ra1, FS tip radius (default r1 + (ha* + x1 - tip_reduction_coefficient) m)",
        unit="mm",
        lo=0.0,
        lo_open=True,
        reason="above the FS root circle and not above the standard tip circle",
    ),
    Field(
        "gear.tip_reduction_coefficient",
        _G,
        "tip_reduction_coefficient",
        "float",
        "k, FS tip reduction used when flexspline_tip_radius_mm is not given",
        default=0.0,
        lo=0.0,
        hi=1.0,
        when=_INV,
    ),
    Field(
        "gear.neutral_radius_mm",
        _G,
        "neutral_radius",
        "float",
        "r_m, radius of the undeformed neutral line (default rf1 - rim_thickness/2, rim 1 m thick)",
        unit="mm",
        lo=0.0,
        lo_open=True,
        reason="the neutral line lies inside the rim, below the FS root circle",
    ),
    Field(
        "gear.rim_thickness_mm",
        _G,
        "rim_thickness",
        "float",
        "FS wall thickness below the tooth root (used when neutral_radius_mm is not given)",
        unit="mm",
        lo=0.0,
        lo_open=True,
    ),
    Field(
        "gear.flexspline_form_radius_mm",
        _G,
        "flexspline_form_radius",
        "float",
        "lowest radius of the FS active flank (default rf1 + 0.2 m; DCTA rf1 + 0.02 m)",
        unit="mm",
        lo=0.0,
        lo_open=True,
        reason="the active flank starts above the root and the base circle",
    ),
    Field(
        "gear.circular_spline_tip_radius_mm",
        _G,
        "circular_spline_tip_radius",
        "float",
        "ra2 of the reference section (default: standard relation with the fitted x2)",
        unit="mm",
        lo=0.0,
        lo_open=True,
        reason="the CS tip circle must lie outside the CS base circle",
    ),
    Field(
        "gear.circular_spline_root_radius_mm",
        _G,
        "circular_spline_root_radius",
        "float",
        "rf2 of the reference section (default: standard relation with the fitted x2)",
        unit="mm",
        lo=0.0,
        lo_open=True,
        reason="the CS root circle lies outside its tip",
    ),
    Field(
        "gear.circular_spline_radii_follow_shift",
        _G,
        "circular_spline_radii_follow_shift",
        "bool",
        "given CS radii move with x2 along the axis (false: the same in every section)",
        default=True,
        when=_INV,
    ),
    Field(
        "gear.wave_count",
        _G,
        "wave_count",
        "int",
        "number of waves of the wave generator",
        default=2,
        lo=2,
        hi=3,
        reason="strainwave models double-wave (2) and triple-wave (3) drives",
    ),
    Field(
        "gear.tooth_profile",
        _G,
        "tooth_profile",
        "enum",
        "FS tooth form",
        default="involute",
        choices=ToothProfile,
    ),
    # [gear.dcta]
    Field(
        "gear.dcta.pressure_angle_deg",
        _D,
        "pressure_angle",
        "float",
        "inclination of the common tangent from the tooth axis",
        unit="deg",
        default=20.0,
        lo=5.0,
        hi=40.0,
        when=_DCTA,
    ),
    Field(
        "gear.dcta.addendum_coefficient",
        _D,
        "addendum_coefficient",
        "float",
        "ha*, addendum of the DCTA tooth (x m)",
        default=0.9,
        lo=0.2,
        hi=1.5,
        when=_DCTA,
    ),
    Field(
        "gear.dcta.dedendum_coefficient",
        _D,
        "dedendum_coefficient",
        "float",
        "hf*, dedendum of the DCTA tooth (x m)",
        default=1.0,
        lo=0.2,
        hi=1.8,
        when=_DCTA,
    ),
    Field(
        "gear.dcta.addendum_arc_radius_coefficient",
        _D,
        "addendum_arc_radius_coefficient",
        "float",
        "rho_a*, convex addendum arc radius (x m)",
        default=1.2,
        lo=0.2,
        hi=5.0,
        when=_DCTA,
    ),
    Field(
        "gear.dcta.dedendum_arc_radius_coefficient",
        _D,
        "dedendum_arc_radius_coefficient",
        "float",
        "rho_f*, concave dedendum arc radius (x m)",
        default=1.3,
        lo=0.2,
        hi=5.0,
        when=_DCTA,
    ),
    Field(
        "gear.dcta.tangent_length_coefficient",
        _D,
        "tangent_length_coefficient",
        "float",
        "h_l*, length of the common tangent, centred on the pitch point (x m)",
        default=0.3,
        lo=0.0,
        hi=2.0,
        when=_DCTA,
    ),
    Field(
        "gear.dcta.thickness_ratio",
        _D,
        "thickness_ratio",
        "float",
        "s / p, tooth thickness over the pitch at the pitch line",
        default=0.5,
        lo=0.3,
        hi=0.7,
        when=_DCTA,
    ),
    # [wave_generator]
    Field(
        "wave_generator.shape",
        _W,
        "shape",
        "enum",
        "shape of the radial displacement of the neutral line",
        default="cos2",
        choices=WaveGeneratorShape,
    ),
    Field(
        "wave_generator.deformation_coefficient",
        _W,
        "deformation_coefficient",
        "float",
        "w0*, the major-axis displacement of the reference section is w0 = w0* m",
        default=1.0,
        lo=0.0,
        hi=3.0,
        lo_open=True,
        reason="0.8-1.2 is usual",
        when=_NOT_MEASURED,
    ),
    Field(
        "wave_generator.installation_angle_deg",
        _W,
        "installation_angle",
        "float",
        "beta, four rollers at +-beta and 180 +- beta deg",
        unit="deg",
        default=30.0,
        lo=0.0,
        hi=90.0,
        lo_open=True,
        hi_open=True,
        when=_shape("four_roller"),
    ),
    Field(
        "wave_generator.table",
        _W,
        "table",
        "pairs",
        "user shape w/w0 over one wave period: phi_deg (increasing, >= 8) and w_rel",
        when=_shape("table"),
        columns=("phi_deg", "w_rel"),
    ),
    Field(
        "wave_generator.bearing_thickness_mm",
        _W,
        "bearing_thickness",
        "float",
        "elliptical cam: radial thickness of the flexible bearing",
        unit="mm",
        default=2.0,
        lo=0.0,
        hi=50.0,
        when=_shape("elliptical_cam"),
    ),
    Field(
        "wave_generator.wrap_angle_deg",
        _W,
        "wrap_angle",
        "float",
        "two-disc cam: half angle over which the flexspline wraps each disc",
        unit="deg",
        default=30.0,
        lo=5.0,
        hi=60.0,
        when=_shape("two_disc"),
    ),
    Field(
        "wave_generator.measured_file",
        _W,
        "measured_file",
        "file",
        "CSV position_mm,phi_deg,w_mm of measured / FE displacements (relative to the design file)",
        when=_shape("measured"),
    ),
    # [cup]
    Field(
        "cup.cup_length_mm",
        _C,
        "cup_length",
        "float",
        "L, cup length from the diaphragm to the open end",
        unit="mm",
        default=80.0,
        lo=1.0,
        hi=2000.0,
    ),
    Field(
        "cup.face_width_mm",
        _C,
        "face_width",
        "float",
        "b, axial extent of the teeth (shorter than the cup)",
        unit="mm",
        default=8.32,
        lo=0.0,
        lo_open=True,
    ),
    Field(
        "cup.section_count",
        _C,
        "section_count",
        "int",
        "N transverse sections, section 1 at the open end",
        default=9,
        lo=2,
        hi=101,
    ),
    Field(
        "cup.reference_section",
        _C,
        "reference_section",
        "int",
        "section with w0 = w0* m (default the middle one)",
        lo=1,
        hi=101,
        reason="1 is the open end, section_count the diaphragm end",
    ),
    Field(
        "cup.coning",
        _C,
        "coning",
        "enum",
        "how w0 varies along the axis",
        default="straight",
        choices=ConingLaw,
        when=_NOT_MEASURED,
    ),
    Field(
        "cup.coning_table",
        _C,
        "coning_table",
        "pairs",
        "w0 against the distance from the diaphragm: position_mm (increasing) and w0_mm",
        when=_coning("table"),
        columns=("position_mm", "w0_mm"),
    ),
    Field(
        "cup.coning_pivot_mm",
        _C,
        "coning_pivot",
        "float",
        "distance from the diaphragm where the straight generatrix has w = 0",
        unit="mm",
        default=0.0,
        when=_coning("straight"),
        reason="the pivot must lie below the toothed length",
    ),
    Field(
        "cup.circular_spline_outer_radius_mm",
        _C,
        "circular_spline_outer_radius",
        "float",
        "outer radius of the CS ring blank of the solids (default largest rf2 + 3 m)",
        unit="mm",
        lo=0.0,
        hi=5000.0,
        lo_open=True,
    ),
    # [analysis]
    Field(
        "analysis.kinematics",
        _A,
        "kinematics",
        "enum",
        "neutral-line kinematics model",
        default="first_order",
        choices=Kinematics,
    ),
    Field(
        "analysis.fit_method",
        _A,
        "fit_method",
        "enum",
        "how the CS involute is fitted to the conjugate",
        default="unilateral",
        choices=FitMethod,
        when=_INV,
    ),
    Field(
        "analysis.backlash_threshold_um",
        _A,
        "backlash_threshold",
        "float",
        "|j| below this counts as meshing",
        unit="um",
        default=1.0,
        lo=0.0,
        hi=100.0,
        lo_open=True,
    ),
    Field(
        "analysis.backlash_step_deg",
        _A,
        "backlash_step",
        "float",
        "step of the wave-generator (material) angle grid of the backlash maps",
        unit="deg",
        default=0.05,
        lo=0.001,
        hi=1.0,
    ),
    Field(
        "analysis.flank_samples",
        _A,
        "flank_samples",
        "int",
        "points on each FS flank for the envelope and the backlash",
        default=81,
        lo=16,
        hi=2000,
    ),
    Field(
        "analysis.planar_reference_section",
        _A,
        "planar_reference_section",
        "int",
        "section whose profile the planar comparison uses (default the cup's reference)",
        lo=1,
        hi=101,
    ),
)

_BY_KEY = {f.key: f for f in _FIELDS}
_BY_ATTR = {(f.owner, f.attr): f for f in _FIELDS}


def fields() -> tuple[Field, ...]:
    """Every design parameter, in design-file order."""
    return _FIELDS


def field(key: str) -> Field:
    """The parameter with TOML key path ``key`` (``KeyError`` if there is none)."""
    return _BY_KEY[key]


def field_of(owner: str, attr: str) -> Field:
    """The parameter held by attribute ``attr`` of the Params at ``owner`` (``"gear"``, ...)."""
    return _BY_ATTR[(owner, attr)]


def tables() -> list[str]:
    """The TOML tables in order (``""`` is the top level)."""
    out: list[str] = []
    for f in _FIELDS:
        if f.table not in out:
            out.append(f.table)
    return out


def _type_error(f: Field, value: Any) -> InputError:
    want = {"int": "an integer", "float": "a number", "bool": "true or false"}[f.kind]
    got = type(value).__name__
    extra = ""
    if f.kind == "int" and isinstance(value, float) and math.isfinite(value):
        if value.is_integer():
            extra = f"; write {int(value)} (integer keys take no decimal point)"
    shown = repr(value) if isinstance(value, float) else fmt(value)
    return InputError(f, f"must be {want}, got {got} {shown}{extra}")


def check_number(f: Field, value: Any) -> float:
    """Type check of a numeric parameter (TOML units); returns it as a float."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _type_error(f, value)
    if f.kind == "int" and not isinstance(value, int):
        raise _type_error(f, value)
    try:
        v = float(value)
    except OverflowError:
        raise InputError(f, f"got an integer with {len(str(value))} digits; too large") from None
    if not math.isfinite(v):
        raise InputError(f, f"must be finite, got {fmt(v)}")
    return v


def range_error(
    f: Field,
    value: Any,
    lo: float | None,
    hi: float | None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    reason: str = "",
) -> InputError:
    """The standard out-of-range error (value and bounds in TOML units)."""
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    lo_s = "-inf" if lo is None else fmt(lo)
    hi_s = "inf" if hi is None else fmt(hi)
    u = f" {f.unit}" if f.unit else ""
    why = reason or f.reason
    extra = f"; {why}" if why else ""
    return InputError(
        f, f"got {fmt(value)}{u}; valid range is {left}{lo_s}, {hi_s}{right}{u}{extra}"
    )


def check_range(
    f: Field,
    value: Any,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    reason: str = "",
) -> None:
    """Check a TOML-unit value against bounds (defaults: the field's static bounds)."""
    if lo is None and hi is None:
        lo, hi, lo_open, hi_open = f.lo, f.hi, f.lo_open, f.hi_open
    v = check_number(f, value)
    bad = (lo is not None and (v <= lo if lo_open else v < lo)) or (
        hi is not None and (v >= hi if hi_open else v > hi)
    )
    if bad:
        raise range_error(f, value, lo, hi, lo_open=lo_open, hi_open=hi_open, reason=reason)


def check_field(f: Field, value: Any) -> Any:
    """Validate one internal-unit value of ``f`` (type, finiteness, static range, choices).

    Returns the value, an enum member for ``kind == "enum"``.
    """
    if value is None:
        if f.required:
            raise InputError(f, "is required")
        return None
    if f.kind == "enum":
        assert f.choices is not None
        if isinstance(value, f.choices):
            return value
        try:
            return f.choices(value)
        except ValueError:
            raise InputError(f, f"got {value!r}; valid options are {f.range_text()}") from None
    if f.kind == "bool":
        if not isinstance(value, bool):
            raise _type_error(f, value)
        return value
    if f.kind in ("int", "float"):
        check_number(f, value)
        check_range(f, f.to_toml(value))
    return value


def markdown_table() -> str:
    """The parameter table of ``docs/formats.md`` (generated; a test compares the two)."""
    rows = ["| key | unit | default | valid | used with | meaning |", "|---|---|---|---|---|---|"]
    for f in _FIELDS:
        if f.required:
            default = "**required**"
        elif f.default is None:
            default = "derived"
        elif isinstance(f.default, tuple):
            default = "[]"
        elif isinstance(f.default, str):
            default = f"`{f.default}`"
        else:
            default = fmt(f.default)
        valid = f.range_text().replace(f" {f.unit}", "") if f.unit else f.range_text()
        if f.kind == "pairs" and f.columns:
            valid = f"arrays `{f.columns[0]}`, `{f.columns[1]}`"
        used = "; ".join(
            f"`{sel}` = " + " / ".join(f"`{v}`" for v in allowed) for sel, allowed in f.when or ()
        )
        doc = f.doc + (f" ({f.reason})" if f.reason else "")
        rows.append(
            f"| `{f.key}` | {f.unit} | {default} | {valid.replace('|', '/')} | {used} | "
            f"{doc.replace('|', '/')} |"
        )
    return "\n".join(rows) + "\n"

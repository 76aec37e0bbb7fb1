"""Frozen, validated input parameters (``...Params``) of a strain-wave-gear design.

All lengths in mm, all angles in radians (see :mod:`strainwave.conventions`).  Defaults, types
and static ranges come from the field spec (:mod:`strainwave.params.spec`); ``__post_init__``
applies them and adds the checks that relate several parameters.  A bad value raises
:class:`~strainwave.errors.InputError` carrying the spec field (its TOML key, the value in the
key's unit and the valid range).  Variants are made with :func:`dataclasses.replace`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..enums import ConingLaw, FitMethod, Kinematics, ToothProfile, WaveGeneratorShape
from ..errors import InputError
from ..geometry.gear import gear_radii
from . import spec
from .spec import fmt

if TYPE_CHECKING:
    from ..geometry.gear import GearGeometry

__all__ = [
    "DctaParams",
    "GearParams",
    "WaveGeneratorParams",
    "CupParams",
    "AnalysisParams",
    "DesignParams",
]


def _d(key: str) -> Any:
    """The internal-unit default of a parameter, from the spec."""
    f = spec.field(key)
    return f.to_internal(f.default)


def _validate(obj: object, owner: str) -> None:
    """Type, finiteness, static range and choices of every spec field held by ``obj``."""
    for f in spec.fields():
        if f.owner != owner or f.kind not in ("int", "float", "bool", "enum"):
            continue
        value = spec.check_field(f, getattr(obj, f.attr))
        if f.kind == "enum":
            object.__setattr__(obj, f.attr, value)


def _range(
    owner: str, attr: str, value: float, lo: float | None, hi: float | None, **kw: Any
) -> None:
    """A range check whose bounds depend on other parameters (all in internal units)."""
    f = spec.field_of(owner, attr)
    conv = f.to_toml
    spec.check_range(
        f,
        conv(value),
        None if lo is None else conv(lo),
        None if hi is None else conv(hi),
        **kw,
    )


def _err(owner: str, attr: str, message: str) -> InputError:
    return InputError(spec.field_of(owner, attr), message)


@dataclass(frozen=True)
class DctaParams:
    """Double-circular-arc common-tangent (DCTA) flexspline tooth, in the tooth frame S1.

    The right flank, from the root up: a concave dedendum arc (radius ``rho_f``), a straight
    common tangent through the pitch point ``(s / 2, r1 - r_m)`` inclined by ``pressure_angle``
    from the tooth axis and ``h_l`` long (centred on the pitch point), and a convex addendum arc
    (radius ``rho_a``).  Both arcs are tangent to the segment.  The flank runs from the root
    line ``y = y_p - hf`` to the tip line ``y = y_p + ha`` (y_p = r1 - r_m).  Lengths are
    coefficients times the module.

    Attributes
    ----------
    pressure_angle : rad, inclination of the common tangent from the tooth axis.
    addendum_coefficient, dedendum_coefficient : ha*, hf*.
    addendum_arc_radius_coefficient, dedendum_arc_radius_coefficient : rho_a*, rho_f*.
    tangent_length_coefficient : h_l*.
    thickness_ratio : s / p at the pitch line (p = pi m).
    """

    pressure_angle: float = _d("gear.dcta.pressure_angle_deg")
    addendum_coefficient: float = _d("gear.dcta.addendum_coefficient")
    dedendum_coefficient: float = _d("gear.dcta.dedendum_coefficient")
    addendum_arc_radius_coefficient: float = _d("gear.dcta.addendum_arc_radius_coefficient")
    dedendum_arc_radius_coefficient: float = _d("gear.dcta.dedendum_arc_radius_coefficient")
    tangent_length_coefficient: float = _d("gear.dcta.tangent_length_coefficient")
    thickness_ratio: float = _d("gear.dcta.thickness_ratio")

    def __post_init__(self) -> None:
        _validate(self, "gear.dcta")


@dataclass(frozen=True)
class GearParams:
    """Tooth data of the flexspline (FS, external, z1 teeth) and circular spline (CS, z2 teeth).

    Attributes
    ----------
    tooth_count_flexspline, tooth_count_circular_spline : int
        z1 and z2; z2 - z1 must be a positive multiple of ``wave_count``.
    module : float, mm
    pressure_angle : float, rad
        Standard pressure angle alpha0 of both involutes.
    profile_shift_flexspline : float
        x1, in the standard convention ``s1 = m (pi/2 + 2 x1 tan alpha0)``.
    addendum_coefficient, dedendum_clearance_coefficient : float
        ha* and c*; FS root radius ``rf1 = r1 - (ha* + c* - x1) m``.
    flexspline_tip_radius : float or None, mm
        ra1.  None: ``r1 + (ha* + x1 - tip_reduction_coefficient) m``.
    tip_reduction_coefficient : float
        Used only when ``flexspline_tip_radius`` is None.
    neutral_radius : float or None, mm
        r_m, radius of the undeformed neutral line.  None: ``rf1 - rim_thickness / 2``.
    rim_thickness : float or None, mm
        Wall thickness below the FS tooth root; used only when ``neutral_radius`` is None.
    flexspline_form_radius : float or None, mm
        Lowest radius of the FS active involute flank.  None: ``rf1 + 0.2 m`` (THEORY 1.6).
    circular_spline_tip_radius, circular_spline_root_radius : float or None, mm
        ra2 and rf2 of the **reference** section.  None: from the fitted (standard) x2 of each
        section, ``ra2 = ra1 - (x1 - x2) m`` and ``rf2 = r2 + (x2 + ha* + c*) m``.
    circular_spline_radii_follow_shift : bool
        True (default): given radii move with the profile shift along the axis, as the standard
        relations do (``ra2_k = ra2_ref + (x2_k - x2_ref) m``, the same for rf2).  False: the
        given radii are used unchanged in every section.
    wave_count : int
        Number of waves (2 for the usual double-wave drive).
    """

    tooth_count_flexspline: int
    tooth_count_circular_spline: int
    module: float
    pressure_angle: float = _d("gear.pressure_angle_deg")
    profile_shift_flexspline: float = _d("gear.profile_shift_flexspline")
    addendum_coefficient: float = _d("gear.addendum_coefficient")
    dedendum_clearance_coefficient: float = _d("gear.dedendum_clearance_coefficient")
    flexspline_tip_radius: float | None = None
    tip_reduction_coefficient: float = _d("gear.tip_reduction_coefficient")
    neutral_radius: float | None = None
    rim_thickness: float | None = None
    flexspline_form_radius: float | None = None
    circular_spline_tip_radius: float | None = None
    circular_spline_root_radius: float | None = None
    circular_spline_radii_follow_shift: bool = _d("gear.circular_spline_radii_follow_shift")
    wave_count: int = _d("gear.wave_count")
    tooth_profile: ToothProfile = ToothProfile(_d("gear.tooth_profile"))
    dcta: DctaParams | None = None

    def __post_init__(self) -> None:
        G = "gear"
        _validate(self, G)
        for attr in (
            "flexspline_tip_radius",
            "neutral_radius",
            "rim_thickness",
            "flexspline_form_radius",
            "circular_spline_tip_radius",
            "circular_spline_root_radius",
        ):
            spec.check_field(spec.field_of(G, attr), getattr(self, attr))
        if self.tooth_profile is ToothProfile.DCTA and self.dcta is None:
            object.__setattr__(self, "dcta", DctaParams())
        z1, z2, waves = (
            self.tooth_count_flexspline,
            self.tooth_count_circular_spline,
            self.wave_count,
        )
        dz = z2 - z1
        if dz <= 0 or dz % waves != 0:
            raise _err(
                G,
                "tooth_count_circular_spline",
                f"tooth difference z2 - z1 must be a positive multiple of the wave count, got "
                f"{dz} ({z2} - {z1}) for {waves} waves; e.g. set it to {z1 + waves}",
            )
        g = gear_radii(self)
        if self.flexspline_tip_radius is not None:
            _range(
                G,
                "flexspline_tip_radius",
                self.flexspline_tip_radius,
                g["rf1"],
                g["r1"] + (self.addendum_coefficient + self.profile_shift_flexspline) * self.module,
                lo_open=True,
                reason="the FS tip must lie above the FS root circle and not above the standard "
                "tip circle",
            )
        if self.neutral_radius is not None and self.rim_thickness is not None:
            raise _err(
                G, "neutral_radius", "give either neutral_radius_mm or rim_thickness_mm, not both"
            )
        if self.rim_thickness is not None:
            _range(
                G, "rim_thickness", self.rim_thickness, 0.0, g["rf1"], lo_open=True, hi_open=True
            )
        if self.neutral_radius is not None:
            _range(
                G,
                "neutral_radius",
                self.neutral_radius,
                0.5 * g["rf1"],
                g["rf1"],
                hi_open=True,
                reason="the neutral line must lie inside the rim, below the FS tooth root "
                f"circle rf1 = {g['rf1']:.4f} mm",
            )
        rb1 = g["r1"] * math.cos(self.pressure_angle)
        if self.flexspline_form_radius is not None:
            _range(
                G,
                "flexspline_form_radius",
                self.flexspline_form_radius,
                max(rb1, g["rf1"]),
                g["ra1"],
                hi_open=True,
                reason="the active flank starts above the root and the base circle",
            )
        if self.circular_spline_tip_radius is not None:
            _range(
                G,
                "circular_spline_tip_radius",
                self.circular_spline_tip_radius,
                g["r2"] * math.cos(self.pressure_angle),
                None,
                lo_open=True,
                reason="the CS tip circle must lie outside the CS base circle",
            )
        if self.circular_spline_root_radius is not None:
            lo = self.circular_spline_tip_radius if self.circular_spline_tip_radius else g["r2"]
            _range(
                G,
                "circular_spline_root_radius",
                self.circular_spline_root_radius,
                lo,
                None,
                lo_open=True,
                reason="the CS root circle must lie outside its tip circle",
            )

    @property
    def geometry(self) -> GearGeometry:
        """Derived radii and angles (see :class:`~strainwave.geometry.gear.GearGeometry`)."""
        from ..geometry.gear import GearGeometry

        return GearGeometry.from_params(self)


@dataclass(frozen=True)
class WaveGeneratorParams:
    """Wave generator: the shape of the radial displacement and its size.

    Attributes
    ----------
    shape : WaveGeneratorShape
    deformation_coefficient : float
        w0*; the major-axis displacement of the reference section is ``w0 = w0* m``.
    installation_angle : float, rad
        beta of the four-roller generator (rollers at +-beta and pi +- beta).
    table_angles : tuple of float, rad
        Material angles of a user shape table over one wave period [0, 2 pi / wave_count).
    table_values : tuple of float
        w / w0 at ``table_angles``; normalised so that the value at phi = 0 is 1.
    bearing_thickness : float, mm
        Elliptical cam: radial thickness of the flexible bearing; the neutral line is the cam
        offset by ``bearing_thickness + half the FS wall`` (wall = 2 (rf1 - r_m)).
    wrap_angle : float, rad
        Two-disc cam: half angle over which the flexspline wraps each disc.
    measured_positions : tuple of float, mm
        Measured data: distances from the diaphragm of the axial stations.
    measured_angles : tuple of float, rad
        Measured data: material angles over one wave period [0, 2 pi / wave_count).
    measured_w : tuple of tuples, mm
        Measured data: w[station][angle]; the sections interpolate linearly between stations
        and the coning law and w0* are not used.
    """

    shape: WaveGeneratorShape = WaveGeneratorShape(_d("wave_generator.shape"))
    deformation_coefficient: float = _d("wave_generator.deformation_coefficient")
    installation_angle: float = _d("wave_generator.installation_angle_deg")
    table_angles: tuple[float, ...] = ()
    table_values: tuple[float, ...] = ()
    bearing_thickness: float = _d("wave_generator.bearing_thickness_mm")
    wrap_angle: float = _d("wave_generator.wrap_angle_deg")
    measured_positions: tuple[float, ...] = ()
    measured_angles: tuple[float, ...] = ()
    measured_w: tuple[tuple[float, ...], ...] = ()

    def __post_init__(self) -> None:
        W = "wave_generator"
        _validate(self, W)
        if self.shape is WaveGeneratorShape.TABLE:
            f = spec.field("wave_generator.table")
            if len(self.table_angles) < 8 or len(self.table_angles) != len(self.table_values):
                raise InputError(
                    f,
                    f"needs >= 8 (angle, value) pairs of equal length, got "
                    f"{len(self.table_angles)} angles and {len(self.table_values)} values",
                )
            for i, (a, v) in enumerate(zip(self.table_angles, self.table_values, strict=True)):
                _finite(f"wave_generator.table.phi_deg[{i}]", a)
                _finite(f"wave_generator.table.w_rel[{i}]", v)
            if any(b <= a for a, b in zip(self.table_angles, self.table_angles[1:], strict=False)):
                raise InputError("wave_generator.table.phi_deg", "angles must increase strictly")
        if self.shape is WaveGeneratorShape.MEASURED:
            f = spec.field("wave_generator.measured_file")
            npos, nang = len(self.measured_positions), len(self.measured_angles)
            if npos < 1 or nang < 8:
                raise InputError(
                    f, f"needs >= 1 axial station and >= 8 angles, got {npos} and {nang}"
                )
            if len(self.measured_w) != npos or any(len(r) != nang for r in self.measured_w):
                raise InputError(f, "every axial station needs a w value at every angle")
            values = [*self.measured_positions, *self.measured_angles]
            values += [w for row in self.measured_w for w in row]
            if not all(isinstance(v, int | float) and math.isfinite(v) for v in values):
                raise InputError(f, "every position, angle and w must be a finite number")


def _finite(key: str, value: object) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(key, f"must be a number, got {type(value).__name__} {value!r}")
    if not math.isfinite(value):
        raise InputError(key, f"must be finite, got {fmt(value)}")


@dataclass(frozen=True)
class CupParams:
    """Cup and sections along the axis (mm).

    Attributes
    ----------
    cup_length : float, mm
        L, from the diaphragm to the open end.
    face_width : float, mm
        b, axial extent of the teeth (section 1 at the open end, section N at l = L - b).
    section_count : int
        N >= 2 transverse sections (odd N puts one section in the middle).
    reference_section : int or None
        1-based section in which w0 = w0* m; None: the middle section (N + 1) / 2 (N odd) or the
        middle of the face width.
    coning : ConingLaw
    coning_pivot : float, mm
        Distance from the diaphragm at which the straight generatrix has zero displacement
        (0: the diaphragm itself); ``w0 ∝ (l - pivot)``.
    circular_spline_outer_radius : float or None, mm
        Outer radius of the CS ring blank of the solids (None: CS root radius + 3 m).
    table_positions : tuple of float, mm
        Distances from the diaphragm of a user coning table.
    table_w0 : tuple of float, mm
        Major-axis displacement at ``table_positions``.
    """

    cup_length: float = _d("cup.cup_length_mm")
    face_width: float = _d("cup.face_width_mm")
    section_count: int = _d("cup.section_count")
    reference_section: int | None = None
    coning: ConingLaw = ConingLaw(_d("cup.coning"))
    table_positions: tuple[float, ...] = ()
    table_w0: tuple[float, ...] = ()
    coning_pivot: float = _d("cup.coning_pivot_mm")
    circular_spline_outer_radius: float | None = None

    def __post_init__(self) -> None:
        C = "cup"
        _validate(self, C)
        for attr in ("reference_section", "circular_spline_outer_radius"):
            spec.check_field(spec.field_of(C, attr), getattr(self, attr))
        if self.face_width >= self.cup_length:
            raise _err(
                C,
                "face_width",
                f"got {fmt(self.face_width)} mm; the face width must "
                f"be shorter than the cup length {fmt(self.cup_length)} mm",
            )
        _range(
            C,
            "coning_pivot",
            self.coning_pivot,
            None,
            self.cup_length - self.face_width,
            hi_open=True,
        )
        if self.reference_section is not None:
            _range(C, "reference_section", self.reference_section, 1, self.section_count)
        if self.coning is ConingLaw.TABLE:
            f = spec.field("cup.coning_table")
            if len(self.table_positions) < 2 or len(self.table_positions) != len(self.table_w0):
                raise InputError(f, "needs >= 2 (position, w0) pairs of equal length")
            for i, (a, w) in enumerate(zip(self.table_positions, self.table_w0, strict=True)):
                _finite(f"cup.coning_table.position_mm[{i}]", a)
                _finite(f"cup.coning_table.w0_mm[{i}]", w)
                if w <= 0:
                    raise InputError(
                        f"cup.coning_table.w0_mm[{i}]",
                        f"got {fmt(w)} mm; valid range is (0, inf) mm",
                    )
            if any(
                b <= a for a, b in zip(self.table_positions, self.table_positions[1:], strict=False)
            ):
                raise InputError("cup.coning_table.position_mm", "positions must increase strictly")
            lo, hi = self.cup_length - self.face_width, self.cup_length
            if self.table_positions[0] > lo + 1e-9 or self.table_positions[-1] < hi - 1e-9:
                raise InputError(
                    "cup.coning_table.position_mm",
                    f"must cover the toothed length [{fmt(lo)}, {fmt(hi)}] mm, got "
                    f"[{fmt(self.table_positions[0])}, {fmt(self.table_positions[-1])}]",
                )

    @property
    def reference_index(self) -> int:
        """0-based index of the reference section (may be fractional for an even N)."""
        if self.reference_section is not None:
            return int(self.reference_section) - 1
        return (int(self.section_count) - 1) // 2

    def axial_positions(self) -> list[float]:
        """Distances l_k from the diaphragm of the sections, open end first (mm)."""
        n = int(self.section_count)
        return [self.cup_length - self.face_width * k / (n - 1) for k in range(n)]

    def reference_position(self) -> float:
        """Distance from the diaphragm of the reference section (mm)."""
        if self.reference_section is None and int(self.section_count) % 2 == 0:
            return self.cup_length - self.face_width / 2.0
        return self.axial_positions()[self.reference_index]


@dataclass(frozen=True)
class AnalysisParams:
    """Numerical and analysis settings.

    Attributes
    ----------
    kinematics : Kinematics
    fit_method : FitMethod
    backlash_threshold : float, mm
        |j| <= threshold counts as meshing (default 1 um).
    backlash_step : float, rad
        Step of the phi grid of the backlash maps over the half-wave (default 0.05 deg).
    flank_samples : int
        Points on each FS flank for the envelope and the backlash.
    planar_reference_section : int or None
        1-based section whose fitted profile the planar comparison uses everywhere
        (None: the cup's reference section).
    """

    kinematics: Kinematics = Kinematics(_d("analysis.kinematics"))
    fit_method: FitMethod = FitMethod(_d("analysis.fit_method"))
    backlash_threshold: float = _d("analysis.backlash_threshold_um")
    backlash_step: float = _d("analysis.backlash_step_deg")
    flank_samples: int = _d("analysis.flank_samples")
    planar_reference_section: int | None = None

    def __post_init__(self) -> None:
        _validate(self, "analysis")
        spec.check_field(
            spec.field("analysis.planar_reference_section"), self.planar_reference_section
        )


@dataclass(frozen=True)
class DesignParams:
    """A complete design input: gear pair, wave generator, cup and analysis settings."""

    gear: GearParams
    wave_generator: WaveGeneratorParams = field(default_factory=WaveGeneratorParams)
    cup: CupParams = field(default_factory=CupParams)
    analysis: AnalysisParams = field(default_factory=AnalysisParams)
    name: str = "design"
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if (
            self.analysis.planar_reference_section is not None
            and self.analysis.planar_reference_section > self.cup.section_count
        ):
            _range(
                "analysis",
                "planar_reference_section",
                self.analysis.planar_reference_section,
                1,
                self.cup.section_count,
                reason="cup.section_count",
            )
        g = self.gear.geometry
        if g.form_radius >= g.ra1:
            raise _err(
                "gear",
                "flexspline_form_radius",
                f"active flank start {g.form_radius:.4f} mm is not below the FS tip "
                f"radius {g.ra1:.4f} mm",
            )
        if g.neutral_radius >= g.rf1:
            raise _err(
                "gear",
                "neutral_radius",
                f"got {g.neutral_radius:.4f} mm; the neutral line must lie below the FS "
                f"root circle rf1 = {g.rf1:.4f} mm (inside the rim)",
            )

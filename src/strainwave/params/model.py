"""Frozen, validated input parameters (``...Params``) of a strain-wave-gear design.

All lengths in mm, all angles in radians (see :mod:`strainwave.conventions`).  The TOML loader in
:mod:`strainwave.io.config` converts ``..._deg`` keys.  Every value is checked in
``__post_init__``; a bad value raises :class:`~strainwave.errors.InputError` naming the config key,
the value and the valid range.  Variants are made with :func:`dataclasses.replace`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum, StrEnum
from typing import TYPE_CHECKING

from .errors import InputError
from .geometry.gear import gear_radii

if TYPE_CHECKING:
    from .geometry.gear import GearGeometry

__all__ = [
    "WaveGeneratorShape",
    "ToothProfile",
    "DctaParams",
    "ConingLaw",
    "Kinematics",
    "FitMethod",
    "GearParams",
    "WaveGeneratorParams",
    "CupParams",
    "AnalysisParams",
    "DesignParams",
]


class WaveGeneratorShape(StrEnum):
    """Radial displacement shape ``w(phi) / w0`` of the neutral curve."""

    COS2 = "cos2"
    FOUR_ROLLER = "four_roller"
    TABLE = "table"
    ELLIPTICAL_CAM = "elliptical_cam"  # elliptical cam + flexible bearing (offset curve)
    TWO_DISC = "two_disc"  # two eccentric discs, free ring between the wrap limits
    MEASURED = "measured"  # w per angle per axial station (CSV)


class ToothProfile(StrEnum):
    """Flexspline tooth form."""

    INVOLUTE = "involute"
    DCTA = "dcta"  # double circular arc with common tangent


class ConingLaw(StrEnum):
    """How the major-axis displacement w0 varies along the cup axis."""

    STRAIGHT = "straight"  # w0 proportional to the distance from the diaphragm
    TABLE = "table"  # user table of w0 against axial position
    NONE = "none"  # every section deforms like the reference section


class Kinematics(StrEnum):
    """Mapping between the material angle and the deformed neutral curve (THEORY 2.1)."""

    FIRST_ORDER = "first_order"  # rho = r_m + w(phi), psi = phi + v/r_m, v = -int w
    EXACT = "exact"  # rho(psi) = r_m + w(psi), phi from the arc length


class FitMethod(StrEnum):
    """How the manufacturable CS involute is fitted to the conjugate points (THEORY 1.6)."""

    UNILATERAL = "unilateral"  # no interference, touching the conjugate at one point
    LEAST_SQUARES = "least_squares"  # least squares of the normal deviation (may interfere)


def _enum(cls: type[Enum], key: str, value: object) -> Enum:
    if isinstance(value, cls):
        return value
    try:
        return cls(value)
    except ValueError:
        options = ", ".join(repr(m.value) for m in cls)
        raise InputError(key, f"got {value!r}; valid options are {options}") from None


def _number(key: str, value: object, *, integer: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        kind = "an integer" if integer else "a number"
        raise InputError(key, f"must be {kind}, got {type(value).__name__} {value!r}")
    if integer and not isinstance(value, int):
        if float(value).is_integer():
            return float(value)
        raise InputError(key, f"must be an integer, got {value!r}")
    if not math.isfinite(value):
        raise InputError(key, f"must be finite, got {value!r}")
    return float(value)


def _check_range(
    key: str,
    value: object,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    integer: bool = False,
    unit: str = "",
    hint: str = "",
) -> None:
    v = _number(key, value, integer=integer)
    bad = (lo is not None and (v <= lo if lo_open else v < lo)) or (
        hi is not None and (v >= hi if hi_open else v > hi)
    )
    if bad:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        u = f" {unit}" if unit else ""
        extra = f"; {hint}" if hint else ""
        raise InputError(
            key, f"got {value!r}{u}; valid range is {left}{lo_s}, {hi_s}{right}{u}{extra}"
        )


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

    pressure_angle: float = math.radians(20.0)
    addendum_coefficient: float = 0.9
    dedendum_coefficient: float = 1.0
    addendum_arc_radius_coefficient: float = 1.2
    dedendum_arc_radius_coefficient: float = 1.3
    tangent_length_coefficient: float = 0.3
    thickness_ratio: float = 0.5

    def __post_init__(self) -> None:
        k = "gear.dcta."
        _check_range(
            k + "pressure_angle_deg",
            math.degrees(_number(k + "pressure_angle_deg", self.pressure_angle)),
            5.0,
            40.0,
            unit="deg",
        )
        _check_range(k + "addendum_coefficient", self.addendum_coefficient, 0.2, 1.5)
        _check_range(k + "dedendum_coefficient", self.dedendum_coefficient, 0.2, 1.8)
        _check_range(
            k + "addendum_arc_radius_coefficient", self.addendum_arc_radius_coefficient, 0.2, 5.0
        )
        _check_range(
            k + "dedendum_arc_radius_coefficient", self.dedendum_arc_radius_coefficient, 0.2, 5.0
        )
        _check_range(k + "tangent_length_coefficient", self.tangent_length_coefficient, 0.0, 2.0)
        _check_range(k + "thickness_ratio", self.thickness_ratio, 0.3, 0.7)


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

    tooth_count_flexspline: int = 200
    tooth_count_circular_spline: int = 202
    module: float = 0.5
    pressure_angle: float = math.radians(20.0)
    profile_shift_flexspline: float = 0.0
    addendum_coefficient: float = 1.0
    dedendum_clearance_coefficient: float = 0.35
    flexspline_tip_radius: float | None = None
    tip_reduction_coefficient: float = 0.0
    neutral_radius: float | None = None
    rim_thickness: float | None = None
    flexspline_form_radius: float | None = None
    circular_spline_tip_radius: float | None = None
    circular_spline_root_radius: float | None = None
    circular_spline_radii_follow_shift: bool = True
    wave_count: int = 2
    tooth_profile: ToothProfile = ToothProfile.INVOLUTE
    dcta: DctaParams | None = None

    def __post_init__(self) -> None:
        k = "gear."
        object.__setattr__(
            self, "tooth_profile", _enum(ToothProfile, k + "tooth_profile", self.tooth_profile)
        )
        if self.tooth_profile is ToothProfile.DCTA and self.dcta is None:
            object.__setattr__(self, "dcta", DctaParams())
        _check_range(
            k + "tooth_count_flexspline", self.tooth_count_flexspline, 20, 2000, integer=True
        )
        _check_range(
            k + "tooth_count_circular_spline",
            self.tooth_count_circular_spline,
            22,
            2100,
            integer=True,
        )
        _check_range(
            k + "wave_count",
            self.wave_count,
            2,
            3,
            integer=True,
            hint="strainwave models double-wave (2) and triple-wave (3) drives",
        )
        dz = int(self.tooth_count_circular_spline) - int(self.tooth_count_flexspline)
        if dz <= 0 or dz % int(self.wave_count) != 0:
            raise InputError(
                k + "tooth_count_circular_spline",
                f"tooth difference z2 - z1 must be a positive multiple of the wave count, got "
                f"{dz} ({self.tooth_count_circular_spline} - {self.tooth_count_flexspline}) for "
                f"{self.wave_count} waves; e.g. set it to "
                f"{int(self.tooth_count_flexspline) + int(self.wave_count)}",
            )
        _check_range(k + "module", self.module, 0.05, 10.0, unit="mm")
        _check_range(
            k + "pressure_angle_deg",
            math.degrees(_number(k + "pressure_angle_deg", self.pressure_angle)),
            10.0,
            40.0,
            unit="deg",
        )
        _check_range(k + "profile_shift_flexspline", self.profile_shift_flexspline, -2.0, 6.0)
        _check_range(k + "addendum_coefficient", self.addendum_coefficient, 0.3, 1.5)
        _check_range(
            k + "dedendum_clearance_coefficient", self.dedendum_clearance_coefficient, 0.0, 1.0
        )
        _check_range(k + "tip_reduction_coefficient", self.tip_reduction_coefficient, 0.0, 1.0)
        g = gear_radii(self)
        if self.flexspline_tip_radius is not None:
            _check_range(
                k + "flexspline_tip_radius_mm",
                self.flexspline_tip_radius,
                g["rf1"],
                g["r1"] + (self.addendum_coefficient + self.profile_shift_flexspline) * self.module,
                lo_open=True,
                unit="mm",
                hint="the FS tip must lie above the FS root circle and not above the standard "
                "tip circle",
            )
        if self.neutral_radius is not None and self.rim_thickness is not None:
            raise InputError(
                k + "neutral_radius_mm",
                "give either neutral_radius_mm or rim_thickness_mm, not both",
            )
        if self.rim_thickness is not None:
            _check_range(
                k + "rim_thickness_mm",
                self.rim_thickness,
                0.0,
                g["rf1"],
                lo_open=True,
                hi_open=True,
                unit="mm",
            )
        if self.neutral_radius is not None:
            _check_range(
                k + "neutral_radius_mm",
                self.neutral_radius,
                0.5 * g["rf1"],
                g["rf1"],
                hi_open=True,
                unit="mm",
                hint="the neutral line must lie inside the rim, below the FS tooth root "
                f"circle rf1 = {g['rf1']:.4f} mm",
            )
        rb1 = g["r1"] * math.cos(self.pressure_angle)
        if self.flexspline_form_radius is not None:
            _check_range(
                k + "flexspline_form_radius_mm",
                self.flexspline_form_radius,
                max(rb1, g["rf1"]),
                g["ra1"],
                hi_open=True,
                unit="mm",
                hint="the active flank starts above the root and the base circle",
            )
        if self.circular_spline_tip_radius is not None:
            _check_range(
                k + "circular_spline_tip_radius_mm",
                self.circular_spline_tip_radius,
                g["r2"] * math.cos(self.pressure_angle),
                None,
                lo_open=True,
                unit="mm",
                hint="the CS tip circle must lie outside the CS base circle",
            )
        if self.circular_spline_root_radius is not None:
            lo = self.circular_spline_tip_radius if self.circular_spline_tip_radius else g["r2"]
            _check_range(
                k + "circular_spline_root_radius_mm",
                self.circular_spline_root_radius,
                lo,
                None,
                lo_open=True,
                unit="mm",
                hint="the CS root circle must lie outside its tip circle",
            )

    @property
    def geometry(self) -> GearGeometry:
        """Derived radii and angles (see :class:`~strainwave.geometry.gear.GearGeometry`)."""
        from .geometry.gear import GearGeometry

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

    shape: WaveGeneratorShape = WaveGeneratorShape.COS2
    deformation_coefficient: float = 1.0
    installation_angle: float = math.radians(30.0)
    table_angles: tuple[float, ...] = ()
    table_values: tuple[float, ...] = ()
    bearing_thickness: float = 2.0
    wrap_angle: float = math.radians(30.0)
    measured_positions: tuple[float, ...] = ()
    measured_angles: tuple[float, ...] = ()
    measured_w: tuple[tuple[float, ...], ...] = ()

    def __post_init__(self) -> None:
        k = "wave_generator."
        object.__setattr__(self, "shape", _enum(WaveGeneratorShape, k + "shape", self.shape))
        _check_range(
            k + "deformation_coefficient",
            self.deformation_coefficient,
            0.0,
            3.0,
            lo_open=True,
            hint="w0 = w0* m on the major axis; 0.8-1.2 is usual",
        )
        _check_range(
            k + "installation_angle_deg",
            math.degrees(_number(k + "installation_angle_deg", self.installation_angle)),
            0.0,
            90.0,
            lo_open=True,
            hi_open=True,
            unit="deg",
        )
        if self.shape is WaveGeneratorShape.TABLE:
            if len(self.table_angles) < 8 or len(self.table_angles) != len(self.table_values):
                raise InputError(
                    k + "table",
                    f"needs >= 8 (angle, value) pairs of equal length, got "
                    f"{len(self.table_angles)} angles and {len(self.table_values)} values",
                )
            for i, (a, v) in enumerate(zip(self.table_angles, self.table_values, strict=True)):
                _number(f"{k}table.phi_deg[{i}]", a)
                _number(f"{k}table.w_rel[{i}]", v)
            if any(b <= a for a, b in zip(self.table_angles, self.table_angles[1:], strict=False)):
                raise InputError(k + "table.phi_deg", "angles must increase strictly")
        _check_range(k + "bearing_thickness_mm", self.bearing_thickness, 0.0, 50.0, unit="mm")
        _check_range(
            k + "wrap_angle_deg",
            math.degrees(_number(k + "wrap_angle_deg", self.wrap_angle)),
            5.0,
            60.0,
            unit="deg",
            hint="the flexspline wraps each disc over +-wrap_angle about the major axis",
        )
        if self.shape is WaveGeneratorShape.MEASURED:
            npos, nang = len(self.measured_positions), len(self.measured_angles)
            if npos < 1 or nang < 8:
                raise InputError(
                    k + "measured_file",
                    f"needs >= 1 axial station and >= 8 angles, got {npos} and {nang}",
                )
            if len(self.measured_w) != npos or any(len(r) != nang for r in self.measured_w):
                raise InputError(
                    k + "measured_file", "every axial station needs a w value at every angle"
                )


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

    cup_length: float = 80.0
    face_width: float = 8.32
    section_count: int = 9
    reference_section: int | None = None
    coning: ConingLaw = ConingLaw.STRAIGHT
    table_positions: tuple[float, ...] = ()
    table_w0: tuple[float, ...] = ()
    coning_pivot: float = 0.0
    circular_spline_outer_radius: float | None = None

    def __post_init__(self) -> None:
        k = "cup."
        object.__setattr__(self, "coning", _enum(ConingLaw, k + "coning", self.coning))
        _check_range(k + "cup_length_mm", self.cup_length, 1.0, 2000.0, unit="mm")
        _check_range(k + "face_width_mm", self.face_width, 0.0, None, lo_open=True, unit="mm")
        if self.face_width >= self.cup_length:
            raise InputError(
                k + "face_width_mm",
                f"got {self.face_width} mm; the face width must "
                f"be shorter than the cup length {self.cup_length} mm",
            )
        _check_range(k + "section_count", self.section_count, 2, 101, integer=True)
        if self.circular_spline_outer_radius is not None:
            _check_range(
                k + "circular_spline_outer_radius_mm",
                self.circular_spline_outer_radius,
                0.0,
                5000.0,
                lo_open=True,
                unit="mm",
            )
        _check_range(
            k + "coning_pivot_mm",
            self.coning_pivot,
            None,
            self.cup_length - self.face_width,
            hi_open=True,
            unit="mm",
            hint="the pivot of the straight generatrix must lie below the toothed length",
        )
        if self.reference_section is not None:
            _check_range(
                k + "reference_section",
                self.reference_section,
                1,
                self.section_count,
                integer=True,
                hint="1 is the open end, section_count the diaphragm end",
            )
        if self.coning is ConingLaw.TABLE:
            if len(self.table_positions) < 2 or len(self.table_positions) != len(self.table_w0):
                raise InputError(
                    k + "coning_table", "needs >= 2 (position, w0) pairs of equal length"
                )
            if any(
                b <= a for a, b in zip(self.table_positions, self.table_positions[1:], strict=False)
            ):
                raise InputError(k + "coning_table.position_mm", "positions must increase strictly")
            lo, hi = self.cup_length - self.face_width, self.cup_length
            if self.table_positions[0] > lo + 1e-9 or self.table_positions[-1] < hi - 1e-9:
                raise InputError(
                    k + "coning_table.position_mm",
                    f"must cover the toothed length [{lo:g}, {hi:g}] mm, got "
                    f"[{self.table_positions[0]:g}, {self.table_positions[-1]:g}]",
                )
            for i, w in enumerate(self.table_w0):
                _check_range(f"{k}coning_table.w0_mm[{i}]", w, 0.0, None, lo_open=True, unit="mm")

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

    kinematics: Kinematics = Kinematics.FIRST_ORDER
    fit_method: FitMethod = FitMethod.UNILATERAL
    backlash_threshold: float = 1e-3
    backlash_step: float = math.radians(0.05)
    flank_samples: int = 81
    planar_reference_section: int | None = None

    def __post_init__(self) -> None:
        k = "analysis."
        object.__setattr__(self, "kinematics", _enum(Kinematics, k + "kinematics", self.kinematics))
        object.__setattr__(self, "fit_method", _enum(FitMethod, k + "fit_method", self.fit_method))
        _check_range(
            k + "backlash_threshold_um",
            _number(k + "backlash_threshold_um", self.backlash_threshold) * 1e3,
            0.0,
            100.0,
            lo_open=True,
            unit="um",
        )
        _check_range(
            k + "backlash_step_deg",
            math.degrees(_number(k + "backlash_step_deg", self.backlash_step)),
            0.001,
            1.0,
            unit="deg",
        )
        _check_range(k + "flank_samples", self.flank_samples, 16, 2000, integer=True)
        if self.planar_reference_section is not None:
            _check_range(
                k + "planar_reference_section", self.planar_reference_section, 1, 101, integer=True
            )


@dataclass(frozen=True)
class DesignParams:
    """A complete design input: gear pair, wave generator, cup and analysis settings."""

    gear: GearParams = field(default_factory=GearParams)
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
            raise InputError(
                "analysis.planar_reference_section",
                f"got {self.analysis.planar_reference_section}; valid range is "
                f"[1, {self.cup.section_count}] (cup.section_count)",
            )
        g = self.gear.geometry
        if g.form_radius >= g.ra1:
            raise InputError(
                "gear.flexspline_form_radius_mm",
                f"active flank start {g.form_radius:.4f} mm is not below the FS tip "
                f"radius {g.ra1:.4f} mm",
            )
        if g.neutral_radius >= g.rf1:
            raise InputError(
                "gear.neutral_radius_mm",
                f"got {g.neutral_radius:.4f} mm; the neutral line must lie below the FS "
                f"root circle rf1 = {g.rf1:.4f} mm (inside the rim)",
            )

"""Load analysis of a design (issue 12): tooth load sharing from the no-load gaps, the FE
tooth compliance (scikit-fem), torsional stiffness T1/T2/K1-K3, flexspline stresses with a
Goodman safety factor, ratcheting torque; spatial vs planar.  See docs/load.md.

An adapter package: ``import strainwave`` does not import it; scikit-fem is needed only by
the FE step (the ``load`` extra).
"""

__all__: list[str] = []

"""Inspection and manufacturing data of a design: balls, lead, topography, EDM contours."""

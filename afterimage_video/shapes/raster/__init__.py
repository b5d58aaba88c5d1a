"""Outlines to cells: FreeType's coverage, composited in painting order, within a bound on
the work."""

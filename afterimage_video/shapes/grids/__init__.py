"""Shapes given cell by cell: ASCII grid files and the built-in patterns."""

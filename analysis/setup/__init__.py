"""Inputs: scene files and materials, read and validated against the closed schemas."""

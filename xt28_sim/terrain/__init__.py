"""Terrains: two-track profiles on a grid, the ISO 8608 generator, the shipped test track, plots."""

"""xt28_control: EGH and L-EGH suspension controllers (issue 4)."""

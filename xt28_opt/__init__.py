"""xt28_opt: NSGA-II optimisation of the suspensions (issue 6)."""

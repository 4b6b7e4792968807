# The seed paper's Table 1, "Results of the simulation with FTire": F. Baez, A. Ismoilov,
# U. Sellgren, K. Andersson, B. Löfgren, "Multi-objective performance optimization of
# pendulum-arm suspensions for forestry machines" (KTH, Skogforsk), section 3 and Table 1.
# The Skogforsk hard-ground test track at 0.5 m/s (the paper's standard speed over it; 30 s
# takes every wheel over every obstacle) with 10 t on the bunk (the machine file's payload),
# the detailed tyre (FTire; ours: enveloping), the seat's translational acceleration as the
# paper's multibody tool reports it. Values quoted from the paper; Nt in kN, a_v in m/s², VDV
# in m/s^1.75 (the paper's eq. 4: the largest axis, no factor), vdv_8h its extension to 8
# hours. The paper gives Table 1 on the test track only.
#
# Tolerances are ours: what a fit is asked to reach (5 % of each value). vdv_8h has none: it
# follows from the run's VDV and is compared, not fitted. The suspended rows are the median
# designs of the paper's fronts (passive, L-EGH semi-active, L-EGH active), which this file
# does not define: a study verifies its own and sets them beside these (docs/validation.md).
source: "Baez et al., Multi-objective performance optimization of pendulum-arm suspensions for forestry machines, Table 1 (FTire)"
study_terrain: track
runs:
  unsuspended:
    run: {terrain: track, speed_m_s: 0.5, duration_s: 30.0, suspension: unsuspended,
          tire: enveloping, seat_signal: translational}
    metrics:
      nt_kn: {value: 42.378, tolerance: 2.119}
      a_v: {value: 3.312, tolerance: 0.166}
      vdv: {value: 7.905, tolerance: 0.395}
      vdv_8h: {value: 44.002}
  passive:
    design: the median design of the paper's passive front
    metrics: {nt_kn: {value: 17.370}, a_v: {value: 0.766}, vdv: {value: 1.776},
              vdv_8h: {value: 9.886}}
  semi_active:
    design: the median design of the paper's L-EGH semi-active front
    metrics: {nt_kn: {value: 17.610}, a_v: {value: 0.781}, vdv: {value: 1.692},
              vdv_8h: {value: 9.418}}
  active:
    design: the median design of the paper's L-EGH active front, stiffened so that it did not tip
    metrics: {nt_kn: {value: 13.339}, a_v: {value: 0.590}, vdv: {value: 1.610},
              vdv_8h: {value: 8.961}}

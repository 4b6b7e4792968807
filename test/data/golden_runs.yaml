# Golden runs: point tyre, default gains and step. Per run its set-up and the values it gives:
# a_v (m/s^2), VDV (m/s^1.75, the paper's eq. 4: largest axis, no factor), Nt (kN), r.m.s. roll
# and pitch of the chassis about their means (rad). Rerun by test/integration/test_golden_runs.py
# (to `rtol`); docs/control.md's and docs/validation.md's tables are checked against them by
# test/unit/test_docs.py. Regenerate with `python test/golden.py --write`.
rtol: 1.0e-06
runs:
  track_unsuspended:
    terrain: track
    speed_m_s: 0.5
    duration_s: 30.0
    suspension: unsuspended
    controller: null
    a_v: 3.202726
    vdv: 5.929357
    nt_kn: 134.5417
    roll_rms_rad: 0.01797013
    pitch_rms_rad: 0.01158421
  track_passive:
    terrain: track
    speed_m_s: 0.5
    duration_s: 30.0
    suspension: passive
    controller: null
    a_v: 1.081358
    vdv: 1.737247
    nt_kn: 51.42754
    roll_rms_rad: 0.01380339
    pitch_rms_rad: 0.01008162
  track_semi_active_egh:
    terrain: track
    speed_m_s: 0.5
    duration_s: 30.0
    suspension: semi_active
    controller: egh
    a_v: 0.9741607
    vdv: 1.738378
    nt_kn: 48.04418
    roll_rms_rad: 0.01173343
    pitch_rms_rad: 0.009549687
  track_semi_active_l_egh:
    terrain: track
    speed_m_s: 0.5
    duration_s: 30.0
    suspension: semi_active
    controller: l_egh
    a_v: 0.9769896
    vdv: 1.710388
    nt_kn: 48.30362
    roll_rms_rad: 0.01118991
    pitch_rms_rad: 0.008805376
  track_active_egh:
    terrain: track
    speed_m_s: 0.5
    duration_s: 30.0
    suspension: active
    controller: egh
    a_v: 0.8581904
    vdv: 1.675825
    nt_kn: 37.94787
    roll_rms_rad: 0.008893048
    pitch_rms_rad: 0.007705186
  track_active_l_egh:
    terrain: track
    speed_m_s: 0.5
    duration_s: 30.0
    suspension: active
    controller: l_egh
    a_v: 0.7853801
    vdv: 1.440266
    nt_kn: 36.16634
    roll_rms_rad: 0.006861842
    pitch_rms_rad: 0.005556663
  class_f_unsuspended:
    terrain: class_f
    speed_m_s: 1.6666666666666665
    duration_s: 40.0
    suspension: unsuspended
    controller: null
    a_v: 3.138529
    vdv: 7.316515
    nt_kn: 172.0548
    roll_rms_rad: 0.01929262
    pitch_rms_rad: 0.01908947
  class_f_passive:
    terrain: class_f
    speed_m_s: 1.6666666666666665
    duration_s: 40.0
    suspension: passive
    controller: null
    a_v: 1.925782
    vdv: 4.590726
    nt_kn: 65.36958
    roll_rms_rad: 0.02073987
    pitch_rms_rad: 0.01853777
  class_f_semi_active_egh:
    terrain: class_f
    speed_m_s: 1.6666666666666665
    duration_s: 40.0
    suspension: semi_active
    controller: egh
    a_v: 1.875388
    vdv: 4.764098
    nt_kn: 64.51981
    roll_rms_rad: 0.01942963
    pitch_rms_rad: 0.01779997
  class_f_semi_active_l_egh:
    terrain: class_f
    speed_m_s: 1.6666666666666665
    duration_s: 40.0
    suspension: semi_active
    controller: l_egh
    a_v: 1.878371
    vdv: 4.804649
    nt_kn: 65.29873
    roll_rms_rad: 0.01789084
    pitch_rms_rad: 0.01670077
  class_f_active_egh:
    terrain: class_f
    speed_m_s: 1.6666666666666665
    duration_s: 40.0
    suspension: active
    controller: egh
    a_v: 1.855606
    vdv: 4.986358
    nt_kn: 59.31276
    roll_rms_rad: 0.01724569
    pitch_rms_rad: 0.01535229
  class_f_active_l_egh:
    terrain: class_f
    speed_m_s: 1.6666666666666665
    duration_s: 40.0
    suspension: active
    controller: l_egh
    a_v: 1.837339
    vdv: 4.988106
    nt_kn: 59.43419
    roll_rms_rad: 0.01201439
    pitch_rms_rad: 0.01157576

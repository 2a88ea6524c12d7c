# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-edrs:
    runs: 4
    laps: 4
    lap_time_mean_s: 32.016875
    lap_time_sd_s: 0.12104363882501425
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.23885693933567598
    position_error_sd_m: 0.03746016398563884
    position_error_p95_m: 0.5981530758090404
    lost_runs: 0
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.812500000000004
    lap_time_sd_s: 0.06717514421272121
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.1356077702468516
    position_error_sd_m: 0.051395855180637925
    position_error_p95_m: 0.43725643759915467
    lost_runs: 0
  gtarf-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.485
    lap_time_sd_s: 0.06717514421272372
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  gtarf-blackout:
    runs: 2
    laps: 2
    lap_time_mean_s: 32.0375
    lap_time_sd_s: 0.12020815280171177
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.16616283068203008
    position_error_sd_m: 0.04397015354695486
    position_error_p95_m: 0.6634442757172865
    lost_runs: 0
  gtarf-blackout-vision-guard:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.8675
    lap_time_sd_s: 0.10960155108391315
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.23457487904126606
    position_error_sd_m: 0.00790901871829837
    position_error_p95_m: 0.6132441393572042
    lost_runs: 0
  gtarf-cw-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.588749999999997
    lap_time_sd_s: 0.001767766952964761
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  gtarf-kidnap-estimate:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.69625
    lap_time_sd_s: 0.10076271631908684
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.20222680429215625
    position_error_sd_m: 0.004236018306748567
    position_error_p95_m: 0.7917526489833953
    lost_runs: 0
  oval-6ms-truth:
    runs: 3
    laps: 6
    lap_time_mean_s: 11.910000000000002
    lap_time_sd_s: 0.18740330840195962
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  oval-race-truth:
    runs: 2
    laps: 4
    lap_time_mean_s: 11.271875000000001
    lap_time_sd_s: 0.29631328437989407
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0

# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.41375
    lap_time_sd_s: 0.09015611460128571
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.09980143529099975
  gtarf-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 30.955000000000002
    lap_time_sd_s: 0.0070710678118640685
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
  gtarf-blackout:
    runs: 1
    laps: 1
    lap_time_mean_s: 31.557499999999997
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.10833229078683781
  gtarf-cw-6ms-truth:
    runs: 1
    laps: 1
    lap_time_mean_s: 30.810000000000002
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
  gtarf-kidnap-estimate:
    runs: 1
    laps: 1
    lap_time_mean_s: 31.464999999999996
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.16483308015776535
  oval-6ms-truth:
    runs: 3
    laps: 6
    lap_time_mean_s: 11.795
    lap_time_sd_s: 0.0615832769508083
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
  oval-race-truth:
    runs: 2
    laps: 4
    lap_time_mean_s: 11.08
    lap_time_sd_s: 0.17158574144335575
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0

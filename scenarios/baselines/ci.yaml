# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.2275
    lap_time_sd_s: 0.038890872965262425
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0908166937322388
    position_error_sd_m: 0.0060456967330975026
    position_error_p95_m: 0.32139131394317566
    lost_runs: 0
  gtarf-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 30.955000000000002
    lap_time_sd_s: 0.0070710678118640685
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  gtarf-blackout:
    runs: 1
    laps: 1
    lap_time_mean_s: 31.1825
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.1250918610393365
    position_error_sd_m: 0.0
    position_error_p95_m: 0.31676032644929064
    lost_runs: 0
  gtarf-cw-6ms-truth:
    runs: 1
    laps: 1
    lap_time_mean_s: 30.810000000000002
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  gtarf-kidnap-estimate:
    runs: 1
    laps: 1
    lap_time_mean_s: 31.474999999999998
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.13617510155504375
    position_error_sd_m: 0.0
    position_error_p95_m: 0.42162343350473125
    lost_runs: 0
  oval-6ms-truth:
    runs: 3
    laps: 6
    lap_time_mean_s: 11.795
    lap_time_sd_s: 0.0615832769508083
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  oval-race-truth:
    runs: 2
    laps: 4
    lap_time_mean_s: 11.08
    lap_time_sd_s: 0.17158574144335575
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0

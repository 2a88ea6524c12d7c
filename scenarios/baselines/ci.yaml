# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.3675
    lap_time_sd_s: 0.01060660171779359
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.08081264760327339
    position_error_sd_m: 0.021476656689605505
    position_error_p95_m: 0.2197281962330036
    lost_runs: 0
  gtarf-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.17625
    lap_time_sd_s: 0.022980970388567015
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  gtarf-blackout:
    runs: 1
    laps: 1
    lap_time_mean_s: 31.1125
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.11531563641752342
    position_error_sd_m: 0.0
    position_error_p95_m: 0.27226421800926776
    lost_runs: 0
  gtarf-cw-6ms-truth:
    runs: 1
    laps: 1
    lap_time_mean_s: 31.2575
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
    lap_time_mean_s: 31.285
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0990079687796657
    position_error_sd_m: 0.0
    position_error_p95_m: 0.2822471985876129
    lost_runs: 0
  oval-6ms-truth:
    runs: 3
    laps: 6
    lap_time_mean_s: 11.724583333333333
    lap_time_sd_s: 0.03432989464980475
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0
  oval-race-truth:
    runs: 2
    laps: 4
    lap_time_mean_s: 11.223749999999999
    lap_time_sd_s: 0.19638928178492834
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    lost_runs: 0

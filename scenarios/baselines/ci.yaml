# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.3075
    lap_time_sd_s: 0.420728534805995
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.1315553086125072
    position_error_sd_m: 0.03490402562937342
    position_error_p95_m: 0.399301731511568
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
    lap_time_mean_s: 31.455
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.12837075662728842
    position_error_sd_m: 0.0
    position_error_p95_m: 0.4948749307802293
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
    lap_time_mean_s: 31.832500000000003
    lap_time_sd_s: 0.0
    crashed_runs: 0
    crash_rate: 0.0
    position_error_mean_m: 0.17784217785119344
    position_error_sd_m: 0.0
    position_error_p95_m: 0.7893234185170599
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

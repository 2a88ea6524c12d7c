# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-edrs:
    runs: 4
    laps: 12
    lap_time_mean_s: 31.785416666666663
    lap_time_sd_s: 0.2837589272390894
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.2717080401747612
    position_error_sd_m: 0.012236943537771819
    position_error_p95_m: 0.7480431206534993
    position_error_p95_sd_m: 0.03113679455266254
    lost_runs: 0
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.86875
    lap_time_sd_s: 0.17854446224959913
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.12641480259240126
    position_error_sd_m: 0.025126990481725467
    position_error_p95_m: 0.3836455260064701
    position_error_p95_sd_m: 0.13124117974591185
    lost_runs: 0
  gtarf-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.512500000000003
    lap_time_sd_s: 0.07424621202459031
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    position_error_p95_sd_m: 0.0
    lost_runs: 0
  gtarf-blackout:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.53
    lap_time_sd_s: 0.509116882454311
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.14494212616282776
    position_error_sd_m: 0.02851978710629286
    position_error_p95_m: 0.41669905914360766
    position_error_p95_sd_m: 0.15927454305267524
    lost_runs: 0
  gtarf-blackout-vision-guard:
    runs: 4
    laps: 4
    lap_time_mean_s: 31.91
    lap_time_sd_s: 0.16463343119386806
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.2730878196656884
    position_error_sd_m: 0.02532940158233435
    position_error_p95_m: 0.73970633377381
    position_error_p95_sd_m: 0.10933074396258058
    lost_runs: 0
  gtarf-cw-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.601249999999997
    lap_time_sd_s: 0.061871843353821905
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    position_error_p95_sd_m: 0.0
    lost_runs: 0
  gtarf-kidnap-estimate:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.785000000000004
    lap_time_sd_s: 0.07778174593051732
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.1446564607210853
    position_error_sd_m: 0.008700883390176562
    position_error_p95_m: 0.5410816615323436
    position_error_p95_sd_m: 0.18330115086126142
    lost_runs: 0
  oval-6ms-truth:
    runs: 3
    laps: 6
    lap_time_mean_s: 11.852916666666665
    lap_time_sd_s: 0.20342330659653185
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    position_error_p95_sd_m: 0.0
    lost_runs: 0
  oval-race-truth:
    runs: 2
    laps: 4
    lap_time_mean_s: 11.51875
    lap_time_sd_s: 0.37227621913484255
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    position_error_p95_sd_m: 0.0
    lost_runs: 0

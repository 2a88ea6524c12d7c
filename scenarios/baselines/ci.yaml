# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-edrs:
    runs: 4
    laps: 12
    lap_time_mean_s: 31.6725
    lap_time_sd_s: 0.18480026072393974
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.20992718788615394
    position_error_sd_m: 0.028962856409651468
    position_error_p95_m: 0.6244969039244992
    position_error_p95_sd_m: 0.12145851763912474
    lost_runs: 0
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.691249999999997
    lap_time_sd_s: 0.022980970388564503
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.12926683464515548
    position_error_sd_m: 0.008923448576349656
    position_error_p95_m: 0.4149883523322534
    position_error_p95_sd_m: 0.013475330440703252
    lost_runs: 0
  gtarf-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.495
    lap_time_sd_s: 0.049497474683058526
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
    lap_time_mean_s: 31.566249999999997
    lap_time_sd_s: 0.001767766952967273
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.13339720899785032
    position_error_sd_m: 0.011959984713443068
    position_error_p95_m: 0.41891523754586313
    position_error_p95_sd_m: 0.02720951467732004
    lost_runs: 0
  gtarf-blackout-vision-guard:
    runs: 4
    laps: 4
    lap_time_mean_s: 31.814375000000002
    lap_time_sd_s: 0.16443558769317698
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.21873781869625597
    position_error_sd_m: 0.03824669950530097
    position_error_p95_m: 0.6253380254952229
    position_error_p95_sd_m: 0.19106867456666207
    lost_runs: 0
  gtarf-cw-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.39
    lap_time_sd_s: 0.16617009357884077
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
    lap_time_mean_s: 31.9
    lap_time_sd_s: 0.31819805153394587
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.14939259335441085
    position_error_sd_m: 0.03333423374095261
    position_error_p95_m: 0.47885134741274693
    position_error_p95_sd_m: 0.13450915889428525
    lost_runs: 0
  gtarf-race-pf-edrs:
    runs: 4
    laps: 4
    lap_time_mean_s: 27.491249999999997
    lap_time_sd_s: 0.6332637023126031
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.26456123442923396
    position_error_sd_m: 0.05977122895766614
    position_error_p95_m: 0.7511948989340742
    position_error_p95_sd_m: 0.3467112005873178
    lost_runs: 0
  oval-6ms-truth:
    runs: 3
    laps: 6
    lap_time_mean_s: 11.856666666666667
    lap_time_sd_s: 0.056583271968548725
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
    lap_time_mean_s: 11.192499999999999
    lap_time_sd_s: 0.36607148664343275
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    position_error_p95_sd_m: 0.0
    lost_runs: 0

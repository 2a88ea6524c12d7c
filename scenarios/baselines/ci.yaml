# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-edrs:
    runs: 4
    laps: 12
    lap_time_mean_s: 31.766666666666666
    lap_time_sd_s: 0.14114118227269054
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.22269603999888088
    position_error_sd_m: 0.03470396089184471
    position_error_p95_m: 0.5972599860978288
    position_error_p95_sd_m: 0.12757435404399822
    lost_runs: 0
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.775000000000002
    lap_time_sd_s: 0.24041630560342353
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.1351029182308613
    position_error_sd_m: 0.047895917240493885
    position_error_p95_m: 0.44568237876740746
    position_error_p95_sd_m: 0.25684488346856005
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
    lap_time_mean_s: 31.78125
    lap_time_sd_s: 0.07601397897755506
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.16105944558062468
    position_error_sd_m: 0.01778765984085097
    position_error_p95_m: 0.4922464915458803
    position_error_p95_sd_m: 0.11975314568464313
    lost_runs: 0
  gtarf-blackout-vision-guard:
    runs: 4
    laps: 4
    lap_time_mean_s: 31.685000000000002
    lap_time_sd_s: 0.1651766730907653
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.22096404029407454
    position_error_sd_m: 0.05609747351594916
    position_error_p95_m: 0.6015654777337835
    position_error_p95_sd_m: 0.191125018494851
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
    lap_time_mean_s: 31.58375
    lap_time_sd_s: 0.09722718241314726
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.17897955475254962
    position_error_sd_m: 0.050676613396919895
    position_error_p95_m: 0.6580474159966094
    position_error_p95_sd_m: 0.12129501412979711
    lost_runs: 0
  gtarf-race-pf-edrs:
    runs: 4
    laps: 4
    lap_time_mean_s: 27.3675
    lap_time_sd_s: 0.3505531343462777
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.10915955467722077
    position_error_sd_m: 0.016027550792747924
    position_error_p95_m: 0.29707591123853516
    position_error_p95_sd_m: 0.12400725268261124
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

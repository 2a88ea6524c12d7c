# Figures of the suite scenarios/ci, recorded by `rally baseline`; `rally check` compares with them.
suite: scenarios/ci
recorded_with: rally baseline scenarios/ci --out scenarios/baselines/ci.yaml
scenarios:
  gtarf-6ms-pf-edrs:
    runs: 4
    laps: 12
    lap_time_mean_s: 31.781041666666663
    lap_time_sd_s: 0.21812855449912505
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.2153589334609842
    position_error_sd_m: 0.023271400772441588
    position_error_p95_m: 0.6888411711332517
    position_error_p95_sd_m: 0.0908133313456405
    lost_runs: 0
  gtarf-6ms-pf-oracle:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.745
    lap_time_sd_s: 0.14495689014324104
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.14503804304850842
    position_error_sd_m: 0.013566657491887145
    position_error_p95_m: 0.4388864439722398
    position_error_p95_sd_m: 0.001767547481896795
    lost_runs: 0
  gtarf-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.56
    lap_time_sd_s: 0.038890872965259914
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
    lap_time_mean_s: 31.77
    lap_time_sd_s: 0.10960155108391567
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.14100857773179984
    position_error_sd_m: 0.028930921052310977
    position_error_p95_m: 0.5508152537213298
    position_error_p95_sd_m: 0.03536646027026412
    lost_runs: 0
  gtarf-blackout-vision-guard:
    runs: 4
    laps: 4
    lap_time_mean_s: 31.859375
    lap_time_sd_s: 0.15550154072119676
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.20740383598403095
    position_error_sd_m: 0.01779282167567537
    position_error_p95_m: 0.5839082185019913
    position_error_p95_sd_m: 0.10663073101232992
    lost_runs: 0
  gtarf-cw-6ms-truth:
    runs: 2
    laps: 2
    lap_time_mean_s: 31.48
    lap_time_sd_s: 0.18384776310850096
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
    lap_time_mean_s: 31.71625
    lap_time_sd_s: 0.2775394116157187
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.15946670231627716
    position_error_sd_m: 0.02003825858910757
    position_error_p95_m: 0.4666557631650653
    position_error_p95_sd_m: 0.11056577726342362
    lost_runs: 0
  gtarf-race-pf-edrs:
    runs: 4
    laps: 4
    lap_time_mean_s: 28.284374999999997
    lap_time_sd_s: 0.3976670246575656
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.2349726801251797
    position_error_sd_m: 0.0667963569638968
    position_error_p95_m: 0.5856740585494257
    position_error_p95_sd_m: 0.2014646654329205
    lost_runs: 0
  oval-6ms-truth:
    runs: 3
    laps: 6
    lap_time_mean_s: 11.861666666666666
    lap_time_sd_s: 0.13151679233720193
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
    lap_time_mean_s: 11.421875
    lap_time_sd_s: 0.09524912510534257
    crashed_runs: 0
    crash_rate: 0.0
    stalled_runs: 0
    position_error_mean_m: 0.0
    position_error_sd_m: 0.0
    position_error_p95_m: 0.0
    position_error_p95_sd_m: 0.0
    lost_runs: 0

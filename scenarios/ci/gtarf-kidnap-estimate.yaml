# CI: the estimate thrown 1.5 m off re-converges within 3 s. Two seeds.
extends: ../faults/kidnap-estimate.yaml
seeds: 2

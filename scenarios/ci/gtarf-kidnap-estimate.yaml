# CI: the estimate thrown 1.5 m off re-converges within 3 s.
extends: ../faults/kidnap-estimate.yaml

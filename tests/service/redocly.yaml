# Lint rules for api/openapi.yaml (tests/service/lint.test.mjs): Redocly's recommended set, errors fail.
extends:
  - recommended
rules:
  info-license: off          # the project has not chosen a licence yet
  operation-4xx-response: warn  # /healthz, /openapi.yaml and / have no client error to report

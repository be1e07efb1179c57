#!/usr/bin/env bash
# Installs the service tests' npm packages (package-lock.json) into tests/service/node_modules,
# only when they are missing or the lock file changed since the last install.
set -euo pipefail
cd "$(dirname "$0")"
stamp=node_modules/.cyclo-lock
if [ -f "$stamp" ] && cmp -s package-lock.json "$stamp"; then
  echo "service tests: npm packages up to date"
  exit 0
fi
npm ci --no-audit --no-fund --loglevel=error
cp package-lock.json "$stamp"

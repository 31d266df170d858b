#!/usr/bin/env bash
# Start a throwaway local PostgreSQL for the store tests and print its SQLAlchemy URL.
# Installs Debian's postgresql when missing; listens on 127.0.0.1 only.
set -euo pipefail
if ! command -v pg_lsclusters >/dev/null 2>&1; then
  echo "installing Debian's PostgreSQL for the store tests…" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >/dev/null
fi
read -r version cluster port status _ < <(pg_lsclusters --no-header | head -n 1)
if [ "$status" != "online" ]; then
  pg_ctlcluster "$version" "$cluster" start >&2
fi
run_psql() { su postgres -c "psql -p $port -qtAc \"$1\""; }
if [ -z "$(run_psql "SELECT 1 FROM pg_roles WHERE rolname = 'rewardlab'")" ]; then
  run_psql "CREATE ROLE rewardlab LOGIN PASSWORD 'rewardlab'" >&2
fi
if [ -z "$(run_psql "SELECT 1 FROM pg_database WHERE datname = 'rewardlab_test'")" ]; then
  run_psql "CREATE DATABASE rewardlab_test OWNER rewardlab" >&2
fi
echo "postgresql+psycopg://rewardlab:rewardlab@127.0.0.1:${port}/rewardlab_test"

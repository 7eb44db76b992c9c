#!/usr/bin/env bash
# Start a throwaway PostgreSQL server on loopback for the storage test. Prints its URL
# and, on the second line, its data folder (for `pg_ctl stop`). Needs Debian's
# postgresql package and root (the server runs as the postgres user).
set -euo pipefail
pgbin=$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -n 1)
dir=$(mktemp -d /tmp/nwnbook-pg.XXXXXX)
chown postgres "$dir"
su postgres -c "$pgbin/initdb -D $dir/data -A trust -U postgres" > /dev/null
for port in $(seq 54329 54349); do
  if su postgres -c "$pgbin/pg_ctl -D $dir/data -l $dir/log -w start \
      -o '-c listen_addresses=127.0.0.1 -p $port -k $dir'" > /dev/null 2>&1; then
    su postgres -c "$pgbin/createdb -h 127.0.0.1 -p $port -U postgres nwnbook"
    echo "postgresql://postgres@127.0.0.1:$port/nwnbook"
    echo "$dir/data"
    exit 0
  fi
done
echo "no free port for PostgreSQL in 54329-54349" >&2
exit 1

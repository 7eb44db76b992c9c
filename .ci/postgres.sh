#!/usr/bin/env bash
# Start a throwaway PostgreSQL server on loopback (port 54329) for the storage test and
# print its URL. Needs Debian's postgresql package and root (the server runs as postgres).
set -euo pipefail
pgbin=$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -n 1)
dir=$(mktemp -d /tmp/nwnbook-pg.XXXXXX)
chown postgres "$dir"
su postgres -c "$pgbin/initdb -D $dir/data -A trust -U postgres" > /dev/null
su postgres -c "$pgbin/pg_ctl -D $dir/data -l $dir/log -w start \
  -o '-c listen_addresses=127.0.0.1 -p 54329 -k $dir'" > /dev/null
su postgres -c "$pgbin/createdb -h 127.0.0.1 -p 54329 -U postgres nwnbook"
echo "postgresql://postgres@127.0.0.1:54329/nwnbook"

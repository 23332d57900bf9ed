#!/usr/bin/env bash
# Copies the myRIO binary and its start-up script to a myRIO, installs the script to start
# at boot, and (re)starts the firmware. NI Linux RT's default user is admin.
#   make deploy-myrio HOST=myrio.local [USER=admin] [BINARY=build/myrio/bin/stewart_fw] [DRY_RUN=1]
# DRY_RUN=1 prints every step and changes nothing.
set -euo pipefail
host=${HOST:-}
user=${USER_NAME:-admin}
binary=${BINARY:-build/myrio/bin/stewart_fw}
init=tools/myrio/stewart_fw.init
dest=/home/admin/stewart

if [[ -z $host ]]; then
  echo "deploy-myrio: HOST=... is needed (the myRIO's name or address)" >&2
  exit 2
fi
if [[ ! -f $binary ]]; then
  echo "deploy-myrio: no binary at $binary (make firmware builds it)" >&2
  exit 1
fi
target="$user@$host"
steps=(
  "ssh $target mkdir -p $dest"
  "scp $binary $target:$dest/stewart_fw"
  "scp $init $target:/tmp/stewart_fw.init"
  "ssh $target 'install -m 755 /tmp/stewart_fw.init /etc/init.d/stewart_fw && update-rc.d -f stewart_fw remove >/dev/null; update-rc.d stewart_fw defaults 99 && /etc/init.d/stewart_fw restart'"
)
for s in "${steps[@]}"; do
  if [[ ${DRY_RUN:-0} == 1 ]]; then
    echo "$s"
  else
    echo "+ $s"
    eval "$s"
  fi
done

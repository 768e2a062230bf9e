#!/bin/sh
# Joins the CSVs of `cylstab map` for several models into one, a first
# column `model` naming each row's model (the maps must share their header):
#   sh mk/join_maps.sh small A.csv large B.csv > map.csv
# make map uses it for results/map.csv (system (10) and the large-angle
# model side by side, plots/section4_map.gp draws it).
set -eu
header=
while [ $# -ge 2 ]; do
  name=$1 file=$2
  shift 2
  h=$(head -n 1 "$file")
  if [ -z "$header" ]; then
    header=$h
    printf 'model,%s\n' "$h"
  elif [ "$h" != "$header" ]; then
    echo "join_maps: $file: its header differs from the first map's" >&2
    exit 2
  fi
  tail -n +2 "$file" | sed "s/^/$name,/"
done
if [ $# -ne 0 ]; then
  echo "join_maps: expected pairs MODEL FILE" >&2
  exit 2
fi

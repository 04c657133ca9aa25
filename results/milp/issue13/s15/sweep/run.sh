#!/bin/bash
# usage: run.sh BIN CLASSDIR TAG opts...
BIN=$1; DIR=$2; TAG=$3; shift 3
OUT=${OUT_DIR:-.}/$TAG.csv
: > $OUT
for f in $(ls $DIR/*.json | sort -V); do
  $BIN optimal --instance $f --time-limit 10 "$@" --format json | /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); print('$(basename $f .json)', d['status'], d['objective'], d['bound'], d['nodes'], d['time_s'], d['certified'])" >> $OUT
done

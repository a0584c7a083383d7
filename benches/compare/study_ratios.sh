#!/bin/bash
# The study targets of benches/compare/RESULTS.md, one run: 21 single runs
# against the 21-point study of the same points (1 thread), for a gain axis
# (control.kd) and a structural axis (gpl.weight_fraction), whole process.
# usage: benches/compare/study_ratios.sh BIN LABEL   (rows in /tmp/{kd,wf}_LABEL.csv)
set -euo pipefail
B=$1; L=$2
t0=$(date +%s.%N)
for k in $(seq 0 15000 300000); do $B -q flutter --set control.kd=$k > /dev/null; done
t1=$(date +%s.%N)
$B -q study --vary control.kd=0:3e5:15000 --threads 1 --format csv > /tmp/kd_$L.csv
t2=$(date +%s.%N)
for w in $(python3 -c "print(' '.join(f'{0.002+0.0004*i:.4f}' for i in range(21)))"); do $B -q flutter --set gpl.weight_fraction=$w > /dev/null; done
t3=$(date +%s.%N)
$B -q study --vary gpl.weight_fraction=0.002:0.01:0.0004 --threads 1 --format csv > /tmp/wf_$L.csv
t4=$(date +%s.%N)
python3 -c "
a,b,c,d,e=$t0,$t1,$t2,$t3,$t4
print('$L kd: 21 singles %.2f s, study %.2f s, ratio %.3f; wf: 21 singles %.2f s, study %.2f s, ratio %.3f' % (b-a, c-b, (c-b)/(b-a), d-c, e-d, (e-d)/(d-c)))"

#!/usr/bin/env bash
# maglev study yau2009: every file, every section, every conclusion line.
# usage: test_study.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
check "study runs: exit 0" "$maglev" study yau2009 --out "$tmp/study"
for f in report.md sec61_tr06_flux-pi.csv sec61_tr06_flux-pi-printed.csv sec61_tr06_flux-gap.csv sec62_tuning.csv sec63_speed.csv sec64_settlement.csv; do
	check "wrote $f" test -s "$tmp/study/$f"
done
check "sec63: 61 speeds" test "$(wc -l <"$tmp/study/sec63_speed.csv")" -eq 62
check "sec64: 61 speeds" test "$(wc -l <"$tmp/study/sec64_settlement.csv")" -eq 62
check "sec63: speeds in SI (100 km/h = 27.78 m/s)" grep -q "^27.7777777777778," "$tmp/study/sec63_speed.csv"
check "sec62: 12 tuning rows (2 vehicles x 3 laws x 2 methods)" test "$(wc -l <"$tmp/study/sec62_tuning.csv")" -eq 13
for s in "## 6.1" "## 6.2" "## 6.3" "## 6.4" "## The paper's conclusions"; do
	check "report has '$s'" grep -q "^$s" "$tmp/study/report.md"
done
for c in 1 2 3 4 5; do
	check "report answers conclusion ($c)" grep -q "^| ($c) |" "$tmp/study/report.md"
done
check "the published controller's runs all fail, with either gap sign, said so" grep -Eq \
	"of its 244 runs, 0 complete with the physical gap sign \(244 end in contact\) and 0 with the sign as printed" \
	"$tmp/study/report.md"
# the as-printed law: Table 3 against the frame's Routh-Hurwitz bound (docs/model.md M-5.2b),
# K Gamma0^2 R0 gamma0^2 / M_b = 8 (0.0432621)^2 (1666.67)^2 / 34000 = 1.22 for MG-1
check "as printed: MG-1's (Kp + R0 h0) Ki = 0.010 against 1.22 needed, unstable 3.63 +- 7.98i" \
	grep -q "^| MG-1 | 0.01 | 1.22 | 3.63 +- 7.98i, 3.3 +- 7.41i |" "$tmp/study/report.md"
check "as printed: MG-1 at 400 km/h touches at 0.72 s (the speed table's range holds it)" \
	bash -c "awk -F, 'NR > 1 && !/^#/ && \$1 > 111.1 && \$1 < 111.2 { print \$8, \$9 }' '$tmp/study/sec63_speed.csv' | grep -q '^contact 0.72'"
# each case's allowed speed (docs/model.md M-9.9): 6 cases in each of sec. 6.3 and 6.4; the
# published controller's contact at the first speed; MG-1 flux-gap with the bowl is the default
# scene's, whose speed sweep over the same grid says it too
check "report: an allowed speed for each of the 12 cases" \
	test "$(grep -c '^- allowed speed, MG-[12], ' "$tmp/study/report.md")" -eq 12
check "report: the published controller's allowed speed is below the range, contact at the first speed" \
	test "$(grep -c '^- allowed speed, MG-[12], flux-pi.*: < 100 km/h: contact at the first speed$' "$tmp/study/report.md")" -eq 8
"$maglev" sweep scenes/default.scene --speed 100:700:10 --csv "$tmp/default.csv" -q
kmh=$(sed -n 's/^# allowed: run.speed first fails at [0-9.]* m\/s (\([0-9.]*\) km\/h): deck_acc reaches 100 %.*/\1/p' "$tmp/default.csv")
check "report: MG-1 flux-gap with settlement allowed to $(printf '%.1f' "$kmh") km/h (deck_acc), as maglev sweep of the default scene" \
	grep -q "^- allowed speed, MG-1, flux-gap: $(printf '%.1f' "$kmh") km/h: deck_acc reaches 100 %" "$tmp/study/report.md"
check "flux-gap completes every run" test "$(grep -c 'all 61 complete' "$tmp/study/report.md")" -eq 4
check "conclusion (3) says MG-2 / MG-1 once when it is 1.000 at every speed" \
	grep -q "MG-2 / MG-1 = 1.000 at every speed" "$tmp/study/report.md"
# the departure span's band as maglev run gives it: Table 1's f1 = 6.481 Hz, f3 = 9 f1 (M-9.4)
check "the report gives a_max's band: 58.33 Hz, modes 1-3 of 20" \
	grep -q "max(30 Hz, 1.5 f1, f3) = 58.33 Hz, modes 1-3 of 20 (f1 = 6.481 Hz, f3 = 58.33 Hz)" "$tmp/study/report.md"
check "TR06 with the published gains ends in contact" grep -q "^- flux-pi.*touches the rail" "$tmp/study/report.md"
# with the figures built, the four figures the report names are there, each with its CSV
# named; the paper's comparisons with and without settlement in one figure each
pngs=$(grep -o '([a-z0-9_]*\.png)' "$tmp/study/report.md" | tr -d '()')
if grep -q "built without the figures" "$tmp/study/report.md"; then
	skip "the study's figures (this maglev was built without the figures, cairo)"
else
	check "the report names the five figures" test "$(echo "$pngs" | wc -w)" -eq 5
	for png in $pngs; do
		check "figure $png drawn" test -s "$tmp/study/$png"
		csv=$(grep -A2 "($png)" "$tmp/study/report.md" | grep -o 'its data: \[[a-z0-9_.-]*\.csv\]' |
			sed 's/.*\[//; s/\]//')
		check "figure $png: the report names its CSV ($csv), which is there" \
			test -n "$csv" -a -s "$tmp/study/$csv"
	done
	check "Figs. 12 and 16 are one figure, with and without settlement" \
		grep -q "fig12_16_av_max.png" "$tmp/study/report.md"
	check "its CSV holds both vehicles with and without settlement" \
		grep -q "^run.speed \[m/s\],MG-1_flat_av_max \[m/s^2\],MG-2_flat_av_max \[m/s^2\],MG-1_settled_av_max \[m/s^2\],MG-2_settled_av_max \[m/s^2\]$" \
		"$tmp/study/fig12_16_av_max.csv"
fi

# ---- MG-1 against MG-2, auto gains and held gains (src/cli/study_gains.c, M-5.3) ----
g=$tmp/study/mg1_mg2_gains.csv
check "wrote mg1_mg2_gains.csv: 61 speeds and the held gains' '#' line" \
	bash -c "[ \$(grep -vc '^#' '$g') -eq 62 ] && grep -q '^# held: MG-1.s auto gains' '$g'"
check "the report has its section" grep -q "^## MG-1 against MG-2, auto gains and held gains" \
	"$tmp/study/report.md"
# the held gains as the '#' line gives them (%.17g: they read back to the same doubles)
held_sets=$(grep '^# held:' "$g" | grep -oE 'controller\.[a-z_]+=[-0-9.e+]+' | sed 's/^/--set /')
flux=(--set controller.law=flux-gap --set controller.kp=auto --set controller.ki=auto)
# PEAKS SCENE SETS...: |a_v| |a_b| h_min of maglev run's JSON
peaks() {
	"$maglev" run "$@" --json - 2>/dev/null | /usr/bin/python3 -c '
import json, sys
p = json.load(sys.stdin)["peaks"]
print(abs(p["body_acc"]["value"]), abs(p["frame_acc"]["value"]), p["gap_min"]["value"])'
}
# COLUMNS of the CSV's row at SPEED km/h (the tag before _av_max, _ab_max, _gap_min, _gap_share)
row() { # TAG SPEED
	awk -F, -v tag="$1" -v v="$2" 'NR == 1 { for (i = 1; i <= NF; i++) { n = $i; sub(/ \[.*/, "", n); c[n] = i }; next }
		/^#/ { next }
		{ d = $1 * 3.6 - v; if (d < 1e-6 && d > -1e-6) print $c[tag "_av_max"], $c[tag "_ab_max"],
			$c[tag "_gap_min"], $c[tag "_gap_share"] }' "$g"
}
# GOT WANT H0: the CSV's four (%.9g) against maglev run's three and h_min / h0, to 2e-8
same() {
	echo "$1 $2 $3" | awk '{ n = split($0, a, " ")
		w[1] = a[5]; w[2] = a[6]; w[3] = a[7]; w[4] = a[7] / a[8]
		for (k = 1; k <= 4; k++) { d = a[k] - w[k]; if (d < 0) d = -d
			if (d > 2e-8 * (w[k] < 0 ? -w[k] : w[k])) exit 1 } }'
}
bowl=(--set settlement.profile=bowl --set settlement.max=0.1m)
level=(--set settlement.profile=none)
for v in 400 600; do
	for set in flat settled; do
		if [ $set = flat ]; then s=("${level[@]}"); else s=("${bowl[@]}"); fi
		one=$(peaks scenes/yau2009-mg1.scene "${flux[@]}" "${s[@]}" --set run.speed=${v}km/h)
		two=$(peaks scenes/yau2009-mg2.scene "${flux[@]}" "${s[@]}" --set run.speed=${v}km/h)
		# shellcheck disable=SC2086
		held=$(peaks scenes/yau2009-mg1.scene "${flux[@]}" $held_sets --set vehicle.gap=30mm \
			"${s[@]}" --set run.speed=${v}km/h)
		echo "$set $v km/h: run MG-1 $one | MG-2 $two | MG-2 held $held"
		echo "$set $v km/h: csv MG-1 $(row MG-1_$set $v) | MG-2 $(row MG-2_auto_$set $v) | held $(row MG-2_held_$set $v)"
		check "$set, $v km/h: MG-1's |a_v|, |a_b|, h_min, h_min/h0 are maglev run's" \
			same "$(row MG-1_$set $v)" "$one" 0.015
		check "$set, $v km/h: MG-2's with its auto gains are maglev run's (mg2 scene)" \
			same "$(row MG-2_auto_$set $v)" "$two" 0.030
		check "$set, $v km/h: MG-2's with MG-1's gains held are maglev run's (mg1, gap 30 mm, the '#' gains)" \
			same "$(row MG-2_held_$set $v)" "$held" 0.030
	done
done
# the gap trap both ways: the auto gains make MG-2 move as MG-1 (a_v within 0.1 % on average),
# held they do not (more than 5 %), and MG-2 keeps a larger share of its gap either way
ratios=$(grep -E '^- no settlement: mean a_v MG-2 / MG-1' "$tmp/study/report.md" |
	sed -E 's/.*speeds ([0-9.]+) with auto gains, ([0-9.]+) held.*/\1 \2/')
echo "mean a_v MG-2 / MG-1, no settlement: auto, held = $ratios"
check "auto gains: mean a_v MG-2 / MG-1 within 1e-3 of 1; held: more than 5 % apart" \
	awk -v r="$ratios" 'BEGIN { split(r, a, " "); d = a[1] - 1; if (d < 0) d = -d
		e = a[2] - 1; if (e < 0) e = -e; exit !(d < 1e-3 && e > 0.05) }'
finish

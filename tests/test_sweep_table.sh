#!/usr/bin/env bash
# maglev sweep on a terminal (src/cli/sweep_table.c): without --csv, standard output a
# terminal, a table a person reads -- the swept values in their units, the outcome, the
# train's main peaks in display units and the governing criterion's use (M-9.7) -- in
# 80 columns, ending with how to get the CSV; piped or with --csv -, the CSV as ever.
# The terminal is a pseudo-terminal of script(1) (util-linux); the table's numbers are
# checked against the CSV of the same sweep, converted and judged here.
# usage: test_sweep_table.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
if ! command -v script >/dev/null 2>&1 || ! script -qec true /dev/null >/dev/null 2>&1; then
	skip_all "script(1) cannot give a pseudo-terminal here"
fi
cp scenes/default.scene "$tmp/s.scene"
sweep=(sweep "$tmp/s.scene" --speed 200:500:100)

# CMD... run on a pseudo-terminal (stdout and stderr both): its text, \r dropped, into
# $tmp/tty (what each line shows: the text after its last carriage return)
on_tty() {
	local cmd=
	for w in "$@"; do cmd+=" $(printf '%q' "$w")"; done
	script -qec "$cmd" /dev/null </dev/null | sed 's/\r$//; s/.*\r//' >"$tmp/tty"
	return "${PIPESTATUS[0]}"
}

# ---- the table ----
check "a sweep on a terminal: exit 0" on_tty "$maglev" "${sweep[@]}" --quiet
cp "$tmp/tty" "$tmp/table"
check_showing "no CSV on the terminal" "$tmp/table" bash -c "! grep -q '^run,' '$tmp/table'"
check_showing "its first line names the scene, the runs and the key" "$tmp/table" \
	grep -qE "^maglev sweep .*s\.scene: 4 runs over run\.speed" "$tmp/table"
check_showing "a header of the columns" "$tmp/table" \
	grep -qE '^ +speed +outcome +a_deck +a_v +h_min +W_z +use +governing$' "$tmp/table"
check_showing "... and a line of their display units" "$tmp/table" \
	grep -qE '^ +km/h +m/s\^2 +m/s\^2 +mm +1 +%$' "$tmp/table"
# the default limits (maglev params): deck_acc 5 m/s^2, body_acc 1.3 m/s^2, sperling 2.5,
# gap_min 50 % of the scene's 15 mm gap = 7.5 mm
check_showing "under the header, each criterion's limit in display units and their source" "$tmp/table" \
	bash -c "sed -n 4,5p '$tmp/table' | paste -sd' ' | grep -qx 'limits: deck_acc 5 m/s^2, body_acc 1.3 m/s^2, sperling 2.5, gap_min 7.5 mm;   sources: maglev params'"
check_showing "4 rows, in the sweep's order, each completed" "$tmp/table" \
	bash -c "[ \"\$(awk '/completed/ { print \$1 }' '$tmp/table' | paste -sd' ')\" = '200 300 400 500' ]"
# (but the title, which holds the scene's path as given, and stderr's messages)
check_showing "every line fits 80 columns" "$tmp/table" \
	awk '!/^maglev sweep/ && length($0) > 80 { exit 1 }' "$tmp/table"
check_showing "the last line says how to get the CSV" "$tmp/table" \
	bash -c "tail -n 1 '$tmp/table' | grep -qF -- '--csv FILE, or --csv - or a pipe'"

# ---- its numbers: the CSV of the same sweep in display units, judged here ----
check "the same sweep to a CSV file: exit 0" exit_code 0 "$maglev" "${sweep[@]}" --quiet \
	--csv "$tmp/s.csv"
# per run: speed [km/h], a_deck, a_v [m/s^2], h_min [mm], W_z, and the use [%] of the
# four default limits (deck 5 m/s^2, body 1.3 m/s^2, W_z 2.5, gap 50 % of h0 = 15 mm, a
# lower bound: limit / value) with the largest's name
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { n = $i; sub(/ \[.*/, "", n); c[n] = i }; next }
	/^#/ { next }
	{ d = $c["deck_acc"]; b = $c["body_acc"]; g = $c["gap_min"]; w = $c["sperling_mid"]
	  u["deck_acc"] = (d < 0 ? -d : d) / 5; u["body_acc"] = (b < 0 ? -b : b) / 1.3
	  u["sperling"] = w / 2.5; u["gap_min"] = 0.5 * 0.015 / g
	  m = -1; for (k in u) if (u[k] > m) { m = u[k]; name = k }
	  printf "%.10g %.10g %.10g %.10g %.10g %.10g %s\n", $c["run.speed"] * 3.6, d, b,
		g * 1e3, w, 100 * m, name }' "$tmp/s.csv" >"$tmp/want"
awk '/completed/ { print $1, $3, $4, $5, $6, $7, $8 }' "$tmp/table" >"$tmp/got"
# the table rounds to its digits: 4 decimals of m/s^2, 3 of mm and W_z, 1 of %
close_enough() {
	paste -d' ' "$tmp/got" "$tmp/want" | awk '
	function off(a, b, tol) { return (a - b > tol || b - a > tol) }
	NF != 14 { exit 1 }
	off($1, $8, 1e-9) || off($2, $9, 5.1e-5) || off($3, $10, 5.1e-5) ||
	off($4, $11, 5.1e-4) || off($5, $12, 5.1e-4) || off($6, $13, 0.051) || $7 != $14 {
		print "row " NR ": table " $0; bad = 1 }
	END { exit bad || NR != 4 }'
}
check_showing "speed, a_deck, a_v, h_min, W_z are the CSV's in km/h, m/s^2, mm, 1" "$tmp/got" \
	close_enough
paste -d' ' "$tmp/got" "$tmp/want" | comment
check_showing "the governing use is maglev run's verdict at 300 km/h" "$tmp/table" bash -c "
	\"$maglev\" run '$tmp/s.scene' --set run.speed=300km/h |
	grep -oE 'governing: [a-z_]+ at [0-9.]+ %' >'$tmp/verdict'
	read -r name use < <(sed -E 's/governing: ([a-z_]+) at ([0-9.]+) %/\1 \2/' '$tmp/verdict')
	awk -v n=\"\$name\" -v u=\"\$use\" '\$1 == 300 && \$7 == u && \$8 == n { f = 1 }
		END { exit !f }' '$tmp/table'"

# ---- a failing criterion, two axes ----
check "speed x gap, body_acc 0.3 m/s^2: exit 0" on_tty "$maglev" "${sweep[@]}" --quiet \
	--over vehicle.gap=10:15:5mm --set criteria.body_acc=0.3
check_showing "a failing row says FAIL beside its criterion" "$tmp/tty" \
	grep -qE '^ +500 +10 +completed .* body_acc FAIL$' "$tmp/tty"
check_showing "both swept keys, the gap in mm" "$tmp/tty" \
	grep -qE '^ +km/h +mm +m/s\^2' "$tmp/tty"
check_showing "8 rows, in 80 columns" "$tmp/tty" \
	bash -c "[ \$(grep -c completed '$tmp/tty') -eq 8 ] && awk '!/^maglev sweep/ && length(\$0) > 80 { exit 1 }' '$tmp/tty'"

# ---- absent results are absent: the textbook loads have no body, no magnets ----
check "vehicle.model = force on a terminal: exit 0" on_tty "$maglev" "${sweep[@]}" --quiet \
	--set vehicle.model=force
check_showing "no a_v, h_min or W_z column" "$tmp/tty" \
	bash -c "grep -E '^ +speed +outcome' '$tmp/tty' | grep -vqE 'a_v|h_min|W_z'"
check_showing "... the deck's still there" "$tmp/tty" grep -qE '^ +speed +outcome +a_deck' "$tmp/tty"

# ---- with the progress bar on the same terminal, the rows are whole ----
check "not quiet: exit 0" on_tty "$maglev" "${sweep[@]}"
check_showing "the same 4 rows" "$tmp/tty" bash -c "
	diff <(grep completed '$tmp/tty') <(grep completed '$tmp/table')"

# ---- piped, or --csv -: the CSV, byte for byte ----
"$maglev" "${sweep[@]}" --quiet >"$tmp/piped.csv" 2>/dev/null
check "piped: the CSV file's bytes" cmp -s "$tmp/piped.csv" "$tmp/s.csv"
on_tty "$maglev" "${sweep[@]}" --quiet --csv -
check "--csv - on a terminal: the CSV file's lines" cmp -s "$tmp/tty" "$tmp/s.csv"
# ---- --seeds N: each row a point's N rails, its peaks their X_k, judged on them (M-9.8) ----
check "--seeds 4 on a terminal: exit 0" on_tty "$maglev" "${sweep[@]}" --quiet --seeds 4
cp "$tmp/tty" "$tmp/seeds_table"
"$maglev" "${sweep[@]}" --quiet --seeds 4 --csv "$tmp/seeds.csv"
check_showing "the first line says the rows are X_k of 4 rails" "$tmp/seeds_table" \
	grep -qE "^maglev sweep .*: 4 runs over run\.speed; X_k of 4 rails \(M-9\.8\)$" "$tmp/seeds_table"
# the CSV's X_k columns (deck_acc_char, body_acc_char, gap_min_char) in display units, and
# the governing use judged here on them: gap 7.5 mm / X_k, deck |X_k| / 5, body / 1.3
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { split($i, w, " "); c[w[1]] = i } next }
	/^#/ { next }
	{ d = $c["deck_acc_char"]; b = $c["body_acc_char"]; g = $c["gap_min_char"]
	  u = g > 0 ? 7.5e-3 / g : 0; n = "gap_min"
	  if (d / 5 > u) { u = d / 5; n = "deck_acc" }
	  if (b / 1.3 > u) { u = b / 1.3; n = "body_acc" }
	  printf "%d %.4f %.4f %.3f %.1f %s\n", $c["run.speed"] * 3.6 + 0.5, d, b, g * 1e3, 100 * u, n }' \
	"$tmp/seeds.csv" >"$tmp/seeds_want"
awk '/completed/ { printf "%d %s %s %s %s %s\n", $1, $3, $4, $5, $7, $8 }' "$tmp/seeds_table" \
	>"$tmp/seeds_got"
check_showing "each row's a_deck, a_v, h_min are the CSV's X_k, its use the governing one on them" \
	"$tmp/seeds_got" diff "$tmp/seeds_want" "$tmp/seeds_got"
check "sweep --seeds: the CSV's use_governing is the governing use on the X_k columns" bash -c \
	"awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { split(\$i, w, \" \"); c[w[1]] = i } next } /^#/ { next }
	{ printf \"%.1f\\n\", \$c[\"use_governing\"] }' '$tmp/seeds.csv' | diff - <(awk '{ print \$5 }' '$tmp/seeds_want')"
# ---- the sweep's answer (M-9.9) under the rows: the CSV's '# allowed:' and '# fails:' lines ----
check "300:500:10 on a terminal: exit 0" on_tty "$maglev" sweep "$tmp/s.scene" --speed 300:500:10 --quiet
"$maglev" sweep "$tmp/s.scene" --speed 300:500:10 --quiet --csv "$tmp/ans.csv"
awk '/^(allowed|fails): / { if (s != "") print s; s = $0; next } /^  / && s != "" { sub(/^  /, " "); s = s $0; next }
	{ if (s != "") print s; s = "" } END { if (s != "") print s }' "$tmp/tty" >"$tmp/ans_got"
sed -n 's/^# \(allowed\|fails\): /\1: /p' "$tmp/ans.csv" >"$tmp/ans_want"
check_showing "the allowed speed and the failing bands, as the CSV's lines say them" "$tmp/ans_got" \
	bash -c "[ -s '$tmp/ans_want' ] && diff '$tmp/ans_want' '$tmp/ans_got'"
check_showing "... 370.681 km/h, deck_acc governing" "$tmp/ans_got" \
	grep -q '^allowed: run.speed first fails at 102.967 m/s (370.681 km/h): deck_acc reaches 100 %' "$tmp/ans_got"
finish

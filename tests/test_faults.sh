#!/usr/bin/env bash
# Output faults: a read-only folder, a full disk, a directory or a
# missing folder in the way, Ctrl-C and SIGTERM mid-way, an output that is
# the input.  Every command that writes must say which path and why, exit 1
# (130 if interrupted), and leave no partial file under the final name and
# no temporary file (*.tmp.*) anywhere.
# usage: test_faults.sh MAGLEV   (run from the project root)
#
# As root, permissions do not bite: the read-only folder is a read-only
# tmpfs (else chattr +i), the full disk a tiny tmpfs filled up.  Not root:
# chmod, and /dev/full only.  What cannot be arranged here is skipped, said so.
set -u
maglev=$1
tmp=$(mktemp -d)
mounts=()
immutable=()
cleanup() {
	for d in "${immutable[@]}"; do chattr -i "$d" 2>/dev/null; done
	for m in "${mounts[@]}"; do [ -n "$m" ] && umount "$m" 2>/dev/null; done
	chmod -R u+w "$tmp" 2>/dev/null
	rm -rf "$tmp"
}
trap cleanup EXIT
. "$(dirname "$0")/lib.sh"
# under LeakSanitizer, Mesa's own allocations are not ours (as for test_render_cli.sh)
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(cd "$(dirname "$0")" && pwd)/lsan.supp}
on_fail() { sed 's/^/    /' "$tmp/err" 2>/dev/null | head -5; }

no_temp() { # no temporary file under DIR...
	[ -z "$(find "$@" -name '*.tmp.*' 2>/dev/null)" ]
}
whole_csv() { # not empty, and the last line ends
	[ -s "$1" ] && [ "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n' ]
}

have_render=false
if "$maglev" render 2>&1 | grep -q "this build has no renderer"; then
	skip "render and plot (this build has no renderer)"
else
	have_render=true
fi

scene=$tmp/s.scene
cp scenes/default.scene "$scene"
short=(--set guideway.spans=1)
"$maglev" run "$scene" "${short[@]}" -q --csv "$tmp/run.csv" --every 10 >/dev/null
"$maglev" sweep "$scene" "${short[@]}" --speed 300:400:100 --shard 1/1 -q --csv "$tmp/shard.csv" >/dev/null 2>&1
check "set-up: a short run and a sweep to read" test -s "$tmp/run.csv" -a -s "$tmp/shard.csv"

# The commands that write one file: write_to WRITER PATH
writers=(run_csv run_json sweep merge check)
$have_render && writers+=(plot)
write_to() { # WRITER PATH
	case $1 in
	run_csv) "$maglev" run "$scene" "${short[@]}" -q --csv "$2" ;;
	run_json) "$maglev" run "$scene" "${short[@]}" -q --json "$2" ;;
	sweep) "$maglev" sweep "$scene" "${short[@]}" --speed 300:400:100 -q --csv "$2" ;;
	merge) "$maglev" merge "$2" "$tmp/shard.csv" ;;
	check) "$maglev" check "$scene" --write "$2" ;;
	plot) "$maglev" plot "$tmp/run.csv" --size 160x100 --out "$2" ;;
	esac
}
refused() { # WRITER PATH WHY: exit 1, "PATH: WHY" said, nothing under PATH, no temporary file
	exit_code 1 write_to "$1" "$2" && said "$2: $3" && ! test -e "$2" && no_temp "$(dirname "$2")"
}
refused_all() { # DIR WHY WHAT: every writer to DIR/out.WRITER (a figure's named .png)
	local w name
	for w in "${writers[@]}"; do
		name=out.$w
		[ $w = plot ] && name=out.plot.png
		check "$3: $w: exit 1, '$2' said, no file, no temporary file" refused $w "$1/$name" "$2"
	done
}
device_full() { # WRITER: exit 1, said, the device kept
	write_to "$1" "$devfull" >/dev/null 2>"$tmp/err"
	local rc=$?
	[ $rc -eq 1 ] && said "$devfull: write failed: No space left on device" && test -c "$devfull"
}
in_a_dir() { # WRITER DIR: exit 1, said, still a directory
	write_to "$1" "$2" >/dev/null 2>"$tmp/err"
	local rc=$?
	[ $rc -eq 1 ] && said "$2: cannot write: Is a directory" && test -d "$2"
}

# ---- a read-only folder ----
ro=$tmp/ro
mkdir -p "$ro"
cp "$scene" "$ro/t.scene"
ro_why=""
if [ "$(id -u)" = 0 ]; then
	if mount -t tmpfs -o size=1m tmpfs "$ro" 2>/dev/null; then
		mounts+=("$ro")
		cp "$scene" "$ro/t.scene"
		mount -o remount,ro "$ro" 2>/dev/null && ro_why="Read-only file system"
	fi
	if [ -z "$ro_why" ] && chattr +i "$ro" 2>/dev/null; then
		immutable+=("$ro")
		ro_why="Operation not permitted"
	fi
else
	chmod 555 "$ro" && ro_why="Permission denied"
fi
if [ -n "$ro_why" ]; then
	refused_all "$ro" "cannot write: $ro_why" "read-only folder"
	check "read-only folder: tune --write: exit 1 before tuning, the scene untouched" bash -c \
		"'$maglev' tune '$ro/t.scene' --write >'$tmp/out' 2>'$tmp/err'; [ \$? -eq 1 ] && \
		grep -qF '$ro/t.scene: cannot write: $ro_why' '$tmp/err' && ! grep -q 'K_cr' '$tmp/out' && \
		cmp -s '$scene' '$ro/t.scene'"
	check "read-only folder: check --write into it: exit 1, nothing there" bash -c \
		"'$maglev' check '$ro/t.scene' --write '$ro/u.scene' >/dev/null 2>'$tmp/err'; [ \$? -eq 1 ] && \
		cmp -s '$scene' '$ro/t.scene' && [ ! -e '$ro/u.scene' ]"
	check "read-only folder: study --out it: exit 1 at once" exit_code 1 "$maglev" study yau2009 --out "$ro"
	check "read-only folder: study says where and why" said "$ro/report.md: cannot write: $ro_why"
	check "read-only folder: study --out a new folder in it: exit 1" exit_code 1 "$maglev" study yau2009 --out "$ro/new"
	check "read-only folder: study says it cannot create it" said "$ro/new: cannot create: $ro_why"
	if $have_render; then
		check "read-only folder: render: exit 1" exit_code 1 "$maglev" render "$scene" --out "$ro" --size 160x90 --frames 0:1
		check "read-only folder: render says where and why" said "$ro: cannot write there: $ro_why"
	fi
	check "read-only folder: nothing new in it" test "$(ls -A "$ro")" = t.scene
else
	skip "read-only folder (no way to make one here)"
fi

# ---- a full disk: /dev/full, and (as root) a tiny tmpfs filled up ----
# As root a program that wrongly renamed over a device would replace the
# system's /dev/full: root gets a node of its own (the same device, 1:7).
devfull=/dev/full
if [ "$(id -u)" = 0 ]; then
	devfull=$tmp/dev-full
	mknod -m 666 "$devfull" c 1 7 2>/dev/null && ! echo x 2>/dev/null >"$devfull" || devfull=""
fi
if [ -n "$devfull" ] && [ -c "$devfull" ]; then
	for w in "${writers[@]}"; do
		check "/dev/full: $w: exit 1, 'No space left on device' said, the device kept" device_full $w
	done
	"$maglev" run "$scene" "${short[@]}" -q --csv "$devfull" 2>"$tmp/err" >/dev/null
	check "/dev/full: a run's CSV stops the run at once" grep -q "the run stopped at t = 0\.0" "$tmp/err"
else
	skip "a full device (no /dev/full, or root cannot make a node of it here)"
fi
full=$tmp/full
mkdir -p "$full"
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=256k tmpfs "$full" 2>/dev/null; then
	mounts+=("$full")
	cp "$scene" "$full/t.scene"
	echo old >"$full/old.csv"
	dd if=/dev/zero of="$full/filler" bs=4k 2>/dev/null
	check "full disk: set up (not a byte left)" bash -c "! echo x >'$full/probe'"
	rm -f "$full/probe"
	refused_all "$full" "write failed: No space left on device" "full disk"
	check "full disk: tune --write: exit 1, said, the scene as it was" bash -c \
		"'$maglev' tune '$full/t.scene' --write >/dev/null 2>'$tmp/err'; [ \$? -eq 1 ] && \
		grep -qF '$full/t.scene: write failed: No space left on device (the file is as it was)' '$tmp/err' && \
		cmp -s '$scene' '$full/t.scene'"
	check "full disk: check --write over a scene: exit 1, the scene as it was" bash -c \
		"'$maglev' check '$scene' --set run.speed=300km/h --write '$full/t.scene' >/dev/null 2>'$tmp/err'; \
		[ \$? -eq 1 ] && cmp -s '$scene' '$full/t.scene'"
	check "full disk: a run's CSV over an old one: exit 1, the old one kept" bash -c \
		"'$maglev' run '$scene' ${short[*]} -q --csv '$full/old.csv' 2>'$tmp/err'; [ \$? -eq 1 ] && \
		[ \"\$(cat '$full/old.csv')\" = old ]"
	if $have_render; then
		check "full disk: render: exit 1" exit_code 1 "$maglev" render "$scene" --out "$full" --size 160x90 --frames 0:2
		check "full disk: render says so" said "No space left on device"
	fi
	check "full disk: study: exit 1" exit_code 1 "$maglev" study yau2009 --out "$full/study"
	check "full disk: study says which file and why" grep -q "$full/study/.*: write failed: No space left on device" "$tmp/err"
	check "full disk: study leaves no report" test ! -e "$full/study/report.md"
	check "full disk: no temporary file" no_temp "$full"
	check "full disk: nothing else was left" test "$(ls -A "$full" | tr '\n' ' ')" = "filler old.csv t.scene "
	# a sweep that fills the disk keeps its finished rows and --resume goes on once 8 KiB are freed
	sw=(sweep "$scene" --set guideway.spans=4 --speed 100:700:40 -q)
	"$maglev" "${sw[@]}" --csv "$tmp/sw_ref.csv"
	truncate -s $(($(stat -c %s "$full/filler") - 8192)) "$full/filler"
	"$maglev" "${sw[@]}" --csv "$full/sw.csv" 2>"$tmp/err"
	rc=$?
	n=$(grep -c '^[0-9]' "$full/sw.csv" 2>/dev/null)
	check "full disk mid-sweep: exit 1 ($rc), says the whole rows are kept" bash -c \
		"[ $rc -eq 1 ] && grep -q '$full/sw.csv: write failed: No space left on device after $n of 16 rows: the $n whole rows are kept' '$tmp/err'"
	check "full disk mid-sweep: the file holds $n whole rows, no temporary file" bash -c \
		"$(declare -f whole_csv no_temp); [ '$n' -ge 3 ] && [ '$n' -lt 16 ] && whole_csv '$full/sw.csv' && no_temp '$full'"
	rm -f "$full/filler"
	check "full disk mid-sweep: space freed, --resume gives the uninterrupted sweep's bytes" bash -c \
		"'$maglev' ${sw[*]} --csv '$full/sw.csv' --resume && cmp '$full/sw.csv' '$tmp/sw_ref.csv'"
	umount "$full" && mounts=("${mounts[@]/$full/}")
else
	skip "full disk on a file system (needs root to mount a tiny tmpfs): only /dev/full was tried"
fi

# ---- a directory, or a missing folder, in the way ----
dir=$tmp/adir
mkdir -p "$dir"
for w in "${writers[@]}"; do
	check "a directory: $w: exit 1, 'Is a directory' said, still a directory" in_a_dir $w "$dir"
done
check "a directory: nothing written into it" test -z "$(ls -A "$dir")"
refused_all "$tmp/none" "cannot write: No such file or directory" "a missing folder"
check "a missing folder: not created" test ! -e "$tmp/none"
check "study --out a missing folder's child: exit 1" exit_code 1 "$maglev" study yau2009 --out "$tmp/none/study"
check "study --out a missing folder's child: says so" said "$tmp/none/study: cannot create: No such file or directory"
touch "$tmp/afile"
check "study --out a file: exit 1" exit_code 1 "$maglev" study yau2009 --out "$tmp/afile"
check "study --out a file: says so" said "$tmp/afile/report.md: cannot write: Not a directory"
if $have_render; then
	# a missing --out is made, as study's is; in a missing folder, it is refused
	check "render --out a missing folder's child: exit 1" exit_code 1 "$maglev" render "$scene" --out "$tmp/none/frames" --size 160x90
	check "render --out a missing folder's child: says so" said "$tmp/none/frames: No such file or directory, nor its parent $tmp/none"
	check "render --out a missing folder's child: nothing created" test ! -e "$tmp/none"
fi

# ---- interrupted mid-way: SIGINT and SIGTERM ----
for sig in INT TERM; do
	d=$tmp/int_run_$sig
	mkdir -p "$d"
	echo old >"$d/run.csv"
	interrupt $sig "[ -n \"\$(find '$d' -name 'run.csv.tmp.*' -size +8k)\" ]" 0 \
		"$maglev" run "$scene" --set guideway.spans=100 --set run.dt=0.1ms -q --csv "$d/run.csv" \
		--json "$d/run.json"
	check "SIG$sig of a run: exit 130" test $rc -eq 130
	check "SIG$sig of a run: says which files were not written" said "not written: $d/run.csv, $d/run.json"
	check "SIG$sig of a run: the old CSV kept, no JSON, no temporary file" bash -c \
		"[ \"\$(cat '$d/run.csv')\" = old ] && ! test -e '$d/run.json' && test -z \"\$(find '$d' -name '*.tmp.*')\""

	d=$tmp/int_sweep_$sig
	mkdir -p "$d"
	interrupt $sig "[ -n \"\$(find '$d' -name 'sw.csv.tmp.*')\" ]" 0.3 \
		"$maglev" sweep "$scene" --speed 100:700:1 --jobs 2 --csv "$d/sw.csv"
	check "SIG$sig of a sweep: exit 130" test $rc -eq 130
	check "SIG$sig of a sweep: says how far it got and where" grep -Eq "interrupted: [0-9]+ of 601 runs finished and written to $d/sw.csv" "$tmp/err"
	check "SIG$sig of a sweep: the finished rows, whole; no temporary file" bash -c \
		"$(declare -f whole_csv); whole_csv '$d/sw.csv' && grep -q '^run,' '$d/sw.csv' && test -z \"\$(find '$d' -name '*.tmp.*')\""

	d=$tmp/int_study_$sig
	# the folder is made after the handler is in place
	interrupt $sig "[ -d '$d' ]" 0 "$maglev" study yau2009 --out "$d"
	check "SIG$sig of a study: exit 130" test $rc -eq 130
	check "SIG$sig of a study: says nothing was written, and where" said "interrupted: nothing written to $d"
	check "SIG$sig of a study: no folder, no file left" test ! -e "$d"

	if $have_render; then
		d=$tmp/int_render_$sig
		mkdir -p "$d"
		interrupt $sig "[ \$(ls '$d' | wc -l) -ge 3 ]" 0 \
			"$maglev" render "$scene" --out "$d" --size 160x90 --slowmo 20
		check "SIG$sig of a render: exit 130" test $rc -eq 130
		check "SIG$sig of a render: says how many frames are kept, and where" grep -Eq "interrupted: [0-9]+ whole frames kept in $d" "$tmp/err"
		check "SIG$sig of a render: whole PNGs only, no temporary file" bash -c \
			"for f in '$d'/*; do [ \"\$(tail -c 8 \"\$f\" | od -An -tx1 | tr -d ' \n')\" = 49454e44ae426082 ] || exit 1; done; \
			test -z \"\$(find '$d' -name '*.tmp.*')\""
	fi
done

# ---- an output that is the input ----
cp scenes/default.scene "$tmp/same.scene"
cp "$tmp/same.scene" "$tmp/same.before"
check "check s.scene --write s.scene: refused, exit 2 (it would drop the file's comments)" \
	exit_code 2 "$maglev" check "$tmp/same.scene" --set run.speed=300km/h --write "$tmp/same.scene"
check "check s.scene --write s.scene: says why, the file untouched" bash -c \
	"grep -q 'that is the scene being read' '$tmp/err' && cmp -s '$tmp/same.scene' '$tmp/same.before'"
ln -s same.scene "$tmp/link.scene"
check "check through a symlink onto itself: refused too, the link and its target untouched" bash -c \
	"! '$maglev' check '$tmp/link.scene' --set run.speed=200km/h --write '$tmp/link.scene' 2>/dev/null && \
	test -L '$tmp/link.scene' && cmp -s '$tmp/same.scene' '$tmp/same.before'"
cp "$tmp/same.scene" "$tmp/same.orig"
for opt in --csv --json; do
	check "run s.scene $opt s.scene: refused, exit 2" exit_code 2 "$maglev" run "$tmp/same.scene" "${short[@]}" $opt "$tmp/same.scene"
	check "run s.scene $opt s.scene: says why, before running" bash -c \
		"grep -qF -- '$opt $tmp/same.scene: that is the scene being read' '$tmp/err' && ! test -s '$tmp/out'"
	check "run s.scene $opt s.scene: the scene untouched" cmp -s "$tmp/same.orig" "$tmp/same.scene"
done
check "run --csv a symlink to the scene: refused, exit 2" exit_code 2 "$maglev" run "$tmp/same.scene" "${short[@]}" --csv "$tmp/link.scene"
check "sweep --csv the scene: refused, exit 2" exit_code 2 "$maglev" sweep "$tmp/same.scene" --speed 300:400:100 --csv "$tmp/same.scene"
check "sweep --csv the scene: says why" said "--csv $tmp/same.scene: that is the scene being read"
check "the scene is still untouched" cmp -s "$tmp/same.orig" "$tmp/same.scene"
check "merge into one of its shards: refused, exit 2, the shard untouched" bash -c \
	"cp '$tmp/shard.csv' '$tmp/m.csv' && ! '$maglev' merge '$tmp/m.csv' '$tmp/m.csv' 2>'$tmp/err' && \
	grep -q 'is one of the shards' '$tmp/err' && cmp -s '$tmp/m.csv' '$tmp/shard.csv'"
if $have_render; then
	check "plot --out its own CSV: refused, exit 2, the CSV untouched" bash -c \
		"cp '$tmp/run.csv' '$tmp/r.csv'; '$maglev' plot '$tmp/r.csv' --out '$tmp/r.csv' 2>'$tmp/err'; \
		[ \$? -eq 2 ] && grep -q 'that is the CSV being read' '$tmp/err' && cmp -s '$tmp/run.csv' '$tmp/r.csv'"
fi

# ---- every writer refuses an output that is one of its inputs: one check ----
# (mg_refuse_input: one device and inode, links followed, else one resolved name), per command
mkdir -p "$tmp/in"
mg=$maglev
case $mg in /*) ;; */*) mg=$PWD/$mg ;; esac # the tests below run in $tmp/in
keeps() { # DESCRIPTION COMMAND...: exit 2, "that is ... being read" said, w.scene whole, links kept
	cp scenes/default.scene "$tmp/in/w.scene"
	rm -f "$tmp/in/hard.scene" "$tmp/in"/wlink*
	ln "$tmp/in/w.scene" "$tmp/in/hard.scene"
	for e in scene png csv mp4; do ln -s w.scene "$tmp/in/wlink.$e"; done
	local what=$1
	shift
	check "$what: refused, exit 2, the scene untouched" bash -c \
		"cd '$tmp/in' && \"\$@\" >'$tmp/out' 2>'$tmp/err'; [ \$? -eq 2 ] && \
		grep -q 'that is .* being read' '$tmp/err' && cmp -s w.scene '$PWD/scenes/default.scene' && \
		test -L wlink.scene -a -f w.scene -a ! -L w.scene" _ "$@"
}
in_short=(--set guideway.spans=2)
keeps "modes w.scene --csv w.scene" "$mg" modes w.scene --csv w.scene
keeps "modes --csv a symlink to the scene" "$mg" modes w.scene --csv wlink.scene
keeps "modes --csv a hard link to the scene" "$mg" modes w.scene --csv hard.scene
keeps "modes read through a symlink, --csv its target" "$mg" modes wlink.scene --csv w.scene
keeps "bode w.scene --csv w.scene" "$mg" bode w.scene --csv w.scene --points 4
keeps "bode --csv a symlink to the scene" "$mg" bode w.scene --csv wlink.csv --points 4
keeps "run --csv a hard link to the scene" "$mg" run w.scene "${in_short[@]}" -q --csv hard.scene
keeps "run --json a symlink to the scene" "$mg" run w.scene "${in_short[@]}" -q --json wlink.scene
keeps "sweep --csv a symlink to the scene" "$mg" sweep w.scene "${in_short[@]}" --speed 300:400:100 -q --csv wlink.csv
keeps "check --write a hard link to the scene" "$mg" check w.scene --write hard.scene
keeps "merge into a symlink to its shard" bash -c "cp '$tmp/shard.csv' sh.csv && ln -sf sh.csv shl.csv && \
	'$mg' merge shl.csv sh.csv; rc=\$?; cmp -s sh.csv '$tmp/shard.csv' || rc=9; exit \$rc"
check "bode --csv and --out one file: refused, exit 2, nothing written" bash -c \
	"cd '$tmp/in' && '$mg' bode w.scene --csv same.png --out same.png 2>'$tmp/err'; \
	[ \$? -eq 2 ] && ! test -e same.png && grep -q 'both name' '$tmp/err'"
if $have_render; then
	keeps "modes --out a symlink to the scene" "$mg" modes w.scene --out wlink.png
	keeps "bode --out a symlink to the scene" "$mg" bode w.scene --out wlink.png --points 4
	keeps "plot --out a symlink to its CSV" bash -c "cp '$tmp/run.csv' r.csv && ln -sf r.csv rl.png && \
		'$mg' plot r.csv --out rl.png; rc=\$?; cmp -s r.csv '$tmp/run.csv' || rc=9; exit \$rc"
	if command -v ffmpeg >/dev/null; then
		keeps "render --video a symlink to the scene (--overwrite)" \
			"$mg" render w.scene "${in_short[@]}" --video wlink.mp4 --overwrite --size 160x90
	else
		skip "render --video onto the scene (no ffmpeg)"
	fi
	check "render --out DIR --overwrite, the scene being DIR/frame_00001.png: refused, kept" bash -c \
		"mkdir -p '$tmp/fr' && cp scenes/default.scene '$tmp/fr/frame_00001.png' && \
		'$mg' render '$tmp/fr/frame_00001.png' ${in_short[*]} --out '$tmp/fr' --overwrite \
		--size 160x90 >/dev/null 2>'$tmp/err'; [ \$? -eq 2 ] && grep -q 'that is the scene being read' '$tmp/err' && \
		cmp -s '$tmp/fr/frame_00001.png' scenes/default.scene"
fi
# study reads its shipped scenes (scenes/... from the folder it runs in: a copy here); a
# report.md in DIR that links to one of them is refused before the 700 runs
mkdir -p "$tmp/st/out"
cp -r scenes "$tmp/st/"
ln -s ../scenes/yau2009-mg1.scene "$tmp/st/out/report.md"
ln -s ../scenes/tr06.scene "$tmp/st/out/sec63_speed.csv"
check "study --out DIR with DIR/report.md a link to a scene it reads: refused at once, kept" bash -c \
	"cd '$tmp/st' && timeout 60 '$mg' study yau2009 --out out >/dev/null 2>'$tmp/err'; \
	[ \$? -eq 2 ] && grep -q 'report.md: that is a scene being read' '$tmp/err' && \
	cmp -s scenes/yau2009-mg1.scene '$PWD/scenes/yau2009-mg1.scene'"
rm "$tmp/st/out/report.md"
check "study --out DIR with a CSV it writes a link to a scene: refused too, kept" bash -c \
	"cd '$tmp/st' && timeout 60 '$mg' study yau2009 --out out >/dev/null 2>'$tmp/err'; \
	[ \$? -eq 2 ] && grep -q 'sec63_speed.csv: that is a scene being read' '$tmp/err' && \
	cmp -s scenes/tr06.scene '$PWD/scenes/tr06.scene'"

# ---- where the new file goes, and what it looks like ----
check "/dev/stdout into a pipe is written in place" bash -c \
	"'$maglev' run '$scene' ${short[*]} -q --json /dev/stdout | grep -q '\"outcome\": \"completed\"'"
check "/dev/stdout into a file appends to what the shell has written" bash -c \
	"{ echo first; '$maglev' run '$scene' ${short[*]} -q --json /dev/stdout; } >'$tmp/so.txt' && \
	head -1 '$tmp/so.txt' | grep -qx first && grep -q '\"outcome\"' '$tmp/so.txt'"
check "a new file is 0666 less the umask" bash -c \
	"umask 027; '$maglev' run '$scene' ${short[*]} -q --csv '$tmp/mode.csv' && [ \$(stat -c %a '$tmp/mode.csv') = 640 ]"
check "a replaced file keeps its mode" bash -c \
	"chmod 604 '$tmp/mode.csv' && '$maglev' run '$scene' ${short[*]} -q --csv '$tmp/mode.csv' && [ \$(stat -c %a '$tmp/mode.csv') = 604 ]"
if [ "$(id -u)" = 0 ] && chown 65534:65534 "$tmp/mode.csv" 2>/dev/null; then
	check "root replacing someone's file gives it back to them" bash -c \
		"'$maglev' run '$scene' ${short[*]} -q --csv '$tmp/mode.csv' && [ \"\$(stat -c %u:%g:%a '$tmp/mode.csv')\" = 65534:65534:604 ]"
fi
if $have_render; then
	ln -s fig.png "$tmp/figlink.png"
	check "plot through a symlink: the link kept, its target written" bash -c \
		"'$maglev' plot '$tmp/run.csv' --size 160x100 --out '$tmp/figlink.png' >/dev/null && test -L '$tmp/figlink.png' && test -s '$tmp/fig.png'"
fi

# a damaged module: cut short at any length, or not an ELF library of this
# machine, it is refused by its headers before the loader maps it (a mapping past the
# file's end was SIGBUS at the first touch): exit 2, the file named, never a signal
moddir=$(dirname "$maglev")
printf 'wait\n' >"$tmp/mod.keys"
for mod in maglev-figure.so maglev-render.so maglev-tui.so; do
	if [ ! -f "$moddir/$mod" ]; then
		skip "a damaged $mod (this build has no $mod)"
		continue
	fi
	cmd=(plot "$tmp/none.csv")
	[ $mod = maglev-render.so ] && cmd=(render "$scene" --out "$tmp/modframes")
	[ $mod = maglev-tui.so ] && cmd=(tui "$scene" --script "$tmp/mod.keys" --dump "$tmp/mod.txt")
	size=$(stat -c %s "$moddir/$mod")
	mkdir -p "$tmp/mods"
	for len in 0 10 63 64 1000 4096 50000 $((size / 2)) $((size - 4096)) $((size - 1)); do
		head -c "$len" "$moddir/$mod" >"$tmp/mods/$mod"
		MAGLEV_MODULE_DIR="$tmp/mods" "$maglev" "${cmd[@]}" >"$tmp/out" 2>"$tmp/err"
		got=$?
		check "$mod cut to $len of $size bytes: exit 2 (got $got)" test $got -eq 2
		check "  names the file and says it is cut short" \
			grep -qF "module $tmp/mods/$mod is damaged: it is cut short: $len bytes" "$tmp/err"
	done
	# another machine's library: this one's header with its ELF class and machine changed
	cp "$moddir/$mod" "$tmp/mods/$mod"
	printf '\001' | dd of="$tmp/mods/$mod" bs=1 seek=4 conv=notrunc status=none
	MAGLEV_MODULE_DIR="$tmp/mods" "$maglev" "${cmd[@]}" >"$tmp/out" 2>"$tmp/err"
	got=$?
	check "$mod as a 32-bit ELF: exit 2, says so (got $got)" bash -c \
		"[ $got -eq 2 ] && grep -q 'damaged: built for 32-bit code' '$tmp/err'"
	cp "$moddir/$mod" "$tmp/mods/$mod"
	printf '\267\000' | dd of="$tmp/mods/$mod" bs=1 seek=18 conv=notrunc status=none
	MAGLEV_MODULE_DIR="$tmp/mods" "$maglev" "${cmd[@]}" >"$tmp/out" 2>"$tmp/err"
	got=$?
	check "$mod for another machine (AArch64's 183): exit 2, says so (got $got)" bash -c \
		"[ $got -eq 2 ] && grep -q 'damaged: built for another machine (ELF machine 183' '$tmp/err'"
	# a whole library of this machine, but not this module: another module under its name
	other=maglev-figure.so
	[ $mod = maglev-figure.so ] && other=maglev-render.so
	if [ -f "$moddir/$other" ]; then
		cp "$moddir/$other" "$tmp/mods/$mod"
		MAGLEV_MODULE_DIR="$tmp/mods" "$maglev" "${cmd[@]}" >"$tmp/out" 2>"$tmp/err"
		got=$?
		check "$mod that is $other: exit 1, names it, has no table (got $got)" bash -c \
			"[ $got -eq 1 ] && grep -qF '$tmp/mods/$mod is not the' '$tmp/err' && grep -q '(no mg_[a-z]*_module): reinstall maglev' '$tmp/err'"
	fi
	rm -rf "$tmp/mods"
done

check "no temporary file anywhere" no_temp "$tmp"
finish

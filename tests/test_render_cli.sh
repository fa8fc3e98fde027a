#!/usr/bin/env bash
# maglev render and plot as a user meets them: bad input, faults, Ctrl-C.
# usage: test_render_cli.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
mnt=""
cleanup() {
	[ -n "$mnt" ] && umount "$mnt" 2>/dev/null
	rm -rf "$tmp"
}
trap cleanup EXIT
. "$(dirname "$0")/lib.sh"
on_fail() { sed 's/^/    /' "$tmp/err" 2>/dev/null | head -5; }
hex() { od -An -tx1 | tr -d ' \n'; }

whole_pngs() { # every file in DIR is a whole PNG (signature and IEND), no temporary left
	local n=0
	for f in "$1"/*; do
		[ -e "$f" ] || continue
		case "$f" in *.tmp.*) return 1 ;; esac
		[ "$(head -c 8 "$f" | hex)" = "89504e470d0a1a0a" ] || return 1
		[ "$(tail -c 8 "$f" | hex)" = "49454e44ae426082" ] || return 1
		n=$((n + 1))
	done
	[ "$n" -ge "${2:-1}" ]
}

reap() { # PID: its exit code in $rc; a render still there 5 s on is hung: killed, rc 137
	wait_for "! kill -0 $1 2>/dev/null" 5 || kill -KILL $1
	wait $1
	rc=$?
}
end_fakes() { # what a hung render left running
	for f in "$tmp"/fake/*.pid; do [ -s "$f" ] && kill -KILL "$(cat "$f")" 2>/dev/null; done
}
scene=scenes/default.scene
small=(--size 160x90)
mkdir -p "$tmp/out1"
check "render 3 frames: exit 0" exit_code 0 "$maglev" render $scene --out "$tmp/out1" "${small[@]}" --frames 5:7
check "they are frame_00005..7" test -f "$tmp/out1/frame_00005.png" -a -f "$tmp/out1/frame_00007.png" -a ! -e "$tmp/out1/frame_00008.png"
check "the ffmpeg command is printed" grep -q "ffmpeg -framerate 30 -start_number 5 -i '$tmp/out1/frame_%05d.png'.*libx264" "$tmp/out"
check "frames are whole PNGs" whole_pngs "$tmp/out1" 3

check "a missing out dir is made: exit 0" exit_code 0 "$maglev" render $scene --out "$tmp/made" "${small[@]}" --frames 0:1
check "a missing out dir is made: the frames are in it" whole_pngs "$tmp/made" 2
check "a bad scene makes no folder" exit_code 2 "$maglev" render $scene --out "$tmp/unmade" --set vehicle.gpa=1
check "a bad scene makes no folder: none made" test ! -e "$tmp/unmade"
check "out dir and its parent missing: exit 1" exit_code 1 "$maglev" render $scene --out "$tmp/none/deeper" "${small[@]}"
check "out dir and its parent missing: says so" grep -q "none/deeper: No such file or directory, nor its parent .*none" "$tmp/err"
touch "$tmp/file"
check "out is a file: exit 1" exit_code 1 "$maglev" render $scene --out "$tmp/file" "${small[@]}"
check "out is a file: says so" grep -q "not a folder" "$tmp/err"
if [ "$(id -u)" != 0 ]; then
	mkdir -p "$tmp/ro" && chmod 500 "$tmp/ro"
	check "unwritable out dir: exit 1" exit_code 1 "$maglev" render $scene --out "$tmp/ro" "${small[@]}"
	check "unwritable out dir: says so" grep -q "cannot write there" "$tmp/err"
else
	skip "unwritable folder (root writes anywhere)"
fi
check "size 0x0: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" --size 0x0
check "size 0x0: says the range" grep -q "each side must be 16 to 8192 px" "$tmp/err"
check "size 100000x100000: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" --size 100000x100000
check "size garbage: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" --size big
check "unknown view: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" --view top
check "unknown view: names the views" grep -q "unknown view 'top' (side, follow, span or overview)" "$tmp/err"
check "overview view: exit 0" exit_code 0 "$maglev" render $scene --out "$tmp/ov" "${small[@]}" --view overview --frames 3:3
check "overview view: said in the summary" grep -q "^1 frames (3 to 3) of 160x90, overview view" "$tmp/out"
# the overview's magnification is chosen for the run's largest displacement (the 100 mm
# bowl, 108.1 mm with the car's heave on it: 0.15 x 90 px at 0.96 x 160 px per 350 m is
# 30.8 m drawn, x285, rounded down to x250), said; --exaggerate overrides it
check "overview view: the magnification chosen and said" grep -q "^1 frames (3 to 3) of 160x90, overview view, x250, .*" "$tmp/out"
check "overview view: what it was chosen for" grep -q "^vertical x250 chosen: the run's largest vertical displacement, 108.1 mm (settlement or heave), drawn as 15 % of the frame's height (--exaggerate N sets it)" "$tmp/out"
check "overview --exaggerate 40: exit 0" exit_code 0 "$maglev" render $scene --out "$tmp/ov40" "${small[@]}" --view overview --frames 3:3 --exaggerate 40
check "overview --exaggerate 40: drawn at x40, nothing chosen" bash -c "grep -q '^1 frames (3 to 3) of 160x90, overview view, x40, ' '$tmp/out' && ! grep -q chosen '$tmp/out'"
check "side view: x50 unless asked" exit_code 0 "$maglev" render $scene --out "$tmp/side50" "${small[@]}" --frames 3:3
check "side view: x50 unless asked: said" grep -q '^1 frames (3 to 3) of 160x90, side view, x50, ' "$tmp/out"
check "span 4: exit 0" exit_code 0 "$maglev" render $scene --out "$tmp/sp" "${small[@]}" --span 4 --frames 3:3
check "span 4: the span view" grep -q "span view" "$tmp/out"
check "span 13 of 12: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/sp" "${small[@]}" --span 13 --overwrite
check "span 13 of 12: names the range" grep -q -- "--span 13: the scene has spans 1 to 12" "$tmp/err"
check "span with the side view: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/sp" --view side --span 2
check "span with the side view: says why" grep -q -- "it goes with --view span" "$tmp/err"
check "unknown back end: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" --backend vulkan
check "unknown back end: names them" grep -q "unknown back end 'vulkan' (osmesa or egl)" "$tmp/err"
check "frames beyond the run: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" "${small[@]}" --frames 5000:5001
check "bad frames: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" --frames 7:5
check "bad scene key: exit 2" exit_code 2 "$maglev" render $scene --out "$tmp/out1" --set vehicle.gpa=1

# the summary: the chart's one scale, and a short video's way to be longer
check "whole default run: exit 0" exit_code 0 "$maglev" render $scene --out "$tmp/whole" "${small[@]}"
check "whole default run: the chart's scale is stated" grep -q "the acceleration chart spans +-0.6 m/s^2 in every frame (the run's peak 0.49)" "$tmp/out"
check "whole default run: 2.93 s of video, --slowmo 2 suggested" grep -q "the video lasts 2.93 s: --slowmo 2 makes it 5.87 s" "$tmp/out"
check "slow motion x2: exit 0" exit_code 0 "$maglev" render $scene --out "$tmp/slow" "${small[@]}" --slowmo 2
check "slow motion x2: 5.87 s, nothing suggested" test "$(grep -c -- '--slowmo' "$tmp/out")" = 0

# the printed ffmpeg command is one line of shell: quoted for a folder with a space and
# a quote in its name, padded to even sides for an odd size
odd="$tmp/it's a dir"
check "odd size into a quoted folder: exit 0" exit_code 0 "$maglev" render $scene --out "$odd" --size 161x91 --frames 0:29
cmd=$(sed -n 's/^video: //p' "$tmp/out")
check "the command pads an odd size, quoted" grep -qF -- "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2'" "$tmp/out"
check "the command quotes the folder" grep -qF -- "-i '$tmp/it'\''s a dir/frame_%05d.png'" "$tmp/out"
check "the command is one line that bash reads" bash -n -c "$cmd"
frames_of() { ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$1"; }
if command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null; then
	check "the command runs in bash" bash -c "$cmd </dev/null"
	n=$(frames_of "$odd/maglev.mp4")
	check "its video has the 30 frames stated (ffprobe: $n)" test "$n" = 30
	check "--video: exit 0" exit_code 0 "$maglev" render $scene --video "$tmp/piped.mp4" "${small[@]}" --frames 0:44 --view follow
	check "--video: says where the video is" grep -q "^video: $tmp/piped.mp4 written by ffmpeg (45 frames, 1.50 s at 30 fps)" "$tmp/out"
	n=$(frames_of "$tmp/piped.mp4")
	check "--video: the video has the 45 frames stated (ffprobe: $n)" test "$n" = 45
	check "--video: no temporary file is left" test -z "$(ls -A "$tmp" | grep part)"
	check "--video onto an existing file: exit 2" exit_code 2 "$maglev" render $scene --video "$tmp/piped.mp4" "${small[@]}"
	check "--video onto an existing file: says so" grep -q "piped.mp4 exists" "$tmp/err"
	check "--video a:b.mp4 (a colon, not a protocol): exit 0" bash -c "cd '$tmp' && '$PWD/$maglev' render '$PWD/$scene' --video a:b.mp4 ${small[*]} --frames 0:4 >/dev/null 2>&1"
	n=$(frames_of "file:$tmp/a:b.mp4")
	check "--video a:b.mp4: its 5 frames (ffprobe: $n)" test "$n" = 5
	mkdir -p "$tmp/c:d"
	check "--out c:d: exit 0" bash -c "cd '$tmp' && '$PWD/$maglev' render '$PWD/$scene' --out c:d ${small[*]} --frames 0:4 >'$tmp/out' 2>&1"
	cmd=$(sed -n 's/^video: //p' "$tmp/out")
	check "--out c:d: the printed command names files (file:)" grep -qF -- "-i 'file:c:d/frame_%05d.png'" "$tmp/out"
	check "--out c:d: the command runs" bash -c "cd '$tmp' && $cmd -loglevel error </dev/null"
	n=$(frames_of "file:$tmp/c:d/maglev.mp4")
	check "--out c:d: its video has the 5 frames (ffprobe: $n)" test "$n" = 5
	rm -f "$tmp/real.pid"
	"$maglev" render $scene --video "$tmp/real.mp4" "${small[@]}" --slowmo 20 >"$tmp/out" 2>"$tmp/err" &
	pid=$!
	wait_for "ls -A '$tmp' | grep -q part" && sleep 1
	ff=$(pgrep -g "$(pgrep -P $pid | head -1)" ffmpeg | head -1)
	t0=${EPOCHREALTIME/./}
	kill -INT $pid
	reap $pid
	took=$(((${EPOCHREALTIME/./} - t0) / 1000))
	[ -n "$ff" ] && kill -0 "$ff" 2>/dev/null && kill -KILL "$ff" && ff="$ff (left running)"
	check "a real ffmpeg, Ctrl-C: exit 130 promptly, under 10 s (a stuck encoder holds it 60 s or more) ($rc, $took ms)" test $rc -eq 130 -a $took -lt $((10000 * slow))
	check "  ffmpeg ended (pid ${ff:-none}), the unfinished video removed" bash -c "[ -n '$ff' ] && ! kill -0 '$ff' 2>/dev/null && [ ! -e '$tmp/real.mp4' ] && ! ls -A '$tmp' | grep -q part"
	check "--video and --out: exit 0" exit_code 0 "$maglev" render $scene --video "$tmp/both.mp4" --out "$tmp/both" --size 161x91 --frames 0:9
	n=$(frames_of "$tmp/both.mp4")
	check "--video and --out: 10 frames each ($n in the video)" test "$n" = 10 -a "$(ls "$tmp/both" | wc -l)" = 10
else
	skip "the ffmpeg command runs in bash and --video (ffmpeg is not installed: apt-get install ffmpeg)"
fi
check "--video without ffmpeg: exit 1" exit_code 1 env PATH=/nonexistent "$maglev" render $scene --video "$tmp/none.mp4" "${small[@]}"
check "--video without ffmpeg: says how to get it" grep -q "needs ffmpeg, which is not on PATH: install it (apt-get install ffmpeg)" "$tmp/err"
check "--video without an extension: exit 2 (a usage error)" exit_code 2 "$maglev" render $scene --video "$tmp/noext" "${small[@]}" --frames 0:0
check "--video without an extension: says why" grep -q "give the video a file extension" "$tmp/err"
check "--encoder-timeout 0: exit 2" exit_code 2 "$maglev" render $scene --video "$tmp/t.mp4" --encoder-timeout 0
check "--encoder-timeout 0: names the range" grep -q -- "--encoder-timeout: must be seconds in \[1, 3600\]" "$tmp/err"

# an ffmpeg that stalls (fakes on PATH): Ctrl-C or SIGTERM stops within a second, ffmpeg
# is ended too (SIGTERM, then SIGKILL 0.5 s on), the unfinished video is removed; a stall
# of --encoder-timeout is reported.  Each fake writes its pid into $tmp/fake/KIND.pid.
fake() { # KIND BODY: $tmp/fake/KIND/ffmpeg runs BODY after saying its pid
	mkdir -p "$tmp/fake/$1"
	printf '#!/bin/sh\necho $$ > "%s"\n%s\n' "$tmp/fake/$1.pid" "$2" >"$tmp/fake/$1/ffmpeg"
	chmod +x "$tmp/fake/$1/ffmpeg"
}
fake noread 'exec sleep 1000'                           # never reads its input
fake noexit 'cat >/dev/null; touch "$0.eof"; exec sleep 1000' # reads it all, never exits
fake deaf "trap '' TERM; exec sleep 1000"               # never reads, ignores SIGTERM
fake killed 'head -c 1000 >/dev/null; kill -9 $$'        # killed by a signal
gone() { ! kill -0 "$(cat "$tmp/fake/$1.pid")" 2>/dev/null; }
no_video() { # NAME: neither the video nor a temporary file of it
	[ ! -e "$tmp/fake/$1" ] && [ -z "$(ls -A "$tmp/fake" | grep part)" ]
}
stop_video() { # SIG KIND COND FRAMES: the render of KIND gets SIG once COND holds; $rc, $took (ms)
	local sig=$1 kind=$2 cond=$3
	rm -f "$tmp/fake/$kind.pid"
	PATH="$tmp/fake/$kind:$PATH" "$maglev" render $scene --video "$tmp/fake/$kind.mp4" \
		"${small[@]}" --frames "$4" >"$tmp/out" 2>"$tmp/err" &
	local pid=$!
	wait_for "[ -s '$tmp/fake/$kind.pid' ] && $cond"
	sleep 0.5
	local t0=${EPOCHREALTIME/./}
	kill -"$sig" "$pid"
	reap $pid
	took=$(((${EPOCHREALTIME/./} - t0) / 1000))
}
for kind in noread deaf; do
	stop_video INT $kind true 0:
	check "ffmpeg $kind, Ctrl-C: exit 130 (got $rc)" test $rc -eq 130
	check "ffmpeg $kind, Ctrl-C: stopped promptly, under 10 s ($took ms)" test $took -lt $((10000 * slow))
	check "ffmpeg $kind, Ctrl-C: ffmpeg is ended too" gone $kind
	check "ffmpeg $kind, Ctrl-C: the unfinished video is removed, and said so" \
		bash -c "[ ! -e '$tmp/fake/$kind.mp4' ] && ! ls -A '$tmp/fake' | grep -q part && grep -q 'ffmpeg ended and the unfinished video .* removed' '$tmp/err'"
done
stop_video TERM noexit "[ -e '$tmp/fake/noexit/ffmpeg.eof' ]" 0:3
check "ffmpeg that never exits, SIGTERM after the last frame: exit 130 (got $rc)" test $rc -eq 130
check "  stopped promptly, under 10 s ($took ms)" test $took -lt $((10000 * slow))
check "  ffmpeg is ended too, the unfinished video removed" bash -c "! kill -0 \$(cat '$tmp/fake/noexit.pid') 2>/dev/null && [ ! -e '$tmp/fake/noexit.mp4' ] && ! ls -A '$tmp/fake' | grep -q part"
# a second Ctrl-C, while ffmpeg is given its grace: maglev ends at once, and ffmpeg with it
rm -f "$tmp/fake/deaf.pid"
PATH="$tmp/fake/deaf:$PATH" "$maglev" render $scene --video "$tmp/fake/deaf.mp4" "${small[@]}" >"$tmp/out" 2>"$tmp/err" &
pid=$!
wait_for "[ -s '$tmp/fake/deaf.pid' ]"
sleep 0.5
kill -INT $pid
sleep 0.15
kill -INT $pid 2>/dev/null
reap $pid
check "two Ctrl-C: maglev ends (exit $rc, 130)" test $rc -eq 130
check "two Ctrl-C: ffmpeg is not left running" wait_for "! kill -0 $(cat "$tmp/fake/deaf.pid") 2>/dev/null" 2
check "two Ctrl-C: no video nor temporary file" bash -c "! ls -A '$tmp/fake' | grep -q 'part\|deaf.mp4'"
# a stall: no frame data taken, or no exit after the last frame, for --encoder-timeout 1
t0=${EPOCHREALTIME/./}
check "ffmpeg that never reads, --encoder-timeout 1: exit 1" exit_code 1 env PATH="$tmp/fake/noread:$PATH" \
	timeout -s KILL $((20 * slow)) "$maglev" render $scene --video "$tmp/fake/s.mp4" "${small[@]}" --encoder-timeout 1
took=$(((${EPOCHREALTIME/./} - t0) / 1000))
check "  says the encoder stalled" grep -q "the encoder took no frame data for 1 s: it has stalled" "$tmp/err"
check "  after the timeout, and ffmpeg ended (${took} ms)" test $took -ge 1000 -a $took -lt $((4000 * slow))
check "  ffmpeg is ended, no video" bash -c "! kill -0 \$(cat '$tmp/fake/noread.pid') 2>/dev/null && [ ! -e '$tmp/fake/s.mp4' ] && ! ls -A '$tmp/fake' | grep -q part"
check "ffmpeg that never exits, --encoder-timeout 1: exit 1" exit_code 1 env PATH="$tmp/fake/noexit:$PATH" \
	timeout -s KILL $((20 * slow)) "$maglev" render $scene --video "$tmp/fake/s.mp4" "${small[@]}" --frames 0:3 --encoder-timeout 1
check "  says it stalled after the last frame" grep -q "ffmpeg neither exited nor wrote to the video for 1 s after its last frame" "$tmp/err"
check "  ffmpeg is ended, no video" bash -c "! kill -0 \$(cat '$tmp/fake/noexit.pid') 2>/dev/null && [ ! -e '$tmp/fake/s.mp4' ] && ! ls -A '$tmp/fake' | grep -q part"
check "ffmpeg killed by a signal: exit 1" exit_code 1 env PATH="$tmp/fake/killed:$PATH" \
	timeout -s KILL $((20 * slow)) "$maglev" render $scene --video "$tmp/fake/s.mp4" "${small[@]}"
check "  says which signal" grep -q "ffmpeg was killed by signal 9 (Killed)" "$tmp/err"
check "  and points at no message that is not there" bash -c "! grep -q 'message is above' '$tmp/err'"
end_fakes
check "neither --out nor --video: exit 2" exit_code 2 "$maglev" render $scene

# Ctrl-C in the middle: exit 130, the frames written are whole and kept
mkdir -p "$tmp/int"
interrupt INT "[ \$(ls '$tmp/int' | wc -l) -ge 5 ]" 0 \
	"$maglev" render $scene --out "$tmp/int" "${small[@]}" --slowmo 20
check "Ctrl-C: exit 130" test $rc -eq 130
check "Ctrl-C: says how many frames are kept" grep -q "interrupted: [0-9]* whole frames kept" "$tmp/err"
check "Ctrl-C: the frames are whole, no temporary file" whole_pngs "$tmp/int" 5

# disk full: a 300 kB file system holds one 1280x720 frame
if mkdir -p "$tmp/full" && mount -t tmpfs -o size=300k tmpfs "$tmp/full" 2>/dev/null; then
	mnt="$tmp/full"
	check "disk full: exit 1" exit_code 1 "$maglev" render $scene --out "$tmp/full" --frames 0:5
	check "disk full: says so" grep -q "No space left on device" "$tmp/err"
	check "disk full: the frames written are whole, no temporary file" whole_pngs "$tmp/full" 1
	umount "$tmp/full" && mnt=""
else
	skip "disk full (cannot mount a small tmpfs here)"
fi

# plot
"$maglev" run $scene --csv "$tmp/run.csv" --every 5 --quiet >/dev/null
"$maglev" sweep $scene --speed 200:400:50 --csv "$tmp/sweep.csv" >/dev/null 2>&1
check "plot a run's time history: exit 0" exit_code 0 "$maglev" plot "$tmp/run.csv" --y body_acc,frame_acc --out "$tmp/run.png" --size 320x200
mkdir -p "$tmp/fig" && cp "$tmp/run.png" "$tmp/fig/" 2>/dev/null
check "the figure is a whole PNG" whole_pngs "$tmp/fig" 1
check "plot a sweep at 100 dpi: exit 0" exit_code 0 "$maglev" plot "$tmp/sweep.csv" --dpi 100
check "it is beside the CSV" test -f "$tmp/sweep.png"
check "plot an unknown column: exit 2" exit_code 2 "$maglev" plot "$tmp/run.csv" --y body_jerk
check "plot an unknown column: names it" grep -q "no column 'body_jerk'" "$tmp/err"
check "plot a missing CSV: exit 2" exit_code 2 "$maglev" plot "$tmp/none.csv"
check "plot size 0x0: exit 2" exit_code 2 "$maglev" plot "$tmp/run.csv" --size 0x0
check "plot into a missing folder: exit 1" exit_code 1 "$maglev" plot "$tmp/run.csv" --out "$tmp/none/x.png"

# a run that ends in contact (yau2009-mg1 at t = 0.3854 s): frames to the contact, and one
# last frame at it; at 30 fps and x4 slow motion frames are 1/120 s apart, frame 46 at
# 0.3833 s, so frame 47 is the contact's (a frame made only for it)
mkdir -p "$tmp/contact"
"$maglev" render yau2009-mg1 --out "$tmp/contact" --slowmo 4 --size 160x90 >"$tmp/contact.txt" 2>&1
check "a run ending in contact: frames 0 to 47, the last at the contact" bash -c \
	"[ \$(ls '$tmp/contact' | grep -c '^frame_') -eq 48 ] && test -s '$tmp/contact/frame_00047.png' && [ ! -e '$tmp/contact/frame_00048.png' ]"
check "  the summary says how it ended" grep -q "CONTACT: magnet 1 touched the rail at t = 0.3854 s" "$tmp/contact.txt"
finish

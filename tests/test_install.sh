#!/usr/bin/env bash
# maglev installed like a Unix tool: `meson install` into a scratch DESTDIR,
# then the installed binary, scenes, man page and bash completion, and the
# help they all follow (src/cli/help.c).  A piece whose tool is missing is
# skipped (shown as "# SKIP"), never passed.
# usage: test_install.sh MAGLEV   (MAGLEV in its build folder; run from the project root)
set -u
maglev=$1
build=$(dirname "$maglev")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"

if ! command -v meson >/dev/null; then
	skip_all "no meson to install with"
fi
dest=$tmp/dest
if ! meson install -C "$build" --destdir "$dest" --no-rebuild --quiet >"$tmp/install.log" 2>&1; then
	echo "FAIL: meson install"
	sed 's/^/    /' "$tmp/install.log" | tail -20
	exit 1
fi
# Where meson put each file: "SOURCE": "INSTALLED" pairs of `meson introspect --installed`.
meson introspect "$build" --installed | sed 's/^{//; s/}$//; s/", "/"\n"/g' >"$tmp/installed"
installed() { # the installed path, under $dest, of the source whose path ends in $1
	local to
	to=$(grep -F "$1\": " "$tmp/installed" | head -1 | sed 's/.*": "//; s/"$//')
	[ -n "$to" ] && echo "$dest$to"
}
bin=$(installed "/maglev")
scenes=$(dirname "$(installed scenes/default.scene)")
data=$(dirname "$scenes")
man=$(installed docs/maglev.1)
completion=$(installed assets/maglev.bash)
version=$(meson introspect "$build" --projectinfo | grep -o '"version": *"[^"]*"' | sed 's/.*"\([^"]*\)"$/\1/')

# the files, where they belong
check "binary installed and executable: ${bin#$dest}" test -x "$bin"
check "scenes installed to DATADIR/maglev/scenes" test "$(basename "$scenes")/$(basename "$data")" = scenes/maglev
for s in scenes/*.scene; do
	check "scene installed: $s" cmp -s "$s" "$scenes/$(basename "$s")"
done
check "man page installed to MANDIR/man1" bash -c "[[ '$man' == */man1/maglev.1 ]] && test -s '$man'"
check "completion installed to DATADIR/bash-completion/completions/maglev" \
	bash -c "[[ '$completion' == */bash-completion/completions/maglev ]] && test -s '$completion'"

# the installed binary finds the installed scenes: where it looks is where meson put them
cd "$tmp" # no scenes/ here
check "run default (MAGLEV_DATA=DESTDIR's share/maglev): exit 0" \
	exit_code 0 env MAGLEV_DATA="$data" "$bin" run default --quiet
check "default.scene, with its .scene, is found too" exit_code 0 env MAGLEV_DATA="$data" "$bin" check default.scene
check "check names the file it found" grep -qF "$scenes/default.scene: ok" "$tmp/out"
check "a scene not found: exit 2" exit_code 2 env -u MAGLEV_DATA "$bin" run nosuch
check "a scene not found: names what was tried, in the installed folder" \
	grep -qF "${scenes#$dest}/nosuch.scene" "$tmp/err"
check "scenes lists the installed ones with their comment" \
	bash -c "MAGLEV_DATA='$data' '$bin' scenes | grep -Eq '^  default +maglev default scene: '"
check "a path with '/' is not looked up" exit_code 2 env MAGLEV_DATA="$data" "$bin" run ./default
cd - >/dev/null

# the renderer: a module the program opens on first use, so that every other command starts
# without mapping the GL stack (src/cli/render_module.h)
module=$(installed maglev-render.so)
if [ -n "$module" ]; then
	check "renderer module installed to LIBDIR/maglev: ${module#$dest}" \
		bash -c "[[ '$module' == */maglev/maglev-render.so ]] && test -s '$module'"
	mods=$(dirname "$module")
	mkdir -p "$tmp/frames"
	check "installed render finds its module (MAGLEV_MODULE_DIR=DESTDIR's): exit 0" \
		exit_code 0 env MAGLEV_DATA="$data" MAGLEV_MODULE_DIR="$mods" "$bin" render default \
		--out "$tmp/frames" --frames 0:0 --size 64x36
	check "and writes the frame" test -s "$tmp/frames/frame_00000.png"
	check "a missing module: exit 1" exit_code 1 env MAGLEV_DATA="$data" \
		MAGLEV_MODULE_DIR="$tmp/nowhere" "$bin" render default --out "$tmp/frames"
	check "a missing module: says which file and where it looked" \
		grep -qF "maglev-render.so is missing: looked in $tmp/nowhere" "$tmp/err"
	check "a missing module: plot says so too (exit 1)" exit_code 1 \
		env MAGLEV_MODULE_DIR="$tmp/nowhere" "$bin" plot "$tmp/none.csv"
	# what the dynamic loader opens (LD_DEBUG=files): no GL library outside render and plot
	for c in "--version" "run default --quiet" "params" "check default" "poles default" \
		"sweep default --speed 300:400:100 --quiet"; do
		env MAGLEV_DATA="$data" MAGLEV_MODULE_DIR="$mods" LD_DEBUG=files $bin $c \
			>/dev/null 2>"$tmp/ld.log"
		check "maglev $c maps no GL library" bash -c "! grep -qE 'file=lib(OSMesa|EGL|GL|LLVM)' '$tmp/ld.log'"
		check "maglev $c maps no cairo library" bash -c "! grep -qE 'file=lib(cairo|pixman)' '$tmp/ld.log'"
	done
	env MAGLEV_DATA="$data" MAGLEV_MODULE_DIR="$mods" LD_DEBUG=files "$bin" render default \
		--out "$tmp/frames" --frames 1:1 --size 64x36 >/dev/null 2>"$tmp/ld.log"
	check "maglev render maps the GL library through the module" \
		grep -qE 'file=lib(OSMesa|EGL)[^ ]* .*needed by .*maglev-render.so' "$tmp/ld.log"
else
	skip "renderer module (this build has no renderer)"
fi
# the figures: their own module, cairo mapped by plot alone and never the GL libraries
fmodule=$(installed maglev-figure.so)
if [ -n "$fmodule" ]; then
	check "figure module installed to LIBDIR/maglev: ${fmodule#$dest}" \
		bash -c "[[ '$fmodule' == */maglev/maglev-figure.so ]] && test -s '$fmodule'"
	fmods=$(dirname "$fmodule")
	env MAGLEV_DATA="$data" "$bin" run default --quiet --csv "$tmp/fig.csv"
	env MAGLEV_DATA="$data" MAGLEV_MODULE_DIR="$fmods" LD_DEBUG=files "$bin" plot "$tmp/fig.csv" \
		--out "$tmp/fig.svg" >/dev/null 2>"$tmp/ld.log"
	check "installed plot writes its figure through the module" test -s "$tmp/fig.svg"
	check "maglev plot maps cairo through the figure module" \
		grep -qE 'file=libcairo[^ ]* .*needed by .*maglev-figure.so' "$tmp/ld.log"
	check "maglev plot maps no GL library" bash -c "! grep -qE 'file=lib(OSMesa|EGL|GL|LLVM)' '$tmp/ld.log'"
	check "a missing figure module: says which file and where it looked" bash -c \
		"env MAGLEV_MODULE_DIR='$tmp/nowhere' '$bin' plot '$tmp/fig.csv' 2>&1 | grep -qF 'maglev-figure.so is missing: looked in $tmp/nowhere'"
else
	skip "figure module (this build has no figures)"
fi

# the explorer: its own module (src/cli/tui_module.h), ncursesw mapped by tui alone
tmodule=$(installed maglev-tui.so)
if [ -n "$tmodule" ]; then
	check "explorer module installed to LIBDIR/maglev: ${tmodule#$dest}" \
		bash -c "[[ '$tmodule' == */maglev/maglev-tui.so ]] && test -s '$tmodule'"
	tmods=$(dirname "$tmodule")
	printf 'wait\n' >"$tmp/tui.keys"
	env MAGLEV_DATA="$data" MAGLEV_MODULE_DIR="$tmods" LD_DEBUG=files "$bin" tui default \
		--script "$tmp/tui.keys" --dump "$tmp/tui.txt" >/dev/null 2>"$tmp/ld.log"
	check "installed tui draws through the module (the screen dumped)" test -s "$tmp/tui.txt"
	check "maglev tui maps ncursesw through the explorer module" \
		grep -qE 'file=libncursesw[^ ]* .*needed by .*maglev-tui.so' "$tmp/ld.log"
	for c in "--version" "run default --quiet" "params" "check default" "poles default"; do
		env MAGLEV_DATA="$data" MAGLEV_MODULE_DIR="$tmods" LD_DEBUG=files $bin $c \
			>/dev/null 2>"$tmp/ld.log"
		check "installed maglev $c maps no ncursesw" bash -c "! grep -qE 'file=lib(ncursesw|tinfo)' '$tmp/ld.log'"
	done
	check "a missing explorer module: says which file and where it looked" bash -c \
		"env MAGLEV_MODULE_DIR='$tmp/nowhere' '$bin' tui default --script '$tmp/tui.keys' 2>&1 | grep -qF 'maglev-tui.so is missing: looked in $tmp/nowhere'"
else
	skip "explorer module (this build has no explorer)"
fi

# help: per command, exit codes, version
check "help run mentions --csv" bash -c "'$bin' help run | grep -q -- '--csv FILE'"
check "run --help is help run" cmp -s <("$bin" run --help) <("$bin" help run)
check "help nosuch: exit 2" exit_code 2 "$bin" help nosuch
check "help nosuch: says so" grep -q "no command 'nosuch'" "$tmp/err"
for v in --version -V version; do
	check "$v prints the project version ($version)" bash -c "[ \"\$('$bin' $v)\" = 'maglev $version' ]"
done
commands=$("$bin" help | sed -n 's/^  \([a-z][a-z]*\).*/\1/p')
for cmd in $commands; do
	"$bin" help "$cmd" >"$tmp/help.$cmd"
done
flags() { # the long options in the help of command $1
	sed -n 's/^  \(-[^ ].*\)/\1/p' "$tmp/help.$1" | sed 's/  .*//' | grep -oE -- '--[a-z][a-z-]*'
}
codes=$(sed -n 's/.*MG_EXIT_[A-Z]* = \([0-9]*\).*/\1/p' src/cli/output.h)
check "output.h has the exit codes 0 1 2 3 4 5 6 130" test "$(echo $codes)" = "0 1 2 3 4 5 6 130"
for c in $codes; do
	check "usage names exit status $c" bash -c "'$bin' help | sed -n '/^Exit status/,\$p' | grep -qE '(: | )$c [a-z]'"
done

# the man page: parses, and says what the help says
if command -v man >/dev/null; then
	check "man page parses without warnings" \
		bash -c "man --warnings -l '$man' >/dev/null 2>'$tmp/err' && ! test -s '$tmp/err'"
else
	skip "man page parse (no man); .TH and sections only"
fi
check "man page: .TH" grep -q '^\.TH MAGLEV 1' "$man"
for c in $codes; do
	check "man page EXIT STATUS: $c" bash -c "sed -n '/^\.SH \"*EXIT STATUS/,/^\.SH/p' '$man' | grep -qx '\.B $c'"
done
check "man page: ENVIRONMENT names MAGLEV_DATA" bash -c "sed -n '/^\.SH ENVIRONMENT/,/^\.SH/p' '$man' | grep -q MAGLEV_DATA"
for cmd in $commands; do
	# the man page's section of the command, from its .SS to the next
	sed -n "/^\.SS \"maglev $cmd[ ,\"]/,/^\.S[SH]/p" "$man" | sed '$d' >"$tmp/man.$cmd"
	check "man page has a section for $cmd" test -s "$tmp/man.$cmd"
	for opt in $(flags "$cmd"); do
		check "man page, $cmd: $opt" grep -qF -- "${opt//-/\\-}" "$tmp/man.$cmd"
	done
done

# bash completion
check "completion: bash -n" bash -n "$completion"
complete_for() { # WORDS...: the completions of the last word, one a line
	bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _maglev; printf "%s\n" "${COMPREPLY[@]}"' \
		_ "$completion" "$@" 2>/dev/null
}
check "completion: sourcing it registers _maglev for maglev" \
	bash -c ". '$completion' && complete -p maglev | grep -q -- '-F _maglev maglev'"
check "completion: maglev ru<TAB> gives run" test "$(complete_for maglev ru)" = run
check "completion: maglev r<TAB> offers run" bash -c "$(declare -f complete_for); completion='$completion'; complete_for maglev r | grep -qx run"
check "completion: help completes commands" test "$(complete_for maglev help swe)" = sweep
check "completion: --view" test "$(complete_for maglev render x --view f)" = follow
check "completion: --backend" test "$(complete_for maglev render x --backend "" | tr '\n' ' ')" = "osmesa egl "
check "completion: --view o gives overview" test "$(complete_for maglev render x --view o)" = overview
check "completion: --set section.key= from maglev params" \
	test "$(complete_for "$bin" run x --set vehicle.ga)" = vehicle.gap=
check "completion: installed scene names" \
	bash -c "$(declare -f complete_for); completion='$completion'; MAGLEV_DATA='$data' complete_for '$bin' run yau | grep -qx yau2009-mg1"
for cmd in $commands; do
	want=$( (flags "$cmd"; echo --help) | sort -u | tr '\n' ' ')
	got=$(complete_for maglev "$cmd" -- | sort -u | tr '\n' ' ')
	check "completion: the options of $cmd are those of its help ($want)" test "$got" = "$want"
done

finish

# bash completion for maglev (installed as share/bash-completion/completions/maglev).
# The options are those of `maglev help COMMAND` (src/cli/help.c);
# tests/test_install.sh checks that the two agree.

_maglev_commands='run check sweep merge poles modes bode tune study render plot tui params scenes version help'

# The long options of one command, and --help.
_maglev_options()
{
	case $1 in
	run) echo --set --csv --json --every --seeds --jobs --quiet --strict ;;
	check) echo --set --write ;;
	sweep) echo --set --speed --over --seeds --jobs --shard --csv --resume --overwrite --json --hold-gains --quiet ;;
	poles) echo --set ;;
	modes) echo --set --csv --out ;;
	bode) echo --set --car --magnet --rigid --from --to --points --csv --out ;;
	tune) echo --set --method --write ;;
	study) echo --out --jobs --grid ;;
	render) echo --out --video --set --fps --size --view --span --exaggerate --slowmo --frames --backend --overwrite --encoder-timeout ;;
	plot) echo --out --y --x --title --labels --size --dpi --abs --signed --logx ;;
	tui) echo --set --script --dump --size --timing ;;
	esac
	echo --help
}

# Runs the maglev being completed (as typed: build/maglev, ~/bin/maglev), quietly.
_maglev_run()
{
	local exe=${COMP_WORDS[0]}
	exe=${exe/#\~/$HOME}
	"$exe" "$@" 2>/dev/null
}

# Appends compgen's words to COMPREPLY one per line, so that names with
# spaces stay whole and nothing is glob-expanded.
_maglev_add()
{
	local word
	while IFS= read -r word; do
		COMPREPLY+=("$word")
	done < <(compgen "$@")
}

# Scene files and folders here, and (for a word without '/') the installed scene names.
_maglev_scenes()
{
	local cur=$1
	compopt -o filenames 2>/dev/null
	COMPREPLY=()
	_maglev_add -f -X '!*.scene' -- "$cur"
	_maglev_add -d -- "$cur"
	if [[ $cur != */* ]]; then
		# `maglev scenes` lists "  NAME  TITLE" under each folder
		COMPREPLY+=($(compgen -W "$(_maglev_run scenes | awk '/^  /{print $1}')" -- "$cur"))
	fi
}

_maglev()
{
	local cur=${COMP_WORDS[COMP_CWORD]} prev= cmd=
	((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}
	COMPREPLY=()
	# "--set=key" and "key=value" are split at '=' (COMP_WORDBREAKS): look past it
	if [[ $cur == = ]]; then
		cur=
		prev=${COMP_WORDS[COMP_CWORD - 1]}
		[[ $prev == = ]] && prev=${COMP_WORDS[COMP_CWORD - 2]}
	elif [[ $prev == = ]]; then
		prev=${COMP_WORDS[COMP_CWORD - 2]}
	fi
	((COMP_CWORD > 1)) && cmd=${COMP_WORDS[1]} # the command is always the first word

	if [[ -z $cmd ]]; then
		if [[ $cur == -* ]]; then
			COMPREPLY=($(compgen -W '--help --version -V' -- "$cur"))
		else
			COMPREPLY=($(compgen -W "$_maglev_commands" -- "$cur"))
		fi
		return 0
	fi

	case $prev in
	--set | -s | --over)
		# the keys as `maglev params` lists them: "section.key  default ..."
		local keys
		keys=$(_maglev_run params | awk 'NR > 1 && $1 ~ /\./ {print $1 "="}')
		COMPREPLY=($(compgen -W "$keys" -- "$cur"))
		compopt -o nospace 2>/dev/null
		return 0
		;;
	--view)
		COMPREPLY=($(compgen -W 'side follow span overview' -- "$cur"))
		return 0
		;;
	--backend)
		COMPREPLY=($(compgen -W 'osmesa egl' -- "$cur"))
		return 0
		;;
	--method)
		COMPREPLY=($(compgen -W 'poles sim both' -- "$cur"))
		return 0
		;;
	--out | -o)
		compopt -o filenames 2>/dev/null
		if [[ $cmd == plot ]]; then
			_maglev_add -f -- "$cur"
		else
			_maglev_add -d -- "$cur"
		fi
		return 0
		;;
	--csv | --json | --write | --script | --dump)
		compopt -o filenames 2>/dev/null
		_maglev_add -f -- "$cur"
		return 0
		;;
	--every | --seeds | --jobs | --shard | --speed | --fps | --size | --exaggerate | --slowmo | --frames | \
		--dpi | --title | --x | --y | --labels)
		return 0 # a value to type
		;;
	esac
	# a value after "key=" (e.g. --set run.speed=600km/h): nothing to offer
	if [[ ${COMP_WORDS[COMP_CWORD - 1]} == = || $cur == *=* ]]; then
		return 0
	fi

	if [[ $cur == -* ]]; then
		COMPREPLY=($(compgen -W "$(_maglev_options "$cmd")" -- "$cur"))
		return 0
	fi
	case $cmd in
	run | check | sweep | poles | modes | bode | tune | render | tui) _maglev_scenes "$cur" ;;
	plot | merge)
		compopt -o filenames 2>/dev/null
		_maglev_add -f -X '!*.csv' -- "$cur"
		_maglev_add -d -- "$cur"
		;;
	study) COMPREPLY=($(compgen -W 'yau2009 vbi' -- "$cur")) ;;
	help) COMPREPLY=($(compgen -W "$_maglev_commands" -- "$cur")) ;;
	esac
	return 0
}

complete -F _maglev maglev

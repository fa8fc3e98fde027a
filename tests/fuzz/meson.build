# Fuzzing the scene parser and the --set parser (tests/fuzz/fuzz_scene.c) and the rail
# file reader of irregularity.profile = file (tests/fuzz/fuzz_rail.c).
#
# Always: the targets' properties replayed over their seed corpora (real scenes and the
# scenes/ folder; good and bad rail files) and every input that ever failed
# (regressions/, regressions_rail/), in suite 'unit' -- no fuzzer needed.  One replay
# binary holds both targets (the rail one renamed): its paths after --rail are rail files.
# With -Dfuzz=true (clang): the libFuzzer binaries and suite 'fuzz', a short run of each
# from its seeds (tests/fuzz/run.sh; FUZZ_SECONDS, default 60).
fuzz_replay = executable('fuzz_replay', 'fuzz_scene.c', 'replay.c',
  'fuzz_rail.c', c_args : ['-DMG_FUZZ_REPLAY'],
  link_with : harness, include_directories : include_directories('..'), dependencies : [scene_dep])
test('fuzz_regressions', fuzz_replay,
  args : [meson.current_source_dir() / 'corpus', meson.current_source_dir() / 'regressions',
          meson.project_source_root() / 'scenes',
          '--rail', meson.current_source_dir() / 'corpus_rail',
          meson.current_source_dir() / 'regressions_rail'],
  suite : 'unit', timeout : 120)

if get_option('fuzz')
  foreach name : ['scene', 'rail']
    fuzzer = executable('fuzz_' + name, 'fuzz_' + name + '.c',
      c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'],
      link_with : harness, include_directories : include_directories('..'), dependencies : [scene_dep])
    test(name == 'scene' ? 'fuzz_short' : 'fuzz_rail_short', bash,
      args : [files('run.sh'), fuzzer, meson.current_source_dir(), name],
      suite : 'fuzz', timeout : 900, is_parallel : false)
  endforeach
endif

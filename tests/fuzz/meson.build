# Fuzzing the scene parser and the --set parser (tests/fuzz/fuzz_scene.c).
#
# Always: the target's properties replayed over the seed corpus (real
# scenes), the scenes/ folder and every input that ever failed
# (regressions/), in suite 'unit' -- no fuzzer needed.
# With -Dfuzz=true (clang): the libFuzzer binary and suite 'fuzz', a short
# run from the seeds (tests/fuzz/run.sh; FUZZ_SECONDS, default 60).
fuzz_replay = executable('fuzz_replay', 'fuzz_scene.c', 'replay.c',
  link_with : harness, include_directories : include_directories('..'), dependencies : [scene_dep])
test('fuzz_regressions', fuzz_replay,
  args : [meson.current_source_dir() / 'corpus', meson.current_source_dir() / 'regressions',
          meson.project_source_root() / 'scenes'],
  suite : 'unit', timeout : 120)

if get_option('fuzz')
  fuzz_scene = executable('fuzz_scene', 'fuzz_scene.c',
    c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'],
    link_with : harness, include_directories : include_directories('..'), dependencies : [scene_dep])
  test('fuzz_short', bash,
    args : [files('run.sh'), fuzz_scene, meson.current_source_dir()],
    suite : 'fuzz', timeout : 900, is_parallel : false)
endif

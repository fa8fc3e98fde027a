# Every test speaks TAP (protocol : 'tap'): one "ok N", "not ok N" or "ok N # SKIP" line
# per check (tests/harness.c, tests/lib.sh), so a skipped check shows in meson test.
# Unit tests: fast, each asserts a physical or visible fact (suite 'unit').
# Slow checks (convergence studies over whole runs) are in suite 'slow'.
# Benchmarks run only with `meson test --benchmark`; they never assert a time.

# name : [suite, timeout in s]
c_tests = {
  'scene' : ['unit', 60],
  'scene_edit' : ['unit', 60],
  'beam' : ['unit', 60],
  'girder' : ['unit', 60],
  'girder_shapes' : ['unit', 300],
  'supports' : ['unit', 120],
  'guideway' : ['unit', 120],
  'train' : ['unit', 120],
  'train_poles' : ['unit', 60],
  'rail' : ['unit', 120],
  'rail_file' : ['unit', 120],
  'sim' : ['unit', 120],
  'controller' : ['unit', 60],
  'tune' : ['unit', 60],
  'comfort' : ['unit', 60],
  'results' : ['unit', 60],
  'stats' : ['unit', 60],
  'bode' : ['unit', 60],
  'bode_modal' : ['unit', 120],
  'layout' : ['unit', 60],
  'vbi' : ['unit', 120],
  'moments' : ['unit', 120],
  'accel' : ['unit', 120],
  'allowed' : ['unit', 60],
  'convergence' : ['slow', 300],
  'speeds' : ['slow', 300],
}

harness = static_library('harness', 'harness.c', dependencies : [scene_dep])

foreach name, how : c_tests
  # test_beam tests the modal integrator's internals: the core's private header
  exe = executable('test_' + name, 'test_' + name + '.c',
    include_directories : name in ['beam', 'guideway', 'train', 'girder_shapes', 'supports', 'moments', 'accel'] ? core_private_inc : [],
    # lapacke: the tests' own independent checks (dgeev, dsygv); the core binds it on use
    link_with : harness, dependencies : [scene_dep, lapacke_dep])
  test(name, exe, protocol : 'tap', suite : how[0], workdir : meson.project_source_root(), timeout : how[1])
endforeach

# M-4.5: the refusals (unit) and the convergence study that sets their thresholds (slow)
test_resolution = executable('test_resolution', 'test_resolution.c', link_with : harness,
  dependencies : [scene_dep])
test('resolution', test_resolution, protocol : 'tap', suite : 'unit', workdir : meson.project_source_root(),
  timeout : 60)
test('resolution_convergence', test_resolution, protocol : 'tap', args : ['--convergence'], suite : 'slow',
  workdir : meson.project_source_root(), timeout : 300)

bash = find_program('bash')
subdir('fuzz')
test('cli', bash, protocol : 'tap', args : [files('test_cli.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
test('girders_cli', bash, protocol : 'tap', args : [files('test_girders_cli.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('summary', bash, protocol : 'tap', args : [files('test_summary.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('resolution_cli', bash, protocol : 'tap', args : [files('test_resolution.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('csv', bash, protocol : 'tap', args : [files('test_csv.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('criteria', bash, protocol : 'tap', args : [files('test_criteria.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
test('models', bash, protocol : 'tap', args : [files('test_models.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
test('attack', bash, protocol : 'tap', args : [files('test_attack.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
test('hostile', bash, protocol : 'tap', args : [files('test_hostile.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 600)
test('faults', bash, protocol : 'tap', args : [files('test_faults.sh'), maglev], suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
# what each command maps (LD_DEBUG=files): ncursesw and LAPACK only where used (issue 26)
test('libs', bash, protocol : 'tap', args : [files('test_libs.sh'), maglev], suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('install', bash, protocol : 'tap', args : [files('test_install.sh'), maglev], suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('bode_cli', bash, protocol : 'tap', args : [files('test_bode_cli.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('sweep_dist', bash, protocol : 'tap', args : [files('test_sweep_dist.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
# a real one-node Slurm (slurm-wlm, munge) running assets/slurm/sweep.sbatch: skipped without them
test('slurm', bash, protocol : 'tap', args : [files('test_slurm.sh'), maglev],
  suite : 'slow', workdir : meson.project_source_root(), timeout : 600)
test('sweep_gains', bash, protocol : 'tap', args : [files('test_sweep_gains.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
# the table on a terminal (a pseudo-terminal of script(1)) against the CSV of the same sweep
test('sweep_table', bash, protocol : 'tap', args : [files('test_sweep_table.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('sweep_allowed', bash, protocol : 'tap', args : [files('test_sweep_allowed.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
test('study', bash, protocol : 'tap', args : [files('test_study.sh'), maglev],
  suite : 'slow', workdir : meson.project_source_root(), timeout : 300)
# the ladder study (seconds): Fryba's factors, the files, refusals, Ctrl-C
test('study_vbi', bash, protocol : 'tap', args : [files('test_study_vbi.sh'), maglev],
  suite : 'slow', workdir : meson.project_source_root(), timeout : 300)
# the terminal explorer, read from its dumped screen (only when it is built)
if tui_dep.found()
  # a LAPACK whose dgesv fails (LD_PRELOAD): the girder's modes fail in the explorer
  fail_dgesv = shared_module('fail_dgesv', 'fail_dgesv.c', dependencies : [lapacke_dep])
  test('tui', bash, protocol : 'tap', args : [files('test_tui.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
  # whole-screen goldens: tests/screens/NAME.keys run, NAME.screen expected
  # (MAGLEV_REGEN_SCREENS=1 rewrites them)
  test('screens', bash, protocol : 'tap', args : [files('test_screens.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
  test('tui_views', bash, protocol : 'tap', args : [files('test_tui_views.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
  test('tui_edges', bash, protocol : 'tap', args : [files('test_tui_edges.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
  test('tui_save', bash, protocol : 'tap', args : [files('test_tui_save.sh'), maglev, fail_dgesv],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
  # in a real terminal (tmux; skipped without it): resize, idle CPU, the tty given back
  test('tui_terminal', bash, protocol : 'tap', args : [files('test_tui_terminal.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 120, is_parallel : false)
  test('tui_faults', bash, protocol : 'tap', args : [files('test_tui_faults.sh'), maglev], suite : 'unit', workdir : meson.project_source_root(), timeout : 300, is_parallel : false)
endif

bench_exe = executable('bench', 'bench.c', link_with : harness, dependencies : [scene_dep])
benchmark('runs', bench_exe, workdir : meson.project_source_root())
benchmark('startup', bash, args : [files('bench_startup.sh'), maglev],
  workdir : meson.project_source_root(), timeout : 300)
benchmark('sweep_244', bash, args : [files('bench_sweep.sh'), maglev],
  workdir : meson.project_source_root(), timeout : 300)
benchmark('bode_girders', bash, args : [files('bench_bode.sh'), maglev],
  workdir : meson.project_source_root(), timeout : 300)

# ---- the offscreen renderer (maglev render, plot), only when it is built ----
if have_render
  # Under LeakSanitizer, Mesa's own allocations are not ours (tests/lsan.supp);
  # the EGL driver is unloaded by eglTerminate, so its leaks have no module to
  # name: leak checking is off for that one test, on for every other.
  gl_env = ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp']
  # the renderer's tests read its private headers too (hud.h, png_ring.h)
  render_util = static_library('render_util', 'render_util.c',
    include_directories : render_private_inc, dependencies : [scene_dep, render_dep])
  foreach name : ['render', 'frames', 'frames_look', 'egl']
    exe = executable('test_' + name, 'test_' + name + '.c',
      include_directories : render_private_inc,
      link_with : [harness, render_util], dependencies : [scene_dep, render_dep])
    env = name == 'egl' ? gl_env + ['ASAN_OPTIONS=detect_leaks=0'] : gl_env
    test(name, exe, protocol : 'tap', suite : 'unit', workdir : meson.project_source_root(), timeout : 120,
      env : env)
  endforeach
  test('render_cli', bash, protocol : 'tap', args : [files('test_render_cli.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 300, env : gl_env)
  benchmark('render_1280x720', bash, args : [files('bench_render.sh'), maglev],
    workdir : meson.project_source_root(), timeout : 300)
endif

# ---- the figures (maglev plot), only when they are built ----
if have_figures
  test_figure = executable('test_figure', 'test_figure.c',
    link_with : harness, dependencies : [scene_dep, figure_dep, dependency('libpng')])
  test('figure', test_figure, protocol : 'tap', suite : 'unit', workdir : meson.project_source_root(), timeout : 60)
  test_figure_marks = executable('test_figure_marks', 'test_figure_marks.c',
    link_with : harness, dependencies : [scene_dep, figure_dep, dependency('libpng')])
  test('figure_marks', test_figure_marks, protocol : 'tap', suite : 'unit',
    workdir : meson.project_source_root(), timeout : 60)
  test('figure_cmds', bash, protocol : 'tap', args : [files('test_figure_cmds.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
  test('figure_cli', bash, protocol : 'tap', args : [files('test_figure_cli.sh'), maglev],
    suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
  benchmark('plot', bash, args : [files('bench_plot.sh'), maglev],
    workdir : meson.project_source_root(), timeout : 300)
endif

# ---- the walls between the layers: a probe per wall, compiled as that
# layer's target is (tests/check_walls.py; TAP, one line per probe) ----
test('walls', find_program('python3'),
  args : [files('check_walls.py'), meson.project_build_root(), wall_system],
  depends : symbols_checked, protocol : 'tap', suite : 'unit', timeout : 300)

# ---- test setups: `meson test --setup NAME` ----
# asan: for a build with -Db_sanitize=address,undefined; every UBSan report
# fails the test, LeakSanitizer ignores Mesa's own allocations (lsan.supp).
# The instrumented debug build runs 3-10x slower (test_tui: 14 s release, over
# 300 s under ASan on a loaded 2-core machine): timeouts x3.
add_test_setup('asan', env : [
  'ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1',
  'UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1',
  'LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp',
], timeout_multiplier : 3)
# valgrind: memcheck over every test; shell tests are followed into each
# maglev they start (system tools, python and tmux are not traced).  Mesa's
# own allocations are suppressed (valgrind.supp, each explained there).
valgrind = find_program('valgrind', required : false)
if valgrind.found()
  add_test_setup('valgrind',
    exe_wrapper : [valgrind, '--quiet', '--error-exitcode=1', '--leak-check=full',
      '--show-leak-kinds=definite', '--errors-for-leak-kinds=definite',
      '--suppressions=' + meson.current_source_dir() / 'valgrind.supp',
      # the EGL driver is unloaded by eglTerminate: keep its symbols so that
      # the suppressions still recognise its allocations at exit
      '--keep-debuginfo=yes',
      '--trace-children=yes', '--trace-children-skip=*/bin/*,*python*,*tmux*'],
    timeout_multiplier : 40,
    env : ['MAGLEV_VALGRIND=1'])
endif
test('seeds', bash, protocol : 'tap', args : [files('test_seeds.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 300)
test('outputs', bash, protocol : 'tap', args : [files('test_outputs.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)
test('rail_file_cli', bash, protocol : 'tap', args : [files('test_rail_file_cli.sh'), maglev],
  suite : 'unit', workdir : meson.project_source_root(), timeout : 120)

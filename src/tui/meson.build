# The terminal explorer, a library of its own (-Dtui, ncursesw): it may use
# the core and the scene layer, never the command line, whose headers it
# cannot see (tests/check_layers.py says so at build time too).
# src/cli/cmd_tui.c is its command; include/tui.h its one public header,
# the only folder it exports: app.h, canvas.h, jobs.h, ... stay its own.
tui_lib = static_library('mgtui',
  'actions.c',
  'app.c',
  'autosave.c',
  'canvas.c',
  'frame.c',
  'jobs.c',
  'lineedit.c',
  'overlays.c',
  'panel.c',
  'rails.c',
  'script.c',
  'session.c',
  'term.c',
  'view_peaks.c',
  'view_run.c',
  'view_sweep.c',
  'view_heat.c',
  'view_elev.c',
  'view_loop.c',
  'view_modes.c',
  'views.c',
  include_directories : include_directories('include', '.'),
  implicit_include_directories : false,
  dependencies : [scene_dep, tui_dep, threads_dep])
tui_lib_dep = declare_dependency(link_with : tui_lib,
  include_directories : include_directories('include'), dependencies : [tui_dep, threads_dep])

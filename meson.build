project('maglev', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0.0',
  default_options : ['c_std=c17', 'warning_level=3', 'buildtype=release', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
fs = import('fs')
# Same input, same bits: no contraction into FMA, so every build and the
# sanitizer build compute the golden run identically (test_golden in tests/test_sim.c).
add_project_arguments('-ffp-contract=off', '-D_POSIX_C_SOURCE=200809L', '-Wmissing-prototypes', '-Wshadow',
  language : 'c')

# -Dfuzz=true: every library carries libFuzzer's coverage hooks (tests/fuzz)
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang (CC=clang meson setup ...)')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
  # and every program linked with the hooks' symbols (__sancov_lowest_stack)
  add_project_link_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

m_dep = cc.find_library('m')
threads_dep = dependency('threads')
inih_dep = dependency('inih')
lapacke_dep = dependency('lapacke')
# The core reaches LAPACKE through a table bound on first use (src/core/lapack.c,
# dlopen of liblapacke.so.3): its headers only, no link, so the program does not
# map liblapacke, liblapack, libblas and libgfortran unless a command solves with them
lapacke_headers_dep = lapacke_dep.partial_dependency(compile_args : true, includes : true)
dl_dep = dependency('dl', required : false)
fftw_dep = dependency('fftw3') # Sperling's spectrum (src/core/comfort.c)

# The walls between the layers, as Box2D draws them: each layer's public
# headers live in a folder of their own, src/LAYER/include/, and that folder
# is the only one its dependency exports.  The layer's source folder and its
# private/ folder are given to its own static_library only, so a header of
# another layer's inside is not found by any spelling ("x.h", <x.h>,
# "private/x.h").  No target gets the project root or the build root on its
# path (implicit_include_directories : false).
core_inc = include_directories('src/core/include')
# the core's own headers (beam_impl.h, sim_impl.h, hot.h, ...): the core and
# the unit tests of its internals (tests/meson.build), no face
core_private_inc = include_directories('src/core', 'src/core/private')

# The walls between the layers, read from the sources at every build: a file
# that includes ("x.h" or <x.h>) a header of a higher or side layer, or one
# of another layer's own (outside its include/), or climbs out with "../",
# fails the build (tests/check_layers.py).  The same walls on the built code:
# check_symbols below; each tried by a probe: test 'walls' (tests/meson.build).
layers_checked = custom_target('check_layers',
  output : 'layers.checked',
  command : [find_program('python3'), files('tests/check_layers.py'),
    meson.project_source_root() / 'src', '@OUTPUT@'],
  build_always_stale : true, build_by_default : true)

core_lib = static_library('mgcore',
  'src/core/params.c',
  'src/core/scene.c',
  'src/core/beam.c',
  'src/core/beam_section.c',
  'src/core/beam_shapes.c',
  'src/core/rail.c',
  'src/core/sim.c',
  'src/core/sim_read.c',
  'src/core/vehicle_loads.c',
  'src/core/linear.c',
  'src/core/bode.c',
  'src/core/bode_modal.c',
  'src/core/peaks.c',
  'src/core/comfort.c',
  'src/core/run.c',
  'src/core/tune.c',
  'src/core/resonance.c',
  'src/core/clock.c',
  'src/core/pool.c',
  'src/core/stats.c',
  'src/core/channels.c',
  'src/core/results.c',
  'src/core/criteria.c',
  'src/core/ensemble.c',
  'src/core/allowed.c',
  'src/core/yau2009.c',
  'src/core/route.c',
  'src/core/kinematics.c',
  'src/core/girder.c',
  'src/core/girder_count.c',
  'src/core/girder_band.c',
  'src/core/guideway.c',
  'src/core/girder_section.c',
  'src/core/moments.c',
  'src/core/jacobian.c',
  'src/core/lapack.c',
  include_directories : [core_inc, core_private_inc],
  implicit_include_directories : false,
  dependencies : [m_dep, lapacke_headers_dep, fftw_dep, threads_dep, dl_dep])
core_dep = declare_dependency(link_with : core_lib, include_directories : core_inc,
  dependencies : [m_dep, fftw_dep, threads_dep, dl_dep])

scene_inc = include_directories('src/scene/include')
scene_lib = static_library('mgscene',
  'src/scene/units.c',
  'src/scene/scene_value.c',
  'src/scene/scene_read.c',
  'src/scene/scene_write.c',
  'src/scene/scene_edit.c',
  'src/scene/atomic_file.c',
  'src/scene/scene_find.c',
  'src/scene/rail_file.c',
  include_directories : [scene_inc, include_directories('src/scene', 'src/scene/private')],
  implicit_include_directories : false,
  c_args : ['-DMG_DATADIR="@0@"'.format(get_option('prefix') / get_option('datadir') / 'maglev'),
    '-DMG_SOURCE_ROOT="@0@"'.format(meson.project_source_root())],
  dependencies : [core_dep, inih_dep])
scene_dep = declare_dependency(link_with : scene_lib, include_directories : scene_inc,
  dependencies : [core_dep, inih_dep])

# ---- offscreen renderer (src/render: maglev render, maglev plot) ----
render_opt = get_option('render')
# the two GL back ends are each optional: OSMesa is gone from the newest Mesa,
# EGL surfaceless is not everywhere; the renderer needs at least one
osmesa_dep = dependency('osmesa', required : false)
egl_dep = dependency('egl', required : false)
if render_opt.enabled() and not osmesa_dep.found() and not egl_dep.found()
  error('-Drender=enabled needs OSMesa (libosmesa6-dev) or EGL (libegl-dev)')
endif
gl_deps = []
gl_sources = []
gl_names = []
if osmesa_dep.found()
  gl_deps += osmesa_dep
  gl_sources += 'src/render/context_osmesa.c'
  gl_names += 'OSMesa'
endif
if egl_dep.found()
  gl_deps += egl_dep
  gl_sources += 'src/render/context_egl.c'
  gl_names += 'EGL'
endif
render_deps = gl_deps + [
  dependency('libpng', required : render_opt),
  dependency('freetype2', required : render_opt),
  dependency('cglm', required : render_opt),
  dependency('threads', required : render_opt),
]
have_render = not render_opt.disabled() and gl_deps.length() > 0
foreach d : render_deps
  have_render = have_render and d.found()
endforeach
render_cli_src = []
render_cli_deps = []
# the command line's helpers, in the program and in the renderer module
cli_helper_src = files('src/cli/args.c', 'src/cli/output.c', 'src/cli/csv_in.c')
module_dir = get_option('prefix') / get_option('libdir') / 'maglev'
# what the three modules (render, figure, tui) are built with: the program's version, one
# exported symbol, every library they need resolved and kept to themselves
module_kwargs = {
  'name_prefix' : '',
  'include_directories' : include_directories('src/cli'),
  'implicit_include_directories' : false,
  'c_args' : ['-DMG_VERSION="@0@"'.format(meson.project_version())],
  'gnu_symbol_visibility' : 'hidden',
  'link_args' : ['-Wl,--no-undefined', '-Wl,-Bsymbolic', '-Wl,--exclude-libs,ALL'],
  'install' : true,
  'install_dir' : module_dir,
}
glslang = find_program('glslangValidator', required : have_render ? get_option('shader_check') : false)
if have_render
  # GLSL sources: each checked by glslangValidator (glslang-tools) at build
  # time, so a shader error fails the build, not the first frame; then
  # embedded into the binary with a generated header (shaders/embed.py)
  shader_files = files('shaders/mesh.vert', 'shaders/mesh.frag', 'shaders/ui.vert',
    'shaders/ui.frag')
  shader_checks = []
  if glslang.found()
    foreach sh : shader_files
      shader_checks += custom_target('check_' + fs.name(sh).underscorify(),
        input : sh, output : fs.name(sh) + '.checked', capture : true,
        command : [glslang, '@INPUT@'])
    endforeach
  endif
  # render_shaders (src/render/meson.build): mg_shaders.c and .h land in
  # build/src/render, which render_private_inc names beside src/render
  shader_embed = files('shaders/embed.py')
  subdir('src/render')
  # public: what the command line draws with (movie.h and what it names:
  # world.h, gfx.h, context.h, gl.h); private: world_impl.h, hud.h,
  # png_ring.h, frame_pipe.h and the generated mg_shaders.h
  render_inc = include_directories('src/render/include')
  render_private_inc = include_directories('src/render')
  render_lib = static_library('mgrender',
    'src/render/context.c',
    gl_sources,
    'src/render/gfx.c',
    'src/render/world.c',
    'src/render/world_line.c',
    'src/render/camera.c',
    'src/render/hud.c',
    'src/render/png_ring.c',
    'src/render/frame_pipe.c',
    'src/render/movie.c',
    render_shaders,
    include_directories : [render_inc, render_private_inc],
    implicit_include_directories : false,
    c_args : ['-DMG_HAVE_OSMESA=@0@'.format(osmesa_dep.found() ? 1 : 0),
      '-DMG_HAVE_EGL=@0@'.format(egl_dep.found() ? 1 : 0)],
    dependencies : [scene_dep, m_dep] + render_deps)
  render_dep = declare_dependency(link_with : render_lib, include_directories : render_inc,
    dependencies : [scene_dep] + render_deps)
  # The commands that draw live in a module the program opens on first use
  # (src/cli/render_module.h): every other command starts without mapping
  # the GL stack.  It carries its own copy of the command line's helpers.
  render_module = shared_module('maglev-render',
    'src/cli/render_entry.c',
    'src/cli/cmd_render.c',
    'src/cli/render_video.c',
    cli_helper_src,
    kwargs : module_kwargs,
    dependencies : [scene_dep, render_dep],
  )
  render_cli_src = files('src/cli/render_load.c')
  render_cli_deps = [dl_dep]
endif
render_c_args = ['-DMG_HAVE_RENDER=@0@'.format(have_render ? 1 : 0)]

# ---- figures (src/figure: maglev plot, the figures of study, bode, modes) ----
# cairo draws PNG, SVG and PDF from one drawing code, with text through
# FreeType (cairo-ft); like the renderer, a module opened on first use
# (src/cli/figure_module.h), so no other command maps cairo's libraries
cairo_dep = dependency('cairo', required : get_option('figures'))
png_dep = dependency('libpng', required : get_option('figures'))
cairo_ft_dep = dependency('cairo-ft', required : get_option('figures'))
freetype_dep = dependency('freetype2', required : get_option('figures'))
have_figures = cairo_dep.found() and cairo_ft_dep.found() and freetype_dep.found() and png_dep.found()
if have_figures
  # public: figure.h; figure_impl.h is the figure library's own
  figure_inc = include_directories('src/figure/include')
  figure_lib = static_library('mgfigure', 'src/figure/figure.c', 'src/figure/figure_draw.c',
    'src/figure/figure_band.c',
    'src/figure/figure_style.c', 'src/figure/figure_text.c',
    'src/figure/figure_png.c', 'src/figure/figure_marks.c',
    include_directories : [figure_inc, include_directories('src/figure')],
    implicit_include_directories : false,
    dependencies : [cairo_dep, cairo_ft_dep, freetype_dep, png_dep, m_dep])
  figure_dep = declare_dependency(link_with : figure_lib, include_directories : figure_inc,
    dependencies : [cairo_dep, cairo_ft_dep, freetype_dep, m_dep])
  figure_module = shared_module('maglev-figure',
    'src/cli/figure_entry.c',
    'src/cli/cmd_plot.c',
    'src/cli/plot_table.c', 'src/cli/plot_limits.c',
    'src/cli/sweep_columns.c',
    'src/cli/figure_direct.c',
    cli_helper_src,
    kwargs : module_kwargs,
    dependencies : [scene_dep, figure_dep],
  )
  render_cli_src = files('src/cli/render_load.c')
  render_cli_deps = [dl_dep]
endif
figure_c_args = ['-DMG_HAVE_FIGURES=@0@'.format(have_figures ? 1 : 0)]

# ---- terminal explorer (src/tui: maglev tui) ----
tui_dep = dependency('ncursesw', required : get_option('tui'))
if tui_dep.found()
  subdir('src/tui')
  # like the figures, a module opened on first use (src/cli/tui_module.h): only
  # `maglev tui` (and `maglev` alone on a terminal) maps libncursesw
  tui_module = shared_module('maglev-tui',
    'src/cli/tui_entry.c',
    'src/cli/cmd_tui.c',
    cli_helper_src,
    kwargs : module_kwargs,
    dependencies : [scene_dep, tui_lib_dep],
  )
  render_cli_src = files('src/cli/render_load.c')
  render_cli_deps = [dl_dep]
endif
tui_c_args = ['-DMG_HAVE_TUI=@0@'.format(tui_dep.found() ? 1 : 0)]

maglev = executable('maglev',
  'src/cli/main.c',
  'src/cli/args.c',
  'src/cli/cmd_scene.c',
  'src/cli/help.c',
  'src/cli/cmd_run.c',
  'src/cli/run_text.c',
  'src/cli/run_verdict.c',
  'src/cli/seeds.c',
  'src/cli/seeds_out.c',
  'src/cli/cmd_poles.c',
  'src/cli/cmd_sweep.c',
  'src/cli/sweep_resume.c',
  'src/cli/sweep_file.c',
  'src/cli/sweep_columns.c',
  'src/cli/sweep_seeds.c',
  'src/cli/cmd_tune.c',
  'src/cli/cmd_modes.c',
  'src/cli/cmd_bode.c',
  'src/cli/cmd_study.c',
  'src/cli/study_speed.c',
  'src/cli/study_gains.c',
  'src/cli/study_allowed.c',
  'src/cli/study_files.c',
  'src/cli/study_vbi.c',
  'src/cli/study_vbi_accel.c',
  'src/cli/output.c',
  'src/cli/output_held.c',
  'src/cli/json.c',
  'src/cli/girders_out.c',
  'src/cli/sweep_axis.c',
  'src/cli/sweep_note.c',
  'src/cli/sweep_table.c',
  'src/cli/sweep_note.c', 'src/cli/sweep_allowed.c',
  'src/cli/cmd_merge.c',
  'src/cli/csv_in.c',
  render_cli_src,
  # figure.h for the figures bode and modes build (its types only: the code is the module's)
  include_directories : [include_directories('src/cli')] + (have_figures ? [figure_inc] : []),
  implicit_include_directories : false,
  c_args : ['-DMG_VERSION="@0@"'.format(meson.project_version()),
    '-DMG_MODULE_DIR="@0@"'.format(module_dir)] + render_c_args + figure_c_args + tui_c_args,
  dependencies : [scene_dep, threads_dep] + render_cli_deps,
  install : true)

# The walls on the built code (tests/check_symbols.py): no library calls a
# function of a layer above or beside it, even one declared by hand without
# its header (a tui file calling mg_cmd_run would link into maglev); the core
# calls nothing outside libc, libm, pthread and FFTW (LAPACKE only through
# its table, src/core/lapack.c: a direct call is refused).
# The cli's own symbols are in the object files of the program and of the
# modules, in meson's folder beside each (NAME.p): a custom_target cannot be
# given extracted objects, so it is given the folder and depends on the target.
wall_system = 'libc.so.6,libm.so.6,libpthread.so.0,libfftw3.so'
wall_libs = ['core', core_lib, 'scene', scene_lib]
wall_cli = [maglev]
if have_render
  wall_libs += ['render', render_lib]
  wall_cli += render_module
endif
if have_figures
  wall_libs += ['figure', figure_lib]
  wall_cli += figure_module
endif
if tui_dep.found()
  wall_libs += ['tui', tui_lib]
  wall_cli += tui_module
endif
foreach t : wall_cli
  wall_libs += ['cli', t.full_path() + '.p']
endforeach
symbols_checked = custom_target('check_symbols',
  output : 'symbols.checked',
  command : [find_program('python3'), files('tests/check_symbols.py'), '--cc', cc.cmd_array(), '--',
    '--system', wall_system, '@OUTPUT@',
    wall_libs],
  depends : wall_cli, build_by_default : true)

subdir('tests')

# ---- installed like a Unix tool (meson install): the binary (above), the
# shipped scenes where `maglev run NAME` finds them (MG_DATADIR), the man
# page and the bash completion ----
install_data(files(
    'scenes/default.scene',
    'scenes/tr06.scene',
    'scenes/transrapid-train.scene',
    'scenes/yau2009-mg1.scene',
    'scenes/yau2009-mg2.scene',
  ),
  install_dir : get_option('datadir') / 'maglev' / 'scenes')
install_man('docs/maglev.1')
install_data('assets/slurm/sweep.sbatch', install_dir : get_option('datadir') / 'maglev' / 'slurm')
install_data('assets/maglev.bash',
  install_dir : get_option('datadir') / 'bash-completion' / 'completions',
  rename : 'maglev')

# The explorer (tui) and the renderer (render) are feature options so that
# the core and the command line build anywhere.
summary({
  'command line (maglev run, check, poles, params)' : true,
  'terminal explorer (-Dtui)' : tui_dep.found() ? 'built (maglev tui; ncursesw, maglev-tui.so)' : 'not built',
  'offscreen renderer (-Drender)' : not have_render ? 'not built' : 'built (maglev render; @0@)'.format(
    ' and '.join(gl_names)),
  'shaders checked (glslangValidator)' : have_render and glslang.found(),
  'figures (-Dfigures)' : have_figures ? 'built (maglev plot; cairo: PNG, SVG, PDF)' : 'not built',
}, section : 'Faces')

#!/usr/bin/env python3
"""Each wall between the layers, tried by a probe that must fail (suite unit).

A probe is a few lines of C compiled with exactly the command line meson
gives one layer's target (read from the build: meson-info/intro-targets.json,
the compiler and its parameters, include folders and all).  An include of
another layer's inside, by any spelling, must not be found ("No such file"),
and an include the layer may use must compile.  A probe that calls a function
of a higher layer, declared by hand, compiles; tests/check_symbols.py, run
on the build's libraries with the probe's object added to its layer, must
then refuse it.  And tests/check_layers.py, over a copy of src/ with a probe
file added, must refuse an include of another layer's inside by any spelling
("x.h", <x.h>, "../LAYER/private/x.h").  TAP output: one line per probe, "# SKIP" for a layer that
is not built in this configuration.

usage: check_walls.py BUILD_ROOT SYSTEM_LIBS
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
# meson's target -> the layer it is (tests/check_layers.py ALLOWED)
LAYER = {'mgcore': 'core', 'mgscene': 'scene', 'mgrender': 'render', 'mgfigure': 'figure',
         'mgtui': 'tui', 'maglev': 'cli', 'maglev-render': 'cli', 'maglev-figure': 'cli',
         'maglev-tui': 'cli'}

# (target, include line, must compile?)
INCLUDES = [
    ('mgrender', '"private/beam_impl.h"', False),
    ('mgrender', '<private/beam_impl.h>', False),
    ('mgrender', '"beam_impl.h"', False),
    ('mgrender', '"src/core/private/beam_impl.h"', False),  # the project root
    ('mgrender', '"core/private/beam_impl.h"', False),
    ('mgrender', '"tui.h"', False),
    ('mgrender', '"cli.h"', False),
    ('maglev', '"world_impl.h"', False),
    ('maglev', '<world_impl.h>', False),
    ('maglev', '"figure_impl.h"', False),
    ('maglev', '"app.h"', False),
    ('maglev', '"hud.h"', False),
    ('maglev', '"mg_shaders.h"', False),
    ('maglev', '"sim_impl.h"', False),
    ('maglev', '"scene_text.h"', False),
    ('maglev-render', '"world_impl.h"', False),
    ('maglev-render', '"hud.h"', False),
    ('maglev-figure', '"figure_impl.h"', False),
    ('mgtui', '"cli.h"', False),
    ('mgtui', '"movie.h"', False),
    ('mgtui', '"beam_impl.h"', False),
    ('mgcore', '"scene_io.h"', False),
    ('mgscene', '"hot.h"', False),
    ('mgfigure', '"mg.h"', False),
    # what each may use
    ('mgrender', '"mg.h"', True),
    ('mgrender', '"scene_io.h"', True),
    ('mgrender', '"world_impl.h"', True),
    ('maglev', '"mg.h"', True),
    ('maglev', '"scene_io.h"', True),
    # the explorer is its module's (maglev-tui.so): the program never sees tui.h
    ('maglev', '"tui.h"', False),
    ('maglev-tui', '"tui.h"', True),
    ('maglev-tui', '"app.h"', False),
    ('maglev-render', '"movie.h"', True),
    ('maglev-figure', '"figure.h"', True),
    ('mgtui', '"mg.h"', True),
    ('mgtui', '"app.h"', True),
    ('mgcore', '"beam_impl.h"', True),
    ('mgfigure', '"figure_impl.h"', True),
]

# a legitimate include of another layer's header needs that layer built
NEEDS = {'"tui.h"': 'mgtui', '"movie.h"': 'mgrender', '"figure.h"': 'mgfigure'}

# (target, declaration, call, the symbol check must pass?)
CALLS = [
    ('mgtui', 'int mg_cmd_run(int argc, char **argv);', 'mg_cmd_run(0, 0)', False),
    ('mgrender', 'int mg_tui_run(const void *o, int *signal);', 'mg_tui_run(0, 0)', False),
    ('mgrender', 'int mg_cmd_render(int argc, char **argv);', 'mg_cmd_render(0, 0)', False),
    ('mgcore', 'int mg_scene_load(const char *p, const void *s, int n, void *sc, void *d);',
     'mg_scene_load(0, 0, 0, 0, 0)', False),
    ('mgcore', 'int gzflush(void *f, int how);', 'gzflush(0, 0)', False),  # zlib
    # LAPACKE only through the table bound on first use (src/core/lapack.c)
    ('mgcore', 'int LAPACKE_dgeev(int l, char a, char b, int n, double *m, int lda, double *wr, '
     'double *wi, double *vl, int ldvl, double *vr, int ldvr);',
     'LAPACKE_dgeev(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)', False),
    ('mgtui', 'const void *mg_params(void);', '(mg_params() != 0)', True),
    ('mgrender', 'int mg_scene_load(const char *p, const void *s, int n, void *sc, void *d);',
     'mg_scene_load(0, 0, 0, 0, 0)', True),
]


# tests/check_layers.py over a copy of src/ with one probe file added:
# (the probe's path under src, its include line, must the check pass?)
LINES = [
    ('render/probe.c', '#include <private/beam_impl.h>', False),
    ('render/probe.c', '#include "private/beam_impl.h"', False),
    ('render/probe.c', '#include "../core/private/hot.h"', False),
    ('render/probe.c', '#include "../core/include/mg.h"', False),  # climbs out
    ('cli/probe.c', '#include <world_impl.h>', False),
    ('cli/probe.c', '#include "figure_impl.h"', False),
    ('cli/probe.c', '#include "mg_shaders.h"', False),
    ('tui/probe.c', '#include <cli.h>', False),
    ('core/probe.c', '#include "scene_io.h"', False),
    ('render/probe.c', '#include <mg.h>', True),
    ('render/probe.c', '#include <GL/gl.h>', True),  # not maglev's gl.h
    ('cli/probe.c', '#include <movie.h>', True),
]


def check_lines(tap, tmp):
    for n, (where, line, legit) in enumerate(LINES):
        what = 'check_layers.py %s src/%s: %s' % ('passes' if legit else 'refuses', where, line)
        copy = os.path.join(tmp, 'lines%d' % n, 'src')
        shutil.copytree(os.path.join(HERE, '..', 'src'), copy)
        with open(os.path.join(copy, where), 'w', encoding='utf-8') as f:
            f.write(line + '\n')
        run = subprocess.run([sys.executable, os.path.join(HERE, 'check_layers.py'), copy,
                              os.path.join(tmp, 'lines.stamp')],
                             capture_output=True, text=True, check=False)
        named = 'src/%s:1:' % where in run.stderr
        tap.ok(run.returncode == 0 if legit else (run.returncode == 1 and named), what, run.stderr)
        shutil.rmtree(os.path.dirname(copy))


class Tap:
    def __init__(self):
        self.n, self.failed = 0, 0

    def ok(self, good, what, why=''):
        self.n += 1
        self.failed += not good
        print('%s %d - %s' % ('ok' if good else 'not ok', self.n, what))
        for line in ('' if good else why).strip().splitlines()[:6]:
            print('#   ' + line)

    def skip(self, what, why):
        self.n += 1
        print('ok %d - %s # SKIP %s' % (self.n, what, why))


def compile_probe(target, text, build, tmp, n):
    """(returncode, stderr, object) of the probe compiled as TARGET's sources are."""
    src = [s for s in target['target_sources'] if s.get('language') == 'c'][0]
    path = os.path.join(tmp, 'probe%d.c' % n)
    obj = path[:-2] + '.o'
    with open(path, 'w', encoding='utf-8') as f:
        f.write(text)
    cmd = src['compiler'] + [p for p in src['parameters'] if p not in ('-MD', '-MQ')]
    run = subprocess.run(cmd + ['-c', path, '-o', obj], cwd=build, capture_output=True, text=True,
                         check=False)
    return run.returncode, run.stderr, obj


def symbol_args(targets, extra):
    """check_symbols.py's LAYER FILE pairs: the build's libraries, the cli's
    object folders, the probe's object added to its layer."""
    args = []
    for name, t in sorted(targets.items()):
        layer = LAYER[name]
        path = t['filename'][0]
        args += [layer, path + '.p' if layer == 'cli' else path]
    return args + list(extra)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    build, system = argv[1], argv[2]
    with open(os.path.join(build, 'meson-info', 'intro-targets.json'), encoding='utf-8') as f:
        targets = {t['name']: t for t in json.load(f) if t['name'] in LAYER}
    tap = Tap()
    print('1..%d' % (len(LINES) + len(INCLUDES) + len(CALLS) + 1))
    with tempfile.TemporaryDirectory() as tmp:
        check_lines(tap, tmp)
        for n, (name, header, legit) in enumerate(INCLUDES):
            what = '%s (%s) %s #include %s' % (LAYER[name], name, 'may' if legit else 'may not',
                                                header)
            need = NEEDS.get(header, name) if legit else name
            if name not in targets or need not in targets:
                tap.skip(what, '%s not built' % (name if name not in targets else need))
                continue
            rc, err, _ = compile_probe(targets[name], '#include %s\nint mg_probe_unused;\n' % header,
                                       build, tmp, n)
            if legit:
                tap.ok(rc == 0, what, err)
            else:
                unseen = 'No such file' in err or 'file not found' in err
                tap.ok(rc != 0 and unseen, what, err if not unseen else '')
        cc = [s for s in targets['mgcore']['target_sources'] if s.get('language') == 'c'][0]
        checker = [sys.executable, os.path.join(HERE, 'check_symbols.py'), '--cc'] + \
            cc['compiler'] + ['--', '--system', system]
        run = subprocess.run(checker + [os.path.join(tmp, 'stamp')] + symbol_args(targets, []),
                             capture_output=True, text=True, check=False)
        tap.ok(run.returncode == 0, 'the build itself: no call across the walls', run.stderr)
        for n, (name, decl, call, legit) in enumerate(CALLS, len(INCLUDES)):
            symbol = decl.split('(')[0].split()[-1].lstrip('*')
            what = '%s (%s) %s call %s' % (LAYER[name], name, 'may' if legit else 'may not', symbol)
            if name not in targets:
                tap.skip(what, '%s not built' % name)
                continue
            text = '%s\nint mg_probe(void);\nint mg_probe(void) { return %s; }\n' % (decl, call)
            rc, err, obj = compile_probe(targets[name], text, build, tmp, n)
            if rc != 0:
                tap.ok(False, what + ' (the probe did not compile)', err)
                continue
            run = subprocess.run(checker + [os.path.join(tmp, 'stamp')] +
                                 symbol_args(targets, [LAYER[name], obj]),
                                 capture_output=True, text=True, check=False)
            if legit:
                tap.ok(run.returncode == 0, what, run.stderr)
            else:
                tap.ok(run.returncode == 1 and symbol in run.stderr, what, run.stderr)
    return 1 if tap.failed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))

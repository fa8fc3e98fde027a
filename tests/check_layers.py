#!/usr/bin/env python3
"""The walls between the layers, checked at every build (meson.build).

    core -> scene -> render -> cli
                  \\-> tui ----/
    figure (cairo, no maglev header) -> cli

A file may include the headers of its own layer and of the layers below it,
never above or beside: the core nothing but the core, the explorer (tui) never
the command line, the renderer never tui or cli, the figures (src/figure)
nothing of maglev's, only cairo; the core's private headers
(src/LAYER/private/) only that layer; and no include climbs out of its folder
("../").  Prints every violation, "FILE:LINE: includes HEADER (LAYER) ...",
and exits 1, which fails the build; else writes the stamp file.

usage: check_layers.py SRC_DIR STAMP
"""
import os
import re
import sys

# what each layer may include, besides the C library
ALLOWED = {
    'core': {'core'},
    'scene': {'core', 'scene'},
    'render': {'core', 'scene', 'render'},
    'tui': {'core', 'scene', 'tui'},
    'figure': {'figure'},
    'cli': {'core', 'scene', 'render', 'figure', 'cli', 'tui'},
}
# headers of a layer the command line may not reach into: only the public ones
PUBLIC = {'tui': {'tui.h'}}
GENERATED = {'mg_shaders.h': 'render'}
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    src, stamp = argv[1], argv[2]
    where = dict(GENERATED)  # header name -> layer
    private = {}  # header name -> the layer it is private to
    files = []
    for layer in ALLOWED:
        for root, _, names in os.walk(os.path.join(src, layer)):
            for name in names:
                path = os.path.join(root, name)
                if name.endswith('.h') or name.endswith('.def'):
                    where[name] = layer
                    if os.sep + 'private' in root:
                        private[name] = layer
                if name.endswith(('.c', '.h')):
                    files.append((layer, path))
    bad = []
    for layer, path in sorted(files):
        with open(path, encoding='utf-8') as f:
            for n, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                header = m.group(1)
                name = os.path.basename(header)
                rel = os.path.relpath(path, os.path.dirname(src))
                if '..' in header.split('/'):
                    bad.append('%s:%d: includes "%s": no include climbs out of its folder'
                               % (rel, n, header))
                    continue
                to = where.get(name)
                if to is None:
                    continue  # a header of a library outside src (inih, ncurses, ...)
                if to not in ALLOWED[layer]:
                    bad.append('%s:%d: includes %s (%s): the %s layer may include only %s'
                               % (rel, n, name, to, layer, ', '.join(sorted(ALLOWED[layer]))))
                elif name in private and layer != private[name]:
                    bad.append('%s:%d: includes %s, private to the %s layer'
                               % (rel, n, name, private[name]))
                elif to != layer and to in PUBLIC and name not in PUBLIC[to]:
                    bad.append('%s:%d: includes %s, inside the %s layer (its public header: %s)'
                               % (rel, n, name, to, ', '.join(sorted(PUBLIC[to]))))
    for b in bad:
        sys.stderr.write(b + '\n')
    if bad:
        sys.stderr.write('check_layers: %d include(s) break the walls (tests/check_layers.py)\n'
                         % len(bad))
        return 1
    with open(stamp, 'w', encoding='utf-8') as f:
        f.write('%d files, walls hold\n' % len(files))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))

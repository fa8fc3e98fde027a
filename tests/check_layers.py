#!/usr/bin/env python3
"""The walls between the layers, checked at every build (meson.build).

    core -> scene -> render -> cli
                  \\-> tui ----/
    figure (cairo, no maglev header) -> cli

A file may include the headers of its own layer and the public headers of the
layers below it, never above or beside: the core nothing but the core, the
explorer (tui) never the command line, the renderer never tui or cli, the
figures (src/figure) nothing of maglev's, only cairo.  A layer's public
headers are those in src/LAYER/include/ (the one folder meson exports); every
other header of src/LAYER (its source folder, src/LAYER/private/, the
generated mg_shaders.h) is its own.  The command line (src/cli, with the
render and figure modules) exports nothing.

Both spellings are read, "x.h" and <x.h>.  An include is resolved the ways a
compiler could find it: a quoted one beside the including file, and either
one against every folder of src/ and the project root.  It breaks the walls
when every file it resolves to belongs to a layer the includer may not use,
or is private to another layer; and no include climbs out of its folder
("../").  Prints every violation, "FILE:LINE: includes HEADER ...", and exits
1, which fails the build; else writes the stamp file.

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
# headers generated into the build folder: name -> the layer they are private to
GENERATED = {'mg_shaders.h': 'render'}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')


def scan(src):
    """Every header of src: real path -> (layer, public); and the C files."""
    headers = {}
    files = []
    folders = [os.path.dirname(os.path.abspath(src))]  # the project root
    for layer in ALLOWED:
        top = os.path.join(src, layer)
        for root, _, names in os.walk(top):
            folders.append(os.path.abspath(root))
            public = os.path.relpath(root, top).split(os.sep)[0] == 'include'
            for name in names:
                path = os.path.join(root, name)
                if name.endswith(('.h', '.def')):
                    headers[os.path.realpath(path)] = (layer, public)
                if name.endswith(('.c', '.h')):
                    files.append((layer, path))
    return headers, sorted(files), folders


def resolve(header, quoted, path, folders, headers):
    """The headers of src an include can name: (real path, layer, public)."""
    bases = ([os.path.dirname(os.path.abspath(path))] if quoted else []) + folders
    found = []
    for base in bases:
        real = os.path.realpath(os.path.join(base, header))
        if real in headers and real not in [f[0] for f in found]:
            found.append((real,) + headers[real])
    name = os.path.basename(header)
    if not found and name in GENERATED:
        found.append((name, GENERATED[name], False))
    return found


def judge(layer, header, found, src):
    """None if one of the files the include can name is allowed, else why not."""
    why = None
    for real, to, public in found:
        shown = os.path.relpath(real, os.path.dirname(src)) if os.sep in real else 'generated'
        if to not in ALLOWED[layer]:
            why = 'includes %s (%s, the %s layer): the %s layer may include only %s' % (
                header, shown, to, layer, ', '.join(sorted(ALLOWED[layer])))
        elif to != layer and not public:
            why = 'includes %s (%s), private to the %s layer (its public headers: src/%s/include/)' % (
                header, shown, to, to)
        else:
            return None
    return why


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    src, stamp = argv[1], argv[2]
    headers, files, folders = scan(src)
    bad = []
    for layer, path in files:
        rel = os.path.relpath(path, os.path.dirname(src))
        with open(path, encoding='utf-8') as f:
            for n, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                quoted, header = m.group(1) == '"', m.group(2)
                found = resolve(header, quoted, path, folders, headers)
                why = judge(layer, header, found, src) if found else None
                if why is None and '..' in header.split('/'):
                    why = 'includes "%s": no include climbs out of its folder' % header
                if why is not None:
                    bad.append('%s:%d: %s' % (rel, n, why))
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

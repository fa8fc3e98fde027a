#!/usr/bin/env python3
"""The walls between the layers, checked on the built libraries (meson.build).

check_layers.py reads the includes; this reads what each layer's static
library calls (nm): a function may be declared by hand, without any header,
and still link.  Every symbol a layer leaves undefined must be defined by the
layer itself, by a layer it may use (check_layers.ALLOWED) or outside maglev;
one defined by a layer above or beside it (the command line's mg_cmd_*, the
explorer's, the renderer's) fails.  The core may call nothing outside the C
library, libm, pthread and FFTW (--system; LAPACKE it binds on first use,
src/core/lapack.c, so a direct call is refused), besides the names C
reserves for the compiler's own runtime ("__x", "_X": __muldc3, __asan_*).

The command line is an executable and three modules (render, figure, tui):
their own object files are the cli layer's.

usage: check_symbols.py [--cc CC ... --] [--system LIB,LIB,...] STAMP LAYER FILE...
  FILE is a static library, an object file or a folder of object files; a
  layer may be named more than once (the cli: the objects of the program and
  of its modules).  --system names the shared libraries the core
  may call (found with CC -print-file-name=NAME).  Exit 1 with one line per
  call across a wall, "LAYER calls SYMBOL, defined by LAYER".
"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_layers import ALLOWED  # noqa: E402  one table of who may use whom

RESERVED = re.compile(r'^(__|_[A-Z])')


def nm(paths, *flags):
    """(defined, undefined) global symbol names of objects or archives."""
    out = subprocess.run(['nm', '--format=posix', *flags, *paths], capture_output=True,
                         text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError('nm %s: %s' % (' '.join(paths), out.stderr.strip()))
    defined, undefined = set(), set()
    for line in out.stdout.splitlines():
        parts = line.split()
        if len(parts) < 2 or parts[0].endswith(':'):
            continue  # an archive member's name
        name, kind = parts[0].split('@')[0], parts[1]
        if kind == 'U':
            undefined.add(name)
        elif kind in 'wv':
            continue  # weak references
        elif RESERVED.match(name):
            continue  # the compiler's and the linker's own
        elif kind.isupper() or kind == 'i':
            defined.add(name)
    return defined, undefined


def objects(paths):
    """The files to read: a folder stands for the object files in it."""
    out = []
    for p in paths:
        if os.path.isdir(p):
            found = sorted(os.path.join(p, n) for n in os.listdir(p) if n.endswith('.o'))
            if not found:
                raise RuntimeError('%s: no object files (meson\'s layout changed?)' % p)
            out += found
        elif os.path.exists(p):
            out.append(p)
        else:
            raise RuntimeError('%s: no such file' % p)
    return out


def system_symbols(cc, libs):
    """What the named shared libraries export, and the ones not found."""
    have, missing = set(), []
    for lib in libs:
        out = subprocess.run(cc + ['-print-file-name=' + lib], capture_output=True, text=True,
                             check=False)
        path = out.stdout.strip()
        if out.returncode != 0 or not os.path.isabs(path) or not os.path.exists(path):
            missing.append(lib)
            continue
        have |= nm([path], '-D', '--defined-only')[0]
    return have, missing


def parse(argv):
    cc, system, rest = ['cc'], [], []
    i = 1
    while i < len(argv):
        if argv[i] == '--cc':
            cc, i = [], i + 1
            while i < len(argv) and argv[i] != '--':
                cc.append(argv[i])
                i += 1
        elif argv[i] == '--system':
            system = [s for s in argv[i + 1].split(',') if s]
            i += 1
        else:
            rest.append(argv[i])
        i += 1
    return cc, system, rest


def main(argv):
    cc, system, rest = parse(argv)
    if len(rest) < 3 or len(rest) % 2 != 1:
        sys.stderr.write(__doc__)
        return 2
    stamp = rest[0]
    files = {}
    for layer, path in zip(rest[1::2], rest[2::2]):
        if layer not in ALLOWED:
            sys.stderr.write('check_symbols: no layer %s\n' % layer)
            return 2
        files.setdefault(layer, []).append(path)
    defined, undefined = {}, {}
    for layer, paths in files.items():
        d, u = nm(objects(paths))
        defined[layer], undefined[layer] = d, u - d
    owner = {}
    for layer, names in defined.items():
        for name in names:
            owner.setdefault(name, set()).add(layer)
    bad = []
    for layer in sorted(undefined):
        if layer == 'cli':
            continue
        for name in sorted(undefined[layer]):
            for to in sorted(owner.get(name, ())):
                if to != layer and to not in ALLOWED[layer]:
                    bad.append('%s calls %s, defined by %s: the %s layer may use only %s'
                               % (layer, name, to, layer, ', '.join(sorted(ALLOWED[layer]))))
    notes = []
    if 'core' in undefined and system:
        have, missing = system_symbols(cc, system)
        if missing:
            notes.append('core outside maglev: skipped, not found: %s' % ', '.join(missing))
        else:
            for name in sorted(undefined['core']):
                if name not in have and not RESERVED.match(name) and name not in owner:
                    bad.append('core calls %s, which is in none of %s' % (name, ', '.join(system)))
            notes.append('core outside maglev: only %s' % ', '.join(system))
    for n in notes:
        if 'skipped' in n:
            sys.stderr.write('check_symbols: %s\n' % n)
    for b in bad:
        sys.stderr.write(b + '\n')
    if bad:
        sys.stderr.write('check_symbols: %d call(s) across the walls (tests/check_symbols.py)\n'
                         % len(bad))
        return 1
    with open(stamp, 'w', encoding='utf-8') as f:
        f.write('layers %s: no call across the walls\n' % ', '.join(sorted(files)))
        for n in notes:
            f.write(n + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))

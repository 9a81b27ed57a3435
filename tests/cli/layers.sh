#!/usr/bin/env bash
# layers.sh - the source layers of doc/architecture.md hold: no file of a
# layer (src/<layer>/*.c, *.h, and the public header of a module, which
# belongs to the layer of its .c) includes a header of a layer above it.
# Order (checked: tests/cli/layers.sh): base < law < geom < solve < protocol < app < study < cli.
# usage: bash layers.sh [ignored arguments of the CLI test harness]
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
python3 - "$ROOT" <<'PY'
import os,re,sys
root=sys.argv[1]
order=['base','law','geom','solve','protocol','app','study','cli']
rank={l:i for i,l in enumerate(order)}
layer_of={}
for l in order:
    for f in os.listdir(f'{root}/src/{l}'):
        if f.endswith('.c') or f.endswith('.h'):
            layer_of[('src',l,f)]=l
            if f.endswith('.c'): layer_of[('pub',f[:-2]+'.h')]=l
extra={'solver.h':'solve','sweep.h':'study','case.h':'protocol','version.h':'base','path.h':'base','clock.h':'base','atomic_file.h':'base','status.h':'base'}
for h,l in extra.items(): layer_of[('pub',h)]=l
bad=0
def hdr_layer(inc):
    if inc.startswith('netfrac/'):
        return layer_of.get(('pub',inc[8:]))
    m=re.match(r'(\w+)/(\w+\.h)$',inc)
    if m: return m.group(1)
    return None
files=[]
for l in order:
    for f in os.listdir(f'{root}/src/{l}'):
        files.append((f'{root}/src/{l}/{f}',l))
for f in os.listdir(f'{root}/include/netfrac'):
    l=layer_of.get(('pub',f))
    if l is None: print('no layer for public header',f); bad+=1; continue
    files.append((f'{root}/include/netfrac/{f}',l))
for path,l in files:
    for inc in re.findall(r'#include "([^"]+)"', open(path).read()):
        hl=hdr_layer(inc)
        if hl is None: continue  # same-folder private header
        if rank[hl]>rank[l]:
            print(f'{os.path.relpath(path,root)} ({l}) includes {inc} ({hl})'); bad+=1
print(bad, "violations")
sys.exit(1 if bad else 0)
PY

#!/usr/bin/env python3
"""MuJoCo .msh (int32 nv, nn, nt, nf; float32 v[3nv], n[3nn], t[2nt]; int32 f[3nf]) -> OBJ + MTL.
Usage: msh_to_obj.py IN.msh TEXTURE.png OUT.obj
MuJoCo counts a texture coordinate's v from the image's top, OBJ (and rrbench's renderer) from
its bottom: v is written as 1 - v. FLIP_V=0 writes v as stored (docs/results.md, real meshes)."""
import os, struct, sys
src, texture, out = sys.argv[1:4]
b = open(src, 'rb').read()
nv, nn, nt, nf = struct.unpack('4i', b[:16])
o = 16
v = struct.unpack('%df' % (3 * nv), b[o:o + 12 * nv]); o += 12 * nv
n = struct.unpack('%df' % (3 * nn), b[o:o + 12 * nn]); o += 12 * nn
t = struct.unpack('%df' % (2 * nt), b[o:o + 8 * nt]); o += 8 * nt
f = struct.unpack('%di' % (3 * nf), b[o:o + 12 * nf]); o += 12 * nf
assert o == len(b) and nt == nv
base = os.path.splitext(os.path.basename(out))[0]
with open(os.path.join(os.path.dirname(out), base + '.mtl'), 'w') as m:
    m.write('newmtl material_0\nKd 1 1 1\nmap_Kd %s \n' % os.path.basename(texture))  # trailing space as YCB's
with open(out, 'w') as w:
    w.write('mtllib %s.mtl\nusemtl material_0\n' % base)
    for i in range(nv): w.write('v %.6f %.6f %.6f\n' % v[3 * i:3 * i + 3])
    flip = os.environ.get('FLIP_V', '1') != '0'
    for i in range(nt): w.write('vt %.6f %.6f\n' % (t[2 * i], 1 - t[2 * i + 1] if flip else t[2 * i + 1]))
    for i in range(nf):
        a, bb, c = (x + 1 for x in f[3 * i:3 * i + 3])
        w.write('f %d/%d %d/%d %d/%d\n' % (a, a, bb, bb, c, c))

#!/usr/bin/env python3
"""Times Mesa's llvmpipe on woven's bench scene: the measurement that issue 6's targets rest on,
taken on the machine woven is measured on.

The issue's targets are a third of llvmpipe's frame times on "a machine of this kind",
measured elsewhere. This renders the same scene (the bench scene's two meshes, camera, two
lights, 1280x720, depth test LESS, no culling, no anti-aliasing, an sRGB framebuffer like
woven's 8-bit sRGB output) in the four modes of Table 1, written in GLSL from the paper's
equations and the spec's decisions, as woven's reference model (`src/fabric/model.rs`) reads
them, and prints the median frame time over runs of frames, as the issue measured llvmpipe:

    python3 benches/llvmpipe/llvmpipe.py [--frames 100] [--runs 3] [--threads 2] [--sittings N]
                                         [--one-light]

`--one-light` renders the bench scene with its point light alone, as the issue's scene has one
(meshes/bench-one-light.toml, which woven's side of `--sittings` then benches).

With `--sittings N` it alternates with `woven bench --rounds FRAMES --threads THREADS` N times
(which goes first alternating), and prints each sitting's ratio of llvmpipe's frame time to
woven's mean frame time by mode, with their median: on a noisy machine, ratios measured side
by side are the figure to trust.

It needs Debian's Mesa (libegl-mesa0, libgl1-mesa-dri; bookworm-backports has a newer one)
and PyPI's moderngl and numpy (pillow for `--png`); the meshes come from `woven mesh`, built
with `cargo build --release`. The shaders compute what
woven computes per pixel, not its bits: a cost comparison, not a reference. Not run by CI.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
WOVEN = os.path.join(ROOT, "target", "release", "woven")

# meshes/bench.toml
WIDTH, HEIGHT = 1280, 720
EYE = np.array([1.9, 1.25, 2.5])
TARGET = np.array([0.0, -0.05, 0.0])
FOV_Y, NEAR, FAR = 40.0, 0.1, 50.0
BACKGROUND = (0.02, 0.02, 0.025)
AMBIENT = (0.03, 0.03, 0.035)


def load_obj(path):
    """Positions, UVs and (where the file has them) normals, one per vertex (woven's meshes
    index all three alike), and the triangles."""
    v, vt, vn, f = [], [], [], []
    with open(path) as fh:
        for line in fh:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                v.append([float(x) for x in p[1:4]])
            elif p[0] == "vt":
                vt.append([float(x) for x in p[1:3]])
            elif p[0] == "vn":
                vn.append([float(x) for x in p[1:4]])
            elif p[0] == "f":
                f.append([int(x.split("/")[0]) - 1 for x in p[1:4]])
    v, vt, f = np.array(v, "f4"), np.array(vt, "f4"), np.array(f, "i4")
    if vn:
        n = np.array(vn, "f4")
    else:
        # Area-weighted vertex normals, as woven gives a mesh without them.
        a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
        fn = np.cross(b - a, c - a)
        n = np.zeros_like(v)
        for k in range(3):
            np.add.at(n, f[:, k], fn)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-20)
    # Per-vertex tangents from the UV gradients, with a handedness (woven uses MikkTSpace: the
    # same per-pixel cost).
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    ta, tb, tc = vt[f[:, 0]], vt[f[:, 1]], vt[f[:, 2]]
    e1, e2 = b - a, c - a
    d1, d2 = tb - ta, tc - ta
    r = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    r = np.where(np.abs(r) > 1e-20, 1.0 / np.where(r == 0, 1, r), 0.0)[:, None]
    sdir = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * r
    tdir = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * r
    t = np.zeros_like(v)
    bt = np.zeros_like(v)
    for k in range(3):
        np.add.at(t, f[:, k], sdir)
        np.add.at(bt, f[:, k], tdir)
    t = t - n * np.sum(n * t, axis=1, keepdims=True)
    t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-20)
    w = np.where(np.sum(np.cross(n, t) * bt, axis=1) < 0, -1.0, 1.0).astype("f4")
    data = np.hstack([v, n, t, w[:, None], vt]).astype("f4")
    return data, f


def camera():
    f = TARGET - EYE
    f /= np.linalg.norm(f)
    s = np.cross(f, [0.0, 1.0, 0.0])
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    view = np.identity(4)
    view[0, :3], view[1, :3], view[2, :3] = s, u, -f
    view[:3, 3] = -view[:3, :3] @ EYE
    t = 1.0 / np.tan(np.radians(FOV_Y) / 2)
    proj = np.zeros((4, 4))
    proj[0, 0], proj[1, 1] = t * HEIGHT / WIDTH, t
    proj[2, 2], proj[2, 3] = (FAR + NEAR) / (NEAR - FAR), 2 * FAR * NEAR / (NEAR - FAR)
    proj[3, 2] = -1.0
    return (proj @ view).astype("f4")


COMMON = """
#version 450
const float PI = 3.14159265358979;
uniform vec3 eye;
uniform vec3 ambient;
uniform vec3 light_v[NLIGHTS];      // point: position; directional: the unit direction to it
uniform vec3 light_e[NLIGHTS];      // radiance
uniform bool light_point[NLIGHTS];

void incident(int l, vec3 p, out vec3 dir, out vec3 e) {
    if (light_point[l]) {
        vec3 d = light_v[l] - p;
        float r2 = max(dot(d, d), 1e-12);
        dir = d / sqrt(r2);
        e = light_e[l] / r2;
    } else {
        dir = light_v[l];
        e = light_e[l];
    }
}
"""

BLINN = """
uniform vec3 albedo;
uniform vec3 specular;
uniform float shininess;

vec3 blinn_phong(vec3 p, vec3 n, vec3 v) {
    vec3 c = ambient * albedo;
    for (int l = 0; l < NLIGHTS; l++) {
        vec3 ld, e;
        incident(l, p, ld, e);
        float ndl = dot(n, ld);
        if (ndl > 0.0) {
            vec3 h = normalize(ld + v);
            c += e * (albedo * ndl + specular * pow(max(dot(n, h), 0.0), shininess));
        }
    }
    return c;
}
"""

VERTEX_PLAIN = """
uniform mat4 view_proj;
in vec3 in_pos; in vec3 in_nrm; in vec4 in_tan; in vec2 in_uv;
out vec3 pos; out vec3 nrm; out vec4 tan4; out vec2 uv;
void main() {
    pos = in_pos; nrm = in_nrm; tan4 = in_tan; uv = in_uv;
    gl_Position = view_proj * vec4(in_pos, 1.0);
}
"""

GOURAUD_VS = COMMON + BLINN + """
uniform mat4 view_proj;
in vec3 in_pos; in vec3 in_nrm; in vec4 in_tan; in vec2 in_uv;
out vec3 front; out vec3 back;
void main() {
    vec3 v = normalize(eye - in_pos);
    front = blinn_phong(in_pos, in_nrm, v);
    back = blinn_phong(in_pos, -in_nrm, v);
    gl_Position = view_proj * vec4(in_pos, 1.0);
}
"""

GOURAUD_FS = """
#version 450
in vec3 front; in vec3 back;
out vec4 color;
void main() { color = vec4(gl_FrontFacing ? front : back, 1.0); }
"""

PHONG_FS = COMMON + BLINN + """
in vec3 pos; in vec3 nrm; in vec4 tan4; in vec2 uv;
out vec4 color;
void main() {
    vec3 n = normalize(nrm);
    if (!gl_FrontFacing) n = -n;
    color = vec4(blinn_phong(pos, n, normalize(eye - pos)), 1.0);
}
"""

# The fabric model of src/fabric/model.rs (woven's reference), per pixel: the weave lookup,
# the band of the footprint filter, eq. 3's deformation with its clamp, the widened lobes, the
# occlusion of Fig. 6, the thread noise with slubs, and per light the AS BRDF with eq. 1's
# anisotropic MDF at eq. 4's preimage of h, mixed with the area-averaged far field.
FABRIC_FS = COMMON + """
#define FULL %(full)d
uniform float ends, picks, w_warp, w_weft;
uniform float lex, ley;           // the weft's lobe; the warp's is turned
uniform float c_y0, c_f0, n_s, s_f;
uniform float noise_amp, slub, slub_freq;
uniform uint seed;
uniform vec3 warp_color, weft_color, gap_albedo;
uniform float r_s;
uniform vec3 fractions;
in vec3 pos; in vec3 nrm; in vec4 tan4; in vec2 uv;
out vec4 color;

float fade(float x, float lo, float hi) {
    float t = clamp((x - lo) / (hi - lo), 0.0, 1.0);
    return 1.0 - t * t * (3.0 - 2.0 * t);
}
float widen(float e, float v) { return max(1.0 / (1.0 / (e + 2.0) + v) - 2.0, 1e-3); }
float mean_abs(float a, float b) {
    float r2 = a * a + b * b;
    return r2 == 0.0 ? 0.0 : 0.5 * sqrt(r2) * (1.0 + 0.0822 * 2.0 * a * b / r2);
}
float pow5(float x) { float x2 = x * x; return x2 * x2 * x; }
uint hash(uint x) {
    x ^= x >> 16; x *= 0x85ebca6bu; x ^= x >> 13; x *= 0xc2b2ae35u; x ^= x >> 16;
    return x;
}
float uniform01(bool warp, uint index, uint extra) {
    uint key = hash(seed ^ (uint(warp) << 31) ^ (hash(extra) * 0x9e3779b9u));
    return float(hash(index ^ key) >> 8) * (1.0 / 16777216.0);
}

// AS BRDF with the MDF of lobe (ex, ey) at the preimage of h under deformation d (eq. 4).
vec3 yarn_brdf(vec3 col, float ex, float ey, vec2 d, float ao, vec3 k1, vec3 k2) {
    if (k1.z <= 0.0 || k2.z <= 0.0) return vec3(0.0);
    vec3 h = normalize(k1 + k2);
    float kh = max(dot(k1, h), 1e-8);
    vec2 hp = h.xy;
    if (d != vec2(0.0)) {
        vec2 w = hp - d;
        float ww = dot(w, w);
        float dw = dot(d, w);
        float c = 1.0 - dot(d, d);
        float s = ww > 0.0 ? ww / (-dw + sqrt(dw * dw + ww * c)) : 0.0;
        hp = hp - (1.0 - s) * d;
    }
    float hz = sqrt(max(1.0 - dot(hp, hp), 0.0));
    float r2 = dot(hp, hp);
    float e = r2 > 0.0 ? (ex * hp.x * hp.x + ey * hp.y * hp.y) / r2 : ex;
    float D = sqrt((ex + 1.0) * (ey + 1.0)) / (2.0 * PI) * pow(max(hz, 1e-8), e);
    float fresnel = r_s + (1.0 - r_s) * pow5(1.0 - kh);
    float spec = D * fresnel / (4.0 * kh * max(k1.z, k2.z));
    float diffuse = 28.0 / (23.0 * PI) * (1.0 - r_s) * (1.0 - pow5(1.0 - 0.5 * k1.z))
        * (1.0 - pow5(1.0 - 0.5 * k2.z));
    return (col * diffuse + vec3(spec)) * ao;
}

void main() {
    vec3 geo = normalize(nrm);
    vec3 n = gl_FrontFacing ? geo : -geo;
    vec3 t = normalize(tan4.xyz - geo * dot(geo, tan4.xyz));
    vec3 b = cross(geo, t) * (tan4.w < 0.0 ? -1.0 : 1.0);
    mat3 to_local = transpose(mat3(t, b, n));
    vec3 k2 = to_local * normalize(eye - pos);

    vec2 dx = dFdx(uv), dy = dFdy(uv);
    float cells = sqrt(max(dot(dx * vec2(ends, picks), dx * vec2(ends, picks)),
                           dot(dy * vec2(ends, picks), dy * vec2(ends, picks))));

    // weave::classify, plain weave
    float U = uv.x * ends, V = uv.y * picks;
    float fi = floor(U), fj = floor(V);
    float su = (2.0 * (U - fi) - 1.0) / w_warp;
    float sv = (2.0 * (V - fj) - 1.0) / w_weft;
    uint end = uint(int(fi)), pick = uint(int(fj));
    bool warp_top = ((end + pick) & 1u) == 0u;
    bool on_warp = abs(su) <= 1.0, on_weft = abs(sv) <= 1.0;
    bool warp = on_warp && (warp_top || !on_weft);
    bool gap = !(warp || on_weft);

    // filter::Band
    float twist = fade(cells * max(n_s, 1.0), 0.25, 0.5);
    float curv = fade(cells, 0.25, 0.5);
    float mix_w = 1.0 - fade(cells, 0.35, 0.7);

    float ex = warp ? ley : lex, ey = warp ? lex : ley;
    vec3 col = gap ? gap_albedo : (warp ? warp_color : weft_color);
    vec2 d = vec2(0.0);
    float ao = 1.0;
#if FULL
    // deform::deformation, faded by the band, then the clamp
    float cy = c_y0 * curv, cf = c_f0 * twist;
    float x = n_s * (warp ? V - s_f * su : U - s_f * sv);
    float tw = cf * (2.0 * (x - floor(x)) - 1.0);
    d = warp ? vec2(cy * su, tw) : vec2(tw, cy * sv);
    float len = length(d);
    if (len > 0.99) { d *= 0.99 / len; len = length(d); }
    // filter::widen_lobe with the variance the fading removed; Fig. 6's occlusion
    float vt = (c_f0 * c_f0 - cf * cf) / 3.0, vc = (c_y0 * c_y0 - cy * cy) / 3.0;
    if (!gap) {
        ex = widen(ex, warp ? vc : vt);
        ey = widen(ey, warp ? vt : vc);
        ao = max(max(1.0 - len, 0.0) - (mean_abs(c_f0, c_y0) - mean_abs(cf, cy)), 0.0);
    } else {
        d = vec2(0.0);
    }
    // noise::factor with slubs, faded with the band
    uint index = warp ? end : pick;
    float f = 1.0 + noise_amp * (uniform01(warp, index, 0u) - 0.5);
    float along = (warp ? V : U) * slub_freq;
    float k = floor(along);
    float s = along - k;
    s = s * s * (3.0 - 2.0 * s);
    float ua = uniform01(warp, index, uint(int(k)) + 1u);
    float ub = uniform01(warp, index, uint(int(k)) + 2u);
    f *= 1.0 + slub * (ua + (ub - ua) * s - 0.5);
    if (!gap) col *= 1.0 + (f - 1.0) * (1.0 - mix_w);
#endif

    vec3 c = ambient * col * ao;
    for (int l = 0; l < NLIGHTS; l++) {
        vec3 ld, e;
        incident(l, pos, ld, e);
        vec3 k1 = to_local * ld;
        if (k1.z <= 0.0) continue;
        vec3 fr = gap ? ((k2.z > 0.0) ? col / PI : vec3(0.0)) : yarn_brdf(col, ex, ey, d, ao, k1, k2);
        if (mix_w > 0.0) {
#if FULL
            float fvt = c_f0 * c_f0 / 3.0, fvc = c_y0 * c_y0 / 3.0;
            float fao = max(1.0 - mean_abs(c_f0, c_y0), 0.0);
#else
            float fvt = 0.0, fvc = 0.0, fao = 1.0;
#endif
            vec3 far = yarn_brdf(warp_color, widen(ley, fvc), widen(lex, fvt), vec2(0.0), fao, k1, k2) * fractions.x
                + yarn_brdf(weft_color, widen(lex, fvt), widen(ley, fvc), vec2(0.0), fao, k1, k2) * fractions.y
                + ((k2.z > 0.0) ? gap_albedo / PI : vec3(0.0)) * fractions.z;
            fr = fr * (1.0 - mix_w) + far * mix_w;
        }
        c += fr * e * k1.z;
    }
    color = vec4(c, 1.0);
}
"""


MODES = ["gouraud", "phong", "aniso", "fabric"]

# The bench scene's material and fabric (meshes/bench.toml, with src/fabric/params.rs's defaults
# for what it leaves out).
UNIFORMS = {
    "albedo": (0.30, 0.035, 0.04),
    "specular": (0.3, 0.3, 0.3),
    "shininess": 28.0,
    "ends": 60.0, "picks": 60.0, "w_warp": 1.0, "w_weft": 1.0,
    "lex": 100.0, "ley": 0.1, "c_y0": 0.5, "c_f0": 0.75, "n_s": 4.0, "s_f": 0.5,
    "noise_amp": 0.35, "slub": 0.3, "slub_freq": 0.5, "seed": 1,
    "warp_color": (0.12, 0.018, 0.024), "weft_color": (0.10, 0.015, 0.02),
    "gap_albedo": (0.01, 0.01, 0.01), "r_s": 0.04, "fractions": (0.5, 0.5, 0.0),
}


def scene_path(args):
    """The scene file woven benches: meshes/bench.toml, or with `--one-light`
    meshes/bench-one-light.toml (the same scene with its point light alone)."""
    return os.path.join(ROOT, "meshes", "bench-one-light.toml" if args.one_light else "bench.toml")


def lights(args):
    """The scene file's lights, read from it so that llvmpipe draws what woven draws:
    (is_point, position or direction travelled, colour * intensity)."""
    import tomllib

    with open(scene_path(args), "rb") as fh:
        scene = tomllib.load(fh)["lights"]
    return [
        (
            l["kind"] == "point",
            tuple(l["position"] if l["kind"] == "point" else l["direction"]),
            tuple(l["intensity"] * c for c in l["color"]),
        )
        for l in scene
    ]


def uniform_array(values):
    """A uniform array's value for moderngl, which takes an array of one as its one element."""
    return values[0] if len(values) == 1 else values


def render_times(args, meshes, png=None):
    """llvmpipe's median frame time (ms) by mode over `args.runs` runs of `args.frames`."""
    import moderngl

    ctx = moderngl.create_standalone_context(backend="egl")
    # An 8-bit sRGB target with the encode on, as woven's images are 8-bit sRGB.
    GL_SRGB8_ALPHA8, GL_FRAMEBUFFER_SRGB = 0x8C43, 0x8DB9
    target = ctx.texture((WIDTH, HEIGHT), 4, dtype="f1", internal_format=GL_SRGB8_ALPHA8)
    fbo = ctx.framebuffer(color_attachments=[target], depth_attachment=ctx.depth_renderbuffer((WIDTH, HEIGHT)))
    ctx.enable_direct(GL_FRAMEBUFFER_SRGB)
    fbo.use()
    ctx.enable(moderngl.DEPTH_TEST)
    ctx.depth_func = "<"
    ctx.disable(moderngl.CULL_FACE)

    scene_lights = lights(args)

    def program(vs, fs):
        n = str(len(scene_lights))
        return ctx.program(vertex_shader=vs.replace("NLIGHTS", n), fragment_shader=fs.replace("NLIGHTS", n))

    programs = {
        "gouraud": program(GOURAUD_VS, GOURAUD_FS),
        "phong": program(COMMON + VERTEX_PLAIN, PHONG_FS),
        "aniso": program(COMMON + VERTEX_PLAIN, FABRIC_FS % {"full": 0}),
        "fabric": program(COMMON + VERTEX_PLAIN, FABRIC_FS % {"full": 1}),
    }
    values = dict(UNIFORMS, view_proj=tuple(camera().T.flatten()), eye=tuple(EYE), ambient=AMBIENT)
    light_v = [tuple(v if point else -np.array(v) / np.linalg.norm(v)) for point, v, _ in scene_lights]
    vaos = {}
    for name, prog in programs.items():
        for k, val in values.items():
            if k in prog:
                prog[k].value = val
        prog["light_v"].value = uniform_array(light_v)
        prog["light_e"].value = uniform_array([e for _, _, e in scene_lights])
        prog["light_point"].value = uniform_array([point for point, _, _ in scene_lights])
        vaos[name] = []
        for data, faces in meshes:
            vbo, ibo = ctx.buffer(data.tobytes()), ctx.buffer(faces.astype("i4").tobytes())
            fmt = [(vbo, "3f 3f 4f 2f", "in_pos", "in_nrm", "in_tan", "in_uv")]
            # skip_errors: Gouraud's fragments read no tangent or UV.
            vaos[name].append(ctx.vertex_array(prog, fmt, index_buffer=ibo, skip_errors=True))

    def frame(name):
        ctx.clear(*BACKGROUND, depth=1.0)
        for vao in vaos[name]:
            vao.render(moderngl.TRIANGLES)

    result = {}
    for name in programs:
        for _ in range(3):
            frame(name)
        ctx.finish()
        runs = []
        for _ in range(args.runs):
            t0 = time.perf_counter()
            for _ in range(args.frames):
                frame(name)
            ctx.finish()
            runs.append((time.perf_counter() - t0) * 1000 / args.frames)
        result[name] = (statistics.median(runs), runs)
        if png:
            from PIL import Image

            raw = fbo.read(components=3)
            Image.frombytes("RGB", (WIDTH, HEIGHT), raw).transpose(Image.FLIP_TOP_BOTTOM).save(f"{png}-{name}.png")
    renderer = ctx.info["GL_RENDERER"] + ", " + ctx.info["GL_VERSION"]
    ctx.release()
    return renderer, result


def woven_times(args):
    """woven's mean frame time (ms) by mode, `woven bench --rounds FRAMES --threads THREADS`."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench.json")
        cmd = [WOVEN, "bench", scene_path(args), "--rounds", str(args.frames), "--threads", str(args.threads)]
        cmd += ["--json", out]
        subprocess.run(cmd, check=True, capture_output=True)
        with open(out) as fh:
            table = json.load(fh)["tables"][0]
    modes = [r["mode"] for r in table["rows"]]
    return {m: statistics.mean(r["ms"][modes.index(m)] for r in table["rounds"]) for m in MODES}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2, help="LP_NUM_THREADS, and woven's --threads")
    ap.add_argument("--sittings", type=int, default=0, help="alternate with woven bench this many times")
    ap.add_argument("--png", help="write each mode's last frame as PREFIX-MODE.png")
    ap.add_argument("--one-light", action="store_true", help="the point light alone (meshes/bench-one-light.toml)")
    args = ap.parse_args()
    if not os.access(WOVEN, os.X_OK):
        sys.exit(f"llvmpipe.py: {WOVEN} not found: run `cargo build --release` first")
    # llvmpipe reads its thread count when a context is made.
    os.environ["LP_NUM_THREADS"] = str(args.threads)
    with tempfile.TemporaryDirectory() as tmp:
        meshes = []
        for kind, res in (("drape", 128), ("sphere", 64)):
            path = os.path.join(tmp, kind + ".obj")
            subprocess.run([WOVEN, "mesh", kind, "--res", str(res), "-o", path], check=True, capture_output=True)
            meshes.append(load_obj(path))
    tris = sum(len(f) for _, f in meshes)

    if args.sittings == 0:
        renderer, result = render_times(args, meshes, args.png)
        print(f"{renderer}: LP_NUM_THREADS={args.threads}, {WIDTH}x{HEIGHT}, {tris} triangles, {len(lights(args))} light(s)")
        print(f"median over {args.runs} runs of {args.frames} frames (ms per frame):")
        for m in MODES:
            med, runs = result[m]
            print(f"  {m:8s} {med:7.2f}  (runs: {', '.join(f'{r:.2f}' for r in runs)})")
        g = result["gouraud"][0]
        print("ratios to gouraud: " + ", ".join(f"{m} {result[m][0] / g:.3f}" for m in MODES))
        return 0

    sittings = []
    for i in range(args.sittings):
        if i % 2 == 0:
            renderer, lp = render_times(args, meshes, args.png)
            wv = woven_times(args)
        else:
            wv = woven_times(args)
            renderer, lp = render_times(args, meshes, args.png)
        sittings.append(({m: lp[m][0] for m in MODES}, wv))
        line = ", ".join(f"{m} {lp[m][0]:.2f} / {wv[m]:.2f}" for m in MODES)
        print(f"sitting {i + 1}: llvmpipe / woven ms: {line}", flush=True)
    print(f"{renderer}: LP_NUM_THREADS={args.threads}; woven --threads {args.threads}; {WIDTH}x{HEIGHT}, {tris} triangles, {len(lights(args))} light(s)")
    print(f"{'mode':8s} {'llvmpipe ms':>11s} {'woven ms':>9s} {'llvmpipe / woven':>17s}  (each sitting's ratio)")
    for m in MODES:
        ratios = [lp[m] / wv[m] for lp, wv in sittings]
        lp_ms = statistics.median(lp[m] for lp, _ in sittings)
        wv_ms = statistics.median(wv[m] for _, wv in sittings)
        each = ", ".join(f"{r:.2f}" for r in ratios)
        print(f"{m:8s} {lp_ms:11.2f} {wv_ms:9.2f} {statistics.median(ratios):16.2f}x  ({each})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

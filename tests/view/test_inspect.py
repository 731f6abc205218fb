#!/usr/bin/env python3
"""The viewer's inspection tools under Xvfb (docs/viewer.md "Inspection").

usage: test_inspect.py ASEKIT SOURCE_DIR CORPUS_DIR OUT_DIR

Automated runs (--script, --state-json, --screenshot) and real input through
xdotool (a click on the mesh, typing in the node filter):
- framing: the animated box lands inside the uncovered viewport and fills it;
- picking: clicking tiny.x's projected head joint selects a head / neck bone,
  its left foot a leg bone; the count of filter matches equals the node names
  `asekit info --json` lists with that text;
- camera presets change the view (orbit angles and picture) and keep framing;
- the up axis: tiny_4anim.x with --up z, or key U, puts the head above the feet;
- loop match: the viewer's worst bones are those computed here from `asekit
  sample` local matrices at the clip's first and last frame;
- curves and loop-match panels against goldens (tests/golden/view_*.png,
  ASEKIT_UPDATE_GOLDEN=1 rewrites them: look at them before committing), plus
  property checks that need no golden.
Exits 77 (skipped) when xvfb-run or xdotool is missing; 1 then under CI=true.
"""
import json
import math
import os
import shutil
import subprocess
import sys

asekit, source, corpus, out = sys.argv[1:5]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from needs import require  # noqa: E402
from pngutil import crop, far_pixels, read_png, write_png  # noqa: E402

os.makedirs(out, exist_ok=True)
tiny = os.path.join(corpus, "directx-sdk", "Media", "Tiny", "tiny.x")
tiny4 = os.path.join(corpus, "directx-sdk", "Direct3D", "MultiAnimation", "tiny_4anim.x")
require(paths=[tiny, tiny4], tools=["xvfb-run", "xdotool"], hint="scripts/install-deps.sh")
xvfb = shutil.which("xvfb-run")
failures = []
W, H = 1280, 720


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def view(name, args, frames=6):
    png, state = os.path.join(out, name + ".png"), os.path.join(out, name + ".json")
    for p in (png, state):
        if os.path.exists(p):
            os.remove(p)
    cmd = [xvfb, "-a", "-s", "-screen 0 1600x1200x24", asekit, "view", *args, "--size", "%dx%d" % (W, H),
           "--screenshot", png, "--exit-after-frames", str(frames), "--state-json", state]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    if r.returncode != 0:
        print(r.stdout + r.stderr)
    st = json.load(open(state)) if os.path.exists(state) else None
    return st, (read_png(png) if os.path.exists(png) else None)


DRIVE = r'''
"$T_ASEKIT" view "$T_MODEL" $T_ARGS --size %dx%d --state-json "$T_STATE" & P=$!
WIN=$(xdotool search --sync --name "asekit view" | head -1)
# The title appears before the model is loaded and drawn; under load that takes a while.
sleep 4
eval "$T_ACTIONS"
xdotool key ctrl+q
for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
  kill -0 $P 2>/dev/null || break
  sleep 0.5
done
kill $P 2>/dev/null
wait $P
''' % (W, H)


def click(x, y):
    # Held for a while: ImGui 1.86 reads the button state once a frame, and a
    # busy machine draws few frames, so a quick click could fall between two.
    return ('xdotool mousemove --window "$WIN" %d %d; sleep 0.5; xdotool mousedown 1; sleep 0.4; '
            'xdotool mouseup 1; sleep 1\n' % (round(x), round(y)))


def drive(name, model, args, x=None, y=None, text="", actions=""):
    """Real input: a click at (x, y), maybe typed text (then a click on an empty
    part of the Scene panel, so the field lets keys go), or other xdotool
    `actions` (shell, $WIN = the window); then Ctrl+Q. Returns the state at exit."""
    state = os.path.join(out, name + ".json")
    if os.path.exists(state):
        os.remove(state)
    if x is not None:
        actions = click(x, y) + actions
    if text:
        actions += 'xdotool type --delay 150 "%s"; sleep 0.5\n' % text + click(150, H - 104)
    # (xvfb-run's own script uses names such as ARGS: keep ours apart)
    env = dict(os.environ, T_ASEKIT=asekit, T_MODEL=model, T_ARGS=" ".join(args), T_STATE=state, T_ACTIONS=actions)
    try:
        subprocess.run([xvfb, "-a", "-s", "-screen 0 1600x1200x24", "sh", "-c", DRIVE], env=env, capture_output=True,
                       text=True, timeout=120)
    except subprocess.TimeoutExpired:
        check(False, name + ": the driven viewer finished within 120 s")
    return json.load(open(state)) if os.path.exists(state) else None


def inside(box, rect, tol=1.0):
    return (box[0] >= rect[0] - tol and box[1] >= rect[1] - tol and box[2] <= rect[2] + tol and box[3] <= rect[3] + tol)


def fills(box, rect, share=0.85):
    return (box[2] - box[0]) >= share * (rect[2] - rect[0]) or (box[3] - box[1]) >= share * (rect[3] - rect[1])


# 1. Framing into the uncovered viewport (the Scene panel, timeline, stats line).
for name, args in (("frame_tiny", [tiny, "--frame", "10"]), ("frame_tiny4_up", [tiny4, "--up", "z", "--frame", "5"]),
                   ("frame_tiny_F", [tiny, "--frame", "10", "--script", "ctrl+3,F"])):
    st, _ = view(name, args)
    ok = st is not None and "model_box_on_screen" in st
    check(ok and inside(st["model_box_on_screen"], st["viewport"]),
          "%s: the framed box %s lies inside the viewport %s" % (name, st and st.get("model_box_on_screen"),
                                                                 st and st.get("viewport")))
    check(ok and fills(st["model_box_on_screen"], st["viewport"]), "%s: ...and fills it" % name)
    check(ok and st["viewport"][0] >= 329 and st["viewport"][1] > 40 and st["viewport"][3] <= H - 96,
          "%s: the viewport leaves the Scene panel, stats line and timeline out" % name)

# 2. Picking with the mouse (xdotool), and the node filter.
st, _ = view("pick_probe", [tiny, "--frame", "10"])
joints = st["joints_on_screen"] if st else {}
for joint, want in (("Bip01_Head", ("Head", "Neck")), ("Bip01_L_Foot", ("L_Foot", "L_Calf", "L_Toe"))):
    if joint not in joints:
        check(False, "pick: %s on screen" % joint)
        continue
    x, y, _ = joints[joint]
    sp = drive("pick_" + joint, tiny, ["--frame", "10"], x, y)
    got = sp.get("selected_name", "") if sp else ""
    check(any(w in got for w in want), "pick: a click on %s's joint at (%.0f, %.0f) selects %s" % (joint, x, y, got))
info = subprocess.run([asekit, "info", tiny, "--json"], capture_output=True, text=True, timeout=120)
names = [n["name"] for n in json.loads(info.stdout)["nodes"]]
fb = st["filter_box"] if st else [0, 0, 0, 0]
sf = drive("filter", tiny, ["--frame", "10"], (fb[0] + fb[2]) / 2, (fb[1] + fb[3]) / 2, "finger")
want = sum(1 for n in names if "finger" in n.lower())
check(sf is not None and sf["node_filter"] == "finger" and sf["filter_matches"] == want and want > 0,
      "filter: typing 'finger' lists the %d nodes info names (got %s)" % (want, sf and sf.get("filter_matches")))

# The Scene panel resizes by its right edge, and framing follows it.
sr = drive("resize", tiny, ["--frame", "10"], actions='xdotool mousemove --window "$WIN" 328 300; sleep 0.3; '
           'xdotool mousedown 1; sleep 0.3; xdotool mousemove --window "$WIN" 420 300; sleep 0.3; '
           'xdotool mousemove --window "$WIN" 500 300; sleep 0.3; xdotool mouseup 1; sleep 0.5; xdotool key f; sleep 0.8\n')
check(sr is not None and sr["scene_panel_width"] > 450 and sr["viewport"][0] > 450 and
      inside(sr["model_box_on_screen"], sr["viewport"]),
      "resize: the Scene panel is %s px wide after dragging its edge, and F frames right of it"
      % (sr and sr["scene_panel_width"]))

# Open another file with the dialog (O): it closes, and the new model is framed.
work = os.path.join(out, "browse")
os.makedirs(work, exist_ok=True)
shutil.copyfile(tiny, os.path.join(work, "a_tiny.x"))
shutil.copyfile(os.path.join(source, "samples", "desk_lamp.ase"), os.path.join(work, "b_lamp.ase"))
sb, _ = view("browse_probe", [os.path.join(work, "a_tiny.x"), "--script", "O"])
row = sb["browser_rows"].get("b_lamp.ase") if sb else None
if row:
    # Until the title names the new file: under load a click can fall between two
    # frames, and loading takes a while. A click that landed has closed the dialog,
    # so it is repeated only while the title still names the old file.
    rx, ry = (row[0] + row[2]) / 2, (row[1] + row[3]) / 2
    opened = ('for i in $(seq 1 40); do xdotool search --name "b_lamp.ase" >/dev/null 2>&1 && break; '
              'sleep 0.5; if [ $((i %% 8)) = 0 ]; then %s fi; done; sleep 1\n' % click(rx, ry).replace("\n", ";"))
    so = drive("browse", os.path.join(work, "a_tiny.x"), ["--script", "O"], actions=click(rx, ry) + opened)
    check(so is not None and so["file"].endswith("b_lamp.ase") and not so["browser_open"],
          "open dialog: clicking b_lamp.ase opens it and closes the dialog")
    check(so is not None and inside(so["model_box_on_screen"], so["viewport"]) and
          fills(so["model_box_on_screen"], so["viewport"]), "open dialog: the new model is framed in the viewport")
else:
    check(False, "open dialog: lists b_lamp.ase")

# 3. Camera presets: front / side / top / reset.
shots = {}
for key, yaw, pitch in (("ctrl+1", 0.0, 0.0), ("ctrl+3", math.pi / 2, 0.0), ("ctrl+7", 0.0, 1.55), ("ctrl+0", 0.6, 0.35)):
    sp, png = view("preset_" + key.replace("+", "_"), [tiny, "--frame", "10", "--script", key])
    o = sp["orbit"] if sp else {"yaw": -9, "pitch": -9}
    check(abs(o["yaw"] - yaw) < 1e-4 and abs(o["pitch"] - pitch) < 1e-4, "preset %s: yaw %.3f pitch %.3f" % (key, o["yaw"], o["pitch"]))
    check(sp is not None and inside(sp["model_box_on_screen"], sp["viewport"]), "preset %s: framed in the viewport" % key)
    shots[key] = png
box = (340, 70, 1270, 610)
for a, b in (("ctrl+1", "ctrl+3"), ("ctrl+3", "ctrl+7"), ("ctrl+1", "ctrl+7")):
    if shots.get(a) and shots.get(b):
        d = far_pixels(crop(shots[a], box), crop(shots[b], box), 24)
        check(d > 2000, "presets %s and %s show different views (%d pixels differ)" % (a, b, d))

# Turntable: the automated clock steps 1/60 s a frame, the orbit turns 0.6 rad/s.
stt, _ = view("turntable", [tiny, "--frame", "10", "--script", "T"], frames=61)
check(stt is not None and stt["turntable"] and abs(stt["orbit"]["yaw"] - (0.6 + 0.6 * 60 / 60)) < 0.05,
      "turntable: T turns the orbit by 0.6 rad in 60 frames (yaw %s)" % (stt and stt["orbit"]["yaw"]))


# The selected bone in the skeleton overlay: its joint and bones in cyan.
def cyan(png):
    w, h, ch, rows = png
    return sum(1 for y in range(h) for x in range(330, w)
               if rows[y][x * ch] < 90 and rows[y][x * ch + 1] > 200 and rows[y][x * ch + 2] > 220)


_, ps = view("skeleton_selected", [tiny, "--frame", "10", "--select", "Bip01_L_UpperArm", "--script", "B"])
_, pn = view("skeleton_plain", [tiny, "--frame", "10", "--script", "B"])
if ps and pn:
    check(cyan(ps) > 40 and cyan(pn) < 5, "skeleton: the selected bone is drawn in cyan (%d vs %d cyan pixels)"
          % (cyan(ps), cyan(pn)))

# 4. The up axis: tiny_4anim.x is stored Z-up.
for name, args in (("up_option", [tiny4, "--up", "z", "--script", "ctrl+1"]), ("up_key", [tiny4, "--script", "U,ctrl+1"])):
    su, _ = view(name, args + ["--frame", "0"])
    j = su["joints_on_screen"] if su else {}
    hy, fy = j.get("Bip01_Head", [0, 0])[1], j.get("Bip01_L_Foot", [0, 0])[1]
    tall = su["model_box_on_screen"][3] - su["model_box_on_screen"][1] if su else 1
    check(su is not None and su["up"] == "z" and fy - hy > 0.6 * tall,
          "%s: the head (y %.0f) is above the feet (y %.0f) on screen" % (name, hy, fy))
sl, _ = view("up_none", [tiny4, "--frame", "0", "--script", "ctrl+1"])
j = sl["joints_on_screen"] if sl else {}
check(sl is not None and abs(j["Bip01_L_Foot"][1] - j["Bip01_Head"][1]) < 0.3 * (sl["model_box_on_screen"][3] - sl["model_box_on_screen"][1]),
      "without --up tiny_4anim.x lies (head and feet at about one height)")


# 5. Loop match against `asekit sample` (clip Jog of tiny_4anim.x, 0..91 frames).
def locals_at(frame):
    r = subprocess.run([asekit, "sample", tiny4, "--axes", "gl", "--clip", "Jog", "--frame", str(frame), "--json"],
                       capture_output=True, text=True, timeout=120)
    return {n["name"]: n["local"] for n in json.loads(r.stdout)["nodes"]}


def rotation_angle(a, b):
    # Normalised 3x3 columns (no scale), relative rotation Rᵀ·R', angle from the trace.
    def cols(m):
        c = [m[i][:3] for i in range(3)]
        return [[v / math.sqrt(sum(x * x for x in col)) for v in col] for col in c]
    ca, cb = cols(a), cols(b)
    tr = sum(sum(ca[i][k] * cb[i][k] for k in range(3)) for i in range(3))
    return math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))


sj, pj = view("loop", [tiny4, "--clip", "Jog", "--frame", "10", "--script", "J"])
first, last = locals_at(0), locals_at(91)
ref = sorted(((rotation_angle(first[n], last[n]), n) for n in first), reverse=True)
got = sj["loop_worst"] if sj else []
check(len(got) >= 3 and [g["node"] for g in got[:3]] == [n for _, n in ref[:3]],
      "loop match: the worst three are %s (sample: %s)" % ([g["node"] for g in got[:3]], [n for _, n in ref[:3]]))
check(len(got) >= 3 and all(abs(g["rotation_deg"] - a) < 0.05 for g, (a, _) in zip(got[:3], ref[:3])),
      "loop match: their angles agree with sample's within 0.05 deg (%s vs %s)"
      % ([round(g["rotation_deg"], 3) for g in got[:3]], [round(a, 3) for a, _ in ref[:3]]))
pos = {n: math.dist(first[n][3][:3], last[n][3][:3]) for n in first}
check(all(abs(g["position"] - pos[g["node"]]) < 1e-3 * max(1.0, pos[g["node"]]) for g in got),
      "loop match: position distances agree with sample's")


# 6. Goldens: the curves panel and the loop-match list, with checks of their own.
def golden(name, img):
    path = os.path.join(source, "tests", "golden", "view_%s.png" % name)
    write_png(os.path.join(out, "view_%s.png" % name), img)
    if os.environ.get("ASEKIT_UPDATE_GOLDEN") == "1":
        write_png(path, img)
    want = read_png(path) if os.path.exists(path) else None
    area = img[0] * img[1]
    same = want is not None and (want[0], want[1]) == (img[0], img[1])
    n = far_pixels(img, want) if same else -1
    check(same and n < 0.02 * area, "%s panel matches tests/golden/view_%s.png (%d of %d pixels differ by > 48)"
          % (name, name, n, area))


CURVES = (330, H - 96 - 230, W, H - 96)
_, c10 = view("curves_f10", [tiny, "--frame", "10", "--select", "Bip01_L_UpperArm", "--script", "Y"])
_, c20 = view("curves_f20", [tiny, "--frame", "20", "--select", "Bip01_L_UpperArm", "--script", "Y"])
_, c0 = view("curves_none", [tiny, "--frame", "10", "--script", "Y"])
if c10 and c20 and c0:
    a, b, n = crop(c10, CURVES), crop(c20, CURVES), crop(c0, CURVES)
    area = a[0] * a[1]
    moved = far_pixels(a, b, 24)
    # The curves span the whole clip: another time moves only the time line.
    check(0 < moved < 0.03 * area, "curves: frame 20 vs 10 moves only the time line (%d pixels)" % moved)
    def ink(img):
        return sum(1 for r in img[3] for i in range(0, len(r), 3) if max(r[i], r[i + 1], r[i + 2]) > 120)
    check(ink(a) > ink(n) + 0.01 * area, "curves: a selected bone draws plots (%d bright pixels, %d without a selection)"
          % (ink(a), ink(n)))
    golden("curves", a)
else:
    check(False, "curves: screenshots written")
if pj:
    golden("loop_match", crop(pj, (W - 320, 62, W, 400)))

if failures:
    print("%d check(s) failed; images in %s" % (len(failures), out))
    sys.exit(1)
print("all inspection checks passed")

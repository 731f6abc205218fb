#!/usr/bin/env python3
"""The character tool's previews and edits by real input (xdotool) under Xvfb
(docs/viewer.md "Characters"), checked against the CLI (`asekit sample`, `info`).

usage: test_view_character_preview.py ASEKIT SOURCE_DIR OUT_DIR

One live window on sub/lamp.character.json (the sample lamp, clips "raise" and
"spin" at speed 1, mask "head" = the Forearm subtree, a sphere on Shade):
1. Layer preview: open "Transitions and layers", pick the layer clip "spin", the
   mask "head" and weight 0.5 (Ctrl+click on the slider, type), paused at frame 10.
   The pose the tool draws equals `asekit sample --layer head=spin@0.5` at that
   time for every node,
   and differs from the base only inside the mask.
2. Curves of the blended result: Y, click "blended result". For Forearm (inside the
   mask) the plotted local transforms equal `sample --layer` and differ from
   `sample` without it; for Arm (outside, picked by clicking its tree row) they
   equal the base to 1e-6. Then a transition preview (raise, then spin at 0.5 s over
   0.25 s, picked in the combos, Preview): Arm's curve equals `sample --transition`.
3. Mask ticks in the node tree: open "Masks", select "head", click Shade's exclude
   tick, LampTarget's include tick, Ctrl+Z (undoes LampTarget), BaseMirror's
   include tick.
4. Hit-volume drag: select the sphere, Ctrl + left drag 6 x (8, -5) px in the
   viewport. The saved centre, posed with `sample` of the saved file and projected
   with the camera the state names, moved (48, -30) px on screen.
5. Ctrl+S: the saved file is the expected one, written by hand.
6. Save as into the parent folder: the file lands there, the title names it, the
   model path names the same file from there (`sub/desk_lamp.ase`) and
   `asekit info` loads the new file.
Exits 77 (CTest: skipped) only when xvfb-run or xdotool is missing, 1 then under CI=true.
"""
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from needs import require  # noqa: E402

asekit, source, out = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
asekit = os.path.abspath(asekit) if os.path.exists(asekit) else asekit
os.makedirs(out, exist_ok=True)
failures = []
SIZE = (1280, 800)
TOL = 1e-5  # the tool and the CLI compose the same float jobs; a little room for the replay's clocks

if os.environ.get("ASEKIT_VIEW_INNER") != "1":
    require(tools=["xvfb-run", "xdotool"], hint="apt-get install xvfb xauth xdotool, or scripts/install-deps.sh")
    env = dict(os.environ, ASEKIT_VIEW_INNER="1")
    r = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", sys.executable, *sys.argv], env=env)
    sys.exit(r.returncode)


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


work = os.path.join(out, "preview")
sub = os.path.join(work, "sub")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(sub)
shutil.copy(os.path.join(source, "samples", "desk_lamp.ase"), sub)
shutil.copytree(os.path.join(source, "samples", "textures"), os.path.join(sub, "textures"))
env = dict(os.environ, XDG_CONFIG_HOME=os.path.join(out, "preview-config"))
start = {"asekit_character": 1, "name": "Lamp", "model": "desk_lamp.ase",
         "clips": [{"name": "raise", "start_frame": 0, "end_frame": 30, "loop": True},
                   {"name": "spin", "start_frame": 30, "end_frame": 60, "loop": True}],
         "masks": [{"name": "head", "include": ["Forearm"], "exclude": []}],
         "hit_volumes": [{"name": "shade", "bone": "Shade", "shape": "sphere", "center": [0, 0, 0], "radius": 9}]}
path = os.path.join(sub, "lamp.character.json")
with open(path, "w") as f:
    json.dump(start, f, indent=2)
state = os.path.join(out, "preview.live.json")
if os.path.exists(state):
    os.remove(state)


def load(p):
    with open(p) as f:
        return json.load(f)


def sample(file, t, node=None, layer=None, axes="gl", transition=None):
    """The CLI's pose of `file` at clip time t of "raise": {node: {"local", "world"}}."""
    cmd = [asekit, "sample", file, "--clip", "raise", "--time", repr(t), "--axes", axes, "--json"]
    if transition:
        cmd += ["--transition", transition]
    if node:
        cmd += ["--node", node]
    if layer:
        cmd += ["--layer", layer]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=work)
    if r.returncode != 0:
        check(False, "sample %s: %s" % (cmd, r.stderr[-300:]))
        return {}
    return {n["name"]: n for n in json.loads(r.stdout)["nodes"]}


def max_diff(a, b):
    return max(abs(x - y) for ra, rb in zip(a, b) for x, y in zip(ra, rb))


def xdo(*args):
    subprocess.run(["xdotool", *args], check=False, timeout=30)
    time.sleep(0.15)


def wait_state(pred, what, limit=20.0, required=True):
    t0 = time.time()
    while time.time() - t0 < limit:
        try:
            s = load(state)
            if pred(s):
                return s
        except (OSError, ValueError, KeyError, TypeError):
            pass
        time.sleep(0.2)
    if required:
        check(False, "live: " + what)
    return None


def settle(frames=5):
    """A state written after `frames` more frames (the layout of a frame after the last input)."""
    s = wait_state(lambda s: True, "state", limit=5.0)
    done = (s or {}).get("frames_drawn", 0) + frames
    return wait_state(lambda s: s["frames_drawn"] > done, "frames drawn")


def click_at(x, y, ctrl=False):
    xdo("mousemove", "--window", win, str(int(x)), str(int(y)))
    time.sleep(0.3)
    if ctrl:
        xdo("keydown", "ctrl")
    xdo("click", "1")
    if ctrl:
        xdo("keyup", "ctrl")


def click_widget(name, what, ctrl=False):
    """Clicks the middle of the character panel's widget NAME once it is drawn."""
    s = wait_state(lambda s: name in s["character"]["widgets"], what)
    if not s:
        return False
    time.sleep(0.4)
    x, y, w, h = load(state)["character"]["widgets"][name]
    click_at(x + w / 2, y + h / 2, ctrl)
    return True


def click_row(name, what):
    """Clicks the label of the node tree's row NAME."""
    s = wait_state(lambda s: name in s["tree_rows"], what)
    if not s:
        return False
    x0, y0, x1, y1 = s["tree_rows"][name]
    click_at(x0 + 40, (y0 + y1) / 2)
    return True


def keys(*names):
    for k in names:
        xdo("key", "--clearmodifiers", k)


def away():
    """The pointer over the 3D view: the keys are the viewer's again."""
    xdo("mousemove", "--window", win, "640", "300")
    time.sleep(0.3)


proc = subprocess.Popen([asekit, "view", os.path.join("sub", "lamp.character.json"), "--frame", "0",
                         "--select", "Forearm", "--size", "%dx%d" % SIZE, "--state-json", state], cwd=work, env=env,
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
wid = subprocess.run(["xdotool", "search", "--sync", "--name", "asekit view"], capture_output=True, text=True,
                     timeout=60).stdout.split()
check(bool(wid), "live: the window appeared")
saved, T = {}, 0.0
if wid:
    win = wid[0]
    away()
    wait_state(lambda s: s.get("character") is not None, "the character is loaded")
    keys(*["Right"] * 10)  # paused at frame 10 of raise
    wait_state(lambda s: not s["character"]["playing"] and abs(s["character"]["time_s"] - 10 / 30) < 1e-9,
               "paused at frame 10")
    T = load(state)["character"]["time_s"]

    # The panel's default sections closed, so that the others fit in the window.
    for header in ("events.header", "attachments.header", "clips.header"):
        click_widget(header, "the panel's %s" % header)
        settle(3)
    # 1. The layer preview, picked in the panel.
    click_widget("transitions.header", "the Transitions and layers header")
    click_widget("layer clip", "the layer clip combo")
    click_widget("layer clip.spin", "the layer clip spin in the combo")
    click_widget("on mask", "the mask combo")
    click_widget("on mask.head", "the mask head in the combo")
    for attempt in range(3):
        click_widget("layer.weight", "the weight slider", ctrl=True)  # Ctrl+click: type a value
        time.sleep(0.3)
        xdo("key", "ctrl+a")
        xdo("type", "--delay", "80", "0.5")
        xdo("key", "Return")
        if wait_state(lambda s: s["character"]["preview"]["layer_weight"] == 0.5, "weight", limit=4.0,
                      required=False):
            break
    s = wait_state(lambda s: s["character"]["preview"]["layer_clip"] == 1 and
                   s["character"]["preview"]["layer_weight"] == 0.5, "layer spin at weight 0.5 picked")
    click_widget("transitions.header", "the Transitions and layers header, closed again")
    base, layered = sample("sub/lamp.character.json", T), sample("sub/lamp.character.json", T, layer="head=spin@0.5")
    if s and base and layered:
        pose = settle()["character"]["pose_locals"]
        worst = max(max_diff(pose[n], layered[n]["local"]) for n in layered)
        check(worst < TOL, "layer preview: the drawn pose is `sample --layer head=spin@0.5` (%.2g)" % worst)
        inside = {"Forearm", "Shade"}
        for n in layered:
            d = max_diff(pose[n], base[n]["local"])
            if n in inside:
                check(d > 1e-3, "layer preview: %s (in the mask) differs from the base (%.3g)" % (n, d))
            else:
                check(d < 1e-6, "layer preview: %s (outside the mask) is the base (%.2g)" % (n, d))

    # 2. The curves of the blended result.
    away()
    keys("y")
    s = wait_state(lambda s: s.get("curves_plotted", {}).get("mode") == "source" and s["curves_blended_box"][2] > 0,
                   "Y: the curves of the source clip, with the blended choice")
    if s:
        x0, y0, x1, y1 = s["curves_blended_box"]
        click_at((x0 + x1) / 2, (y0 + y1) / 2)
    s = wait_state(lambda s: s["curves_plotted"]["mode"] == "blended" and s["curves_plotted"]["node"] == "Forearm",
                   "blended result: the curves of Forearm")
    picks = (0, 17, 45, 70, 101)  # not the last sample: the loop's end time wraps in the clock
    if s:
        c = s["curves_plotted"]
        check(len(c["times_s"]) == 121 and abs(c["times_s"][-1] - 1.0) < 1e-9,
              "blended curve: 121 samples over raise (%s)" % c["times_s"][-1:])
        worst, apart = 0.0, 0.0
        for i in picks:
            t = c["times_s"][i]
            want = sample("sub/lamp.character.json", t, "Forearm", "head=spin@0.5")["Forearm"]["local"]
            worst = max(worst, max_diff(c["locals"][i], want))
            apart = max(apart, max_diff(c["locals"][i], sample("sub/lamp.character.json", t, "Forearm")["Forearm"]["local"]))
        check(worst < TOL, "blended curve of Forearm (in the mask) = `sample --layer` (%.2g)" % worst)
        check(apart > 1e-3, "blended curve of Forearm differs from the source clip's (%.3g)" % apart)
    click_row("Arm", "the node tree's Arm row")
    s = wait_state(lambda s: s.get("selected_name") == "Arm" and s["curves_plotted"]["node"] == "Arm" and
                   s["curves_plotted"]["mode"] == "blended", "clicking Arm's row: its blended curve")
    if s:
        c = s["curves_plotted"]
        worst = max(max_diff(c["locals"][i], sample("sub/lamp.character.json", c["times_s"][i], "Arm")["Arm"]["local"])
                    for i in picks)
        check(worst < 1e-6, "blended curve of Arm (outside the mask) = the source clip (%.2g)" % worst)
    # ... and of a transition preview (raise, then spin at 0.5 s over 0.25 s: the panel's defaults)
    # with the layer on it, against `sample --transition --layer`.
    click_widget("transitions.header", "the Transitions and layers header, again")
    click_widget("from (A)", "the from combo")
    click_widget("from (A).raise", "raise in the from combo")
    click_widget("to (B)", "the to combo")
    click_widget("to (B).spin", "spin in the to combo")
    click_widget("transition.preview", "the Preview button")
    s = wait_state(lambda s: s["curves_plotted"]["mode"] == "blended" and " then spin" in s["curves_plotted"]["label"],
                   "the transition preview: the blended curve of Arm follows it")
    if s:
        c = s["curves_plotted"]
        check(abs(c["times_s"][-1] - 0.75) < 1e-9, "transition curve: from 0 through the crossfade's end (%s)"
              % c["times_s"][-1])
        worst, apart = 0.0, 0.0
        for i in (0, 40, 81, 95, 110, 120):
            t = c["times_s"][i]
            want = sample("sub/lamp.character.json", t, "Arm", "head=spin@0.5",
                          transition="raise:spin@0.5")["Arm"]["local"]
            worst = max(worst, max_diff(c["locals"][i], want))
            base_arm = sample("sub/lamp.character.json", t, "Arm")["Arm"]["local"]
            apart = max(apart, max_diff(c["locals"][i], base_arm) if t > 0.55 else 0.0)
        check(worst < TOL, "transition curve of Arm = `sample --transition raise:spin@0.5` (%.2g)" % worst)
        check(apart > 1e-3, "transition curve of Arm leaves the source clip's in the crossfade (%.3g)" % apart)
    click_widget("transitions.header", "the Transitions and layers header, closed")
    wait_state(lambda s: s["character"]["clip"] == "spin" and not s["character"]["preview"]["in_transition"],
               "the preview ends on spin")
    away()
    keys("Prior", "Home")  # back to raise, paused at its start, then frame 10 again
    keys(*["Right"] * 10)
    wait_state(lambda s: s["character"]["clip"] == "raise" and not s["character"]["playing"] and
               abs(s["character"]["time_s"] - T) < 1e-9, "back on raise, paused at frame 10")

    # 3. Mask ticks in the node tree.
    click_widget("masks.header", "the Masks header")
    click_widget("mask.head", "the mask head in the list")
    click_widget("masks.header", "the Masks header, closed again (the mask stays selected)")
    click_widget("tree.exclude.Shade", "Shade's exclude tick in the tree")
    s = wait_state(lambda s: s["character"]["history"] == 1, "the exclude tick is an edit")
    first_label = s["character"]["undo_label"] if s else None
    click_widget("tree.include.LampTarget", "LampTarget's include tick")
    wait_state(lambda s: s["character"]["history"] == 2, "the include tick is an edit")
    away()
    keys("ctrl+z")
    wait_state(lambda s: s["character"]["history"] == 2 and s["character"]["undo_label"] == first_label,
               "Ctrl+Z undid the include")
    click_widget("tree.include.BaseMirror", "BaseMirror's include tick")
    wait_state(lambda s: s["character"]["history"] == 2 and s["character"]["undo_label"] != first_label,
               "a second include (the undone one dropped)")

    # 4. Drag the hit volume.
    click_widget("hit_volumes.header", "the Hit volumes header")
    click_widget("hit_volume.shade", "the sphere in the list")
    away()
    before = wait_state(lambda s: s["character"]["gizmo"]["target"] == "hit_volume", "the gizmo on the sphere")
    before = settle()
    xdo("keydown", "ctrl")
    xdo("mousedown", "1")
    for _ in range(6):
        xdo("mousemove_relative", "--", "8", "-5")
    xdo("mouseup", "1")
    xdo("keyup", "ctrl")
    wait_state(lambda s: s["character"]["history"] == 3, "a hit-volume drag is one edit")
    keys("ctrl+s")
    wait_state(lambda s: not s["character"]["dirty"], "Ctrl+S saved")
    saved = load(path)
    camera = before["character"]["camera"] if before else None

    # 6. Save as into the parent folder.
    keys("ctrl+shift+s")
    if click_widget("saveas.field", "Ctrl+Shift+S: the path field"):
        for _ in range(80):
            if load(state)["character"]["save_as_field"] == "":
                break
            xdo("keydown", "BackSpace")
            time.sleep(0.3)
            xdo("keyup", "BackSpace")
        xdo("type", "--delay", "60", "up.character.json")
        wait_state(lambda s: s["character"]["save_as_field"] == "up.character.json", "save as: typed the path")
        click_widget("saveas.save", "save as: the Save button")
        wait_state(lambda s: s["character"]["path"] == "up.character.json" and not s["character"]["dirty"] and
                   s["title"] == "asekit view - up.character.json", "save as: the tool's path and the title")
    away()
    keys("ctrl+q")
try:
    proc.wait(timeout=30)
except subprocess.TimeoutExpired:
    proc.kill()
    proc.wait()
check(proc.returncode == 0, "live: exit 0 (%s)" % (proc.stdout.read()[-400:] if proc.stdout else ""))

# 5. What those actions make, by hand: Shade excluded, BaseMirror included (LampTarget undone).
expected = json.loads(json.dumps(start))
expected["masks"] = [{"name": "head", "include": ["Forearm", "BaseMirror"], "exclude": ["Shade"]}]
moved = saved.get("hit_volumes", [{}])[0].get("center", [0, 0, 0]) if saved else [0, 0, 0]
expected["hit_volumes"][0]["center"] = moved
check(saved == expected, "saved: the expected file\n  got      %s\n  expected %s" % (json.dumps(saved),
                                                                                  json.dumps(expected)))


def project(p_gl, cam):
    """Window pixels of a gl-space point: [x y z 1] . view . projection (docs/cli.md --camera-json)."""
    v = [p_gl[0], p_gl[1], p_gl[2], 1.0]
    for m in (cam["view"], cam["projection"]):
        v = [sum(v[r] * m[r][c] for r in range(4)) for c in range(4)]
    return ((v[0] / v[3] + 1) / 2 * SIZE[0], (1 - v[1] / v[3]) / 2 * SIZE[1])


def world_point(local, world):
    """[x y z 1] . world (rows as `sample --json` writes them)."""
    return [sum(([*local, 1.0])[r] * world[r][c] for r in range(4)) for c in range(3)]


if saved and camera:
    # The drag happened at clip time T with the layer at weight 0.5 on the saved mask.
    file = os.path.join("sub", "lamp.character.json")
    shade_max = sample(file, T, "Shade", "head=spin@0.5", axes="max")["Shade"]["world"]
    shade_gl = sample(file, T, "Shade", "head=spin@0.5")["Shade"]["world"]
    to_gl = lambda p: [p[0], p[2], -p[1]]  # max (Z up) -> gl (Y up), docs/cli.md "Axes"
    check(max(abs(a - b) for a, b in zip(to_gl(shade_max[3][:3]), shade_gl[3][:3])) < 1e-3,
          "hit-volume drag: the Z-up to Y-up mapping holds for Shade's origin")
    a = project(to_gl(world_point([0, 0, 0], shade_max)), camera)
    b = project(to_gl(world_point(moved, shade_max)), camera)
    g = before["character"]["gizmo"]["points"][0]
    check(abs(a[0] - g[0]) < 1.5 and abs(a[1] - g[1]) < 1.5,
          "hit-volume drag: the old centre projects onto the gizmo (%.1f, %.1f) vs (%.1f, %.1f)" % (*a, *g))
    check(abs(b[0] - a[0] - 48) < 3 and abs(b[1] - a[1] + 30) < 3,
          "hit-volume drag: the saved centre %s moved (%.1f, %.1f) px on screen, the pointer (48, -30)"
          % (moved, b[0] - a[0], b[1] - a[1]))

up = os.path.join(work, "up.character.json")
check(os.path.exists(up), "save as: the file landed in the parent folder")
if os.path.exists(up):
    doc = load(up)
    check(doc.get("model") == "sub/desk_lamp.ase", "save as: the model path names the same file (%s)" % doc.get("model"))
    r = subprocess.run([asekit, "info", up], capture_output=True, text=True, timeout=60)
    check(r.returncode == 0 and "Forearm" in r.stdout, "save as: `asekit info` loads the new file (%s)" % r.stderr[-300:])
check(load(path) == saved, "save as: the old file is unchanged")

if failures:
    print("%d check(s) failed; state in %s" % (len(failures), state))
    sys.exit(1)
print("all character preview checks passed")

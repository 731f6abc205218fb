#!/usr/bin/env python3
"""`asekit view` as the character tool, under Xvfb (docs/viewer.md "Characters").

usage: test_view_character.py ASEKIT SOURCE_DIR OUT_DIR

1. "New character" (Ctrl+Shift+N, through --script) on a copy of the sample writes
   what `character init` would: compared with a file written here by hand from the
   ASE header (scene name and frames).
2. Real input with xdotool into a live window: step frames, mark a range (I / P),
   Ctrl+N (a clip from the range), E (an event), click the attachment field, type a
   model file and click "Attach", Ctrl + drag the gizmo and undo that drag (one
   step; the handles are drawn in their axis colours where --state-json says, and
   follow the pointer), add a second event, Ctrl+Z (undo that one step),
   Ctrl+Q (the unsaved-changes prompt opens; click Cancel), Ctrl+S (save), Ctrl+Q.
   The saved JSON must equal the expected one written below from those actions; our
   own save keeps the history, a change by another program reloads the file; the
   recent-files list must name the file.
3. The character panel and the posed attachment / hit volumes: a screenshot, the
   panel compared with tests/golden/view_character_panel.png (as the viewer's other
   goldens), and independently: the 3D view changes with the attachment and shows
   the hit volumes' wireframe colour.
4. Playback of the sample character: a looping clip wraps, a one-shot clip at half
   speed holds its end, and the events that fire, against the numbers in the file.
5. Live windows, one edit each (an event): Save as (Ctrl+Shift+S, type a new name in
   the popup, click Save) writes the new file, the tool's path names it, the old
   file is left alone; Ctrl+Q then Discard exits with the file unchanged; Ctrl+Q then Save
   exits with the edit in the file.
6. The transition preview clicked in the panel: the crossfade's weight rises over time,
   then the target is the clip.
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

if os.environ.get("ASEKIT_VIEW_INNER") != "1":
    require(tools=["xvfb-run", "xdotool"], hint="apt-get install xvfb xauth xdotool, or scripts/install-deps.sh")
    # Everything below runs inside one virtual X server, so xdotool reaches the window.
    env = dict(os.environ, ASEKIT_VIEW_INNER="1")
    r = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", sys.executable, *sys.argv], env=env)
    sys.exit(r.returncode)

from pngutil import read_png, crop, write_png, far_pixels, differing_pixels  # noqa: E402


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


# A folder of its own holding the sample model, the bulb (the attachment) and the
# textures, so that the character's paths stay inside its folder.
work = os.path.join(out, "character")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
for f in ("desk_lamp.ase", "bulb.ase"):
    shutil.copy(os.path.join(source, "samples", f), work)
shutil.copytree(os.path.join(source, "samples", "textures"), os.path.join(work, "textures"))
env = dict(os.environ, XDG_CONFIG_HOME=os.path.join(out, "config"))
shutil.rmtree(env["XDG_CONFIG_HOME"], ignore_errors=True)


def view(args, frames=5, state=None, shot=None, timeout=120):
    cmd = [asekit, "view", *args, "--size", "%dx%d" % SIZE, "--exit-after-frames", str(frames)]
    if state:
        cmd += ["--state-json", state]
    if shot:
        cmd += ["--screenshot", shot]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=work, env=env)


def load(path):
    with open(path) as f:
        return json.load(f)


def scene_header(ase):
    """The scene's file name and frames, read from the ASE text itself."""
    name = first = last = None
    with open(ase, errors="replace") as f:
        for line in f:
            w = line.split()
            if w[:1] == ["*SCENE_FILENAME"]:
                name = line.split('"')[1]
            if w[:1] == ["*SCENE_FIRSTFRAME"]:
                first = int(w[1])
            if w[:1] == ["*SCENE_LASTFRAME"]:
                last = int(w[1])
    return name, first, last


# 1. New character from the open model.
scene_name, first, last = scene_header(os.path.join(work, "desk_lamp.ase"))
r = view(["desk_lamp.ase", "--script", "ctrl+shift+n"], state=os.path.join(out, "new.json"))
made = os.path.join(work, "desk_lamp.character.json")
check(r.returncode == 0 and os.path.exists(made), "new character: written next to the model (%s)" % r.stderr[-300:])
# An ASE scene is one clip over its frames, named after *SCENE_FILENAME (as `info` lists it);
# `character init` names the character clip after it and takes it as the source.
expect_new = {"asekit_character": 1, "name": "desk_lamp", "model": "desk_lamp.ase",
              "clips": [{"name": scene_name, "source": scene_name, "start_frame": first, "end_frame": last,
                         "loop": True}]}
if os.path.exists(made):
    check(load(made) == expect_new, "new character: the content of `character init` (%s)" % load(made))
st = load(os.path.join(out, "new.json")) if os.path.exists(os.path.join(out, "new.json")) else {}
check("character" in st and st["character"]["path"].endswith("desk_lamp.character.json"),
      "new character: opened in the viewer")

# 2. Real input. The character file to start from, by hand.
start = {"asekit_character": 1, "name": "Lamp", "model": "desk_lamp.ase", "x_note": {"kept": True},
         "clips": [{"name": "all", "start_frame": first, "end_frame": last, "loop": True}]}
path = os.path.join(work, "lamp.character.json")
with open(path, "w") as f:
    json.dump(start, f, indent=2)
state = os.path.join(out, "live.json")
if os.path.exists(state):
    os.remove(state)
proc = subprocess.Popen([asekit, "view", "lamp.character.json", "--frame", "0", "--select", "Shade",
                         "--size", "%dx%d" % SIZE, "--state-json", state], cwd=work, env=env,
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def xdo(*args):
    subprocess.run(["xdotool", *args], check=False, timeout=30)
    time.sleep(0.15)


def keys(*names):
    for k in names:
        xdo("key", "--clearmodifiers", k)


def wait_state(pred, what, limit=20.0, required=True):
    t0 = time.time()
    while time.time() - t0 < limit:
        try:
            s = load(state)
            if pred(s):
                return s
        except (OSError, ValueError):
            pass
        time.sleep(0.2)
    if required:
        check(False, "live: " + what)
    return None


GIZMO_COLOURS = ((235, 64, 52), (70, 210, 70), (60, 120, 255))  # X, Y, Z (view_character_ui.cpp)


def gizmo_handles_drawn(s):
    """F12, then: along each handle the state names, its axis colour in the screenshot."""
    if not s:
        return
    shots_before = set(f for f in os.listdir(work) if f.endswith(".png"))
    keys("F12")
    deadline = time.time() + 10
    new = []
    while time.time() < deadline and not new:
        time.sleep(0.3)
        new = [f for f in os.listdir(work) if f.endswith(".png") and f not in shots_before]
    check(bool(new), "live: F12 wrote a screenshot")
    if not new:
        return
    time.sleep(0.5)  # written atomically, but give it a moment
    w, h, ch, rows = read_png(os.path.join(work, new[0]))
    (ox, oy), ends = s["character"]["gizmo"]["points"][0], s["character"]["gizmo"]["points"][1:]
    seen = 0
    for (ex, ey), want in zip(ends, GIZMO_COLOURS):
        if ((ex - ox) ** 2 + (ey - oy) ** 2) ** 0.5 < 12:
            continue  # seen end-on: too short to sample
        hit = False
        for t in (0.45, 0.6, 0.75):
            px, py = ox + (ex - ox) * t, oy + (ey - oy) * t
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    x, y = int(round(px)) + dx, int(round(py)) + dy
                    if 0 <= x < w and 0 <= y < h:
                        p = rows[y][x * ch:x * ch + 3]
                        hit = hit or all(abs(p[k] - want[k]) < 40 for k in range(3))
        seen += hit
    check(seen >= 2, "live: the gizmo's axis handles are drawn in their colours (%d of 3 axes)" % seen)


wid = subprocess.run(["xdotool", "search", "--sync", "--name", "asekit view"], capture_output=True, text=True,
                     timeout=60).stdout.split()
check(bool(wid), "live: the window appeared")
saved_text = "{}"
if wid:
    win = wid[0]
    # No window manager: the pointer over the window gives it the keyboard.
    xdo("mousemove", "--window", win, "640", "300")
    wait_state(lambda s: s.get("character") is not None, "the character is loaded")
    keys(*["Right"] * 5, "i", *["Right"] * 10, "p", "ctrl+n")
    keys(*["Right"] * 3, "e")
    s = wait_state(lambda s: s["character"]["clip"] == "clip2" and s["character"]["history"] == 2,
                   "a clip from the range and an event (two edits)")
    # The rectangles of a frame drawn after the edits (the panel's layout moved with them).
    done = s["frames_drawn"] + 10 if s else 0
    for attempt in range(3):
        s = wait_state(lambda s: s["frames_drawn"] > done and "attach.model" in s["character"]["widgets"],
                       "the attachment field is drawn")
        if not s:
            break
        fx, fy, fw, fh = s["character"]["widgets"]["attach.model"]
        xdo("mousemove", "--window", win, str(int(fx + fw / 2)), str(int(fy + fh / 2)))
        xdo("click", "1")
        time.sleep(0.3)
        xdo("key", "ctrl+a")
        xdo("type", "--delay", "60", "bulb.ase")
        s = wait_state(lambda s: s["character"]["model_field"] == "bulb.ase", "typed", limit=5.0, required=False)
        if not s:
            continue
        done = s["frames_drawn"] + 5
        s = wait_state(lambda s: s["frames_drawn"] > done, "the attach button is drawn")
        bx, by, bw, bh = s["character"]["widgets"]["attach.button"]
        xdo("mousemove", "--window", win, str(int(bx + bw / 2)), str(int(by + bh / 2)))
        time.sleep(0.3)
        xdo("click", "1")
        if wait_state(lambda s: s["character"]["attachments_drawn"] == 1, "attached", limit=5.0, required=False):
            break
    check(s is not None and load(state)["character"]["attachments_drawn"] == 1,
          "live: typed into the field, clicked Attach: the bulb is attached and drawn (%d tries)" % (attempt + 1))
    # Back over the 3D view, so the keys are the viewer's again.
    xdo("mousemove", "--window", win, "640", "300")
    time.sleep(0.3)
    # The gizmo's handles are drawn on the new attachment (F12: a screenshot into the folder).
    before = wait_state(lambda s: s["character"]["gizmo"]["target"] == "attachment" and
                        len(s["character"]["gizmo"]["points"]) == 4, "the gizmo is on the new attachment")
    gizmo_handles_drawn(before)
    # Ctrl + left drag moves the new attachment; the whole drag is one undo step.
    xdo("keydown", "ctrl")
    xdo("mousedown", "1")
    for _ in range(6):
        xdo("mousemove_relative", "--", "8", "-5")
    xdo("mouseup", "1")
    xdo("keyup", "ctrl")
    wait_state(lambda s: s["character"]["history"] == 4 and s["character"]["undo_label"] == "move attachment",
               "a gizmo drag is one edit (\"move attachment\")")
    settled = (load(state) or {}).get("frames_drawn", 0) + 5  # frames drawn after the whole drag
    after = wait_state(lambda s: s["frames_drawn"] > settled, "frames after the drag")
    if before and after:
        # Moved in the view plane at its depth: the handles follow the pointer, 6 x (8, -5) pixels.
        (x0, y0), (x1, y1) = before["character"]["gizmo"]["points"][0], after["character"]["gizmo"]["points"][0]
        check(abs(x1 - x0 - 48) < 4 and abs(y1 - y0 + 30) < 4,
              "live: the gizmo followed the drag (%.1f, %.1f) px, the pointer moved (48, -30)" % (x1 - x0, y1 - y0))
        # ... and the attachment as drawn is where its handles are.
        ax, ay = after["character"]["gizmo"].get("attachment_px", (-1e9, -1e9))
        check(abs(ax - x1) < 1.5 and abs(ay - y1) < 1.5,
              "live: the moved attachment is drawn at its gizmo (%.1f, %.1f) vs (%.1f, %.1f)" % (ax, ay, x1, y1))
    keys("ctrl+z")
    wait_state(lambda s: s["character"]["undo_label"] == "attach bulb", "the drag undone in one step")
    keys("Right", "Right", "e")
    wait_state(lambda s: s["character"]["history"] == 4 and s["character"]["undo_label"] == "add event event to clip2",
               "a second event (the drag's redo step dropped)")
    keys("ctrl+z")
    wait_state(lambda s: s["character"]["history"] == 4 and s["character"]["undo_label"] == "attach bulb" and
               s["character"]["dirty"] and s["title"] == "asekit view - lamp.character.json *",
               "undo one step (the second event); the title marks unsaved edits")
    # Closing with unsaved edits asks first: Cancel keeps the window.
    keys("ctrl+q")
    s = wait_state(lambda s: s["character"]["prompt"] and "prompt.cancel" in s["character"]["widgets"],
                   "Ctrl+Q with unsaved edits opens the prompt")
    if s:
        time.sleep(0.5)
        cx, cy, cw, chh = load(state)["character"]["widgets"]["prompt.cancel"]
        xdo("mousemove", "--window", win, str(int(cx + cw / 2)), str(int(cy + chh / 2)))
        time.sleep(0.3)
        xdo("click", "1")
        wait_state(lambda s: not s["character"]["prompt"], "Cancel closes the prompt")
        check(proc.poll() is None, "live: the window stayed open")
        xdo("mousemove", "--window", win, "640", "300")
        time.sleep(0.3)
    keys("ctrl+s")
    wait_state(lambda s: not s["character"]["dirty"] and s["title"] == "asekit view - lamp.character.json",
               "saved: no longer dirty, no * in the title")
    saved_text = open(path).read()
    # Our own save does not reload (the history stays); another program's change does.
    time.sleep(1.5)
    wait_state(lambda s: s["character"]["history"] == 4, "our own save keeps the history")
    changed = json.loads(saved_text)
    changed["name"] = "Renamed elsewhere"
    with open(path + ".tmp", "w") as f:
        json.dump(changed, f, indent=2)
    os.replace(path + ".tmp", path)
    wait_state(lambda s: s["character"]["name"] == "Renamed elsewhere" and s["character"]["history"] == 0,
               "an external change reloads the file (no unsaved edits: history cleared)")
    keys("ctrl+q")
try:
    proc.wait(timeout=30)
except subprocess.TimeoutExpired:
    proc.kill()
    check(False, "live: Ctrl+Q closed the saved window")
log = proc.stdout.read() if proc.stdout else ""
check(proc.returncode == 0, "live: exit 0 (%s)" % log[-400:])

# What those actions make, by hand: frames 5..15 of the source marked (5 and 10
# steps of one frame), the new clip named clip2 (the second clip) with the source
# of the clip it was cut from; the event 3 frames into it = source frame 8; the bulb
# on the selected node; the second event (frame 10) undone. Unknown keys kept.
expected = {"asekit_character": 1, "name": "Lamp", "model": "desk_lamp.ase", "x_note": {"kept": True},
            "clips": [{"name": "all", "start_frame": first, "end_frame": last, "loop": True},
                      {"name": "clip2", "start_frame": 5, "end_frame": 15, "loop": True,
                       "events": [{"frame": 8, "name": "event"}]}],
            "attachments": [{"name": "bulb", "model": "bulb.ase", "bone": "Shade", "translation": [0, 0, 0],
                             "rotation_deg": [0, 0, 0], "scale": 1}]}
saved = json.loads(saved_text) if wid else {}
check(saved == expected, "live: the saved file is the expected one\n  got      %s\n  expected %s"
      % (json.dumps(saved), json.dumps(expected)))
check(list(saved.keys())[:4] == ["asekit_character", "name", "model", "x_note"], "live: key order kept")
recent = os.path.join(env["XDG_CONFIG_HOME"], "asekit", "recent.json")
check(os.path.exists(recent) and path in load(recent), "recent files: %s names the file" % recent)

# 3. The panel, the attachment and the hit volumes in a deterministic screenshot.
full = dict(expected)
full["hit_volumes"] = [{"name": "shade", "bone": "Shade", "shape": "sphere", "center": [0, 0, 0], "radius": 9}]
bare = {k: v for k, v in full.items() if k not in ("attachments", "hit_volumes")}
for name, doc in (("full", full), ("bare", bare)):
    with open(os.path.join(work, name + ".character.json"), "w") as f:
        json.dump(doc, f, indent=2)
shots = {}
for name in ("full", "bare"):
    png = os.path.join(out, "character_%s.png" % name)
    r = view([name + ".character.json", "--clip", "clip2", "--frame", "3", "--select", "Shade"], shot=png,
             state=os.path.join(out, "character_%s.json" % name))
    check(r.returncode == 0 and os.path.exists(png), "screenshot %s written (%s)" % (name, r.stderr[-300:]))
    shots[name] = read_png(png) if os.path.exists(png) else None
if shots["full"] and shots["bare"]:
    view_box = (340, 60, SIZE[0] - 370, SIZE[1] - 100)
    changed = differing_pixels(shots["full"], shots["bare"], view_box)
    check(changed > 50, "attachment and hit volume drawn: the 3D view changes (%d sampled pixels)" % changed)
    w, h, ch, rows = shots["full"]
    yellow = sum(1 for y in range(view_box[1], view_box[3], 2) for x in range(view_box[0], view_box[2], 2)
                 if rows[y][x * ch] > 200 and rows[y][x * ch + 1] > 170 and rows[y][x * ch + 2] < 110)
    check(yellow > 20, "hit volume wireframe in its colour (%d pixels)" % yellow)
    panel_box = (SIZE[0] - 360, 60, SIZE[0], 420)
    got = crop(shots["full"], panel_box)
    write_png(os.path.join(out, "character_panel.png"), got)
    area = (panel_box[2] - panel_box[0]) * (panel_box[3] - panel_box[1])
    ink = sum(1 for r_ in got[3] for i in range(0, len(r_), 3) if min(r_[i], r_[i + 1], r_[i + 2]) > 150)
    check(ink > 800, "character panel: holds text (%d bright pixels)" % ink)
    golden = os.path.join(source, "tests", "golden", "view_character_panel.png")
    if os.environ.get("ASEKIT_UPDATE_GOLDEN") == "1":
        write_png(golden, got)
    want = read_png(golden) if os.path.exists(golden) else None
    same = want is not None and (want[0], want[1]) == (got[0], got[1])
    far = far_pixels(got, want) if same else None
    check(same and far < 0.02 * area, "character panel matches tests/golden/view_character_panel.png "
          "(%s of %d pixels differ by > 48)" % (far, area))

# 4. Playback as the runtime plays it, on the sample character (samples/desk_lamp.character.json:
# "raise" frames 0..30 looping with an event at frame 15, "spin" 30..60 one-shot at speed 0.5;
# 30 fps). Automated runs advance 1/60 s a frame.
shutil.copy(os.path.join(source, "samples", "desk_lamp.character.json"), work)
sample_doc = load(os.path.join(work, "desk_lamp.character.json"))
fps = 30.0
for clip, frames in (("raise", 80), ("spin", 180)):  # away from event and end times
    c = next(x for x in sample_doc["clips"] if x["name"] == clip)
    duration = (c["end_frame"] - c["start_frame"]) / fps
    played = frames / 60.0 * c.get("speed", 1.0)
    want = played % duration if c["loop"] else min(played, duration)
    st_path = os.path.join(out, "play_%s.json" % clip)
    r = view(["desk_lamp.character.json", "--clip", clip], frames=frames, state=st_path)
    st = load(st_path)["character"] if os.path.exists(st_path) else None
    check(st is not None and st["clip"] == clip and abs(st["time_s"] - want) < 1e-6,
          "playback %s: clip time %s after %d frames (expected %.6f: %s)"
          % (clip, st and st["time_s"], frames, want, "wraps" if c["loop"] else "holds the last pose"))
    if clip == "raise" and st is not None:
        names = [f["name"] for f in st["fired"]]
        want_fired = [e["name"] for e in c["events"] for k in range(3)
                      if (e["frame"] - c["start_frame"]) / fps + k * duration <= played]
        check(names == want_fired, "playback raise: events fired %s (expected %s)" % (names, want_fired))

# 5. Save as and the unsaved-changes prompt's Save and Discard, in live windows. Each
# starts from the file `start` above, makes one edit (an event 3 frames into "all",
# source frame first + 3) and then saves it elsewhere, discards it or saves it.
def live(name, doc=start, one_edit=True):
    """A live window on NAME.character.json (written from `doc`); (process, window, bytes on disk)."""
    global state
    file = os.path.join(work, name + ".character.json")
    with open(file, "w") as f:
        json.dump(doc, f, indent=2)
    state = os.path.join(out, name + ".live.json")
    if os.path.exists(state):
        os.remove(state)
    p = subprocess.Popen([asekit, "view", name + ".character.json", "--frame", "0", "--size", "%dx%d" % SIZE,
                          "--state-json", state], cwd=work, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    w = subprocess.run(["xdotool", "search", "--sync", "--name", "asekit view"], capture_output=True, text=True,
                       timeout=60).stdout.split()
    check(bool(w), "%s: the window appeared" % name)
    if w:
        xdo("mousemove", "--window", w[0], "640", "300")
        wait_state(lambda s: s.get("character") is not None, "%s: the character is loaded" % name)
    if w and one_edit:
        keys("Right", "Right", "Right", "e")
        wait_state(lambda s: s["character"]["dirty"] and s["character"]["history"] == 1, "%s: one edit" % name)
    with open(file, "rb") as f:
        return p, (w[0] if w else None), f.read()


def click_widget(win, name, what):
    """Clicks the middle of widget NAME once --state-json has its rectangle (after the popup settles)."""
    if not wait_state(lambda s: name in s["character"]["widgets"], what):
        return False
    time.sleep(0.5)
    x, y, w, h = load(state)["character"]["widgets"][name]
    xdo("mousemove", "--window", win, str(int(x + w / 2)), str(int(y + h / 2)))
    time.sleep(0.3)
    xdo("click", "1")
    return True


def finish(p, what):
    try:
        p.wait(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
    check(p.returncode == 0, "%s: exit 0 (%s)" % (what, p.stdout.read()[-400:] if p.stdout else ""))


edited = json.loads(json.dumps(start))
edited["clips"][0]["events"] = [{"frame": first + 3, "name": "event"}]

# Save as (Ctrl+Shift+S): a popup with the path; a new name in the same folder.
proc, win, before = live("saveas")
if win:
    keys("ctrl+shift+s")
    if click_widget(win, "saveas.field", "save as: Ctrl+Shift+S opens the popup with its path field"):
        # The field holds the current path (the click put the cursor after it): clear it. Each
        # BackSpace is held over a frame (a press and release between two frames is lost).
        for _ in range(60):
            if load(state)["character"]["save_as_field"] == "":
                break
            xdo("keydown", "BackSpace")
            time.sleep(0.3)
            xdo("keyup", "BackSpace")
        xdo("type", "--delay", "60", "renamed.character.json")
        wait_state(lambda s: s["character"]["save_as_field"] == "renamed.character.json", "save as: typed the path")
        click_widget(win, "saveas.save", "save as: the Save button")
        wait_state(lambda s: s["character"]["path"] == "renamed.character.json" and not s["character"]["dirty"] and
                   s["title"] == "asekit view - renamed.character.json",
                   "save as: the tool's path and the window title name the new file, no unsaved edits")
    xdo("mousemove", "--window", win, "640", "300")
    keys("ctrl+q")
finish(proc, "save as")
renamed = os.path.join(work, "renamed.character.json")
check(os.path.exists(renamed) and load(renamed) == edited,
      "save as: the new file holds the document with the edit (%s)"
      % (load(renamed) if os.path.exists(renamed) else "missing"))
check(open(os.path.join(work, "saveas.character.json"), "rb").read() == before, "save as: the old file is unchanged")

# Ctrl+Q with an unsaved edit, then Discard (the file stays) or Save (the file holds the edit).
for choice, want in (("discard", None), ("save", edited)):
    name = "close_" + choice
    proc, win, before = live(name)
    if win:
        keys("ctrl+q")
        click_widget(win, "prompt." + choice, "%s: Ctrl+Q with an unsaved edit opens the prompt" % name)
    finish(proc, "%s: the window closed" % name)
    file = os.path.join(work, name + ".character.json")
    if want is None:
        check(open(file, "rb").read() == before, "%s: the file on disk is unchanged" % name)
    else:
        check(load(file) == want, "%s: the file holds the edit (%s)" % (name, load(file)))

# 6. The transition preview, from the file's transition (raise -> spin over 2 s): open
# "Transitions and layers", click the transition, click "Preview transition". The tool
# plays raise, starts the crossfade at t = 0.5 s, whose weight rises from 0 to 1 over the
# 2 s (smoothstep, anim/animator.h), and then spin is the clip.
crossfade = {"asekit_character": 1, "name": "Lamp", "model": "desk_lamp.ase",
             "clips": [{"name": "raise", "start_frame": 0, "end_frame": 30, "loop": True},
                       {"name": "spin", "start_frame": 30, "end_frame": 60, "loop": True}],
             "transitions": [{"from": "raise", "to": "spin", "duration_s": 2.0}]}
proc, win, _ = live("preview", crossfade, one_edit=False)
weights = []
if win:
    wait_state(lambda s: not s["character"]["preview"]["transition"], "preview: none before the click")
    if (click_widget(win, "transitions.header", "preview: the Transitions header") and
            click_widget(win, "transitions.first", "preview: the transition in the list") and
            click_widget(win, "transition.preview", "preview: the Preview button")):
        t0 = time.time()
        while time.time() - t0 < 20.0:
            s = wait_state(lambda s: True, "preview: state", limit=2.0)
            p = s["character"]["preview"] if s else {}
            if p.get("in_transition"):
                weights.append(p["weight"])
            elif weights and s["character"]["clip"] == "spin":
                break
            time.sleep(0.2)
        check(len(weights) >= 2 and all(0.0 <= w <= 1.0 for w in weights) and weights[-1] > weights[0] and
              all(b >= a for a, b in zip(weights, weights[1:])),
              "preview: the crossfade's weight rises over time (%s)" % weights)
        s = load(state)["character"]
        check(s["clip"] == "spin" and not s["preview"]["in_transition"],
              "preview: after the crossfade spin is the clip (%s, %s)" % (s["clip"], s["preview"]))
    xdo("mousemove", "--window", win, "640", "300")
    keys("ctrl+q")
finish(proc, "preview: the window closed")

if failures:
    print("%d check(s) failed; images in %s" % (len(failures), out))
    sys.exit(1)
print("all character tool checks passed")

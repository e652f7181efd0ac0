#!/usr/bin/env python3
"""Writes resources/devset-webcam: demonstrations seen through a lab's two
webcams (shared/spec/scenario.md: imaging.compression, rolling_shutter_s,
auto_exposure, flicker, defocus_px, vignetting; cameras[i].time_offset_s and
drop_rate; events camera_bump and light).

Each base demonstration (both paper tasks and novel tasks, from
resources/devset and resources/devset-novel) is written once per variant:
every effect alone at a realistic webcam level, all of them together, all
together with a knocked left or right camera, and all together with a lamp
switched on. Levels are drawn from a fixed seed, so the set is the same on
every run.  Usage: scripts/webcam-devset.py [--out DIR]
"""
import argparse
import copy
import json
import os
import random

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASES = [
    "devset/task1-careful-r1.json",
    "devset/task2-careful-r1.json",
    "devset/task1-fast-r2.json",
    "devset/task2-sloppy-r3.json",
    "devset-novel/novelcheck-04-sloppy-m.json",
    "devset-novel/novelcheck-10-careful.json",
]


def mjpeg(rng):
    return {"compression": {"codec": "mjpeg", "quality": rng.choice([50, 60, 70, 80])}}


def h264(rng):
    return {"compression": {"codec": "h264", "bitrate_kbps": rng.choice([600, 1000, 1500, 2500]), "gop": 30}}


def rolling(rng):
    return {"rolling_shutter_s": round(rng.uniform(0.015, 0.033), 4)}


def exposure(rng):
    return {"auto_exposure": {"target": round(rng.uniform(0.4, 0.5), 2), "rate": round(rng.uniform(0.05, 0.2), 2)}}


def flicker(rng):
    return {"rolling_shutter_s": round(rng.uniform(0.015, 0.033), 4),
            "flicker": {"hz": rng.choice([100, 120]), "depth": round(rng.uniform(0.05, 0.2), 2)}}


def optics(rng):
    return {"defocus_px": round(rng.uniform(0.5, 1.2), 2), "vignetting": round(rng.uniform(0.2, 0.4), 2)}


def unsync(doc, rng, fps):
    doc["cameras"][1]["time_offset_s"] = round(rng.uniform(0.3, 0.95) / fps, 4)
    for cam in doc["cameras"]:
        cam["drop_rate"] = round(rng.uniform(0.01, 0.05), 3)


def bump(side, rng):
    return {"at": round(rng.uniform(2.5, 4.0), 2), "camera_bump": side,
            "rotate_deg": [round(rng.uniform(-2.5, 2.5), 2) for _ in range(3)],
            "shift_m": [round(rng.uniform(-0.01, 0.01), 3) for _ in range(3)],
            "duration": round(rng.uniform(0.2, 0.4), 2)}


def light(rng):
    return {"at": round(rng.uniform(3.0, 5.0), 2),
            "light": {"ambient": round(rng.uniform(0.5, 0.7), 2), "light_dir": [-0.3, -0.4, 1.0]},
            "duration": 0.2}


EFFECTS = {"mjpeg": mjpeg, "h264": h264, "rolling": rolling, "exposure": exposure, "flicker": flicker,
           "optics": optics}


def variant(base, name, rng):
    doc = copy.deepcopy(base)
    fps = doc.get("fps", 30)
    imaging = doc.setdefault("imaging", {})
    if name in EFFECTS:
        imaging.update(EFFECTS[name](rng))
    elif name == "unsync":
        unsync(doc, rng, fps)
    else:  # all, all-bump-left, all-bump-right, all-light
        for make in (rolling, exposure, optics):
            imaging.update(make(rng))
        imaging.update((mjpeg if rng.random() < 0.5 else h264)(rng))
        imaging["flicker"] = flicker(rng)["flicker"]
        unsync(doc, rng, fps)
        if name.startswith("all-bump-"):
            doc["events"] = [bump(name[len("all-bump-"):], rng)]
        elif name == "all-light":
            doc["events"] = [light(rng)]
    doc["name"] = base["name"] + "-webcam-" + name
    doc["seed"] = base["seed"] * 31 + len(name)
    return doc


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "resources", "devset-webcam"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rng = random.Random(25)
    names = list(EFFECTS) + ["unsync", "all", "all-bump-left", "all-bump-right", "all-light"]
    count = 0
    for rel in BASES:
        with open(os.path.join(ROOT, "resources", rel)) as f:
            base = json.load(f)
        for name in names:
            doc = variant(base, name, rng)
            path = os.path.join(args.out, doc["name"] + ".json")
            with open(path + ".tmp", "w") as f:
                json.dump(doc, f, indent=2, sort_keys=True)
                f.write("\n")
            os.replace(path + ".tmp", path)
            count += 1
    print(f"wrote {count} scenarios to {args.out}")


if __name__ == "__main__":
    main()

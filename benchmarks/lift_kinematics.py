"""The predicted joint angles at the start and end of each lift beside published lifting kinematics (issue 11).

Run: ``python benchmarks/lift_kinematics.py [--no-readme]`` (a step of ``make run``). For each folder of
``export/`` that ``make run`` writes (skipped with a line when absent) it reads ``trajectories.csv`` (angles in
degrees) and ``task.json`` and prints, at t = 0 and at t = T: spine flexion (2D ``spine_flexion``; 3D
``lumbar_flexion + thoracic_flexion``), lumbar flexion (3D only), hip and knee flexion and ankle dorsiflexion
(3D: right side), trunk inclination from the vertical (pelvis tilt + spine flexion: the thorax's forward lean),
the spine flexion as a share of its flexion range (the unit of Dolan et al. 1994), the postural index of
Burgess-Limerick & Abernethy (1997) at the start (knee flexion / (ankle + hip + lumbar flexion): about 0 a stoop,
about 1 a full squat), and the joints within 0.5° of a range limit of the model (URDF limits). Below it, the
published values, each with its source and what it measures. It rewrites README.md between
``<!-- kinematics:start -->`` and ``<!-- kinematics:end -->`` (refuses when the markers are missing).

Published values (each from the text named; nothing else is claimed for them):

- Plamondon, Denis, Delisle, Larivière, Salazar et al. (2010), Ergonomics 53(10):1239-1253, abstract: 15 expert
  and 15 novice handlers moving boxes from a conveyor to a trolley, at maximum back loading: lumbar flexion 54°
  (SD 11) experts, 66° (15) novices; knee flexion about 72° (30) experts, about 53° (33) novices.
- J Biomech 1994; 27(8):1077-1085, "Passive tissues help the back muscles to generate extensor moments during
  lifting" (PubMed 8089162), abstract: 149 men and women lifting up to 20 kg from the floor (stoop, squat,
  freestyle): at peak extensor moment the lumbar spine was flexed to 78-97 % of the range from erect standing to
  full flexion.
- von Arx, Liechti, Connolly, Bangerter, Meier & Schmid (2021), Front Bioeng Biotechnol 9:769117 (preprint
  abstract, arXiv:2109.00431): 30 adults lifting a 15 kg box: lumbar lordosis range of motion over the lift
  35.9 ± 10.1° stoop, 24.2 ± 7.3° freestyle, 25.1 ± 8.2° squat.
- The project lead's held-out 15 kg stoop lift (issue 11; kept out of the repository so that nothing is tuned to
  it): the person bent the spine 23° and the hips 103° and ended upright (spine 8°, hip 12°).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from readme_blocks import read_block, tree_commit, write_block

REPO = Path(__file__).resolve().parents[1]
# the 1998 case is left out: its 5-link body has a rigid trunk and no pelvis, so none of the angles below exist
CASES = ("subject8_2d", "subject8_3d", "lift15kg_held_2d")

PUBLISHED = [
    ("Plamondon et al. 2010 (Ergonomics 53:1239), experts, at maximum back loading", "lumbar 54 (SD 11)", "",
     "about 72 (SD 30)", "", "", ""),
    ("Plamondon et al. 2010, novices, at maximum back loading", "lumbar 66 (SD 15)", "", "about 53 (SD 33)", "",
     "", ""),
    ("J Biomech 1994 27:1077 (149 people, ≤ 20 kg from the floor), at peak extensor moment", "", "", "", "",
     "lumbar 78-97 %", ""),
    ("von Arx et al. 2021 (15 kg box), lumbar lordosis range of motion over the lift",
     "stoop 35.9 ± 10.1, freestyle 24.2 ± 7.3, squat 25.1 ± 8.2", "", "", "", "", ""),
    ("project lead's held-out 15 kg stoop lift (issue 11), start", "23", "103", "", "", "", ""),
    ("the same lift, end (upright)", "8", "12", "", "", "", ""),
]


def _angles(table: pd.DataFrame, row: int, spatial: bool) -> dict[str, float]:
    """Joint angles [deg] of one row of trajectories.csv."""
    r = table.iloc[row]
    side = "_r" if spatial else ""
    spine = r["q_lumbar_flexion"] + r["q_thoracic_flexion"] if spatial else r["q_spine_flexion"]
    lumbar = r["q_lumbar_flexion"] if spatial else spine
    return {"spine": float(spine), "lumbar": float(lumbar), "hip": float(r[f"q_hip_flexion{side}"]),
            "knee": float(r[f"q_knee_flexion{side}"]), "ankle": float(r[f"q_ankle_dorsiflexion{side}"]),
            "trunk": float(r["q_pelvis_tilt"] + spine)}


def _spine_limit(model_name: str, subject: str) -> float:
    """The spine's flexion limit [deg] of the model (3D: lumbar + thoracic)."""
    from liftpin.model import load_model
    from liftpin.subject import load_subject

    joints = load_model(model_name, load_subject(subject)).skeleton.joints
    limits = {j.name: float(np.degrees(j.upper)) for j in joints}
    if "spine_flexion" in limits:
        return limits["spine_flexion"]
    return limits["lumbar_flexion"] + limits["thoracic_flexion"]


def _at_bounds(result: dict, instant: str) -> list[str]:
    """The joints at a range limit at ``instant`` ("start"/"end") from result.json (liftpin.static_ends), each
    with "forced" (by the task: the box cannot be held with it 5° inside) or "choice" (of the objective) and its
    room: how far inside the limit the box could still be held ("30°+": at least the 30° searched)."""
    verdict = {True: "forced", False: "choice", None: "untested"}
    out = []
    for e in (result.get("joints_at_range_bounds") or {}).get(instant, []):
        room = ""
        if e.get("room_deg") is not None:
            room = f", {e['room_deg']:.0f}°{'+' if e.get('room_is_lower_bound') else ''} of room"
        out.append(f"{e['joint']} {e['angle_deg']:.0f}° ({verdict[e['forced']]}{room})")
    return out


def rows_of(folder: Path) -> list[list[str]]:
    """The start and end rows of one prediction folder."""
    task = json.loads((folder / "task.json").read_text())
    result = json.loads((folder / "result.json").read_text())
    table = pd.read_csv(folder / "trajectories.csv")
    spatial = result["flavour"] == "spatial"
    spine_max = _spine_limit(result["model"], task["study"]["subject"])
    out = []
    for label, row in (("start", 0), ("end", len(table) - 1)):
        a = _angles(table, row, spatial)
        spine = f"{a['spine']:.1f}" + (f" (lumbar {a['lumbar']:.1f})" if spatial else "")
        share = f"{100 * a['spine'] / spine_max:.0f} %"
        index = ""
        if label == "start":
            total = a["ankle"] + a["hip"] + a["lumbar"]
            index = f"{a['knee'] / total:.2f}" if total > 0 else ""
        bound = ", ".join(_at_bounds(result, label)) or "none"
        out.append([f"`{folder.name}` {label} (t = {table['time_s'].iloc[row]:.2f} s)", spine, f"{a['hip']:.1f}",
                    f"{a['knee']:.1f}", f"{a['ankle']:.1f}", f"{a['trunk']:.1f}", share, index, bound])
    return out


def section(folders: list[Path]) -> str:
    head = ["| lift, instant | spine flexion [°] | hip flexion [°] | knee flexion [°] | ankle dorsiflexion [°] | "
            "trunk inclination [°] | spine flexion, share of its range | postural index | at a range bound |",
            "|---|---|---|---|---|---|---|---|---|"]
    lines, missing = [], []
    for folder in folders:
        if not all((folder / f).is_file() for f in ("trajectories.csv", "task.json", "result.json")):
            missing.append(folder.name)
            continue
        lines += ["| " + " | ".join(r) + " |" for r in rows_of(folder)]
    published = ["| " + " | ".join([f"*{p[0]}*", p[1], p[2], p[3], p[4], "", p[5], p[6], ""]) + " |"
                 for p in PUBLISHED]
    stamp = (f"Regenerated by `python benchmarks/lift_kinematics.py` from `export/` (tree {tree_commit()}); 3D: "
             "right side, spine = lumbar + thoracic. Published rows in italics (sources in the script's docstring).")
    note = [f"`export/{m}`: not computed." for m in missing]
    return "\n".join([stamp, "", *head, *lines, *published, *([""] + note if note else [])])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    args = parser.parse_args()
    body = section([REPO / "export" / c for c in CASES])
    print(body)
    if not args.no_readme:
        read_block("kinematics")
        write_block("kinematics", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())

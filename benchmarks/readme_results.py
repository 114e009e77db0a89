"""Regenerate the README's results tables from the reference prediction folders that ``make run`` writes.

Run: ``python benchmarks/readme_results.py`` (the last step of ``make run``). It reads ``export/<study>/result.json``,
``task.json`` and ``trajectories.csv`` of each reference pipeline and rewrites the text between
``<!-- results:start -->`` and ``<!-- results:end -->`` in README.md: the predicted weight and lift time beside
the references the pipeline names (its ``[reference]`` section), whether the prediction is trusted, its check
grid, the binding constraints and the joints at a range bound at the start and end of the lift. Nothing in the
table is typed by hand.
"""

from __future__ import annotations

import json
import platform
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd

from liftpin.report.limits import range_bound_texts
from readme_blocks import read_block, write_block

REPO = Path(__file__).resolve().parents[1]
STUDIES = ["subject8_2d", "subject8_3d", "ayoub1998_sagittal5_16kg", "lift15kg_held_2d"]
EQUALITIES = ("static_start", "static_end", "box_start", "box_end")


def _toe_check(folder: Path, result: dict) -> str:
    """Independent of liftpin's problem code: the toe torque each contact needs, Fz·max(0, x_cop − x_mtp), with
    the ball of the foot placed by numeric Pinocchio kinematics of the ``q_`` columns, against the toe strength.
    In 3D the distance ahead of the ball is taken on the floor square to the MTP axis (its sole frame's y axis:
    the foot may turn within its ±2 mm band, and the MTP axis turns with it), as ``independent_checks.py`` does."""
    import pinocchio as pin

    from independent_checks import ahead_of_mtp_m, csv_states
    from liftpin.model import load_model
    from liftpin.strength import mtp_flexor_strength
    from liftpin.subject import load_subject

    task = json.loads((folder / "task.json").read_text())
    subject = load_subject(task["study"]["subject"])
    model = load_model(result["model"], subject).model
    data = model.createData()
    table = pd.read_csv(folder / "trajectories.csv")
    sides = ["r", "l"] if model.existFrame("mtp_r") else [""]
    if not model.existFrame("mtp" + ("_r" if sides != [""] else "")):
        return "- toes: this model has no ball-of-foot frame (no toe joint);"
    limit = mtp_flexor_strength(subject) * (1.0 if sides != [""] else 2.0)  # 2D: both feet together
    need = dict.fromkeys(sides, 0.0)
    for k, (q, _, _) in enumerate(csv_states(model, table)):
        pin.framesForwardKinematics(model, data, q)
        for side in sides:
            pre, suffix = (f"{side}_", f"_{side}") if side else ("", "")
            mtp = data.oMf[model.getFrameId(f"mtp{suffix}")].translation[:2]
            axis = data.oMf[model.getFrameId(f"sole{suffix}")].rotation[:, 1] if side else np.array([0.0, 1.0, 0.0])
            cop = np.array([table[f"cop_{pre}x_m"].iloc[k], table[f"cop_{pre}y_m"].iloc[k] if side else 0.0])
            lever = max(0.0, ahead_of_mtp_m(cop, mtp, axis))
            need[side] = max(need[side], table[f"grf_{pre}z_N"].iloc[k] * lever)
    text = ", ".join(f"{v:.2f} N·m" + (f" ({s})" if s else "") for s, v in need.items())
    return (f"- toes (numeric Pinocchio on trajectories.csv): torque needed ahead of the ball of the foot at most "
            f"{text}, against {limit:.2f} N·m of toe flexor strength{' per foot' if sides != [''] else ''};")


def _readback(folder: Path, result: dict) -> str | None:
    """3D: each foot's COP read back by OpenSim from the exported files, in its foot's frame (None without
    OpenSim or an export)."""
    from liftpin import opensim_tools

    if result.get("flavour") != "spatial" or not (folder / "opensim").is_dir() or not opensim_tools.available():
        return None
    from liftpin.export.readback import cop_outside_feet_m
    from liftpin.subject import load_subject
    from liftpin.task import task_from_dict

    data = json.loads((folder / "task.json").read_text())
    source = data.pop("source", None)
    task = task_from_dict(data, source)
    out = cop_outside_feet_m(folder / "opensim", task, load_subject(task.study.subject), result["lift_time_s"])
    return (f"- read back with OpenSim from the exported files (COP in each foot's frame, {out['samples']} samples in "
            f"[0, T]): outside the foot by at most {1e3 * out['r']:.2f} mm (right), {1e3 * out['l']:.2f} mm (left);")


def _binding(result: dict) -> str:
    """Each constraint block at a bound somewhere, with its entries and the number of rows (node × entry)."""
    rows: Counter = Counter()
    entries: dict[str, set] = {}
    for row in result.get("active_constraints_detail", []):
        if row["block"] in EQUALITIES:  # always "active" (results written before solve left them out)
            continue
        rows[row["block"]] += 1
        if row["entry"]:
            entries.setdefault(row["block"], set()).add(row["entry"])
    parts = []
    for block, n in rows.most_common():
        names = sorted(entries.get(block, ()))
        shown = ", ".join(names[:6]) + (", ..." if len(names) > 6 else "")
        parts.append(f"{block}{f' ({shown})' if shown else ''} ×{n}")
    return "; ".join(parts) or "none"


def measured_on() -> str:
    """Where the committed predictions were solved, from each ``result.json``'s provenance (the CPU, core count,
    architecture and Python; results differ between machines at the level of local optima): "on AMD EPYC, 2
    cores (x86_64, Python 3.11.7)", each machine with its studies when they differ; a result without a recorded
    CPU is "an unrecorded machine"."""
    where: dict[str, list[str]] = {}
    for study in STUDIES:
        path = REPO / "export" / study / "result.json"
        if not path.is_file():
            continue
        prov = json.loads(path.read_text()).get("provenance", {})
        name = (f"{prov['cpu']}, {prov.get('cores', '?')} cores ({prov.get('machine', '?')}, Python "
                f"{prov.get('python', '?')})") if prov.get("cpu") else "an unrecorded machine"
        where.setdefault(name, []).append(study)
    if not where:
        return f"this machine ({platform.machine()}, Python {platform.python_version()})"
    if len(where) == 1:
        return f"{next(iter(where))} (each `result.json`'s provenance)"
    return "; ".join(f"{name} ({', '.join(f'`{s}`' for s in studies)})" for name, studies in where.items()) + \
        " (each `result.json`'s provenance)"


def section() -> str:
    lines = [f"Measured by `make run` on {measured_on()}; regenerated by `python benchmarks/readme_results.py`.", ""]
    for study in STUDIES:
        folder = REPO / "export" / study
        if not (folder / "result.json").is_file():
            lines += [f"`export/{study}`: not computed.", ""]
            continue
        result = json.loads((folder / "result.json").read_text())
        task = json.loads((folder / "task.json").read_text())
        lines += [f"**{study}** (`{result['model']}`, {result['objective_kind']})", "",
                  "| | weight [N] | lift time [s] | liftpin vs this |", "|---|---|---|---|"]
        w, t = result["weight_N"], result["lift_time_s"]
        for ref in task.get("reference", {}).get("values", []):
            time = f"{ref['lift_time_s']:.3f}" if ref.get("lift_time_s") is not None else ""
            lines.append(f"| {ref['label']} | {ref['weight_N']:.2f} | {time} | "
                         f"{(w - ref['weight_N']) / ref['weight_N'] * 100:+.1f} % |")
        split = ""
        if "weight_right_N" in result:
            split = f" (right {result['weight_right_N']:.1f}, left {result['weight_left_N']:.1f})"
        lines.append(f"| **liftpin** | **{w:.1f}**{split} | **{t:.3f}** | |")
        check = result.get("check_grid", {})
        bounds = range_bound_texts(result)
        solver = result["solver"]
        lines += ["",
                  f"- trusted: **{'yes' if result['solver']['success'] else 'NO'}**; {len(solver['runs'])} IPOPT "
                  f"runs, {solver['iterations']} iterations, solve {solver['solve_s']:.1f} s, build "
                  f"{solver['build_s']:.1f} s;",
                  f"- check grid: {check.get('points', 0)} points, rows beyond tolerance: "
                  f"{len(check.get('beyond_tolerance', []))}, constraint-only nodes: "
                  f"{check.get('constraint_only_nodes', 0)}, largest COP excess "
                  f"{check.get('max_excess_by_constraint', {}).get('cop_in_foot', float('nan')):.1e};",
                  f"- binding at the optimum: {_binding(result)};",
                  f"- joints at a range limit at t = 0: {'; '.join(bounds.get('start', [])) or 'none'};",
                  f"- at t = T: {'; '.join(bounds.get('end', [])) or 'none'}.", ""]
        lines[-1:-1] = [_toe_check(folder, result)]
        readback = _readback(folder, result)
        if readback:
            lines[-1:-1] = [readback]
        ergo = result.get("ergonomics", {})
        if "peak_l5s1_dynamic_compression_N" in ergo:
            lines[-1:-1] = [f"- peak L5/S1 compression {ergo['peak_l5s1_dynamic_compression_N']:.0f} N dynamic, "
                            f"{ergo['peak_l5s1_static_compression_N']:.0f} N static (single-extensor model);"]
    return "\n".join(lines)


GROUPS = {"glutei": "glutei", "hamstrings": "hamstrings", "quadriceps": "quadriceps",
          "gastrocnemius_soleus": "gastrocnemius/soleus"}
TRACKED = {"pelvis tilt": ["pelvis_tilt"], "hips": ["hip_flexion_r", "hip_flexion_l"],
           "knees": ["knee_angle_r", "knee_angle_l"], "ankles": ["ankle_angle_r", "ankle_angle_l"],
           "lumbar extension": ["lumbar_extension"], "shoulder flexion": ["arm_flex_r", "arm_flex_l"],
           "elbows": ["elbow_flex_r", "elbow_flex_l"], "pronation": ["pro_sup_r", "pro_sup_l"]}


def cmc_section(folder: Path = REPO / "export" / "subject8_2d") -> str:
    """SO against CMC on the 2D reference and scaled Rajagopal2016, from the two ``summary.json`` files of
    ``liftpin muscles ... --target rajagopal2016 --method so|cmc``; a note when either is missing."""
    paths = {m: folder / f"muscles_rajagopal2016_{m}" / "summary.json" for m in ("so", "cmc")}
    if not all(p.is_file() for p in paths.values()):
        return f"(no CMC result in {folder.relative_to(REPO)}: run `liftpin muscles "\
               f"{folder.relative_to(REPO)} --target rajagopal2016 --method cmc`)"
    so, cmc = (json.loads(p.read_text()) for p in paths.values())
    result = json.loads((folder / "result.json").read_text())
    for d in (so, cmc):
        if abs(float(d["lift_time_s"]) - float(result["lift_time_s"])) > 1e-6:
            return (f"(the SO or CMC result in {folder.relative_to(REPO)} is of an earlier "
                    f"prediction (T = {d['lift_time_s']:.3f} s against {result['lift_time_s']:.3f} s): run "
                    f"`make run`)")
    t = cmc["timings_s"]
    total_min = sum(t.values()) / 60.0
    track = []
    for label, names in TRACKED.items():
        names = [n for n in names if n in cmc["tracking_rms_deg"]]
        if names:
            rms = max(cmc["tracking_rms_deg"][n] for n in names)
            top = max(cmc["tracking_max_deg"][n] for n in names)
            track.append(f"{label} {rms:.2f}° ({top:.1f}°)")
    trans = max(cmc.get("tracking_rms_m", {}).values(), default=float("nan")) * 1000
    attempts = "; ".join(f"{a['target']} target {'completed' if a['completed'] else 'failed: ' + str(a['failure'])}"
                         f" in {a['run_time_s'] / 60:.1f} min" for a in cmc.get("cmc_attempts", []))
    lines = [
             f"Written by `python benchmarks/readme_results.py` from `export/subject8_2d/muscles_rajagopal2016_so/` "
             f"and `_cmc/summary.json` (the 2D reference prediction, W = {cmc['box_weight_N']:.1f} N, "
             f"T = {cmc['lift_time_s']:.3f} s). CMC: {attempts}; the whole command {total_min:.1f} min on this "
             f"2-core machine (CMC {t.get('cmc_s', 0) / 60:.1f} min, "
             f"JointReaction {t.get('joint_reaction_s', 0):.0f} s). "
             f"Pelvis residual force RMS {cmc['residual_force_rms_N']:.1f} N "
             f"({cmc['residual_force_rms_percent_of_body_plus_box_weight']:.1f} % of body plus box weight), moment RMS "
             f"{cmc['residual_moment_rms_Nm']:.1f} N·m. Tracking RMS (maximum), worst side: " + ", ".join(track)
             + f"; pelvis translations within {trans:.1f} mm RMS.", "",
             "SO against CMC on the same prediction (scaled Rajagopal2016, right side, min-max [N]):", "",
             f"| | SO ({so['time_step_s'] * 1000:.0f} ms step) | CMC ({cmc['cmc_target']} target"
             f"{', rigid tendons' if cmc.get('cmc_rigid_tendons') else ''}) |", "|---|---|---|"]
    for key, label in GROUPS.items():
        a, b = so["muscle_groups_right"][key], cmc["muscle_groups_right"][key]
        lines.append(f"| {label} | {a['sum_min_N']:.0f}-{a['sum_max_N']:.0f} | "
                     f"{b['sum_min_N']:.0f}-{b['sum_max_N']:.0f} |")
    lines.append(f"| pelvis residual force / moment RMS | {so['residual_force_rms_N']:.1f} N / "
                 f"{so['residual_moment_rms_Nm']:.1f} N·m | {cmc['residual_force_rms_N']:.1f} N / "
                 f"{cmc['residual_moment_rms_Nm']:.1f} N·m |")
    res = ("hip_flexion_r", "knee_angle_r", "ankle_angle_r", "lumbar_extension")
    lines.append("| reserve peaks: hip flexion, knee, ankle, lumbar extension | "
                 + ", ".join(f"{so['reserve_peak_Nm'][r]:.1f}" for r in res) + " N·m | "
                 + ", ".join(f"{cmc['reserve_peak_Nm'][r]:.1f}" for r in res) + " N·m |")
    lines.append(f"| `back` (L5/S1 level) compression peak | {so['l5s1']['compression_peak_N']:.0f} N | "
                 f"{cmc['l5s1']['compression_peak_N']:.0f} N |")
    return "\n".join(lines)


# The muscle-force paper ("Muscle force prediction in OpenSim using skeleton motion optimization results as input
# data", Xiang lab; shared/papers/002): its text on Figs. 6-7 (CMC on its own 2D prediction, leg and spine models),
# the range over the lift [N]; "–" where it gives no value. Not liftpin's numbers: shown beside them.
PAPER_GROUPS = {"glutei": "3100-3400", "hamstrings": "no significant change", "quadriceps": "vasti ≈1600 initially",
                "gastrocnemius_soleus": "–", "erector_spinae": "shown", "multifidus": "–",
                "internal_oblique": "800-1200", "external_oblique": "–", "latissimus_dorsi": "415-430",
                "rectus_abdominis": "–"}
ALL_GROUPS = {**GROUPS, "erector_spinae": "erector spinae", "multifidus": "multifidus",
              "internal_oblique": "internal oblique", "external_oblique": "external oblique",
              "latissimus_dorsi": "latissimus dorsi", "rectus_abdominis": "rectus abdominis"}
MUSCLE_RUNS = [("subject8_3d", "pose2sim", "so"), ("subject8_2d", "rajagopal2016", "so"),
               ("subject8_2d", "rajagopal2016", "cmc"), ("subject8_2d", "gait10dof18musc", "so")]


def muscles_section() -> str:
    """The muscle-group table of every ``liftpin muscles`` result under ``export/`` (:data:`MUSCLE_RUNS`), beside
    the paper's Figs. 6-7: right-side group sums (min-max over the lift, muscles counted, the largest muscle), the
    L5/S1 (or ``back``) reaction, the pelvis residuals, the hip reserves and the run's size and time. A column
    whose prediction is not the folder's current one says so."""
    runs = []
    for study, target, method in MUSCLE_RUNS:
        path = REPO / "export" / study / f"muscles_{target}_{method}" / "summary.json"
        if path.exists():
            current = json.loads((REPO / "export" / study / "result.json").read_text())["weight_N"]
            runs.append((study, target, method, json.loads(path.read_text()), current))
    if not runs:
        return "(no `liftpin muscles` result under export/: `make run` makes them when ../shared/ is present)"
    head = ["", "paper (Figs. 6-7; CMC, 2D prediction, leg + spine models)"]
    for study, target, method, d, current in runs:
        stale = "" if abs(d["box_weight_N"] - current) < 1e-6 else f", an older prediction (now {current:.1f} N)"
        head.append(f"{'3D' if study.endswith('3d') else '2D'} → {target} {method.upper()} (W = "
                    f"{d['box_weight_N']:.1f} N, T = {d['lift_time_s']:.3f} s{stale})")
    lines = ["Written by `python benchmarks/readme_results.py` from the `muscles_*/summary.json` of `export/"
             "subject8_2d` and `export/subject8_3d` (right-side muscle groups, each the sum of its muscles' forces, "
             "minimum to maximum over the lift [N]; muscles in the group, the largest one and its peak):", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for key, label in ALL_GROUPS.items():
        cells = [label, PAPER_GROUPS[key]]
        for *_, d, _ in runs:
            g = d["muscle_groups_right"].get(key)
            cells.append("" if g is None else f"{g['sum_min_N']:.0f}-{g['sum_max_N']:.0f} ({g['muscles']}; "
                         f"{g['largest_muscle']} {g['largest_muscle_peak_N']:.0f})")
        lines.append("| " + " | ".join(cells) + " |")

    def row(label: str, paper: str, cell) -> None:
        lines.append("| " + " | ".join([label, paper] + [cell(d) for *_, d, _ in runs]) + " |")

    row("L5/S1 compression peak, AP shear peak [kN] (joint)", "–",
        lambda d: f"{d['l5s1']['compression_peak_N'] / 1000:.2f}, {d['l5s1']['shear_ap_peak_abs_N'] / 1000:.2f} "
                  f"(`{d['l5s1']['joint']}`)")
    row("pelvis residual force RMS (% of body + box weight)", "–",
        lambda d: f"{d['residual_force_rms_N']:.1f} N ({d['residual_force_rms_percent_of_body_plus_box_weight']:.1f}"
                  " %)")
    row("pelvis residual moment RMS", "–", lambda d: f"{d['residual_moment_rms_Nm']:.1f} N·m")
    row("hip flexion reserve peak (/ ID peak), r / l", "–",
        lambda d: " / ".join(f"{d['reserve_peak_Nm'][k]:.1f}" for k in ("hip_flexion_r", "hip_flexion_l")
                             if k in d["reserve_peak_Nm"]) + " N·m ("
        + " / ".join(f"{d['reserve_peak_ratio'][k]:.2f}" for k in ("hip_flexion_r", "hip_flexion_l")
                     if k in d["reserve_peak_ratio"]) + ")")
    row("time step, frames, solve + joint reaction time", "–",
        lambda d: f"{d['time_step_s'] * 1000:.0f} ms, {d['frames']}, "
                  f"{d['timings_s'].get('so_s', d['timings_s'].get('cmc_s', 0.0)):.0f} s + "
                  f"{d['timings_s']['joint_reaction_s']:.0f} s")
    return "\n".join(lines)


def main() -> int:
    for name in ("results", "cmc", "muscles"):
        read_block(name)  # every block present, or nothing is written
    write_block("results", section())
    write_block("cmc", cmc_section())
    write_block("muscles", muscles_section())
    print("README.md results regenerated")
    return 0


if __name__ == "__main__":
    sys.exit(main())

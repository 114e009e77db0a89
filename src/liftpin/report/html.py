"""``report.html``: one self-contained page (no network) that an ergonomist reads at a glance.

Sections: headline (weight, time, trusted or not, the limiting factors in words), references, NIOSH lifting
equation, the Liberty Mutual lift equations, spine L5/S1, the 3D viewer, figures, and the details behind them.
Images are embedded as data URIs and the viewer's JavaScript comes from the installed meshcat package.
"""

from __future__ import annotations

import base64
import html
import math

from liftpin.exceptions import LiftpinError
from liftpin.report import liberty_mutual, niosh, spine
from liftpin.report import limits as limits_mod
from liftpin.report.folder import PredictionFolder
from liftpin.report.scene import Scene

G = 9.80665  # [m/s²] standard gravity: N <-> kg
NIOSH_SOURCE = ("Waters, Putz-Anderson &amp; Garg (1994), <i>Applications Manual for the Revised NIOSH Lifting "
                "Equation</i>, DHHS (NIOSH) Publication 94-110 (revised 2021)")
HIGH_SPEED_CM_S = 76.2  # [cm/s] "about 30 inches/second" (manual section 1.2, footnote 4)

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0 auto;
       max-width: 1180px; padding: 0 18px 40px; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; margin: 18px 0 4px; }
h2 { border-bottom: 2px solid #ddd; padding-bottom: 3px; margin-top: 34px; }
.sub { color: #666; margin: 0 0 14px; }
.headline { display: flex; gap: 18px; flex-wrap: wrap; margin: 12px 0; }
.card { border: 1px solid #ccc; border-radius: 8px; padding: 10px 16px; min-width: 170px; background: #fafafa; }
.card .big { font-size: 1.7em; font-weight: 600; } .card .small { color: #555; font-size: 0.9em; }
.ok { color: #17702b; } .bad { color: #b00020; } .warn { color: #a55b00; }
table { border-collapse: collapse; margin: 8px 0 12px; }
th, td { border: 1px solid #ddd; padding: 4px 9px; text-align: left; vertical-align: top; }
th { background: #f1f1f1; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
img { max-width: 100%; border: 1px solid #eee; } figure { margin: 14px 0; }
figcaption { color: #555; font-size: 0.92em; } .note { color: #555; font-size: 0.92em; }
.controls { margin: 6px 0 10px; display: flex; gap: 12px; align-items: center; }
ul.limits li { margin: 3px 0; }
"""
CAPTIONS = {
    "snapshots.png": "Stick figures of the prediction (liftpin predict).",
    "joint_angles.png": "Joint angles against time.",
    "joint_angles_lr.png": "Left against right joint angles (3D).",
    "torques.png": "Joint torques against their strength limits.",
    "grf_cop.png": "Ground reaction and centre of pressure against heel and toe.",
    "grf_lr.png": "Left and right vertical ground reactions (3D).",
    "experiment.png": "Predicted against measured joint angles.",
    "muscles.png": "Muscle forces (liftpin muscles, OpenSim static optimization).",
}


def render(pred: PredictionFolder, scene: Scene | None, snapshots_png: bytes | None, viewer: str | None,
           scene_error: str | None = None, sex: str | None = None) -> str:
    """The whole page as a string; ``sex`` is the subject's (for the Liberty Mutual equations)."""
    task, result = pred.task, pred.result
    parts = [f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
             f"<title>liftpin report: {_e(task.study.name)}</title><style>{CSS}</style></head><body>",
             f"<h1>{_e(task.study.name)}: predicted lift</h1>",
             f"<p class=\"sub\">model <b>{_e(pred.model_name)}</b>, subject <b>{_e(task.study.subject)}</b>, "
             f"objective <b>{_e(str(result.get('objective_kind', task.objective.kind)))}</b>; made from the "
             "<code>result.json</code>, <code>task.json</code> and <code>trajectories.csv</code> beside this page"
             "</p>"]
    parts.append(_headline(pred))
    parts.append(_references(pred))
    parts.append(_guarded("NIOSH lifting equation", lambda: _niosh(pred)))
    parts.append(_guarded("Liberty Mutual lifting equations", lambda: _liberty_mutual(pred, sex)))
    parts.append(_guarded("Spine: L5/S1 loads", lambda: _spine(pred)))
    parts.append("<h2>3D viewer</h2>")
    if viewer:
        parts.append("<p class=\"note\">Drag to rotate, scroll to zoom, right-drag to pan. The slider sets the "
                     "time; &#9654; plays the lift at real time. Green arrows: ground reaction on each foot "
                     f"(1 m per kN). {_e(_sentence('; '.join(scene.notes))) if scene else ''}</p>")
        parts.append(viewer)
    else:
        parts.append(f"<p class=\"bad\">No viewer: {_e(scene_error or 'the scene could not be built')}</p>")
    parts.append(_figures(pred, snapshots_png))
    parts.append(_details(pred))
    parts.append("<p class=\"note\">Written by <code>liftpin report</code> from the files of this folder only "
                 "(result.json, task.json, trajectories.csv, the figures) and the subject's model.</p>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


def _guarded(title: str, section) -> str:
    """A section, or its title and why it could not be computed (a missing column or an invalid input): one
    section's gap does not cost the page."""
    try:
        return section()
    except LiftpinError as err:
        reason = str(err)
    except KeyError as err:
        reason = f"trajectories.csv has no column {err.args[0]!r}"
    return f"<h2>{_e(title)}</h2><p class=\"bad\">Not computed: {_e(reason)}</p>"


def _headline(pred: PredictionFolder) -> str:
    result = pred.result
    weight, time = pred.weight_N, pred.lift_time_s
    kind = result.get("objective_kind", pred.task.objective.kind)
    weight_title = "maximum box weight" if kind == "max_weight" else "box weight (given)"
    trusted, why = _trust(result)
    cards = [
        f"<div class=\"card\"><div class=\"small\">{weight_title}</div><div class=\"big\">{weight:.1f} N</div>"
        f"<div class=\"small\">{weight / G:.1f} kg</div></div>",
        f"<div class=\"card\"><div class=\"small\">lift time</div><div class=\"big\">{time:.2f} s</div>"
        f"<div class=\"small\">{'free' if pred.task.motion.lift_time_s is None else 'fixed'}</div></div>",
        f"<div class=\"card\"><div class=\"small\">result</div><div class=\"big {'ok' if trusted else 'bad'}\">"
        f"{'trusted' if trusted else 'NOT trusted'}</div><div class=\"small\">{_e(why)}</div></div>",
    ]
    try:
        _, res = niosh_result(pred)
        li = res.lifting_index
        if not math.isinf(li):
            small = f"lifting index {li:.2f}"
        elif res.origin.rwl > 0:
            small = (f"outside the equation's limits; origin alone {res.origin.rwl * G:.0f} N "
                     f"(LI {res.load_kg / res.origin.rwl:.2f})")
        else:
            small = "outside the equation's limits"
        cards.append(f"<div class=\"card\"><div class=\"small\">NIOSH RWL (same geometry)</div><div class=\"big\">"
                     f"{res.rwl_kg * G:.0f} N</div><div class=\"small\">{_e(small)}</div></div>")
    except (LiftpinError, KeyError):
        pass  # the NIOSH section says why
    peaks = [v for v in spine.spine_values(pred.trajectories, pred.folder)
             if v.kind == "compression" and v.peak_N is not None]
    if peaks:
        top = max(peaks, key=lambda v: v.peak_N)
        css = "bad" if top.peak_N > spine.MAXIMUM_LIMIT_N else "warn" if top.peak_N > spine.ACTION_LIMIT_N else "ok"
        cards.append(f"<div class=\"card\"><div class=\"small\">peak L5/S1 compression</div><div class=\"big "
                     f"{css}\">{top.peak_N / 1000:.1f} kN</div><div class=\"small\">limits 3.4 / 6.4 kN</div></div>")
    out = ["<h2>Headline</h2>", f"<div class=\"headline\">{''.join(cards)}</div>"]
    rows = limits_mod.active_rows(result)
    grouped = limits_mod.group_limits(rows)
    limits = [lim for lim in grouped if not lim.is_task_condition]
    model_rows = sorted({lim.words for lim in grouped if lim.block in limits_mod.MODEL_BLOCKS})
    if limits:
        title = ("What limited the lift" if kind == "max_weight" else
                 "What shaped the motion (the weight is given)")
        out.append(f"<p><b>{title}</b> (constraints at their bounds at the optimum):</p>"
                   "<ul class=\"limits\">" + "".join(f"<li>{_e(lim.text(time))}</li>" for lim in limits) + "</ul>")
        if model_rows:
            out.append("<p class=\"note\">Modelling tolerances also at their bounds: " + _e("; ".join(model_rows))
                       + ".</p>")
    else:
        ratios = limits_mod.strength_ratio_limits(result)
        if ratios:
            out.append("<p><b>What limited the lift</b>: result.json lists no active constraints for this model; "
                       "from the peak torque/strength ratios (≥ 0.999), the strength limits reached are: "
                       + _e(", ".join(ratios)) + ".</p>")
        else:
            out.append("<p>result.json lists no active constraints.</p>")
    bounds = limits_mod.range_bound_texts(result)
    if any(bounds.values()):
        items = "".join(f"<li>{_e(when)}: {_e(text)}</li>" for key, when in (("start", "t = 0"), ("end", "t = T"))
                        for text in bounds.get(key, []))
        margin = any(e.get("task_margin_deg") is not None
                     for e in (result.get("joints_at_range_bounds") or {}).get("end", []))
        also = ("; a joint that the task's end margin, motion.end_range_margin_deg, holds inside its range is listed "
                "as such, not tested") if margin else ""
        out.append("<p><b>Joints at a range limit</b> (tested: how far inside its limit each could be held with "
                   f"the box still held statically at its place{also}):</p><ul class=\"limits\">" + items + "</ul>")
    return "\n".join(out)


def _trust(result: dict) -> tuple[bool, str]:
    solver = result.get("solver") or {}
    status = solver.get("status", "unknown status")
    violated = result.get("violated_constraints") or []
    beyond = (result.get("check_grid") or {}).get("beyond_tolerance") or []
    if not solver.get("success"):
        return False, f"the solver did not converge ({status})"
    if violated:
        return False, f"{len(violated)} constraint(s) violated"
    if beyond:
        return False, f"{len(beyond)} constraint(s) beyond tolerance between the nodes"
    grid = (result.get("check_grid") or {}).get("points")
    where = f", every constraint holds on the {grid}-point check grid" if grid else ", constraints hold at the nodes"
    return True, f"IPOPT converged ({status}){where}"


def _references(pred: PredictionFolder) -> str:
    ref = pred.task.reference
    out = ["<h2>References</h2>"]
    if not ref.values:
        out.append("<p class=\"note\">The pipeline has no <code>[reference]</code> section: no published or measured "
                   "values to compare with.</p>")
        return "\n".join(out)
    rows = [f"<tr><td><b>this prediction</b></td><td class=\"num\">{pred.weight_N:.2f}</td>"
            f"<td class=\"num\"></td><td class=\"num\">{pred.lift_time_s:.3f}</td></tr>"]
    for v in ref.values:
        diff = 100.0 * (pred.weight_N - v.weight_N) / v.weight_N if v.weight_N > 0 else math.nan
        t = "" if v.lift_time_s is None else f"{v.lift_time_s:.3f}"
        rows.append(f"<tr><td>{_e(v.label)}</td><td class=\"num\">{v.weight_N:.2f}</td>"
                    f"<td class=\"num\">{diff:+.1f} %</td><td class=\"num\">{t}</td></tr>")
    out.append("<table><tr><th></th><th>weight [N]</th><th>prediction against it</th><th>lift time [s]</th></tr>"
               + "".join(rows) + "</table>")
    if ref.source:
        out.append(f"<p class=\"note\">Source: {_e(ref.source)}</p>")
    return "\n".join(out)


def niosh_result(pred: PredictionFolder) -> tuple[niosh.LiftGeometry, niosh.NioshResult]:
    """The NIOSH assessment of the prediction's task geometry with the task's ``[niosh]`` options."""
    geo = niosh.lift_geometry(pred.trajectories)
    opts = pred.task.niosh
    res = niosh.assess_lift(geo.h_origin_cm, geo.v_origin_cm, geo.h_dest_cm, geo.v_dest_cm, pred.weight_N / G,
                            opts.frequency_per_min, opts.duration, opts.coupling, geo.a_origin_deg, geo.a_dest_deg,
                            opts.significant_control)
    return geo, res


def _niosh(pred: PredictionFolder) -> str:
    geo, res = niosh_result(pred)
    opts = pred.task.niosh
    out = ["<h2>NIOSH lifting equation</h2>",
           f"<p>Recommended weight limit (RWL) and lifting index (LI) of the revised NIOSH equation ({NIOSH_SOURCE}) "
           "for the same task geometry: hands at the grip points of the prediction at t = 0 (origin) and t = T "
           "(destination); H from the mid-point between the ankles, V above the floor, D = |V<sub>dest</sub> − "
           f"V<sub>origin</sub>| = {res.d:.1f} cm; frequency {opts.frequency_per_min:g} lifts/min, "
           f"{opts.duration} duration, {opts.coupling} coupling (task options <code>[niosh]</code>).</p>"]
    head = ("<tr><th></th><th>H [cm]</th><th>V [cm]</th><th>A [°]</th><th>HM</th><th>VM</th><th>DM</th>"
            "<th>AM</th><th>FM</th><th>CM</th><th>RWL [kg]</th><th>RWL [N]</th>"
            "<th>LI of the predicted weight</th></tr>")
    rows = []
    for p in (res.origin, res.destination):
        m = p.multipliers
        li = "∞ (RWL = 0)" if p.rwl <= 0 else f"{res.load_kg / p.rwl:.2f}"
        rows.append(f"<tr><td>{p.where}</td>" + "".join(f"<td class=\"num\">{x:.1f}</td>" for x in (p.h, p.v, p.a_deg))
                    + "".join(f"<td class=\"num\">{x:.3f}</td>" for x in (m.hm, m.vm, m.dm, m.am, m.fm, m.cm))
                    + f"<td class=\"num\">{p.rwl:.2f}</td><td class=\"num\">{p.rwl * G:.1f}</td>"
                    f"<td class=\"num\">{li}</td></tr>")
    out.append("<table>" + head + "".join(rows) + "</table>")
    governing = ("the lower of origin and destination (significant control at the destination, section 2.3)"
                 if res.significant_control else "the origin (no significant control at the destination)")
    li = res.lifting_index
    li_text = "not defined (RWL = 0)" if math.isinf(li) else f"{li:.2f}"
    verdict = ("the task is outside the equation's limits (RWL = 0)" if math.isinf(li) else
               "LI ≤ 1: the design goal of the manual (section 1.4.3)" if li <= 1.0 else
               "LI > 1: increased risk of lifting-related low back pain for some workers (section 1.4.3)"
               + ("; LI > 3: nearly all workers at increased risk" if li > 3.0 else ""))
    out.append(f"<p><b>RWL = {res.rwl_kg:.2f} kg ({res.rwl_kg * G:.1f} N)</b>, {governing}. Lifting index of the "
               f"predicted weight ({pred.weight_N:.1f} N): <b>LI = {li_text}</b>: {verdict}.</p>")
    if math.isinf(li) and res.origin.rwl > 0:
        out.append(f"<p>At the origin alone: RWL = {res.origin.rwl:.2f} kg ({res.origin.rwl * G:.1f} N), "
                   f"LI = {res.load_kg / res.origin.rwl:.2f}.</p>")
    notes = [f"{p.where}: {n}" for p in (res.origin, res.destination) for n in p.notes]
    mean_speed = res.d / pred.lift_time_s if pred.lift_time_s > 0 else math.inf  # [cm/s]
    notes.append(f"mean vertical hand speed D/T = {mean_speed:.0f} cm/s; the manual does not apply to high-speed "
                 f"lifts (about {HIGH_SPEED_CM_S:.0f} cm/s, section 1.2)"
                 + (": this lift is faster" if mean_speed > HIGH_SPEED_CM_S else ""))
    if pred.task.feet.friction < 0.4:
        notes.append(f"foot-floor friction {pred.task.feet.friction:g} < 0.4: outside the manual's conditions")
    out.append("<ul class=\"note\">" + "".join(f"<li>{_e(n)}</li>" for n in notes) + "</ul>")
    out.append("<p class=\"note\">The two numbers answer different questions: the RWL is a load that nearly all "
               "healthy workers could lift repeatedly over up to 8 hours without an increased risk of low back "
               "pain; liftpin's maximum is the heaviest box this one subject's modelled strength and balance allow "
               "once. Multipliers are computed from the formulas (manual p. 7), FM from Table 5 and CM from "
               "Table 7 (see <code>liftpin/report/niosh.py</code>).</p>")
    return "\n".join(out)


def _liberty_mutual(pred: PredictionFolder, sex: str | None) -> str:
    out = ["<h2>Liberty Mutual lifting equations</h2>"]
    geo = niosh.lift_geometry(pred.trajectories)
    h_all = _grip_reach_m(pred)
    h_max, h_mean = float(max(h_all)), float(sum(h_all) / len(h_all))
    opts = pred.task.niosh
    v0, v1 = geo.v_origin_cm / 100.0, geo.v_dest_cm / 100.0  # [m]
    sexes = [sex] + [s for s in ("male", "female") if s != sex] if sex in ("male", "female") else ["male", "female"]
    load = pred.weight_N / G  # [kg]
    out.append("<p>Maximum acceptable load (MAL) of the Liberty Mutual lift equations (Potvin, Ciriello, Snook, "
               "Maynard &amp; Brogmus 2021, <i>Ergonomics</i> 64(8):955-970; the Snook &amp; Ciriello tables as "
               "equations): the load that 50 % of workers of a sex would accept for 8 hours of this lift. Inputs: "
               f"reach H = {h_max:.2f} m (the largest during the lift; the paper allows the mean or the maximum, "
               f"mean {h_mean:.2f} m), V = {v0:.3f} m to {v1:.3f} m (DV = {abs(v1 - v0):.3f} m, VRM = "
               f"{0.5 * (v0 + v1):.3f} m), F = {opts.frequency_per_min:g} per min, coupling {opts.coupling} "
               "(coupling scale factor 1.0 / 0.925 / 0.84 for good / fair / poor, section 4.3).</p>")
    rows = []
    for s in sexes:
        res = liberty_mutual.lift_mal(s, h_max, v0, v1, opts.frequency_per_min, opts.coupling)
        mean_h = liberty_mutual.lift_mal(s, h_mean, v0, v1, opts.frequency_per_min, opts.coupling)
        status = "applies" if res.applies else "outside the equation: " + "; ".join(res.outside)
        subject = " (the subject's)" if s == sex else ""
        rows.append(f"<tr><td>{s}{subject}</td><td class=\"num\">{res.mal_kg:.1f}</td>"
                    f"<td class=\"num\">{mean_h.mal_kg:.1f}</td><td class=\"num\">{res.mal_75_kg:.1f}</td>"
                    f"<td class=\"num\">{res.percent_capable(load):.1f} %</td>"
                    f"<td class=\"num\">{res.h_sf:.3f} / {res.vrm_sf:.3f} / {res.dv_sf:.3f} / {res.f_sf:.3f} / "
                    f"{res.coupling_sf:.3f}</td><td>{_e(status)}</td></tr>")
    out.append("<table><tr><th>sex</th><th>MAL [kg] (max H)</th><th>MAL [kg] (mean H)</th>"
               "<th>acceptable to 75 % [kg]</th><th>would accept the predicted "
               f"{load:.1f} kg</th><th>H / VRM / DV / F / coupling scale factors</th><th>range check</th></tr>"
               + "".join(rows) + "</table>")
    out.append("<p class=\"note\">The paper's design criterion is a load acceptable to at least 75 % of "
               "females (section 3.4). The equations are for smooth two-handed lifts without significant "
               "twisting, of boxes with handles (the coupling factor corrects for none), 8 hours a day; they "
               "do not account for box size. Coefficients: <code>liftpin/report/liberty_mutual.py</code>.</p>")
    return "\n".join(out)


def _grip_reach_m(pred: PredictionFolder) -> list[float]:
    """Horizontal distance [m] of the hands' mid-point from the ankles' mid-point at every row."""
    traj = pred.trajectories
    if "grip_x_m" in traj:
        x = traj["grip_x_m"].to_numpy(float)
        y = traj["grip_y_m"].to_numpy(float) if "grip_y_m" in traj else 0.0 * x
    else:
        x = 0.5 * (traj["grip_r_x_m"].to_numpy(float) + traj["grip_l_x_m"].to_numpy(float))
        y = 0.5 * (traj["grip_r_y_m"].to_numpy(float) + traj["grip_l_y_m"].to_numpy(float))
    return [math.hypot(a, b) for a, b in zip(x, y, strict=True)]


def _spine(pred: PredictionFolder) -> str:
    back = (pred.result.get("ergonomics") or {}).get("back_muscle_model")
    values = spine.spine_values(pred.trajectories, pred.folder)
    out = ["<h2>Spine: L5/S1 loads</h2>",
           f"<p>Peak L5/S1 loads against the NIOSH compression limits: {spine.ACTION_LIMIT_N / 1000:.1f} kN (action "
           f"limit) and {spine.MAXIMUM_LIMIT_N / 1000:.1f} kN (maximum permissible limit) (NIOSH 1981, Work "
           "Practices Guide for Manual Lifting; the biomechanical criterion of Waters et al. 1993).</p>"]
    rows = []
    for v in values:
        peak = "—" if v.peak_N is None else f"{v.peak_N:.0f}"
        when = "" if v.time_s is None else f"{v.time_s:.2f}"
        css = "" if v.peak_N is None or v.kind != "compression" else (
            "bad" if v.peak_N > spine.MAXIMUM_LIMIT_N else "warn" if v.peak_N > spine.ACTION_LIMIT_N else "ok")
        rows.append(f"<tr><td>{_e(v.label)}</td><td class=\"num\">{peak}</td><td class=\"num\">{when}</td>"
                    f"<td class=\"{css}\">{_e(v.verdict)}</td><td>{_e(v.source)}</td></tr>")
    out.append("<table><tr><th>L5/S1 load</th><th>peak [N]</th><th>at [s]</th><th>against the limits</th>"
               "<th>from</th></tr>" + "".join(rows) + "</table>")
    if all(v.peak_N is None for v in values):
        out.append(f"<p class=\"note\">L5/S1 loads are not computed for the {_e(pred.model_name)} model.</p>")
    if back:
        out.append(f"<p class=\"note\">Back model of the prediction: {_e(back)}.</p>")
    muscles = spine.muscle_outputs(pred.folder)
    if muscles and not any("muscle model" in v.label for v in values):
        out.append("<p class=\"note\">Muscle forces are present (" + _e(", ".join(p.name for p in muscles))
                   + "), but they hold no L5/S1 compression (the target model has no lumbar muscles), so there "
                   "is no muscle-based spine value.</p>")
    elif not muscles:
        out.append("<p class=\"note\">No muscle-model output in this folder (<code>liftpin muscles</code> not "
                   "run).</p>")
    return "\n".join(out)


def _figures(pred: PredictionFolder, snapshots_png: bytes | None) -> str:
    out = ["<h2>Figures</h2>"]
    if snapshots_png:
        out.append(_img(snapshots_png, "3D snapshots at 0, 25, 50, 75 and 100 % of the lift time, from the side "
                        "and from the front-oblique, equal axes [m]: bones, head, box, table, floor and the "
                        "ground reaction on each foot (green, 1 m per kN)."))
    for path in pred.figures():
        caption = CAPTIONS.get(path.name, path.stem.replace("_", " "))
        out.append(_img(path.read_bytes(), f"{caption} (<code>{_e(path.name)}</code>)"))
    return "\n".join(out)


def _details(pred: PredictionFolder) -> str:
    result = pred.result
    out = ["<h2>Details</h2>"]
    rows = limits_mod.active_rows(result)
    if rows:
        lines = "".join(
            f"<tr><td><code>{_e(r.name)}</code></td><td>{_e(limits_mod.words(r.block, r.entry))}</td>"
            f"<td class=\"num\">{'' if r.time_s is None else f'{r.time_s:.3f}'}</td></tr>" for r in rows)
        out.append("<details><summary>Active constraint rows (" + str(len(rows)) + ")</summary><table><tr><th>row"
                   "</th><th>in words</th><th>t [s]</th></tr>" + lines + "</table></details>")
    runs = (result.get("solver") or {}).get("runs") or []
    if runs:
        lines = "".join(f"<tr><td>{_e(str(r.get('label', '')))}</td><td>{_e(str(r.get('status', '')))}</td>"
                        f"<td class=\"num\">{r.get('iterations', '')}</td>"
                        f"<td class=\"num\">{float(r.get('solve_s', 0.0)):.2f}</td></tr>" for r in runs)
        out.append("<details><summary>IPOPT runs (" + str(len(runs)) + ")</summary><table><tr><th>run</th>"
                   "<th>status</th><th>iterations</th><th>solve [s]</th></tr>" + lines + "</table></details>")
    return "\n".join(out)


def _img(png: bytes, caption: str) -> str:
    data = base64.b64encode(png).decode("ascii")
    return (f"<figure><img alt=\"figure\" src=\"data:image/png;base64,{data}\">"
            f"<figcaption>{caption}</figcaption></figure>")


def _sentence(text: str) -> str:
    """``text`` with a capital first letter and a full stop (empty stays empty)."""
    return f"{text[0].upper()}{text[1:]}." if text else ""


def _e(text: str) -> str:
    return html.escape(str(text), quote=True)

"""Constraint rows in words: the joints, directions, sides, body points and foot edges of liftpin's constraint
blocks (``strength_upper[hip_flexion_r]`` -> "right hip flexion strength"). Plain tables and one function, shared by
the report (:mod:`liftpin.report.limits`) and the error messages of the posture search
(:mod:`liftpin.problem.diagnosis`)."""

from __future__ import annotations

# DOF (side suffix removed) -> (joint, positive direction, negative direction); the positive direction is the
# one named by the DOF (liftpin models --dofs). strength_upper bounds the positive torque, strength_lower the
# negative one.
DOF_WORDS: dict[str, tuple[str, str, str]] = {
    "hip_flexion": ("hip", "flexion", "extension"),
    "hip_adduction": ("hip", "adduction", "abduction"),
    "hip_rotation": ("hip", "internal rotation", "external rotation"),
    "knee_flexion": ("knee", "flexion", "extension"),
    "ankle_dorsiflexion": ("ankle", "dorsiflexion", "plantarflexion"),
    "subtalar_inversion": ("subtalar", "inversion", "eversion"),
    "mtp_extension": ("toe (MTP)", "extension", "flexion"),
    "spine_flexion": ("spine", "flexion", "extension"),
    "lumbar_flexion": ("lumbar spine", "flexion", "extension"),
    "lumbar_bending": ("lumbar spine", "left bending", "right bending"),
    "lumbar_rotation": ("lumbar spine", "left rotation", "right rotation"),
    "thoracic_flexion": ("thoracic spine", "flexion", "extension"),
    "thoracic_bending": ("thoracic spine", "left bending", "right bending"),
    "thoracic_rotation": ("thoracic spine", "left rotation", "right rotation"),
    "shoulder_flexion": ("shoulder", "flexion", "extension"),
    "shoulder_abduction": ("shoulder", "abduction", "adduction"),
    "shoulder_rotation": ("shoulder", "internal rotation", "external rotation"),
    "elbow_flexion": ("elbow", "flexion", "extension"),
    "forearm_pronation": ("forearm", "pronation", "supination"),
    "wrist_flexion": ("wrist", "flexion", "extension"),
    "wrist_deviation": ("wrist", "ulnar deviation", "radial deviation"),
}

SIDES = {"r": "right", "l": "left"}

# box_clears_body entries: the body points the box must clear.
BODY_POINTS = {
    "toe": "toes", "shank": "shins", "knee": "knees", "thigh_low": "lower thighs", "thigh_high": "upper thighs",
    "hip": "hips", "l5s1": "lower abdomen (L5/S1 level)", "chest": "chest", "head": "head", "thigh": "thighs",
    "trunk": "trunk",
}

COP_EDGES = {"toe": "toes", "heel": "heels", "medial": "inner edge of the foot",
             "lateral": "outer edge of the foot"}

# Blocks whose entries are "<side>_<detail>" in 3D: one phrase per side.
PER_SIDE = frozenset({"foot_flat", "foot_fixed", "friction", "free_moment", "normal_force", "toe_strength"})


def words(block: str, entry: str | None) -> str:
    """One active block and entry in words (the table of this module); unknown blocks keep their names."""
    entry_text = "" if entry in (None, "") else str(entry)
    if block in ("strength_upper", "strength_lower"):
        dof, side = _split_side(entry_text)
        joint, positive, negative = DOF_WORDS.get(dof, (dof.replace("_", " "), "positive", "negative"))
        direction = positive if block == "strength_upper" else negative
        prefix = f"{side} " if side else ""
        return f"{prefix}{joint} {direction} strength"
    base, side = _split_side(block)
    if entry_text[:2] in ("r_", "l_") and base in PER_SIDE | {"cop_in_foot"}:  # 3D: "<side>_<detail>" entries
        side, entry_text = SIDES[entry_text[0]], entry_text[2:]
    elif entry_text in SIDES and base in PER_SIDE:
        side, entry_text = SIDES[entry_text], ""
    elif entry_text == "feet" and base in PER_SIDE:
        entry_text = ""
    foot = f"{side} foot" if side else "foot"
    if base == "foot_fixed":
        return f"{foot} held on its place (±2 mm)"
    if base == "toe_strength":
        which = f"{side} foot" if side else "both feet"
        return f"toe flexor strength ({which}: load ahead of the ball of the foot)"
    if base == "cop_in_foot":
        edge = COP_EDGES.get(entry_text, entry_text or "foot edge")
        where = f"the {edge}" if not side else f"the {edge} ({side} foot)"
        return f"balance at {where}"
    if base == "normal_force":
        return f"{foot} about to lift off (least normal force)"
    if base == "friction":
        return f"{foot} about to slip (friction)"
    if base == "foot_flat":
        return f"{foot} flat on the floor"
    if base == "free_moment":
        return f"{foot} about to twist (free moment)"
    if block == "box_clears_body":
        point, point_side = _split_side(entry_text)
        name = BODY_POINTS.get(point, point.replace("_", " ") or "body")
        if point_side and name.endswith("s") and name != "toes":
            name = name[:-1]  # one leg: "the right knee"
        return f"box clearance at the {f'{point_side} ' if point_side else ''}{name}"
    fixed = {
        "box_above_floor": "box on the floor",
        "box_clears_table": "box clearance at the table edge",
        "trunk_inclination": "trunk inclination limit",
        "pelvis_tilt_range": "pelvis tilt range",
        "hand_distance": "distance between the hands (box width)",
        "box_level": "box kept level",
        "kinematic_symmetry": "left-right symmetry of the joint angles (±0.1 rad)",
        "mirror_symmetry": "no lateral bending or axial rotation of pelvis and spine beyond ±0.05 rad (mirror image)",
        "box_facing_forward": "box facing forward",
        "hand_load_difference": "share of the box load between the hands (Eq. 12)",
        "static_start": "at rest at the start",
        "static_end": "at rest at the end",
        "box_start": "box at its start position",
        "box_end": "box at its end position",
    }
    if block in fixed:
        return fixed[block]
    return f"{block.replace('_', ' ')}" + (f" [{entry_text}]" if entry_text else "")




def _split_side(name: str) -> tuple[str, str]:
    """``hip_flexion_r`` -> (``hip_flexion``, ``right``); names without a side suffix keep an empty side."""
    if len(name) > 2 and name[-2] == "_" and name[-1] in SIDES:
        return name[:-2], SIDES[name[-1]]
    return name, ""

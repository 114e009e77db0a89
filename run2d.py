import json, sys, time
import numpy as np
from liftpin.task import load_task, task_from_dict
from liftpin.results import task_dict
from liftpin.solve import predict
name = sys.argv[1]; extra = json.loads(sys.argv[2]) if len(sys.argv) > 2 else {}
t = load_task(f"pipelines/{name}.toml")
d = task_dict(t)
d.pop("source", None); d["motion"].update(extra)
d["solver"]["progress"] = False
t2 = task_from_dict(d, source=t.source)
t0 = time.time()
sol = predict(t2)
print("success", sol.success, sol.failure, [v.name for v in sol.violated][:5])
sol.unseal()
print(f"W {sol.weight_N:.2f} T {sol.lift_time_s:.3f} J {sol.objective:.6f} wall {time.time()-t0:.0f}s")
print("end bounds", [(e["joint"], e["limit"], round(e["angle_deg"],2)) for e in sol.range_bounds["end"]])
print("start bounds", [(e["joint"], e["limit"], round(e["angle_deg"],2)) for e in sol.range_bounds["start"]])
if sol.stand_up:
    su = sol.stand_up
    print("stand_up", su["time_s"], su["effort_integral"], {k: round(np.degrees(v),1) for k,v in su["end_posture_rad"].items()})
    print("check", {k: v for k, v in su["check"]["max_excess_by_constraint"].items() if v > 0}, su["check"]["beyond_tolerance"][:5])
tr = sol.trajectories
for j in sol.joint_names[:12]:
    pass
print("end angles deg", {n: round(float(np.degrees(sol.column(n)[-1])),1) for n in sol.joint_names if n in ("hip_flexion","knee_flexion","ankle_dorsiflexion","spine_flexion","shoulder_flexion","elbow_flexion")})
print("active", sorted({a["block"] for a in sol.active}))
np.save(f"/tmp/sb/{name}_{'su' if extra else 'ref'}.npy", sol.x)

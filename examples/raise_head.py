# Raise the creature's head by 15° with the report's system, then with the paper's defaults.
import lapdeform

V, F, groups = lapdeform.read_mesh("meshes/creature.obj")
head, body = groups["head"], groups["body"]
raised = lapdeform.deform(V, F, head, rotate=("x", -15), preset="report")
lapdeform.write_mesh("creature_raised.ply", raised, F)

session = lapdeform.Deformer(V, F, weights="cotan", interp="slerp")  # factors per constraint set
session.set_constraints(head, fixed=body)
for degrees in (-10, -20, -30):                                      # each pose back-substitutes
    V2 = session.deform(rotate=("x", degrees), pivot="centroid")
print(session.measure(V2, V2[session.handle])["volume"])

#!/usr/bin/env python3
# Optional cross-check (issue 10): `pip install ross-rotordynamics "plotly<6"`, then
# `python3 scripts/ross_check.py` prints ROSS 2.3.0's mesh stiffness (mean, max, min, N/m) of
# the pairs below; tests/energy_stiffness.rs holds the 27/35 numbers it printed.
import warnings, json
warnings.filterwarnings("ignore")
from ross.gear_element import GearElementTVMS, Mesh
from ross.materials import Material
from ross.units import Q_
mat = Material("Gear_steel", rho=Q_(7.81, "g/cm**3"), E=Q_(206, "GPa"), Poisson=0.3)
def gear(z):
    return GearElementTVMS(n=0, material=mat, module=Q_(2, "mm"), width=Q_(20, "mm"),
        n_teeth=z, bore_diameter=Q_(35, "mm"), pr_angle=Q_(20, "deg"))
out = {}
for a, b in [(27, 35), (35, 27), (40, 80), (35, 35)]:
    m = Mesh(gear(a), gear(b))
    _, k = m.get_stiffness_for_mesh_period(1, 1000)
    out[f"{a}/{b}"] = [sum(k)/len(k), max(k), min(k)]
print(json.dumps(out))

"""Print the verification tables of docs/linear.md (sections 3 and 4).

Run: ``python benchmarks/linear_tables.py`` (about 20 s on 2 cores).
"""
import numpy as np
import groundres as gr
from groundres import PaperForm, unstable_bands
from groundres.linear.eigen import eigenvalues
from groundres.linear.floquet import monodromy, trace_integral
from groundres.linear.floquet_modes import floquet_response
from groundres.linear.neutral import required_blade_damping
from groundres.linear.deutsch import deutsch_comparison, resonance_speed, deutsch_nb, deutsch_band
from groundres.linear.design import failed_damper_study
from groundres.model.units import rad_s_to_rpm
fmt=lambda bs: ", ".join(f"[{b.low:.8f}, {b.high:.8f}]" for b in bs) or "none"
wid=lambda bs: sum(b.high-b.low for b in bs)
floquet_bands=lambda m, lo, hi: unstable_bands(m, lo, hi, method="floquet")
LIGHT=PaperForm(epsilon=0.02,nu0=0.3,n0=0.05,nb=0.1)
for name in ['tongue1984','hammond1974_x']:
    g=gr.example(name); m=g.paper; lo,hi=(float(v) for v in g.to_omega(g.speed_range))
    print('##',name, m.epsilon,m.nu0,m.n0,m.nb, lo,hi)
    mb=unstable_bands(m,lo,hi); print('multiblade', fmt(mb), wid(mb))
    fb=floquet_bands(m,lo,hi); print('floquet   ', fmt(fb), wid(fb))
    for bd in [(0.5,1,1,1),(0,1,1,1)]:
        md=m.with_(blade_damping=tuple(m.nb*np.array(bd,float))); b=floquet_bands(md,lo,hi)
        print('dissimilar',bd, fmt(b), wid(b), [b_.peak_growth for b_ in b])
        if g.units == "SI" and b:
            p0=g.scales.speed; print('   rpm', [(float(rad_s_to_rpm(x.low*p0)), float(rad_s_to_rpm(x.high*p0))) for x in b])
    b2=floquet_bands(m.with_(n_blades=2),lo,hi); print('n=2', fmt(b2), wid(b2))
    b3=floquet_bands(m.with_(n_blades=3),lo,hi); print('n=3', fmt(b3), wid(b3))
print('## LIGHT')
m=LIGHT; lo,hi=0.5,3.0
mb=unstable_bands(m,lo,hi); print('multiblade', fmt(mb), wid(mb))
for bd in [(0.5,1,1,1),(0,1,1,1),(0,1,0,1),(0,0,1,1)]:
    md=m.with_(blade_damping=tuple(m.nb*np.array(bd,float))); b=floquet_bands(md,lo,hi)
    print('dissimilar',bd, fmt(b), wid(b))
b2=floquet_bands(m.with_(n_blades=2),lo,hi); print('n=2', fmt(b2), wid(b2))
# Floquet vs multiblade agreement
worst=0
for n in [3,4,5]:
  for w in np.linspace(0.3,5,12):
    mm=LIGHT.with_(n_blades=n)
    got=np.sort(floquet_response(mm,[w]).eigenvalues.real[0])
    lag=np.roots([1,2*mm.nb,float(mm.omega_b2(w))]).real
    ref=np.sort(np.concatenate([eigenvalues(mm,w).real,np.tile(lag,n-2)]))
    worst=max(worst,np.abs(got-ref).max())
print('floquet vs multiblade worst', worst)
worst=0
for n in [2,3,4]:
  for w in np.linspace(0.3,5,8):
    mm=LIGHT.with_(n_blades=n, blade_damping=tuple(np.linspace(0,0.2,n)))
    worst=max(worst, abs(np.linalg.slogdet(monodromy(mm,w))[1]-trace_integral(mm,w)))
print('liouville worst', worst)
# Deutsch table
_,wb=resonance_speed(LIGHT)
t=np.array([0.08,0.04,0.02,0.01,0.005,0.0025,0.00125])
r=deutsch_comparison(LIGHT,t,np.sqrt(t/(8*wb)))
print('deutsch scaled'); [print(f"{a:.5f} {b:.5f} {c:.6f} {d:.6f} {e:.4f} {f:+.2e}") for a,b,c,d,e,f in zip(r.epsilon,r.n0,r.nb_deutsch,r.nb_exact,r.omega_exact,r.relative_error)]
r=deutsch_comparison(LIGHT,t,0.05)
print('deutsch n0=0.05'); [print(f"{a:.5f} {b:.5f} {c:.6f} {d:.6f} {e:.4f} {f:+.2e}") for a,b,c,d,e,f in zip(r.epsilon,r.n0,r.nb_deutsch,r.nb_exact,r.omega_exact,r.relative_error)]
m=gr.example('tongue1984').paper
print('tongue deutsch', deutsch_nb(m), required_blade_damping(m,0.5,4.0))
for e,d in [(0.02,0.05),(0.005,0.02),(0.001,0.01)]:
    mm=PaperForm(epsilon=e,nu0=0.3,n0=d,nb=d); print('band', e,d, deutsch_band(mm), fmt(unstable_bands(mm,0.5,3)))
# one damper degrading (linear.design.failed_damper_study, blade 1; the rotors are identical)
hx=gr.example("hammond1974_x")
for name, m, (lo, hi) in [("light", LIGHT, (0.5, 3.0)),
                          ("hammond1974_x", hx.paper, tuple(float(v) for v in hx.to_omega(hx.speed_range))),
                          ("tongue1984", gr.example("tongue1984").paper, (0.5, 3.0))]:
    st = failed_damper_study(m, lo, hi, fractions=[1.0, 0.75, 0.5, 0.25, 0.1, 0.05, 0.0])
    print("degradation", name)
    for c in st.cases:
        print(f"  {c['fraction']:.2f} {fmt(c['bands'])} width {c['width']:.4f} peak {c['peak_growth']:.5f}")

"""
Coleman diagram of Hammond's helicopter
=======================================

The modal frequencies and growth rates of Hammond's (1974) helicopter
(``hammond1974``: fuselage in x and y on the landing gear, four blades) against
rotor speed, from the multiblade equations (:func:`groundres.linear_response`). The modes are tracked by their
shapes (MAC) and named by them. :func:`groundres.plots.linear.coleman_figure`
draws the fixed- and rotating-frame frequencies and the growth rates.
"""

import matplotlib.pyplot as plt
import numpy as np

import groundres as gr
from groundres.plots.linear import coleman_figure

model = gr.example("hammond1974")
speeds = np.linspace(*model.speed_range, 200)  # rotor speeds, rad/s (an SI model)
resp = gr.linear_response(model, speeds)       # the multiblade method: identical blades
print(f"method {resp.method}; modes {', '.join(resp.modes)}")

fig = coleman_figure(resp)
plt.show()

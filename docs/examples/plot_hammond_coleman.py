"""
Coleman diagram of Hammond's helicopter
=======================================

The modal frequencies and growth rates of Hammond's (1974) helicopter
(``hammond1974``: fuselage in x and y on the landing gear, four blades) against
rotor speed, from the multiblade equations. The modes are tracked by their
shapes (MAC) and named by them. :func:`groundres.plots.linear.coleman_figure`
draws the fixed- and rotating-frame frequencies and the growth rates.
"""

import matplotlib.pyplot as plt
import numpy as np

from groundres import example
from groundres.linear import modal_response
from groundres.plots.linear import coleman_figure

ex = example("hammond1974")
speeds = np.linspace(*ex.speed_range, 200)  # rotor speeds, rad/s
resp = modal_response(ex.ground, speeds)

fig = coleman_figure(resp)
plt.show()

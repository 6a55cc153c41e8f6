"""The web app's figures: pure functions, results in, plotly figures out (no Dash, no I/O).

- :mod:`figures.sizing`: the sizing results (design-space maps, budgets, Fig. 20.4, Table 20.1,
  the ground-power breakdown);
- :mod:`figures.flight`: simulated flights and landing campaigns (the chapter's Figs. 20.8 to
  20.11, a full cycle's views, approach and final, winch and catch);
- :mod:`figures.envelope`: a campaign's landing envelope against the Dryden intensity W20;
- :mod:`figures.study`: a design study (maps over the grid, the Pareto plot, the envelope per
  design);
- :mod:`figures.power`: what a design yields (power curve, the site's winds, yield budget);
- :mod:`figures.common`: what they share (a placeholder figure, a legend under the plot).
"""

import plotly.io as pio

# The app's figures use plotly_white. Made the process-wide default once, here, on importing
# any figure module: a new figure then starts from the already validated template, whereas
# ``template="plotly_white"`` in ``update_layout`` re-validates it on every figure (about
# 12 ms each, a tenth of the budget of a design-space callback).
pio.templates.default = "plotly_white"

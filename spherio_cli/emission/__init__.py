"""Hadron emission from the freeze-out surface: the manual's hadron-emission block.

The first part estimates the number of hadrons of each species from each frozen-out SPH particle with
statistical (Bose/Fermi) distributions: weigpr() (the Cooper-Frye momentum integral of the element's
dSigma_mu, :func:`.weigpr.weigpr`), peso() (the same with the normal assumed time-like, so that the element's
volume is nu/s, :func:`.weigpr.peso`) and setevg(), which stores the yields summed over the particles. The second
part draws the hadrons themselves: evgen() with prodis() (the emission probability of a momentum) and pdmax()
(its maximum over momenta, the envelope of the rejection sampling).
"""

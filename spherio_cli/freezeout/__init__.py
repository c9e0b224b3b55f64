"""The freeze-out block of the manual (lssf, flintp, normal, normal_ce, checkce, probce, checkxn, recordxn).

``lssf.Lssf`` is the hook solvediff() calls after every step: thermal Cooper-Frye freeze-out at tempfzout with the
three-point interpolation, the initial surface, and the ``ihydromode 01`` coupling; ``continuous.Emission`` the
continuous emission (emcontinua, kappa); ``chemical.Chemical`` the chemical freeze-out (quimfz, iquimmode);
``normal`` the normals and surface elements. The product is a :class:`~spherio_cli.state.FreezeoutSurface`.
"""

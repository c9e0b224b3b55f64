"""Outputs of a run: the surveillance log ztr.data, and (as the later blocks land) HDF5, tables and hadron lists.

Only this package imports file-format libraries (h5py, uproot).
"""

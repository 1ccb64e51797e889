"""
The ``so3-interp`` command line, an adapter over the planner and the study.

``main`` (the commands ``compare``, ``path``, ``study``), ``args`` (parsing the boundaries and
the flags), ``formats`` (text, CSV and JSON) and ``plots`` (PNG figures, with matplotlib).
Nothing in the package imports it but ``__main__``; degrees exist only here.
"""

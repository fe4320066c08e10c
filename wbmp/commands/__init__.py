"""Sub-commands of the ``wbmp`` CLI, one module each (see :mod:`wbmp.cli`)."""
